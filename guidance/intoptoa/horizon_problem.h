// The receding-horizon trajectory problem of INTOPTOA (thesis §5.2, Eq. 84–87, with the planning
// model Eq. 69–71), transcribed as in NTG (§2.2, Eq. 61–66): the flat outputs x, y, z (guidance
// frame, metres) are B-splines over normalised time tau in [0, 1]; t = tau * t_f with free t_f.
//
// Variables: [c_x (p), c_y (p), c_z (p), t_f], p = B-spline coefficients per output.
// Collocation: N nodes tau_j = (j / (N - 1))^g, j = 0..N-1 (both ends included), g the spline's
// grading (1: uniform, the thesis's; the breakpoints are graded the same way).
// Cost ("tracking", Eq. 84): t_f * sum_j mu_j sum_d ((p_d(t_j) - p_T,d(t_j)) / R_d)^2 with
//   trapezoidal weights mu_j (sum 1) and a target p_T(t) = p_T0 + v_T t (may move).
// Cost ("time", Eq. 68): t_f.
// Path constraints at nodes 1..N-1 (node 0 is the fixed current state):
//   clearance   z - h(x_W, y_W) >= clearance        (Eq. 85 on the height surface)
//   velocity    u in [u_min, u_max], v in [v_min, v_max], w in [w_min, w_max]    (Eq. 86)
//   speed       u^2 + v^2 + w^2 in [V_min^2, V_max^2]                              (Eq. 86)
//   optionally  u^2 + v^2 <= V_h,max^2 (a horizontal speed limit, as the benchmark's 10 ft/s)
//   ellipsoid   sum_d (a_d / a_max,d)^2 <= 1                                        (Eq. 75/86)
//   optionally  the same ellipsoid on the commanded acceleration a_c = a + tau_lag * da/dt (Eq. 71)
// Initial conditions at node 0: p, v, a equal to the current state (9 equalities).
// Terminal conditions at node N-1 (Eq. 87): x = x_f, w = 0, and a = 0 if selected; z = z_f if
// selected (Eq. 73, for the chapter-3 time-optimal studies). When the horizon reaches the final
// waypoint (input terminal_rest): also u = v = 0, y = y_f and a = 0, i.e. rest at the goal. These
// rest rows are always in the problem (fixed sparsity) and free unless terminal_rest is set.
//
// Derivatives: each row and the cost term of a node are written once as functions of the few node
// quantities they read (guidance/intoptoa/hyperdual.h); their exact gradients and Hessians in
// those quantities are chained to the coefficients and t_f. The height surface enters by its
// value, analytic gradient and curvature; the map gives no second derivatives, so the curvature
// is central differences of its gradient with step `height_hessian_step`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "guidance/intoptoa/bspline.h"
#include "guidance/intoptoa/guidance_frame.h"
#include "guidance/intoptoa/height_map.h"
#include "guidance/intoptoa/nlp.h"

namespace ofn::core {
class Section;
}

namespace ofn::intoptoa {

/// Which cost the horizon problem minimises.
enum class CostKind {
  kTracking,  ///< Eq. 84: integrated weighted squared distance to the target
  kTime,      ///< Eq. 68: the final time
};

/// Constant parameters of the horizon problem (SI units, guidance frame).
struct HorizonParams {
  BSplineSpec spline{6, 4, 5};  ///< thesis: k = 6, s = 4, l = 5 -> 14 coefficients
  int collocation_points = 30;  ///< N (>= 3)
  /// Clearance rows between the nodes: this many points per node interval (equally spaced in
  /// tau) carry the clearance row only (no cost, no other rows). 0: at the nodes only.
  int clearance_subdivisions = 0;
  CostKind cost = CostKind::kTracking;
  Eigen::Vector3d cost_scale{30.0, 10.0, 10.0};  ///< R_x, R_y, R_z of Eq. 84 [m]
  double clearance = 6.0;                        ///< R_s above the height surface [m]
  double u_min = 0.0, u_max = 10.0;              ///< longitudinal speed bounds [m/s]
  double v_min = -5.0, v_max = 5.0;              ///< lateral speed bounds [m/s]
  double w_min = -2.0, w_max = 3.0;              ///< vertical speed bounds (up +) [m/s]
  double speed_min = 0.0, speed_max = 12.0;      ///< total speed bounds [m/s]
  double speed_max_horizontal = 0.0;             ///< bound on sqrt(u^2 + v^2) [m/s]; 0: none
  Eigen::Vector3d accel_max{2.0, 2.0, 1.5};      ///< semi-axes of the ellipsoid [m/s^2]
  Eigen::Vector3d lag_tau{0.3, 0.3, 0.3};        ///< first-order lag tau_x,y,z of Eq. 71 [s]
  bool limit_command_accel = false;       ///< also bound a_c = a + tau da/dt by the ellipsoid
  bool terminal_accel_zero = false;       ///< Eq. 87: a(t_f) = 0 (true) or free (false)
  bool terminal_z_fixed = false;          ///< Eq. 73 (chapter-3 studies): z(t_f) = input z_final_G
  double t_f_min = 0.5, t_f_max = 120.0;  ///< bounds on the final time [s]
  double height_hessian_step = 0.1;       ///< step of the height map's 2nd differences [m]
  /// A horizon ending at rest at the goal (HorizonInput::terminal_rest) also ends at the goal's
  /// height: z(t_f) = input z_final_G there (else z(t_f) is tracked by the cost, not fixed).
  bool terminal_z_at_goal = false;
  /// Climb-out from below the clearance [m/s]; 0: off. When a solve starts lower than
  /// `clearance` above the surface (inside the grid's safety boundary), the clearance rows hold
  /// min(clearance, c0 + rate * t_j) instead: c0 the start's clearance, t_j = tau_j times the
  /// horizon's shortest time at u_max. A start that already meets the clearance, or one that
  /// reaches it by node 1 at this rate, gets the same bounds as with 0.
  double clearance_recovery_rate = 0.0;
  /// The climb-out's allowance holds over the start's surface only: where the surface under a
  /// clearance point is higher than under the start, the allowance (clearance minus the
  /// climb-out's bound) shrinks, to none over a rise of max(allowance, 0.5 m), by a smoothstep
  /// in the rise. So a plan starting inside the safety boundary may climb out in place or move
  /// away, but not carry its deficit onto higher ground (into the obstacle's clearance box).
  /// false: the allowance holds over any surface (the bounds alone, as before).
  bool clearance_recovery_level = false;
  /// The climb-out starts from the start's vertical state: the bound is c0 + rate * max(0, t -
  /// t_d) + max(w t, -w^2 / a_z), with w0 the start's climb rate, w = min(0, w0), t_d = 2 max(0,
  /// rate - w0) / a_z and a_z the ellipsoid's vertical semi-axis: a start at rest or descending
  /// is not asked for `rate` at once. From rest with zero acceleration a plan rises as a cubic
  /// at first and cannot follow a bound rising linearly from t = 0 within the acceleration
  /// limit (gen11_boxes: every solve of 0.1-4.9 s failed). false: c0 + rate * t from t = 0.
  bool clearance_recovery_onset = false;
};

struct HorizonInput;
/// Whether z(t_f) is held to HorizonInput::z_final_G: terminal_z_fixed, or terminal_z_at_goal on
/// a horizon ending at rest at the goal. The problem's kFinalZ row and the checker both use it.
bool final_z_fixed(const HorizonParams& p, const HorizonInput& in);

/// Reads HorizonParams from a section (keys documented in docs/intoptoa.md); `finish()` is left
/// to the caller. Throws core::ConfigError on bad values.
HorizonParams parse_horizon_params(core::Section& s);

/// The per-solve inputs: everything that changes from one receding-horizon step to the next.
struct HorizonInput {
  GuidanceFrame frame;                                 ///< guidance frame of the current leg
  Eigen::Vector3d p0_G = Eigen::Vector3d::Zero();      ///< current position [m]
  Eigen::Vector3d v0_G = Eigen::Vector3d::Zero();      ///< current velocity [m/s]
  Eigen::Vector3d a0_G = Eigen::Vector3d::Zero();      ///< current acceleration [m/s^2]
  Eigen::Vector3d target_G = Eigen::Vector3d::Zero();  ///< target at t = 0 [m]
  Eigen::Vector3d target_velocity_G = Eigen::Vector3d::Zero();  ///< target velocity [m/s]
  double x_final_G = 100.0;    ///< terminal longitudinal position (Eq. 87) [m]
  double z_final_G = 0.0;      ///< terminal height (terminal_z_fixed / _at_goal) [m]
  bool terminal_rest = false;  ///< end at rest at (x_final_G, y_final_G): u = v = 0, a = 0
  double y_final_G = 0.0;      ///< terminal lateral position if terminal_rest [m]
  double w_max = -1.0;         ///< climb-rate limit for this solve [m/s]; < 0: params' w_max
  /// V_tL of Eq. 86 for this solve [m/s]: the total speed is at least this at the nodes from
  /// `speed_min_node` on (the planner leaves the first nodes free while the vehicle speeds up);
  /// < 0: the params' speed_min at every node.
  double speed_min = -1.0;
  int speed_min_node = 1;          ///< first collocation node where `speed_min` holds (>= 1)
  const HeightMap* map = nullptr;  ///< obstacle surface; nullptr: no clearance constraint
};

/// What a constraint row expresses (for diagnostics and tests).
enum class RowKind {
  kClearance,
  kVelocity,  ///< axis = component
  kSpeedSq,
  kHorizontalSpeedSq,
  kAccelEllipsoid,
  kCommandAccelEllipsoid,
  kInitialPosition,  ///< axis = component
  kInitialVelocity,
  kInitialAccel,
  kFinalX,
  kFinalW,
  kFinalZ,
  kFinalAccel,
  kFinalVelocity,  ///< axis 0 or 1: u or v at the end (rest)
  kFinalY,
};

/// Diagnostic description of one constraint row.
struct RowInfo {
  RowKind kind;
  int node;  ///< collocation node index
  int axis;  ///< 0, 1, 2 or -1
};

/// The horizon NLP. Construction builds the collocation tables and the sparsity once;
/// `set_input` changes the per-solve data without allocating. Evaluations do not allocate.
class HorizonProblem final : public SparseNlp {
 public:
  /// Throws core::ConfigError if the params are inconsistent (load time).
  explicit HorizonProblem(const HorizonParams& params);

  void set_input(const HorizonInput& in);
  const HorizonInput& input() const { return in_; }
  const HorizonParams& params() const { return params_; }
  const BSpline& spline() const { return spline_; }
  int num_coefficients() const { return p_; }
  int num_nodes() const { return n_nodes_; }
  /// Normalised time of node j (j < num_nodes(): a collocation node; num_nodes() and above:
  /// the clearance points between nodes, see clearance_subdivisions).
  double node_tau(int j) const { return tau_[j]; }
  /// Collocation nodes and clearance points.
  int num_points() const { return n_all_; }
  /// Index of t_f in the variable vector.
  int tf_index() const { return 3 * p_; }
  const std::vector<RowInfo>& rows() const { return rows_; }
  /// The climb-rate bound in force (input's w_max if >= 0, else the params').
  double effective_w_max() const;

  /// A straight, level initial guess: from p0 to (x_final, y0, z0) at the cruise speed
  /// min(u_max, speed_max, speed_max_horizontal) (at least 1 m/s); with terminal_rest to
  /// (x_final, y_final, z0), decelerating to rest.
  std::vector<double> straight_guess() const;
  /// An initial guess fitted to samples of a path: times t_j >= 0 from now [s] (increasing,
  /// last = the guessed t_f) and positions in the guidance frame.
  std::vector<double> guess_from_samples(const std::vector<double>& t,
                                         const std::vector<Eigen::Vector3d>& p_G) const;

  // SparseNlp
  int num_variables() const override { return 3 * p_ + 1; }
  int num_constraints() const override { return static_cast<int>(rows_.size()); }
  int jacobian_nnz() const override { return static_cast<int>(jac_cols_.size()); }
  int hessian_nnz() const override { return static_cast<int>(hess_rows_.size()); }
  void variable_bounds(double* lo, double* hi) const override;
  void constraint_bounds(double* lo, double* hi) const override;
  void jacobian_structure(int* rows, int* cols) const override;
  void hessian_structure(int* rows, int* cols) const override;
  bool eval_f(const double* x, double* f) const override;
  bool eval_grad_f(const double* x, double* grad) const override;
  bool eval_g(const double* x, double* g) const override;
  bool eval_jac_g(const double* x, double* values) const override;
  bool eval_h(const double* x, double obj_factor, const double* lambda,
              double* values) const override;

 private:
  static constexpr int kMaxK = 12;
  static constexpr int kQ = 13;  // q = p(3), v(3), a(3), j(3), T
  struct Row {
    RowKind kind;
    int node;
    int axis;
    double lo, hi;
    int jac_begin, jac_end;  // range in jac_cols_
  };
  struct NodeQ {  // physical quantities at a node
    double q[kQ];
  };
  void node_quantities(const double* x, int j, double* q) const;
  /// The node quantities (indices into q) a row or the cost reads, at most 6.
  struct Slots {
    int n;
    int idx[6];
  };
  static Slots row_slots(const Row& r);
  /// A row's value as a function of its slots v (double or hyper-dual); `curvature`: the
  /// height surface's second derivatives are needed (for the Hessian).
  template <class S>
  S row_phi(const Row& r, const S* v, bool curvature) const;
  /// Node j's cost term as a function of v = (x, y, z, T).
  template <class S>
  S cost_phi(int j, const S* v) const;
  /// A row (r) or node j's cost term (r null) on hyper-dual numbers: returns its value, adds w
  /// times its q-gradient to gq and, if G is not null, w times its q-Hessian to G (13 x 13,
  /// row-major).
  double term(const Row* r, int j, const double* q, double w, double* gq, double* G) const;
  template <int O>
  double term_of_order(const Row* r, int j, const double* q, double w, double* gq, double* G) const;
  template <int N, int O>
  double term_derivatives(const Row* r, int j, const double* q, const Slots& s, double w,
                          double* gq, double* G) const;
  double row_value(const Row& r, const double* q) const;
  double node_cost(int j, const double* q) const;
  /// Chains a q-gradient to the node's local variables: out[d * k + i] and out[3k] (T).
  void chain_gradient(int j, const double* q, const double* gq, double* gy) const;
  void height_guidance(double x_G, double y_G, double* h, double* gx, double* gy,
                       double hess[3]) const;

  HorizonParams params_;
  BSpline spline_;
  int p_ = 0, k_ = 0, n_nodes_ = 0;
  int n_all_ = 0;  // nodes and the clearance points between them
  HorizonInput in_;
  /// The climb-out of the current input (set_input): the start's clearance c0 [m], the
  /// horizon's shortest time at u_max [s], the surface height under the start [m]; active when
  /// c0 < clearance and the rate is > 0.
  struct ClimbOut {
    bool active = false;
    double c0 = 0.0, t_lb = 0.0, h0 = 0.0;
    double t_d = 0.0, w_down = 0.0, drop = 0.0;  ///< clearance_recovery_onset's terms
  } climb_out_;
  /// The climb-out's bound at each clearance point (nodes, then the points between them) [m]:
  /// the clearance where the climb-out is inactive. Filled by set_input.
  std::vector<double> climb_bound_;
  std::vector<double> tau_, mu_;
  std::vector<int> first_;     // first active coefficient per node
  std::vector<double> basis_;  // per node: 4 x k values (derivatives 0..3 in tau)
  std::vector<Row> row_data_;
  std::vector<RowInfo> rows_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> jac_local_;  // local index (d * k + i or 3k) per Jacobian entry
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> hess_pos_;  // per node (3k+1)^2 positions into the values (-1: none)
  std::vector<std::vector<int>> node_rows_;  // rows attached to each node
};

}  // namespace ofn::intoptoa
