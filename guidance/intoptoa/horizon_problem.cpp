#include "guidance/intoptoa/horizon_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <type_traits>
#include <utility>

#include "core/config.h"
#include "guidance/intoptoa/hyperdual.h"

namespace ofn::intoptoa {
namespace {

constexpr double kInf = 2e19;  // Ipopt treats |bound| >= 1e19 as infinite

// Derivative orders (bit r = order r) and axes (bit d) a row depends on, and whether on t_f.
struct RowDeps {
  unsigned orders;
  unsigned axes;
  bool uses_t;
};

RowDeps deps_of(RowKind kind, int axis) {
  const unsigned one = axis >= 0 ? (1u << axis) : 0u;
  switch (kind) {
    case RowKind::kClearance:
      return {1u, 7u, false};
    case RowKind::kVelocity:
      return {2u, one, true};
    case RowKind::kSpeedSq:
      return {2u, 7u, true};
    case RowKind::kHorizontalSpeedSq:
      return {2u, 3u, true};
    case RowKind::kFinalVelocity:
      return {2u, one, true};
    case RowKind::kFinalY:
      return {1u, 2u, false};
    case RowKind::kAccelEllipsoid:
      return {4u, 7u, true};
    case RowKind::kCommandAccelEllipsoid:
      return {12u, 7u, true};
    case RowKind::kInitialPosition:
      return {1u, one, false};
    case RowKind::kInitialVelocity:
      return {2u, one, true};
    case RowKind::kInitialAccel:
      return {4u, one, true};
    case RowKind::kFinalX:
      return {1u, 1u, false};
    case RowKind::kFinalW:
      return {2u, 4u, true};
    case RowKind::kFinalZ:
      return {1u, 4u, false};
    case RowKind::kFinalAccel:
      return {4u, one, true};
  }
  return {0u, 0u, false};
}

}  // namespace

HorizonProblem::HorizonProblem(const HorizonParams& params)
    : params_(params), spline_(params.spline) {
  const HorizonParams& P = params_;
  if (P.spline.order < 4 || P.spline.order > kMaxK) {
    throw core::ConfigError(core::in_code("HorizonParams"), "spline.order",
                            "expected an order in [4, 12]");
  }
  if (P.collocation_points < 3)
    throw core::ConfigError(core::in_code("HorizonParams"), "collocation_points",
                            "expected at least 3 points");
  if (!(P.u_min <= P.u_max && P.v_min <= P.v_max && P.w_min <= P.w_max && 0.0 <= P.speed_min &&
        P.speed_min <= P.speed_max)) {
    throw core::ConfigError(core::in_code("HorizonParams"), "u_min..speed_max",
                            "expected speed bounds with lower <= upper and 0 <= speed_min");
  }
  if (!(P.accel_max.minCoeff() > 0.0 && P.cost_scale.minCoeff() > 0.0 &&
        P.lag_tau.minCoeff() >= 0.0)) {
    throw core::ConfigError(core::in_code("HorizonParams"), "accel_max, cost_scale, lag_tau",
                            "expected accel_max and cost_scale > 0, lag_tau >= 0");
  }
  if (!(P.t_f_min > 0.0 && P.t_f_min < P.t_f_max && P.height_hessian_step > 0.0)) {
    throw core::ConfigError(core::in_code("HorizonParams"), "t_f_min, t_f_max, height_hessian_step",
                            "expected 0 < t_f_min < t_f_max and height_hessian_step > 0");
  }
  p_ = spline_.num_coefficients();
  k_ = spline_.order();
  n_nodes_ = P.collocation_points;
  if (P.clearance_subdivisions < 0)
    throw core::ConfigError(core::in_code("HorizonParams"), "clearance_subdivisions",
                            "expected a count >= 0");
  const int N = n_nodes_, k = k_, L = 3 * k + 1, m = P.clearance_subdivisions;
  // Clearance points between the nodes: m per node interval, indices N.. (cost weight 0).
  n_all_ = N + (N - 1) * m;
  const int NA = n_all_;

  // Nodes, trapezoidal weights on [0, 1], basis tables.
  tau_.resize(NA);
  climb_bound_.resize(NA);
  mu_.assign(NA, 0.0);
  first_.resize(NA);
  basis_.assign(static_cast<std::size_t>(NA) * 4 * k, 0.0);
  // Nodes at (j / (N - 1))^grading, the spline's grading (1: uniform, the thesis's); the
  // trapezoidal weights follow the node spacing.
  const double g = P.spline.grading;
  for (int j = 0; j < N; ++j) tau_[j] = graded_point(static_cast<double>(j) / (N - 1), g);
  for (int j = 0; j < N; ++j) {
    const double lo = tau_[std::max(j - 1, 0)], hi = tau_[std::min(j + 1, N - 1)];
    mu_[j] = g == 1.0 ? (j == 0 || j == N - 1 ? 0.5 : 1.0) / (N - 1) : 0.5 * (hi - lo);
  }
  for (int j = N; j < NA; ++j) {
    const int e = j - N, interval = e / m, sub = e % m;
    tau_[j] =
        g == 1.0 ? (interval + (sub + 1.0) / (m + 1.0)) / (N - 1)
                 : tau_[interval] + (sub + 1.0) / (m + 1.0) * (tau_[interval + 1] - tau_[interval]);
  }
  for (int j = 0; j < NA; ++j)
    first_[j] = spline_.eval_basis(tau_[j], 3, &basis_[static_cast<std::size_t>(j) * 4 * k]);

  // Rows.
  auto add = [&](RowKind kind, int node, int axis) {
    row_data_.push_back({kind, node, axis, 0.0, 0.0, 0, 0});
    rows_.push_back({kind, node, axis});
  };
  for (int d = 0; d < 3; ++d) add(RowKind::kInitialPosition, 0, d);
  for (int d = 0; d < 3; ++d) add(RowKind::kInitialVelocity, 0, d);
  for (int d = 0; d < 3; ++d) add(RowKind::kInitialAccel, 0, d);
  for (int j = 1; j < N; ++j) {
    add(RowKind::kClearance, j, -1);
    for (int d = 0; d < 3; ++d) add(RowKind::kVelocity, j, d);
    add(RowKind::kSpeedSq, j, -1);
    if (P.speed_max_horizontal > 0.0) add(RowKind::kHorizontalSpeedSq, j, -1);
    add(RowKind::kAccelEllipsoid, j, -1);
    if (P.limit_command_accel) add(RowKind::kCommandAccelEllipsoid, j, -1);
  }
  add(RowKind::kFinalX, N - 1, 0);
  add(RowKind::kFinalW, N - 1, 2);
  if (P.terminal_z_fixed || P.terminal_z_at_goal) add(RowKind::kFinalZ, N - 1, 2);
  // Terminal acceleration (zero if terminal_accel_zero or at rest, else free) and the rest rows.
  for (int d = 0; d < 3; ++d) add(RowKind::kFinalAccel, N - 1, d);
  add(RowKind::kFinalVelocity, N - 1, 0);
  add(RowKind::kFinalVelocity, N - 1, 1);
  add(RowKind::kFinalY, N - 1, 1);
  for (int j = N; j < NA; ++j) add(RowKind::kClearance, j, -1);
  node_rows_.assign(NA, {});
  for (std::size_t r = 0; r < row_data_.size(); ++r) {
    node_rows_[row_data_[r].node].push_back(static_cast<int>(r));
  }

  // Jacobian: only the coefficients whose basis derivative (of the orders the row uses) is
  // non-zero at the node, plus t_f where the row depends on it.
  for (std::size_t r = 0; r < row_data_.size(); ++r) {
    Row& row = row_data_[r];
    const RowDeps dep = deps_of(row.kind, row.axis);
    const double* B = &basis_[static_cast<std::size_t>(row.node) * 4 * k];
    row.jac_begin = static_cast<int>(jac_cols_.size());
    for (int d = 0; d < 3; ++d) {
      if (!(dep.axes & (1u << d))) continue;
      for (int i = 0; i < k; ++i) {
        bool nz = false;
        for (int o = 0; o < 4; ++o) {
          if ((dep.orders & (1u << o)) && B[o * k + i] != 0.0) nz = true;
        }
        if (!nz) continue;
        jac_rows_.push_back(static_cast<int>(r));
        jac_cols_.push_back(d * p_ + first_[row.node] + i);
        jac_local_.push_back(d * k + i);
      }
    }
    if (dep.uses_t) {
      jac_rows_.push_back(static_cast<int>(r));
      jac_cols_.push_back(3 * p_);
      jac_local_.push_back(3 * k);
    }
    row.jac_end = static_cast<int>(jac_cols_.size());
  }

  // Hessian (lower triangle): per node, pairs within one axis, x-y pairs (the height surface
  // couples them) and every pair with t_f. No x-z or y-z coupling exists in any term.
  auto global = [&](int j, int a) {
    return a == 3 * k ? 3 * p_ : (a / k) * p_ + first_[j] + a % k;
  };
  auto allowed = [&](int a, int b) {
    if (a == 3 * k || b == 3 * k) return true;
    const int da = a / k, db = b / k;
    return da == db || (da < 2 && db < 2);
  };
  std::map<std::pair<int, int>, int> index;
  for (int j = 0; j < NA; ++j) {
    for (int a = 0; a < L; ++a) {
      for (int b = 0; b <= a; ++b) {
        if (!allowed(a, b)) continue;
        index.emplace(std::make_pair(global(j, a), global(j, b)), 0);
      }
    }
  }
  int pos = 0;
  for (auto& [key, v] : index) {
    v = pos++;
    hess_rows_.push_back(key.first);
    hess_cols_.push_back(key.second);
  }
  hess_pos_.assign(static_cast<std::size_t>(NA) * L * L, -1);
  for (int j = 0; j < NA; ++j) {
    for (int a = 0; a < L; ++a) {
      for (int b = 0; b <= a; ++b) {
        if (!allowed(a, b)) continue;
        hess_pos_[(static_cast<std::size_t>(j) * L + a) * L + b] =
            index.at({global(j, a), global(j, b)});
      }
    }
  }
}

bool final_z_fixed(const HorizonParams& p, const HorizonInput& in) {
  return p.terminal_z_fixed || (p.terminal_z_at_goal && in.terminal_rest);
}

void HorizonProblem::set_input(const HorizonInput& in) {
  in_ = in;
  // Climb-out (clearance_recovery_rate): the start's clearance c0 and the horizon's shortest
  // time at u_max, when the start is below the clearance.
  const HorizonParams& P = params_;
  climb_out_ = ClimbOut{};
  if (in_.map != nullptr && P.clearance_recovery_rate > 0.0) {
    double h = 0.0, hx = 0.0, hy = 0.0;
    height_guidance(in_.p0_G.x(), in_.p0_G.y(), &h, &hx, &hy, nullptr);
    const double c = in_.p0_G.z() + in_.frame.origin_W.z() - h;
    if (std::isfinite(c) && c < P.clearance) {
      climb_out_.active = true;
      climb_out_.c0 = c;
      climb_out_.h0 = h;
      if (P.clearance_recovery_onset) {
        // The climb the start's vertical state allows: a descent w < 0 is stopped first (the
        // height it loses, w^2 / a_z at half the vertical acceleration limit), and the climb
        // at `rate` starts after the time that and the speed-up to `rate` take at half the
        // limit. From rest: t_d = 2 rate / a_z (3.05 s for 2.5 ft/s and 1.64 ft/s^2).
        const double az = std::max(P.accel_max.z(), 1e-3);
        const double w0 = in_.v0_G.z(), w = std::min(w0, 0.0);
        climb_out_.w_down = w;
        climb_out_.drop = w * w / az;
        climb_out_.t_d = 2.0 * std::max(0.0, P.clearance_recovery_rate - w0) / az;
      }
    }
    climb_out_.t_lb =
        std::max(P.t_f_min, std::max(in_.x_final_G - in_.p0_G.x(), 0.0) / std::max(P.u_max, 1e-3));
  }
  // The bound at each clearance point, once per input (constraint_bounds and row_phi read it).
  for (std::size_t j = 0; j < climb_bound_.size(); ++j) {
    climb_bound_[j] = P.clearance;
    if (!climb_out_.active) continue;
    const double t = tau_[j] * climb_out_.t_lb;
    const double psi = P.clearance_recovery_rate * std::max(0.0, t - climb_out_.t_d) +
                       std::max(climb_out_.w_down * t, -climb_out_.drop);
    climb_bound_[j] = std::min(P.clearance, climb_out_.c0 + psi);
  }
}

double HorizonProblem::effective_w_max() const {
  return in_.w_max >= 0.0 ? in_.w_max : params_.w_max;
}

void HorizonProblem::variable_bounds(double* lo, double* hi) const {
  for (int i = 0; i < 3 * p_; ++i) {
    lo[i] = -kInf;
    hi[i] = kInf;
  }
  lo[3 * p_] = params_.t_f_min;
  hi[3 * p_] = params_.t_f_max;
}

void HorizonProblem::constraint_bounds(double* lo, double* hi) const {
  const HorizonParams& P = params_;
  const double vlo[3] = {P.u_min, P.v_min, P.w_min};
  const double vhi[3] = {P.u_max, P.v_max, effective_w_max()};
  for (std::size_t r = 0; r < row_data_.size(); ++r) {
    const Row& row = row_data_[r];
    double l = 0.0, h = 0.0;
    switch (row.kind) {
      case RowKind::kClearance:
        l = in_.map ? P.clearance : -kInf;
        // The climb-out lowers the bound; with clearance_recovery_level the row itself adds
        // the allowance back (row_phi), so the bound stays the clearance.
        if (in_.map && climb_out_.active && !P.clearance_recovery_level)
          l = climb_bound_[static_cast<std::size_t>(row.node)];
        h = kInf;
        break;
      case RowKind::kVelocity:
        l = vlo[row.axis];
        h = std::max(vhi[row.axis], l);
        break;
      case RowKind::kSpeedSq:
        // No lower bound when speed_min = 0: speed^2 >= 0 has a zero gradient at v = 0 (a
        // degenerate active constraint that blows up the barrier multipliers).
        l = P.speed_min > 0.0 ? P.speed_min * P.speed_min : -kInf;
        if (in_.speed_min > 0.0 && row.node >= in_.speed_min_node)
          l = std::max(l, in_.speed_min * in_.speed_min);
        h = P.speed_max * P.speed_max;
        l = std::min(l, h);
        break;
      case RowKind::kHorizontalSpeedSq:
        l = -kInf;
        h = P.speed_max_horizontal * P.speed_max_horizontal;
        break;
      case RowKind::kAccelEllipsoid:
      case RowKind::kCommandAccelEllipsoid:
        l = -kInf;
        h = 1.0;
        break;
      case RowKind::kInitialPosition:
        l = h = in_.p0_G[row.axis];
        break;
      case RowKind::kInitialVelocity:
        l = h = in_.v0_G[row.axis];
        break;
      case RowKind::kInitialAccel:
        l = h = in_.a0_G[row.axis];
        break;
      case RowKind::kFinalX:
        l = h = in_.x_final_G;
        break;
      case RowKind::kFinalZ:
        if (final_z_fixed(P, in_)) {
          l = h = in_.z_final_G;
        } else {
          l = -kInf;
          h = kInf;
        }
        break;
      case RowKind::kFinalW:
        l = h = 0.0;
        break;
      case RowKind::kFinalAccel:
        if (P.terminal_accel_zero || in_.terminal_rest) {
          l = h = 0.0;
        } else {
          l = -kInf;
          h = kInf;
        }
        break;
      case RowKind::kFinalVelocity:
        if (in_.terminal_rest) {
          l = h = 0.0;
        } else {
          l = -kInf;
          h = kInf;
        }
        break;
      case RowKind::kFinalY:
        if (in_.terminal_rest) {
          l = h = in_.y_final_G;
        } else {
          l = -kInf;
          h = kInf;
        }
        break;
    }
    lo[r] = l;
    hi[r] = h;
  }
}

void HorizonProblem::jacobian_structure(int* rows, int* cols) const {
  std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
  std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
}

void HorizonProblem::hessian_structure(int* rows, int* cols) const {
  std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
  std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
}

void HorizonProblem::node_quantities(const double* x, int j, double* q) const {
  const int k = k_;
  const double* B = &basis_[static_cast<std::size_t>(j) * 4 * k];
  const double T = x[3 * p_];
  const double inv[4] = {1.0, 1.0 / T, 1.0 / (T * T), 1.0 / (T * T * T)};
  for (int d = 0; d < 3; ++d) {
    const double* c = x + d * p_ + first_[j];
    for (int r = 0; r < 4; ++r) {
      double s = 0.0;
      for (int i = 0; i < k; ++i) s += B[r * k + i] * c[i];
      q[r * 3 + d] = s * inv[r];
    }
  }
  q[12] = T;
}

void HorizonProblem::height_guidance(double x_G, double y_G, double* h, double* gx, double* gy,
                                     double hess[3]) const {
  const GuidanceFrame& F = in_.frame;
  const double c = std::cos(F.heading), s = std::sin(F.heading);
  const Eigen::Vector3d pw = F.to_world({x_G, y_G, 0.0});
  const HeightSample hs = in_.map->sample(pw.x(), pw.y());
  *h = hs.h;
  *gx = c * hs.dh_dx + s * hs.dh_dy;
  *gy = -s * hs.dh_dx + c * hs.dh_dy;
  if (hess == nullptr) return;
  // World Hessian by central differences of the analytic gradient, then H_G = R^T H_W R.
  const double e = params_.height_hessian_step;
  const HeightSample xp = in_.map->sample(pw.x() + e, pw.y());
  const HeightSample xm = in_.map->sample(pw.x() - e, pw.y());
  const HeightSample yp = in_.map->sample(pw.x(), pw.y() + e);
  const HeightSample ym = in_.map->sample(pw.x(), pw.y() - e);
  const double hxx = (xp.dh_dx - xm.dh_dx) / (2 * e);
  const double hyy = (yp.dh_dy - ym.dh_dy) / (2 * e);
  const double hxy = 0.5 * ((xp.dh_dy - xm.dh_dy) + (yp.dh_dx - ym.dh_dx)) / (2 * e);
  // R = [c -s; s c] maps G to W.
  hess[0] = c * c * hxx + 2 * c * s * hxy + s * s * hyy;
  hess[1] = -c * s * hxx + (c * c - s * s) * hxy + c * s * hyy;
  hess[2] = s * s * hxx - 2 * c * s * hxy + c * c * hyy;
}

HorizonProblem::Slots HorizonProblem::row_slots(const Row& r) {
  switch (r.kind) {
    case RowKind::kClearance:
      return {3, {0, 1, 2}};
    case RowKind::kVelocity:
    case RowKind::kInitialVelocity:
    case RowKind::kFinalW:
    case RowKind::kFinalVelocity:
      return {1, {3 + r.axis}};
    case RowKind::kHorizontalSpeedSq:
      return {2, {3, 4}};
    case RowKind::kSpeedSq:
      return {3, {3, 4, 5}};
    case RowKind::kAccelEllipsoid:
      return {3, {6, 7, 8}};
    case RowKind::kCommandAccelEllipsoid:
      return {6, {6, 7, 8, 9, 10, 11}};
    case RowKind::kInitialPosition:
    case RowKind::kFinalX:
    case RowKind::kFinalZ:
    case RowKind::kFinalY:
      return {1, {r.axis}};
    case RowKind::kInitialAccel:
    case RowKind::kFinalAccel:
      return {1, {6 + r.axis}};
  }
  return {1, {0}};
}

template <class S>
S HorizonProblem::row_phi(const Row& r, const S* v, bool curvature) const {
  const Eigen::Vector3d& m = params_.accel_max;
  switch (r.kind) {
    case RowKind::kClearance: {  // v = x, y, z: world height above the surface
      const S z_W = v[2] + in_.frame.origin_W.z();
      if (in_.map == nullptr) return z_W;
      double h, hx, hy, H[3] = {0.0, 0.0, 0.0};
      height_guidance(value(v[0]), value(v[1]), &h, &hx, &hy, curvature ? H : nullptr);
      S hs;
      if constexpr (std::is_same_v<S, double>) {
        hs = h;
      } else {
        hs = compose2(v[0], v[1], h, hx, hy, H[0], H[1], H[2]);
      }
      if (!climb_out_.active || !params_.clearance_recovery_level) return z_W - hs;
      // The climb-out's allowance a (clearance minus its bound at this point), withdrawn by a
      // smoothstep over a rise of the surface above the start's: a s(u), u = (h - h0) / width,
      // s = 1 for u <= 0, 1 - 3u^2 + 2u^3 on [0, 1], 0 beyond. d/dh of the row stays in
      // [-2.5, -1]: the allowance falls at most 1.5 times as fast as the surface rises.
      const double a = params_.clearance - climb_bound_[static_cast<std::size_t>(r.node)];
      if (!(a > 0.0)) return z_W - hs;
      const double width = std::max(a, 0.5);
      const double u0 = (value(hs) - climb_out_.h0) / width;
      if (u0 <= 0.0) return z_W - hs + a;
      if (u0 >= 1.0) return z_W - hs;
      const S u = (hs - climb_out_.h0) * (1.0 / width);
      return z_W - hs + a * (1.0 - u * u * (3.0 - 2.0 * u));
    }
    case RowKind::kHorizontalSpeedSq:
      return v[0] * v[0] + v[1] * v[1];
    case RowKind::kSpeedSq:
      return v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    case RowKind::kAccelEllipsoid: {
      S s(0.0);
      for (int d = 0; d < 3; ++d) s = s + v[d] * v[d] * (1.0 / (m[d] * m[d]));
      return s;
    }
    case RowKind::kCommandAccelEllipsoid: {  // v = a, then da/dt: a_c = a + tau da/dt
      S s(0.0);
      for (int d = 0; d < 3; ++d) {
        const S ac = v[d] + params_.lag_tau[d] * v[3 + d];
        s = s + ac * ac * (1.0 / (m[d] * m[d]));
      }
      return s;
    }
    default:
      return v[0];  // one quantity (a position, velocity or acceleration component)
  }
}

template <class S>
S HorizonProblem::cost_phi(int j, const S* v) const {
  // v = x, y, z, T: mu_j T sum_d ((p_d - (p_T0,d + v_T,d tau_j T)) / R_d)^2
  const S& T = v[3];
  S L(0.0);
  for (int d = 0; d < 3; ++d) {
    const double R = params_.cost_scale[d];
    const S e = v[d] - (in_.target_G[d] + (in_.target_velocity_G[d] * tau_[j]) * T);
    L = L + e * e * (1.0 / (R * R));
  }
  return mu_[j] * T * L;
}

template <int N, int O>
double HorizonProblem::term_derivatives(const Row* r, int j, const double* q, const Slots& s,
                                        double w, double* gq, double* G) const {
  // Six slots whatever N (row_phi reads as many as the row's kind has: N of them).
  std::array<HD<N, O>, 6> v{};
  for (int i = 0; i < N; ++i) v[i] = HD<N, O>::variable(q[s.idx[i]], i);
  const HD<N, O> f = r ? row_phi(*r, v.data(), O == 2) : cost_phi(j, v.data());
  scatter(f, s.idx, w, gq, G, kQ);
  return f.v;
}

template <int O>
double HorizonProblem::term_of_order(const Row* r, int j, const double* q, double w, double* gq,
                                     double* G) const {
  const Slots s = r ? row_slots(*r) : Slots{4, {0, 1, 2, 12}};
  switch (s.n) {
    case 1:
      return term_derivatives<1, O>(r, j, q, s, w, gq, G);
    case 2:
      return term_derivatives<2, O>(r, j, q, s, w, gq, G);
    case 3:
      return term_derivatives<3, O>(r, j, q, s, w, gq, G);
    case 4:
      return term_derivatives<4, O>(r, j, q, s, w, gq, G);
    default:
      return term_derivatives<6, O>(r, j, q, s, w, gq, G);
  }
}

double HorizonProblem::term(const Row* r, int j, const double* q, double w, double* gq,
                            double* G) const {
  // Without a Hessian to fill, first-order numbers (the same value and gradient, bit for bit).
  return G ? term_of_order<2>(r, j, q, w, gq, G) : term_of_order<1>(r, j, q, w, gq, nullptr);
}

double HorizonProblem::row_value(const Row& r, const double* q) const {
  const Slots s = row_slots(r);
  double v[6];
  for (int i = 0; i < s.n; ++i) v[i] = q[s.idx[i]];
  return row_phi(r, v, false);
}

double HorizonProblem::node_cost(int j, const double* q) const {
  const double v[4] = {q[0], q[1], q[2], q[12]};
  return cost_phi(j, v);
}

void HorizonProblem::chain_gradient(int j, const double* q, const double* gq, double* gy) const {
  const int k = k_;
  const double* B = &basis_[static_cast<std::size_t>(j) * 4 * k];
  const double T = q[12];
  const double inv[4] = {1.0, 1.0 / T, 1.0 / (T * T), 1.0 / (T * T * T)};
  double gT = gq[12];
  for (int d = 0; d < 3; ++d) {
    double gphi[4];
    for (int r = 0; r < 4; ++r) {
      gphi[r] = gq[r * 3 + d] * inv[r];
      gT -= r * gq[r * 3 + d] * q[r * 3 + d] / T;
    }
    for (int i = 0; i < k; ++i) {
      double s = 0.0;
      for (int r = 0; r < 4; ++r) s += B[r * k + i] * gphi[r];
      gy[d * k + i] = s;
    }
  }
  gy[3 * k] = gT;
}

bool HorizonProblem::eval_f(const double* x, double* f) const {
  if (params_.cost == CostKind::kTime) {
    *f = x[3 * p_];
    return std::isfinite(*f);
  }
  double q[kQ], sum = 0.0;
  for (int j = 0; j < n_all_; ++j) {
    node_quantities(x, j, q);
    sum += node_cost(j, q);
  }
  *f = sum;
  return std::isfinite(sum);
}

bool HorizonProblem::eval_grad_f(const double* x, double* grad) const {
  const int n = num_variables();
  std::fill(grad, grad + n, 0.0);
  if (params_.cost == CostKind::kTime) {
    grad[3 * p_] = 1.0;
    return true;
  }
  double q[kQ], gq[kQ], gy[3 * kMaxK + 1];
  const int k = k_;
  for (int j = 0; j < n_all_; ++j) {
    node_quantities(x, j, q);
    std::fill(gq, gq + kQ, 0.0);
    term(nullptr, j, q, 1.0, gq, nullptr);
    chain_gradient(j, q, gq, gy);
    for (int d = 0; d < 3; ++d) {
      for (int i = 0; i < k; ++i) grad[d * p_ + first_[j] + i] += gy[d * k + i];
    }
    grad[3 * p_] += gy[3 * k];
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(grad[i])) return false;
  }
  return true;
}

bool HorizonProblem::eval_g(const double* x, double* g) const {
  double q[kQ];
  for (int j = 0; j < n_all_; ++j) {
    node_quantities(x, j, q);
    for (int r : node_rows_[j]) {
      g[r] = row_value(row_data_[r], q);
      if (!std::isfinite(g[r])) return false;
    }
  }
  return true;
}

bool HorizonProblem::eval_jac_g(const double* x, double* values) const {
  double q[kQ], gq[kQ], gy[3 * kMaxK + 1];
  for (int j = 0; j < n_all_; ++j) {
    node_quantities(x, j, q);
    for (int r : node_rows_[j]) {
      const Row& row = row_data_[r];
      std::fill(gq, gq + kQ, 0.0);
      term(&row, j, q, 1.0, gq, nullptr);
      chain_gradient(j, q, gq, gy);
      for (int e = row.jac_begin; e < row.jac_end; ++e) {
        values[e] = gy[jac_local_[e]];
        if (!std::isfinite(values[e])) return false;
      }
    }
  }
  return true;
}

bool HorizonProblem::eval_h(const double* x, double obj_factor, const double* lambda,
                            double* values) const {
  const int nnz = hessian_nnz();
  std::fill(values, values + nnz, 0.0);
  const int k = k_, L = 3 * k + 1;
  double q[kQ], gacc[kQ], G[kQ * kQ], Hphi[kQ * kQ], tmp[kQ * kQ];
  for (int j = 0; j < n_all_; ++j) {
    node_quantities(x, j, q);
    std::fill(G, G + kQ * kQ, 0.0);
    std::fill(gacc, gacc + kQ, 0.0);
    // Weighted q-space gradient and Hessian of the cost and the rows at this node.
    if (params_.cost == CostKind::kTracking && obj_factor != 0.0)
      term(nullptr, j, q, obj_factor, gacc, G);
    for (int r : node_rows_[j]) {
      if (lambda[r] == 0.0) continue;
      term(&row_data_[r], j, q, lambda[r], gacc, G);
    }
    // Chain to phi = (D_{r,d}, T): q_{r,d} = D_{r,d} T^-r, so dq/dphi is diagonal (sd_a = T^-r)
    // plus a t_f column (ct_a = -r q_a / T): Hphi = J^T G J + sum_a g_a d2q_a/dphi2, O(13^2).
    const double T = q[12];
    double sd[kQ], ct[kQ];
    for (int r = 0; r < 4; ++r) {
      const double tr = std::pow(T, -r);
      for (int d = 0; d < 3; ++d) {
        sd[r * 3 + d] = tr;
        ct[r * 3 + d] = -r * q[r * 3 + d] / T;
      }
    }
    sd[12] = 1.0;
    ct[12] = 0.0;
    // GJ = G * J
    for (int a = 0; a < kQ; ++a) {
      double last = G[a * kQ + 12];
      for (int b = 0; b < 12; ++b) {
        tmp[a * kQ + b] = G[a * kQ + b] * sd[b];
        last += G[a * kQ + b] * ct[b];
      }
      tmp[a * kQ + 12] = last;
    }
    // Hphi = J^T * GJ
    for (int b = 0; b < kQ; ++b) {
      double last = tmp[12 * kQ + b];
      for (int a = 0; a < 12; ++a) {
        Hphi[a * kQ + b] = sd[a] * tmp[a * kQ + b];
        last += ct[a] * tmp[a * kQ + b];
      }
      Hphi[12 * kQ + b] = last;
    }
    // + sum_a g_a d2 q_a / dphi2: d2/dDdT = -r T^(-r-1), d2/dT2 = r(r+1) q / T^2.
    for (int r = 1; r < 4; ++r) {
      for (int d = 0; d < 3; ++d) {
        const int a = r * 3 + d;
        const double cross = -r * std::pow(T, -r - 1) * gacc[a];
        Hphi[a * kQ + 12] += cross;
        Hphi[12 * kQ + a] += cross;
        Hphi[12 * kQ + 12] += r * (r + 1) * q[a] / (T * T) * gacc[a];
      }
    }
    // Local Hessian H_y = A^T Hphi A, A[(r,d), (d,i)] = B_r,i, A[T, T] = 1, lower triangle of the
    // allowed blocks: (x,x), (y,x), (y,y), (z,z), and the t_f row.
    const double* B = &basis_[static_cast<std::size_t>(j) * 4 * k];
    const int* posj = &hess_pos_[static_cast<std::size_t>(j) * L * L];
    static constexpr int kBlocks[4][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 2}};
    double M[4 * kMaxK];
    for (const auto& blk : kBlocks) {
      const int d = blk[0], e = blk[1];
      // M[r][l] = sum_s Hphi[(r,d),(s,e)] B[s][l]
      for (int r = 0; r < 4; ++r) {
        for (int l = 0; l < k; ++l) {
          double acc = 0.0;
          for (int s2 = 0; s2 < 4; ++s2) acc += Hphi[(r * 3 + d) * kQ + s2 * 3 + e] * B[s2 * k + l];
          M[r * k + l] = acc;
        }
      }
      for (int i = 0; i < k; ++i) {
        const int ya = d * k + i;
        for (int l = 0; l < k; ++l) {
          const int yb = e * k + l;
          if (yb > ya) break;
          const int pos = posj[ya * L + yb];
          if (pos < 0) continue;
          double acc = 0.0;
          for (int r = 0; r < 4; ++r) acc += B[r * k + i] * M[r * k + l];
          values[pos] += acc;
        }
      }
    }
    for (int d = 0; d < 3; ++d) {
      for (int i = 0; i < k; ++i) {
        const int pos = posj[(3 * k) * L + d * k + i];
        if (pos < 0) continue;
        double acc = 0.0;
        for (int r = 0; r < 4; ++r) acc += B[r * k + i] * Hphi[12 * kQ + r * 3 + d];
        values[pos] += acc;
      }
    }
    values[posj[(3 * k) * L + 3 * k]] += Hphi[12 * kQ + 12];
  }
  for (int i = 0; i < nnz; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

std::vector<double> HorizonProblem::straight_guess() const {
  double cruise = std::min(params_.u_max, params_.speed_max);
  if (params_.speed_max_horizontal > 0.0) cruise = std::min(cruise, params_.speed_max_horizontal);
  cruise = std::max(1.0, cruise);
  const double dist = std::abs(in_.x_final_G - in_.p0_G.x());
  // At rest on the goal: decelerating along the line (f = s (2 - s), mean speed cruise / 2).
  const bool rest = in_.terminal_rest;
  const double T = std::clamp((rest ? 2.0 : 1.0) * dist / cruise, params_.t_f_min, params_.t_f_max);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  const Eigen::Vector3d end(in_.x_final_G, rest ? in_.y_final_G : in_.p0_G.y(), in_.p0_G.z());
  for (int j = 0; j <= 4 * p_; ++j) {
    const double s = static_cast<double>(j) / (4 * p_);
    t.push_back(s * T);
    p.push_back(in_.p0_G + (rest ? s * (2.0 - s) : s) * (end - in_.p0_G));
  }
  return guess_from_samples(t, p);
}

std::vector<double> HorizonProblem::guess_from_samples(
    const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p_G) const {
  std::vector<double> x(num_variables(), 0.0);
  const double T =
      std::clamp(t.empty() ? params_.t_f_min : t.back(), params_.t_f_min, params_.t_f_max);
  std::vector<double> s(t.size()), y(t.size());
  for (std::size_t j = 0; j < t.size(); ++j) s[j] = std::clamp(t[j] / T, 0.0, 1.0);
  for (int d = 0; d < 3; ++d) {
    for (std::size_t j = 0; j < t.size(); ++j) y[j] = p_G[j][d];
    const std::vector<double> c = fit_bspline(spline_, s, y, 1e-9);
    std::copy(c.begin(), c.end(), x.begin() + d * p_);
  }
  x[3 * p_] = T;
  return x;
}

}  // namespace ofn::intoptoa
