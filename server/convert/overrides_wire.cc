#include "server/convert/overrides_wire.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"
#include "server/core/guidance/guidance_fields.h"
#include "server/core/planning/planner_fields.h"

namespace conav::convert {
namespace {

using google::protobuf::FieldDescriptor;

/// @throws WireError outside the field's kOverrideRanges entry;
///   std::logic_error for a numeric override that has none.
void check_range(const google::protobuf::Descriptor* d, const char* name, double v) {
  for (const OverrideRange& r : kOverrideRanges) {
    if (r.name != name) continue;
    const bool above_min = r.min_included ? v >= r.min : v > r.min;
    if (std::isfinite(v) && above_min && v <= r.max) return;
    std::ostringstream s;
    s << d->name() << "." << name << " must be in " << (r.min_included ? "[" : "(") << r.min << ", "
      << r.max << "], got " << v;
    throw WireError(s.str());
  }
  throw std::logic_error(std::string(d->full_name()) + "." + name + " has no range in " +
                         "kOverrideRanges");
}

/// Sets every parameter `visit` names whose same-named field is present in `m`.
template <class Params, class Visit>
void apply_by_name(const google::protobuf::Message& m, Params& params, Visit visit) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const google::protobuf::Reflection* r = m.GetReflection();
  visit(params, [&](const char* name, auto& field) {
    const FieldDescriptor* fd = d->FindFieldByName(name);
    if (fd == nullptr || !r->HasField(m, fd)) return;
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) {
      if (fd->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
        field = r->GetBool(m, fd);
        return;
      }
    } else if constexpr (std::is_integral_v<T>) {
      if (fd->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
        const std::uint32_t v = r->GetUInt32(m, fd);
        check_range(d, name, static_cast<double>(v));
        field = static_cast<T>(v);
        return;
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      if (fd->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
        const double v = r->GetDouble(m, fd);
        check_range(d, name, v);
        field = v;
        return;
      }
    }
    throw std::logic_error(std::string(d->full_name()) + "." + name +
                           " has a type its parameter cannot take");
  });
}

}  // namespace

void apply_overrides(const v1::PlannerOverrides& overrides, planning::PlannerParams& params) {
  apply_by_name(overrides, params, [](auto& p, auto&& f) { planning::visit_planner_params(p, f); });
}

void apply_overrides(const v1::GuidanceOverrides& overrides, guidance::GuidanceParams& params) {
  apply_by_name(overrides, params,
                [](auto& p, auto&& f) { guidance::visit_guidance_params(p, f); });
  if (overrides.mode() == v1::GUIDANCE_MODE_CLF_CBF) params.mode = guidance::GuidanceMode::kClfCbf;
  if (overrides.mode() == v1::GUIDANCE_MODE_CLF_ONLY) {
    params.mode = guidance::GuidanceMode::kClfOnly;
  }
  if (overrides.cbf_model() == v1::CBF_MODEL_POINT) params.cbf_model = guidance::CbfModel::kPoint;
  if (overrides.cbf_model() == v1::CBF_MODEL_LOOKAHEAD) {
    params.cbf_model = guidance::CbfModel::kLookahead;
  }
}

}  // namespace conav::convert
