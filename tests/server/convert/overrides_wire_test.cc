#include "server/convert/overrides_wire.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

#include "server/core/guidance/guidance_fields.h"
#include "server/core/planning/planner_fields.h"

namespace conav::convert {
namespace {

using google::protobuf::FieldDescriptor;

/// Every parameter name of a field list, with the field's value as a double.
template <class Params, class Visit>
std::map<std::string, double> values(Params& p, Visit visit) {
  std::map<std::string, double> out;
  visit(p, [&](const char* name, auto& field) { out[name] = static_cast<double>(field); });
  return out;
}

/// Sets every field of `m` (but `skip`) to a value that differs from the defaults, and
/// returns what each was set to.
std::map<std::string, double> set_all(google::protobuf::Message& m,
                                      const std::set<std::string>& skip) {
  std::map<std::string, double> set;
  const auto* d = m.GetDescriptor();
  const auto* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (skip.contains(f->name())) continue;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(&m, f, 0.125 * (i + 3));
        set[f->name()] = 0.125 * (i + 3);
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(&m, f, 100u + static_cast<unsigned>(i));
        set[f->name()] = 100.0 + i;
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        r->SetBool(&m, f, true);
        set[f->name()] = 1.0;
        break;
      default:
        ADD_FAILURE() << f->full_name() << " has a type no parameter has";
    }
  }
  return set;
}

template <class Message, class Params, class Visit>
void check_every_field_sets_its_parameter(const std::set<std::string>& skip, Visit visit) {
  Message m;
  const std::map<std::string, double> set = set_all(m, skip);
  ASSERT_FALSE(set.empty());
  Params p;
  const std::map<std::string, double> before = values(p, visit);
  apply_overrides(m, p);
  const std::map<std::string, double> after = values(p, visit);
  for (const auto& [name, value] : set) {
    ASSERT_TRUE(after.contains(name)) << name << " names no parameter: it would be ignored";
    EXPECT_EQ(after.at(name), value) << name;
  }
  // And nothing else changed.
  for (const auto& [name, value] : before) {
    if (!set.contains(name)) {
      EXPECT_EQ(after.at(name), value) << name;
    }
  }
}

TEST(OverridesWireTest, EveryPlannerOverrideSetsTheParameterOfItsName) {
  check_every_field_sets_its_parameter<v1::PlannerOverrides, planning::PlannerParams>(
      {}, [](auto& p, auto&& f) { planning::visit_planner_params(p, f); });
}

TEST(OverridesWireTest, EveryGuidanceOverrideSetsTheParameterOfItsName) {
  check_every_field_sets_its_parameter<v1::GuidanceOverrides, guidance::GuidanceParams>(
      {"mode", "cbf_model"}, [](auto& p, auto&& f) { guidance::visit_guidance_params(p, f); });
}

TEST(OverridesWireTest, TheCbfModelMapsToTheCoreAndUnspecifiedKeepsTheServers) {
  guidance::GuidanceParams p;
  v1::GuidanceOverrides o;
  apply_overrides(o, p);
  EXPECT_EQ(p.cbf_model, guidance::CbfModel::kPoint);
  o.set_cbf_model(v1::CBF_MODEL_LOOKAHEAD);
  apply_overrides(o, p);
  EXPECT_EQ(p.cbf_model, guidance::CbfModel::kLookahead);
  o.set_cbf_model(v1::CBF_MODEL_UNSPECIFIED);
  apply_overrides(o, p);
  EXPECT_EQ(p.cbf_model, guidance::CbfModel::kLookahead);
  o.set_cbf_model(v1::CBF_MODEL_POINT);
  apply_overrides(o, p);
  EXPECT_EQ(p.cbf_model, guidance::CbfModel::kPoint);
  o.set_cbf_lookahead_m(2.5);  // Past its range: refused, nothing applied.
  EXPECT_THROW(apply_overrides(o, p), WireError);
}

TEST(OverridesWireTest, UnsetFieldsKeepTheServersValuesAndModeMapsToTheCore) {
  planning::PlannerParams p;
  p.seed = 9;
  p.clearance_m = 0.3;
  v1::PlannerOverrides po;
  po.set_seed(0);  // Present with the default value: still an override.
  apply_overrides(po, p);
  EXPECT_EQ(p.seed, 0u);
  EXPECT_EQ(p.clearance_m, 0.3);

  guidance::GuidanceParams g;
  v1::GuidanceOverrides go;
  apply_overrides(go, g);
  EXPECT_EQ(g.mode, guidance::GuidanceMode::kClfCbf);
  go.set_mode(v1::GUIDANCE_MODE_CLF_ONLY);
  apply_overrides(go, g);
  EXPECT_EQ(g.mode, guidance::GuidanceMode::kClfOnly);
  go.set_mode(v1::GUIDANCE_MODE_UNSPECIFIED);  // Keeps what the server has.
  apply_overrides(go, g);
  EXPECT_EQ(g.mode, guidance::GuidanceMode::kClfOnly);
}

TEST(OverridesWireTest, EveryNumericOverrideIsBoundedToItsPhysicalRange) {
  const auto refusal = [](auto&& apply) {
    try {
      apply();
    } catch (const WireError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  guidance::GuidanceParams g;
  v1::GuidanceOverrides go;
  go.set_k_f(1.7e308);
  EXPECT_THAT(refusal([&] { apply_overrides(go, g); }),
              ::testing::HasSubstr("GuidanceOverrides.k_f must be in (0, 100], got 1.7e+308"));
  go.set_k_f(NAN);
  EXPECT_THAT(refusal([&] { apply_overrides(go, g); }), ::testing::HasSubstr("k_f"));
  // Every numeric field: its maximum is taken, just past it is not.
  for (const google::protobuf::Message* m :
       {static_cast<const google::protobuf::Message*>(&v1::PlannerOverrides::default_instance()),
        static_cast<const google::protobuf::Message*>(
            &v1::GuidanceOverrides::default_instance())}) {
    const auto* d = m->GetDescriptor();
    for (int i = 0; i < d->field_count(); ++i) {
      const FieldDescriptor* f = d->field(i);
      if (f->cpp_type() != FieldDescriptor::CPPTYPE_DOUBLE) continue;
      const auto range = std::find_if(std::begin(kOverrideRanges), std::end(kOverrideRanges),
                                      [&](const OverrideRange& r) { return r.name == f->name(); });
      ASSERT_NE(range, std::end(kOverrideRanges)) << f->name() << " has no range";
      for (double v : {range->max, std::nextafter(range->max, 1e300)}) {
        std::unique_ptr<google::protobuf::Message> o(m->New());
        o->GetReflection()->SetDouble(o.get(), f, v);
        planning::PlannerParams pp;
        guidance::GuidanceParams gp;
        const std::string what = refusal([&] {
          if (auto* po = dynamic_cast<v1::PlannerOverrides*>(o.get())) apply_overrides(*po, pp);
          if (auto* gpo = dynamic_cast<v1::GuidanceOverrides*>(o.get())) apply_overrides(*gpo, gp);
        });
        EXPECT_EQ(what == "(accepted)", v == range->max) << f->name() << " = " << v << ": " << what;
      }
    }
  }
}

}  // namespace
}  // namespace conav::convert
