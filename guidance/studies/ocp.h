// A multi-phase time-optimal trajectory problem on the INTOPTOA B-spline machinery (thesis
// §2.1.7, §3.2): in each phase the flat outputs x, y, z are B-splines in normalised time
// tau in [0, 1] with their own final time T (t = tau T), so a phase has 3 p + 1 variables.
// Constraint rows are written once as functions of the 13 node quantities
//   q = (x, y, z, u, v, w, a_x, a_y, a_z, j_x, j_y, j_z, T)
// at a collocation node, as hyper-dual numbers: exact Jacobian and Hessian follow by the chain
// rule q -> (coefficients, T). Link rows q_a - q_b = 0 join phases (position, velocity,
// acceleration continuity). The objective is sum_phase weight T plus optional node terms.
// The class is a SparseNlp, solved by guidance/intoptoa/ipopt.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <vector>

#include "guidance/intoptoa/bspline.h"
#include "guidance/intoptoa/hyperdual.h"
#include "guidance/intoptoa/nlp.h"

namespace ofn::studies {

using intoptoa::HD;
constexpr int kQ = 13;
using Hq = HD<kQ>;
using Q = std::array<Hq, kQ>;
using RowFn = std::function<Hq(const Q&)>;
/// Indices into q.
enum QIndex : int { kX = 0, kY, kZ, kU, kV, kW, kAx, kAy, kAz, kJx, kJy, kJz, kT };

struct PhaseSpec {
  intoptoa::BSplineSpec spline{};  ///< thesis: order 6, smoothness 4, 5 intervals
  int nodes = 30;                  ///< collocation nodes tau_j = j / (nodes - 1)
  double t_min = 0.2;              ///< bounds on the phase duration T [s]
  double t_max = 300.0;
  double time_weight = 1.0;  ///< objective += time_weight * T
};

class MultiPhaseOcp : public intoptoa::SparseNlp {
 public:
  /// Throws core::ConfigError for a spline of order < 5 or > 12, or fewer than 2 nodes.
  explicit MultiPhaseOcp(std::vector<PhaseSpec> phases);

  int num_phases() const { return static_cast<int>(phases_.size()); }
  int num_nodes(int phase) const { return phases_[phase].spec.nodes; }
  int t_index(int phase) const { return phases_[phase].offset + 3 * phases_[phase].p; }
  const intoptoa::BSpline& basis(int phase) const { return phases_[phase].basis; }

  /// lo <= f(q at node) <= hi; node -1 is the last node. Returns the row index.
  int add_row(int phase, int node, RowFn f, double lo, double hi);
  /// The same row at nodes first..last of a phase (last -1: the last node).
  void add_path_rows(int phase, const RowFn& f, double lo, double hi, int first = 1, int last = -1);
  /// The same row at every control point of the `deriv`-th derivative (1: velocity, 2:
  /// acceleration) of the phase's splines: f sees q with the velocity (deriv 1) or acceleration
  /// (deriv 2) slots holding control point i of x, y, z (scaled by T^-deriv; the other slots are
  /// not the curve's). A B-spline lies in the convex hull of its control points, so a convex
  /// set holding every control point holds the whole curve: the bound holds between the nodes
  /// too, and is exact for a polynomial of degree <= 1 in that derivative (constant
  /// acceleration, linear velocity). Returns the number of rows added (p - deriv).
  int add_hull_rows(int phase, const RowFn& f, double lo, double hi, int deriv);
  /// Number of control points of the `deriv`-th derivative of a phase (p - deriv).
  int hull_points(int phase, int deriv) const { return phases_[phase].p - deriv; }
  /// The same row at every control point of a + tau da/dt (the command acceleration of Eq. 71
  /// with any tau): the acceleration and jerk slots of q hold the control points of the second
  /// and third derivatives expressed in one common basis (order k - 2, smoothness s - 3), so
  /// (q[kAx + d] + tau q[kJx + d]) is control point i of a_c in that basis, for every tau. A row
  /// convex in a_c then holds along the whole curve. Needs smoothness >= 3 (a continuous jerk);
  /// throws core::ConfigError otherwise. Returns the number of rows added.
  int add_command_hull_rows(int phase, const RowFn& f, double lo, double hi);
  /// Number of control points of a + tau da/dt of a phase (0 if smoothness < 3).
  int command_points(int phase) const { return phases_[phase].cmd_points; }
  /// q_i(phase_a, node_a) - q_i(phase_b, node_b) = 0 for a kinematic index i (0..8).
  int add_link(int phase_a, int node_a, int phase_b, int node_b, int i);
  /// Fixes every coefficient of output d (0 x, 1 y, 2 z) of a phase to `value` (the output is
  /// then constant; rows on it must be left out, they would have no free variable).
  void fix_output(int phase, int d, double value);
  /// objective += weight * f(q at node).
  void add_cost(int phase, int node, RowFn f, double weight);

  /// Start point: each phase's coefficients fitted to path(phase, tau) with duration T[phase].
  std::vector<double> guess(const std::function<std::array<double, 3>(int, double)>& path,
                            const std::vector<double>& durations) const;
  /// The 13 quantities at tau of a phase for the variables x.
  std::array<double, kQ> quantities(const double* x, int phase, double tau) const;
  /// Value of row `r` at x (for tests and reports).
  double row_value(const double* x, int r) const;

  int num_variables() const override { return n_var_; }
  int num_constraints() const override { return static_cast<int>(rows_.size()); }
  int jacobian_nnz() const override;
  int hessian_nnz() const override;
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
  struct Phase {
    PhaseSpec spec;
    intoptoa::BSpline basis;
    int p = 0;       // coefficients per output
    int offset = 0;  // index of the first variable
    // Nodes 0..nodes-1 are the collocation nodes; nodes + i (i = 0..p-2) are virtual nodes
    // whose slots r = 1, 2, 3 hold control point i of the r-th derivative (add_hull_rows).
    // After those, cmd_points virtual nodes from cmd_first on: control points of a and of
    // da/dt in the common basis of add_command_hull_rows.
    int cmd_first = 0, cmd_points = 0;
    std::vector<int> first;  // first active coefficient at each node
    std::vector<double> b;   // node j: b[(j * 4 + r) * k + i] = d^r B_{first+i} / dtau^r
  };
  struct Row {
    int kind = 0;  // 0: node function, 1: link
    int phase = 0, node = 0;
    int phase_b = 0, node_b = 0, qi = 0;
    RowFn f;
    double lo = 0, hi = 0, weight = 0;
    std::vector<int> hess;  // local lower-triangle pair -> hessian entry
    int jac = 0;            // first jacobian entry
  };
  static void append_hull_nodes(Phase& ph);
  static void append_command_nodes(Phase& ph);
  int local_size(int phase) const { return 3 * phases_[phase].basis.order() + 1; }
  int local_var(int phase, int node, int l) const;
  void node_values(const double* x, int phase, int node, double* q) const;
  void seeded(const double* x, int phase, int node, Q& out) const;
  void local_derivatives(const double* x, int phase, int node, const Hq& val, double* gz,
                         double* hz) const;
  void link_derivatives(const double* x, int phase, int node, int qi, double* gz, double* hz) const;
  int hess_entry(int a, int b);

  std::vector<Phase> phases_;
  int n_var_ = 0;
  std::vector<Row> rows_;
  std::vector<Row> costs_;
  int jac_nnz_ = 0;
  std::vector<std::pair<int, double>> fixed_;  // (first variable of the output, value)
  std::map<std::pair<int, int>, int> hess_map_;
  std::vector<std::pair<int, int>> hess_pairs_;
  mutable std::vector<Q> cache_;  // seeded node quantities of one evaluation
};

}  // namespace ofn::studies
