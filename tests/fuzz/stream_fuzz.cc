// libFuzzer: a serialized PilotCommand and RobotState from the wire, through the server's
// checks and one guidance step of a real session. Whatever comes, the reply's force is finite
// and within guidance.max_force_n, and nothing throws.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "conav/v1/conav.pb.h"
#include "server/convert/stream_wire.h"
#include "server/core/planning/plan_tree.h"
#include "server/session/session.h"

namespace {

conav::session::Session& session() {
  static conav::session::ManualClock clock;
  static std::unique_ptr<conav::session::Session> s = [] {
    conav::planning::silence_planner_info_logs();
    const auto scenario = conav::geometry::builtin_scenario("default");
    conav::session::Session::Settings settings;
    settings.planner.max_nodes = 300;
    auto made = std::make_unique<conav::session::Session>("s", "t", "w", "fuzz", "default",
                                                          scenario, settings, clock);
    auto outcome = std::make_shared<conav::session::TreeOutcome>();
    outcome->tree = conav::planning::plan_tree(scenario, settings.planner).tree;
    outcome->solved = true;
    made->on_tree(outcome, false);
    return made;
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte splits the rest: a RobotState, then a PilotCommand.
  const std::size_t split = std::min<std::size_t>(data[0], size - 1);
  conav::v1::RobotState state;
  conav::v1::PilotCommand command;
  if (state.ParseFromArray(data + 1, static_cast<int>(split)) &&
      !conav::convert::robot_state_problem(state)) {
    session().drive(conav::convert::from_proto(state));
  }
  if (!command.ParseFromArray(data + 1 + split, static_cast<int>(size - 1 - split))) return 0;
  if (conav::convert::pilot_command_problem(command)) return 0;
  const conav::session::PilotResult r = session().guide(conav::convert::from_proto(command));
  conav::v1::GuidanceReply reply;
  conav::convert::fill(r, &reply);
  const double f = std::hypot(reply.force_n().x(), reply.force_n().y());
  if (!std::isfinite(f) || f > 25.0 + 1e-9 || !std::isfinite(reply.force_angular_n()) ||
      std::abs(reply.force_linear_n()) > 25.0 + 1e-9) {
    std::abort();
  }
  return 0;
}
