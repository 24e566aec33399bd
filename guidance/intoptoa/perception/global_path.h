// INTOPTOA global path by graph search over the cuboid database (thesis §5.5, Table 3,
// Eq. 90-94). Nodes are made around (four corners at the horizontal clearance) and on top (the
// four roof-edge midpoints pushed out by the horizontal clearance, at top + vertical clearance)
// of every cuboid; nearby nodes are merged; nodes inside other cuboids are raised over them.
// Edges run only forward along the leg (the cubic approximation of Eq. 90-93 needs dx > 0), so
// the graph is a DAG ordered by the along-leg coordinate and the dynamic programme of Eq. 94 is
// one backward sweep from the destination. An edge is rejected if the segment enters a cuboid
// grown by check_fraction of the clearances, or if the Eq. 93 peak acceleration (lateral, and
// vertical with z in place of y) exceeds accel_max * accel_margin.
//
// Frames: inputs and outputs in W. "Along" (s) and "cross" (y) coordinates are in the guidance
// frame: s along the leg direction (angle leg_angle from world x), y to its left, z up.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "guidance/intoptoa/perception/cuboid_db.h"

namespace ofn::perception {

/// Cost of an edge in the dynamic programme.
enum class PathObjective {
  kShortest,  ///< 3D length [m]
  kFastest,   ///< time [s]: max(horizontal length / speed, |dz| / climb_rate_max)
};

/// Constant parameters of the global path search (defaults: thesis benchmark values §6.1).
struct GlobalPathParams {
  double clearance_horizontal = 7.62;  ///< node distance from a cuboid's sides [m] (25 ft)
  double clearance_vertical = 6.035;   ///< node height over a cuboid's top [m] (19.8 ft)
  double check_fraction = 0.9;       ///< segments must keep this fraction of the clearances (0, 1]
  double merge_distance = 2.0;       ///< nodes closer than this are merged (Table 3 step 3) [m]
  double speed = 3.048;              ///< V of Eq. 93 and of the time costs [m/s] (10 ft/s)
  double climb_rate_max = 1.524;     ///< vertical speed for time costs [m/s] (5 ft/s)
  double accel_max = 0.5;            ///< acceleration limit [m/s^2] (1.64 ft/s^2)
  double accel_margin = 2.0;         ///< Eq. 93 estimate may exceed accel_max by this factor
  bool check_vertical_accel = true;  ///< apply Eq. 93 to z as well as to y
  /// If no path passes the Eq. 93 check, search again with violating edges kept at cost +
  /// accel_penalty each (the thesis's "big number") and report kAccelLimited; false: kNoPath.
  bool accel_fallback = true;
  double accel_penalty = 1e4;  ///< [cost units: m or s]
  PathObjective objective = PathObjective::kShortest;
  double lateral_extension = 200.0;  ///< extends_lateral cuboids widened by this per side [m]
  double min_node_height = 2.0;      ///< nodes kept at least this above ground_height [m]
  double ground_height = 0.0;        ///< [m], world z
  double output_spacing = 5.0;       ///< spacing of the interpolated path [m]
  double update_period = 1.0;        ///< search period for the caller [s] (thesis: 1 s)
};

/// What a graph node is.
enum class NodeKind { kStart, kGoal, kSide, kTop };

/// One node of the search graph.
struct PathNode {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double s = 0.0;  ///< along-leg coordinate relative to the start [m]
  NodeKind kind = NodeKind::kSide;
  int cuboid = -1;  ///< index of the cuboid it was made from (-1 for start/goal)
};

/// The search graph: nodes sorted by s (start first, goal last), forward edges in CSR form.
struct PathGraph {
  std::vector<PathNode> nodes;
  std::vector<int> edge_begin;  ///< edges of node k are [edge_begin[k], edge_begin[k+1])
  std::vector<int> edge_to;
  std::vector<double> edge_cost;
  std::vector<char> edge_accel_violation;  ///< 1 if the edge fails Eq. 93 (soft graphs only)
  int start = 0, goal = 0;                 ///< node indices
  int rejected_intersection = 0, rejected_accel = 0, nodes_merged = 0, nodes_dropped = 0;
};

/// Interpolated path point.
struct PathSample {
  double t_s = 0.0;  ///< time [s] (t0 + travel time)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

/// kOk: every edge passes both checks; kAccelLimited: the best path needs edges that fail the
/// Eq. 93 check (fallback search); kNoPath: every path intersects a cuboid (or the goal is not
/// ahead along the leg); kBadInput: non-finite input or non-positive speed/spacing.
enum class PathStatus { kOk, kNoPath, kBadInput, kAccelLimited };
const char* path_status_name(PathStatus s);

/// Result of one global path search.
struct GlobalPath {
  PathStatus status = PathStatus::kNoPath;
  std::vector<Eigen::Vector3d> waypoints_W;  ///< chosen nodes, start to goal
  std::vector<PathSample> samples;           ///< polyline resampled at output_spacing, with times
  double cost = 0.0;                         ///< DP cost (m or s by objective)
  int nodes = 0, edges = 0, rejected_intersection = 0, rejected_accel = 0;
  int accel_violations = 0;  ///< edges of the chosen path failing Eq. 93 (kAccelLimited)
};

/// Eq. 91: coefficients a0..a3 of y(t) = a0 + a1 t + a2 t^2 + a3 t^3 with y(0) = y0, y(tf) = yN,
/// y'(0) = yp0, y'(tf) = ypN (tf > 0).
Eigen::Vector4d cubic_coefficients(double y0, double yN, double yp0, double ypN, double tf);
/// Eq. 93: peak |y''| of the cubic between nodes dx apart along the leg and dy apart across, at
/// constant speed V with both end slopes along the leg: 6 |dy| V^2 / dx^2 [m/s^2]. +inf if
/// dx <= 0.
double cubic_peak_accel(double dx, double dy, double speed);

/// Table 3 steps 1-6: builds the node set and the feasible forward edges. With
/// `accel_soft`, edges failing Eq. 93 are kept at cost + accel_penalty and flagged.
PathGraph build_path_graph(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                           double leg_angle, const std::vector<Cuboid>& cuboids,
                           const GlobalPathParams& params, bool accel_soft = false);

/// Optimal node sequence from graph.start to graph.goal and its cost; empty if unreachable.
struct NodeSequence {
  std::vector<int> nodes;
  double cost = 0.0;
};
/// Eq. 94 dynamic programming: backward sweep over the DAG from the goal.
NodeSequence solve_dp(const PathGraph& graph);
/// Plain Dijkstra on the same graph (cross-check of solve_dp).
NodeSequence solve_dijkstra(const PathGraph& graph);

/// Table 3 steps 1-8: graph, DP, interpolated path (times from t0_s).
GlobalPath plan_global_path(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                            double leg_angle, const std::vector<Cuboid>& cuboids,
                            const GlobalPathParams& params, double t0_s = 0.0);

/// Position on the interpolated path at time t_s (linear, clamped to the ends). Path must have
/// at least one sample.
Eigen::Vector3d sample_path(const GlobalPath& path, double t_s);

/// True if the segment a-b enters the cuboid grown by (grow_h, grow_h, grow_v) (bottom not
/// grown); z_max is taken as +inf if `unbounded_up`.
bool segment_hits_cuboid(const Cuboid& c, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                         double grow_h, double grow_v, bool unbounded_up = false);

}  // namespace ofn::perception
