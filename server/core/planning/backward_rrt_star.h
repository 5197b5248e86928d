#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/util/RandomNumbers.h>

#include "server/core/planning/collision_checker.h"
#include "server/core/planning/planner_params.h"
#include "server/core/planning/position_grid.h"
#include "server/core/planning/steering_law.h"
#include "server/core/planning/tree.h"

namespace conav::planning {

/// Non-holonomic RRT* (Park & Kuipers 2015, the seed's [23]) grown backward from the goal, as
/// the seed's §III-D asks: the root is x_f and the robot travels child -> parent, so any
/// branch is a route to the goal. Written against OMPL's base API on SE(2), so it runs in
/// OMPL's tools; in OMPL terms it solves the problem definition's start -> goal, rooting its
/// tree at the goal state (which must be a GoalState).
///
/// Why not OMPL's RRTstar rooted at the goal: it assumes a symmetric distance and
/// interpolation. Here an edge's cost is Dist(child -> parent) (seed eq. (3), asymmetric) and
/// its trajectory is the Park & Kuipers steering law driven from the child's pose to the
/// parent's. So:
///  * nearest: the least Dist(sample -> n) among the `nearest_candidates` nodes nearest to the
///    sample by position (not over the whole tree: a positional query, then the metric);
///  * choose parent: argmin cost(n) + Dist(new -> n) over the near set, first collision-free;
///  * rewire: node m takes `new` as parent when cost(new) + Dist(m -> new) < cost(m).
/// Neighbour queries go to a grid over positions (PositionGrid): Dist >= r (the positional
/// distance), so a Euclidean ball of radius R holds every node within metric radius R, which
/// are then filtered exactly.
///
/// Growth stops once x(t0) is a node and the tree has max_nodes nodes, or when the
/// termination condition fires. The same map, parameters and seed give the same tree.
class BackwardRrtStar : public ompl::base::Planner {
 public:
  /// @throws std::invalid_argument when `params` fails validate().
  BackwardRrtStar(const ompl::base::SpaceInformationPtr& si,
                  std::shared_ptr<const CollisionChecker> checker, const PlannerParams& params);
  ~BackwardRrtStar() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  /// Vertices are the tree nodes (root marked goal, x(t0) marked start); one edge per
  /// non-root node, child -> parent, weighted by its metric cost.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// The tree of the last solve(), or nullptr before one.
  const Tree* tree() const { return tree_.get(); }
  /// The node at x(t0), or kNoNode while it is not connected.
  NodeId start_node() const { return start_node_; }
  std::size_t iterations() const { return iterations_; }
  /// Hands the tree over (the planner is then cleared).
  std::unique_ptr<Tree> release_tree();

 private:
  struct Candidate {
    NodeId id;
    double dist;   ///< Metric distance in the direction the step needs.
    double total;  ///< cost(id) + dist, for choosing a parent.
  };

  struct Bound {
    double total;  ///< cost(id) + r: no more than cost(id) + Dist.
    NodeId id;
  };

  geometry::Pose2 sample(const geometry::Pose2& start);
  NodeId nearest(const geometry::Pose2& q);
  double neighbourhood_radius() const;
  /// Adds `q` with the cheapest collision-free parent among its neighbourhood, which always
  /// includes `fallback` (the nearest node); returns kNoNode if none can be reached.
  NodeId connect(const geometry::Pose2& q, NodeId fallback);
  void rewire(NodeId added);
  void try_connect_start(const geometry::Pose2& start, NodeId added);
  /// Steers into trajectory_; true when the law arrives and every point is free.
  bool steer_free(const geometry::Pose2& from, const geometry::Pose2& to);
  std::vector<geometry::Pose2> stored_edge() const;

  std::shared_ptr<const CollisionChecker> checker_;
  PlannerParams params_;
  SteeringLaw law_;
  ompl::RNG rng_;
  std::unique_ptr<Tree> tree_;
  std::optional<PositionGrid> grid_;
  NodeId start_node_ = kNoNode;
  std::size_t iterations_ = 0;
  // Scratch kept between iterations so the loop does not allocate once warmed up.
  std::vector<PositionGrid::Neighbour> near_;  ///< (positional distance, node).
  std::vector<Candidate> candidates_;
  std::vector<Bound> bounds_;
  std::vector<PositionGrid::Neighbour> rewire_order_;
  bool fallback_appended_ = false;  ///< near_'s last entry is connect()'s fallback, not the grid's.
  std::vector<geometry::Pose2> trajectory_;
};

}  // namespace conav::planning
