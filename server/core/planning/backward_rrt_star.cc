#include "server/core/planning/backward_rrt_star.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include "server/core/common/check.h"
#include "server/core/planning/ompl_problem.h"

namespace conav::planning {

namespace ob = ompl::base;
using geometry::Pose2;

namespace {

/// The neighbour grid's cell (m): about a third of the rewiring radius of a 2,000-node tree
/// in the study's room, so a query scans a few dozen cells.
constexpr double kGridCellM = 0.5;

/// Writes a pose into an SE(2) state.
void set_state(ob::State* state, const Pose2& p) {
  auto* se2 = state->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  se2->setYaw(p.theta);
}

}  // namespace

BackwardRrtStar::BackwardRrtStar(const ob::SpaceInformationPtr& si,
                                 std::shared_ptr<const CollisionChecker> checker,
                                 const PlannerParams& params)
    : ob::Planner(si, "BackwardRrtStar"),
      checker_(std::move(checker)),
      params_(params),
      law_(params.steering) {
  validate(params_);
  CONAV_THROW_UNLESS(checker_ != nullptr, "BackwardRrtStar needs a collision checker");
  specs_.recognizedGoal = ob::GOAL_STATE;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  specs_.approximateSolutions = false;
}

BackwardRrtStar::~BackwardRrtStar() = default;

void BackwardRrtStar::clear() {
  ob::Planner::clear();
  tree_.reset();
  grid_.reset();
  start_node_ = kNoNode;
  iterations_ = 0;
}

std::unique_ptr<Tree> BackwardRrtStar::release_tree() {
  auto tree = std::move(tree_);
  clear();
  return tree;
}

Pose2 BackwardRrtStar::sample(const Pose2& start) {
  if (start_node_ == kNoNode && rng_.uniform01() < params_.start_bias) return start;
  // Positions closer to the bounds than the clearance can never be nodes: do not draw them.
  const geometry::Bounds& b = checker_->map().bounds;
  const double m = std::min(params_.clearance_m, 0.5 * std::min(b.width_m(), b.height_m()));
  return Pose2{rng_.uniformReal(b.x_min + m, b.x_max - m),
               rng_.uniformReal(b.y_min + m, b.y_max - m),
               rng_.uniformReal(-std::numbers::pi, std::numbers::pi)};
}

NodeId BackwardRrtStar::nearest(const Pose2& q) {
  grid_->nearest_k(q.x, q.y, params_.nearest_candidates, near_);
  NodeId best = kNoNode;
  double best_dist = 0.0;
  for (const auto& [r, id] : near_) {
    const double d = park_kuipers_distance(q, tree_->node(id).pose, params_.steering.metric);
    if (best == kNoNode || d < best_dist || (d == best_dist && id < best)) {
      best = id;
      best_dist = d;
    }
  }
  return best;
}

double BackwardRrtStar::neighbourhood_radius() const {
  const double n = static_cast<double>(tree_->size());
  if (n < 2.0) return params_.max_rewire_radius;
  return std::min(params_.max_rewire_radius, params_.rewire_gamma * std::cbrt(std::log(n) / n));
}

bool BackwardRrtStar::steer_free(const Pose2& from, const Pose2& to) {
  return law_.steer(from, to, trajectory_).reached && checker_->is_free(trajectory_);
}

std::vector<Pose2> BackwardRrtStar::stored_edge() const {
  // An exact-size copy: moving the scratch out would keep its capacity (the longest
  // trajectory seen so far) in every node, and the scratch would reallocate anyway.
  return std::vector<Pose2>(trajectory_.begin(), trajectory_.end());
}

NodeId BackwardRrtStar::connect(const Pose2& q, NodeId fallback) {
  const double radius = neighbourhood_radius();
  grid_->nearest_r(q.x, q.y, radius, near_);
  fallback_appended_ =
      std::none_of(near_.begin(), near_.end(), [&](const auto& n) { return n.second == fallback; });
  if (fallback_appended_) {
    const Pose2& f = tree_->node(fallback).pose;
    near_.emplace_back(std::hypot(q.x - f.x, q.y - f.y), fallback);
  }
  // The parent is the first collision-free neighbour in (cost + Dist, id) order. Dist >= r, so
  // cost + r bounds each neighbour's total from below: the metric is computed, in that order,
  // only for neighbours whose bound could still beat the best total known, which is the same
  // order as computing it for all and sorting (kSlack covers the last bits in which r and the
  // metric's own distance may differ, so no neighbour that could tie is left out).
  constexpr double kSlack = 1e-9;
  bounds_.clear();
  for (const auto& [r, id] : near_) bounds_.push_back(Bound{tree_->node(id).cost + r, id});
  // A heap, not a sort: only the first few bounds are ever looked at.
  const auto bound_after = [](const Bound& a, const Bound& b) { return a.total > b.total; };
  std::make_heap(bounds_.begin(), bounds_.end(), bound_after);
  // candidates_ is a min-heap on (total, id).
  const auto after = [](const Candidate& a, const Candidate& b) {
    return a.total != b.total ? a.total > b.total : a.id > b.id;
  };
  candidates_.clear();
  while (true) {
    while (!bounds_.empty() &&
           (candidates_.empty() || bounds_.front().total - kSlack <= candidates_.front().total)) {
      std::pop_heap(bounds_.begin(), bounds_.end(), bound_after);
      const NodeId id = bounds_.back().id;
      bounds_.pop_back();
      const double d = park_kuipers_distance(q, tree_->node(id).pose, params_.steering.metric);
      if (d > 0.0 && (d <= radius || id == fallback)) {
        candidates_.push_back(Candidate{id, d, tree_->node(id).cost + d});
        std::push_heap(candidates_.begin(), candidates_.end(), after);
      }
    }
    if (candidates_.empty()) break;
    std::pop_heap(candidates_.begin(), candidates_.end(), after);
    const Candidate c = candidates_.back();
    candidates_.pop_back();
    if (steer_free(q, tree_->node(c.id).pose)) {
      const NodeId id = tree_->add(q, c.id, c.dist, stored_edge());
      grid_->add(id, q.x, q.y);
      return id;
    }
  }
  return kNoNode;
}

void BackwardRrtStar::rewire(NodeId added) {
  // near_ still holds the positional neighbourhood computed when `added` was connected.
  const double radius = neighbourhood_radius();
  const Pose2 pose = tree_->node(added).pose;
  const NodeId parent = tree_->node(added).parent;
  const double added_cost = tree_->node(added).cost;
  // Dist >= r, so a node that r already cannot make cheaper is skipped without the metric (the
  // margin covers the last bits in which r and the metric's own distance may differ: the exact
  // test below would skip it too). Reparenting only lowers costs, so a node skipped now would
  // be skipped at its turn as well: only the others need the order the test has always run
  // in, ascending distance with the fallback (when connect() added it) last.
  rewire_order_.clear();
  const std::size_t grid_part = near_.size() - (fallback_appended_ ? 1 : 0);
  for (std::size_t i = 0; i < near_.size(); ++i) {
    const auto [r, m] = near_[i];
    if (m == parent || m == tree_->root() || m == added) continue;
    if (added_cost + r - 1e-12 >= tree_->node(m).cost - 1e-9) continue;
    rewire_order_.push_back({i < grid_part ? r : std::numeric_limits<double>::infinity(), m});
  }
  std::sort(rewire_order_.begin(), rewire_order_.end());
  for (const auto& [r, m] : rewire_order_) {
    const TreeNode& node = tree_->node(m);
    const double d = park_kuipers_distance(node.pose, pose, params_.steering.metric);
    if (d <= 0.0 || d > radius) continue;
    // An ancestor of `added` can never pass this test: its cost is below cost(added).
    if (tree_->node(added).cost + d >= node.cost - 1e-9) continue;
    if (steer_free(node.pose, pose)) tree_->reparent(m, added, d, stored_edge());
  }
}

void BackwardRrtStar::try_connect_start(const Pose2& start, NodeId added) {
  const Pose2& p = tree_->node(added).pose;
  if (std::hypot(p.x - start.x, p.y - start.y) > params_.max_extend_m) return;
  const NodeId id = connect(start, added);
  if (id == kNoNode) return;
  start_node_ = id;
  rewire(id);
}

ob::PlannerStatus BackwardRrtStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const auto* goal = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
  if (goal == nullptr || pdef_->getStartStateCount() == 0) {
    OMPL_ERROR("%s: needs one start state and a GoalState", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  const Pose2 goal_pose = to_pose(goal->getState());
  const Pose2 start = to_pose(pdef_->getStartState(0));
  if (!checker_->is_free(start.position())) return ob::PlannerStatus::INVALID_START;
  if (!checker_->is_free(goal_pose.position())) return ob::PlannerStatus::INVALID_GOAL;

  tree_ = std::make_unique<Tree>(goal_pose);
  grid_.emplace(checker_->map().bounds, kGridCellM);
  grid_->add(tree_->root(), goal_pose.x, goal_pose.y);
  rng_.setLocalSeed(params_.seed);
  start_node_ = start == goal_pose ? tree_->root() : kNoNode;
  iterations_ = 0;

  while (!ptc) {
    if (start_node_ != kNoNode && tree_->size() >= params_.max_nodes) break;
    ++iterations_;
    Pose2 q = sample(start);
    const bool is_start = q == start;
    const NodeId closest = nearest(q);
    const Pose2 near_pose = tree_->node(closest).pose;
    const double r = std::hypot(q.x - near_pose.x, q.y - near_pose.y);
    if (r > params_.max_extend_m) {
      // Too far: put the new node on the way, keeping the sampled heading.
      const double f = params_.max_extend_m / r;
      q.x = near_pose.x + f * (q.x - near_pose.x);
      q.y = near_pose.y + f * (q.y - near_pose.y);
    }
    if (!checker_->is_free(q.position())) continue;
    const NodeId added = connect(q, closest);
    if (added == kNoNode) continue;
    rewire(added);
    if (start_node_ != kNoNode) continue;
    if (is_start && q == start) {
      start_node_ = added;
    } else {
      try_connect_start(start, added);
    }
  }

  if (start_node_ == kNoNode) return ob::PlannerStatus::TIMEOUT;
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  for (NodeId id : tree_->branch(start_node_)) {
    ob::State* s = si_->allocState();
    set_state(s, tree_->node(id).pose);
    path->append(s);
    si_->freeState(s);
  }
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void BackwardRrtStar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!tree_) return;
  // PlannerData keeps pointers to states; it copies them when decoupled from the planner.
  std::vector<unsigned int> index(tree_->size());
  std::vector<ob::State*> states;
  states.reserve(tree_->size());
  for (NodeId id = 0; id < tree_->size(); ++id) {
    ob::State* s = si_->allocState();
    set_state(s, tree_->node(id).pose);
    states.push_back(s);
    if (id == tree_->root()) {
      index[id] = data.addGoalVertex(ob::PlannerDataVertex(s));
    } else if (id == start_node_) {
      index[id] = data.addStartVertex(ob::PlannerDataVertex(s));
    } else {
      index[id] = data.addVertex(ob::PlannerDataVertex(s));
    }
  }
  for (NodeId id = 1; id < tree_->size(); ++id) {
    const TreeNode& n = tree_->node(id);
    data.addEdge(index[id], index[n.parent], ob::PlannerDataEdge(),
                 ob::Cost(n.cost - tree_->node(n.parent).cost));
  }
  // The states were made for this call only: hand copies to `data` and free ours.
  data.decoupleFromPlanner();
  for (ob::State* s : states) si_->freeState(s);
}

}  // namespace conav::planning
