// The baseline's rest-to-rest leg problem (see baseline_problem.h).
#include "guidance/baseline/baseline_problem.h"

#include "core/config.h"
#include "guidance/intoptoa/hyperdual.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace ofn::baseline {

namespace {

constexpr double kDiscEps = 1e-3;  // [m] smoothing of |p - c| at a disc's centre
constexpr double kInf = 1e19;      // Ipopt's infinity

double sgn(double v) {
  return v < 0.0 ? -1.0 : 1.0;
}

}  // namespace

namespace {

using intoptoa::value;

// The footprint distance and the clearance measure, written once for double and for the
// hyper-dual numbers of the rows' derivatives.
template <class S>
S footprint_distance_t(const Obstacle& o, const S& px, const S& py) {
  using std::sqrt;
  const S dx = px - o.center_W.x(), dy = py - o.center_W.y();
  if (o.footprint == Obstacle::Footprint::kDisc)
    return sqrt(dx * dx + dy * dy + kDiscEps * kDiscEps) - o.radius;
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const S qx = c * dx + s * dy;
  const S qy = -s * dx + c * dy;
  const S ax = sgn(value(qx)) * qx - o.half_size.x();
  const S ay = sgn(value(qy)) * qy - o.half_size.y();
  if (value(ax) > 0.0 && value(ay) > 0.0) return sqrt(ax * ax + ay * ay);    // off a corner
  if (value(ax) > 0.0 || value(ay) > 0.0) return value(ax) > 0.0 ? ax : ay;  // off a face
  return value(ax) > value(ay) ? ax : ay;  // inside: the nearer face
}

template <class S>
S clearance_measure_t(const Obstacle& o, const S& x, const S& y, const S& z, double R, double V,
                      double k) {
  using std::exp;
  using std::log;
  const S u = footprint_distance_t(o, x, y) * (1.0 / R);
  const bool above = o.grounded || value(z) - o.z_max >= o.z_min - value(z);
  const S w = (above ? z - o.z_max : o.z_min - z) * (1.0 / V);
  // smax_k(u, w) = m + ln(e^(k (u - m)) + e^(k (w - m))) / k with m = max(u, w) held constant
  // (it cancels in every derivative).
  const double m = std::max(value(u), value(w));
  return m + log(exp(k * (u - m)) + exp(k * (w - m))) * (1.0 / k);
}

}  // namespace

double footprint_distance(const Obstacle& o, const Eigen::Vector2d& p, Eigen::Vector2d* grad) {
  if (grad == nullptr) return footprint_distance_t<double>(o, p.x(), p.y());
  using H = intoptoa::HD<2>;
  const H d = footprint_distance_t(o, H::variable(p.x(), 0), H::variable(p.y(), 1));
  *grad = Eigen::Vector2d(d.g[0], d.g[1]);
  return d.v;
}

double clearance_measure(const Obstacle& o, const Eigen::Vector3d& p, double R, double V, double k,
                         Eigen::Vector3d* grad) {
  if (grad == nullptr) return clearance_measure_t<double>(o, p.x(), p.y(), p.z(), R, V, k);
  using H = intoptoa::HD<3>;
  const H c = clearance_measure_t(o, H::variable(p.x(), 0), H::variable(p.y(), 1),
                                  H::variable(p.z(), 2), R, V, k);
  *grad = Eigen::Vector3d(c.g[0], c.g[1], c.g[2]);
  return c.v;
}

BaselineProblem::BaselineProblem(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                                 std::vector<Obstacle> obstacles, const Limits& limits,
                                 const ProblemSettings& settings,
                                 const std::vector<std::uint8_t>* clearance_active)
    : start_(start_W),
      goal_(goal_W),
      obstacles_(std::move(obstacles)),
      limits_(limits),
      settings_(settings),
      basis_(settings.spline) {
  p_ = basis_.num_coefficients();
  const int k = basis_.order();
  if (k < 3 || p_ < 5)
    throw core::ConfigError(core::in_code("baseline"), "spline",
                            "expected an order >= 3 and >= 5 coefficients");
  if (settings_.limit_subdivisions < 1 || settings_.clearance_points < 1)
    throw core::ConfigError(core::in_code("baseline"), "limit_subdivisions, clearance_points",
                            "expected counts >= 1");
  if (!(settings_.sharpness > 0.0) || !(settings_.t_min > 0.0) ||
      !(settings_.t_max > settings_.t_min))
    throw core::ConfigError(core::in_code("baseline"), "sharpness, t_min, t_max",
                            "expected sharpness > 0 and 0 < t_min < t_max");
  if (!(limits_.speed_horizontal > 0.0 && limits_.speed_vertical > 0.0 && limits_.accel > 0.0 &&
        limits_.clearance_horizontal > 0.0 && limits_.clearance_vertical > 0.0))
    throw core::ConfigError(core::in_code("baseline"), "limits",
                            "expected positive limits and clearances");
  R_ = limits_.clearance_horizontal + settings_.clearance_margin;
  V_ = limits_.clearance_vertical + settings_.clearance_margin;

  const int l = settings_.spline.intervals;
  const int m = settings_.limit_subdivisions;
  std::vector<double> buf(static_cast<std::size_t>(3 * k));
  const auto add_row = [&](Kind kind, double tau, int obstacle) {
    Row r;
    r.kind = kind;
    r.obstacle = obstacle;
    const int deriv = kind == Kind::kClearance ? 0 : (kind == Kind::kAccel ? 2 : 1);
    r.first = basis_.eval_basis(tau, deriv, buf.data());
    r.w.assign(buf.begin() + deriv * k, buf.begin() + (deriv + 1) * k);
    const int na = num_axes(kind);
    const int axis0 = kind == Kind::kSpeedV ? 2 : 0;
    for (int a = 0; a < na; ++a)
      for (int i = 0; i < k; ++i) r.vars.push_back((axis0 + a) * p_ + r.first + i);
    if (uses_t(kind)) r.vars.push_back(3 * p_);
    rows_.push_back(std::move(r));
  };
  // Speeds at the interior limit points, accelerations at the middle of each part.
  for (int i = 0; i < l * m; ++i) {
    const double tau = static_cast<double>(i) / (l * m);
    if (i > 0) {
      add_row(Kind::kSpeedH, tau, -1);
      add_row(Kind::kSpeedV, tau, -1);
    }
    add_row(Kind::kAccel, (i + 0.5) / (l * m), -1);
  }
  const int nc = settings_.clearance_points;
  const int npts = l * nc - 1;
  if (clearance_active &&
      clearance_active->size() != obstacles_.size() * static_cast<std::size_t>(npts))
    throw core::ConfigError(core::in_code("baseline"), "clearance_active",
                            "expected one flag per obstacle and clearance point");
  for (int o = 0; o < static_cast<int>(obstacles_.size()); ++o)
    for (int i = 1; i < l * nc; ++i) {
      if (clearance_active && !(*clearance_active)[o * npts + (i - 1)]) continue;
      add_row(Kind::kClearance, static_cast<double>(i) / (l * nc), o);
      ++clearance_rows_;
    }

  // Jacobian offsets and the Hessian structure (lower triangle, union over rows).
  std::map<std::pair<int, int>, int> hmap;
  jac_nnz_ = 0;
  for (Row& r : rows_) {
    r.jac_offset = jac_nnz_;
    jac_nnz_ += static_cast<int>(r.vars.size());
    const int n = static_cast<int>(r.vars.size());
    for (int a = 0; a < n; ++a)
      for (int b = 0; b <= a; ++b) {
        const std::pair<int, int> key(std::max(r.vars[a], r.vars[b]),
                                      std::min(r.vars[a], r.vars[b]));
        auto it = hmap.find(key);
        if (it == hmap.end()) it = hmap.emplace(key, static_cast<int>(hmap.size())).first;
        r.hess_idx.push_back(it->second);
      }
  }
  hess_rows_.assign(hmap.size(), 0);
  hess_cols_.assign(hmap.size(), 0);
  for (const auto& [key, idx] : hmap) {
    hess_rows_[idx] = key.first;
    hess_cols_[idx] = key.second;
  }
}

int BaselineProblem::num_axes(Kind k) const {
  switch (k) {
    case Kind::kSpeedH:
      return 2;
    case Kind::kSpeedV:
      return 1;
    default:
      return 3;
  }
}

int BaselineProblem::num_clearance_points() const {
  return settings_.spline.intervals * settings_.clearance_points - 1;
}

std::vector<Eigen::Vector3d> BaselineProblem::clearance_points_W(const double* x) const {
  const int k = basis_.order();
  const int n = num_clearance_points();
  std::vector<double> buf(static_cast<std::size_t>(k));
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i) {
    const int first = basis_.eval_basis(static_cast<double>(i) / (n + 1), 0, buf.data());
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < k; ++j) p[a] += buf[j] * x[a * p_ + first + j];
    out[i - 1] = p;
  }
  return out;
}

double BaselineProblem::point_measure(int o, const Eigen::Vector3d& p) const {
  return clearance_measure(obstacles_[o], p, R_, V_, settings_.sharpness, nullptr);
}

double BaselineProblem::clearance_threshold() const {
  return 1.0 + std::log(2.0) / settings_.sharpness;
}

std::vector<double> BaselineProblem::pack(const std::vector<double>& cx,
                                          const std::vector<double>& cy,
                                          const std::vector<double>& cz, double t_f) const {
  std::vector<double> x(static_cast<std::size_t>(num_variables()), 0.0);
  const std::vector<double>* c[3] = {&cx, &cy, &cz};
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < p_; ++i) x[a * p_ + i] = (*c[a])[i];
    x[a * p_ + 0] = x[a * p_ + 1] = start_[a];
    x[a * p_ + p_ - 1] = x[a * p_ + p_ - 2] = goal_[a];
  }
  x[3 * p_] = std::clamp(t_f, settings_.t_min, settings_.t_max);
  return x;
}

void BaselineProblem::variable_bounds(double* lo, double* hi) const {
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < p_; ++i) {
      double& l = lo[a * p_ + i];
      double& h = hi[a * p_ + i];
      if (i <= 1) {
        l = h = start_[a];
      } else if (i >= p_ - 2) {
        l = h = goal_[a];
      } else {
        l = a == 2 ? settings_.min_height : -kInf;
        h = kInf;
      }
    }
  lo[3 * p_] = settings_.t_min;
  hi[3 * p_] = settings_.t_max;
}

void BaselineProblem::constraint_bounds(double* lo, double* hi) const {
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    switch (rows_[j].kind) {
      case Kind::kSpeedH:
        lo[j] = -kInf;
        hi[j] = limits_.speed_horizontal * limits_.speed_horizontal;
        break;
      case Kind::kSpeedV:
        lo[j] = -limits_.speed_vertical;
        hi[j] = limits_.speed_vertical;
        break;
      case Kind::kAccel:
        lo[j] = -kInf;
        hi[j] = limits_.accel * limits_.accel;
        break;
      case Kind::kClearance:
        lo[j] = clearance_threshold();
        hi[j] = kInf;
        break;
    }
  }
}

void BaselineProblem::jacobian_structure(int* rows, int* cols) const {
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    const Row& r = rows_[j];
    for (std::size_t v = 0; v < r.vars.size(); ++v) {
      rows[r.jac_offset + v] = static_cast<int>(j);
      cols[r.jac_offset + v] = r.vars[v];
    }
  }
}

void BaselineProblem::hessian_structure(int* rows, int* cols) const {
  std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
  std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
}

bool BaselineProblem::eval_f(const double* x, double* f) const {
  *f = x[3 * p_];
  return std::isfinite(*f);
}

bool BaselineProblem::eval_grad_f(const double*, double* grad) const {
  std::fill(grad, grad + num_variables(), 0.0);
  grad[3 * p_] = 1.0;
  return true;
}

int BaselineProblem::row_quantities(const Row& r, const double* x, double* q) const {
  const int k = basis_.order();
  const int na = num_axes(r.kind);
  for (int a = 0; a < na; ++a) {
    double s = 0.0;
    for (int i = 0; i < k; ++i) s += r.w[i] * x[r.vars[a * k + i]];
    q[a] = s;
  }
  if (!uses_t(r.kind)) return na;
  q[na] = x[3 * p_];
  return na + 1;
}

// The row's value as a function of its quantities q (axis values of the row's derivative, then
// T), for double and for hyper-dual numbers.
template <class S>
S BaselineProblem::row_phi(const Row& r, const S* q) const {
  switch (r.kind) {
    case Kind::kSpeedH:
      return (q[0] * q[0] + q[1] * q[1]) / (q[2] * q[2]);
    case Kind::kSpeedV:
      return q[0] / q[1];
    case Kind::kAccel: {
      const S T2 = q[3] * q[3];
      return (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) / (T2 * T2);
    }
    case Kind::kClearance:
      return clearance_measure_t(obstacles_[r.obstacle], q[0], q[1], q[2], R_, V_,
                                 settings_.sharpness);
  }
  return S(0.0);
}

// Value, gradient dphi/dq and Hessian d2phi/dq2 (row-major nq x nq) of a row at x.
template <int N, int O>
void BaselineProblem::row_derivatives(const Row& r, const double* q, double* phi, double* grad,
                                      double* hess) const {
  std::array<intoptoa::HD<N, O>, N> s;
  for (int i = 0; i < N; ++i) s[i] = intoptoa::HD<N, O>::variable(q[i], i);
  const intoptoa::HD<N, O> f = row_phi(r, s.data());
  *phi = f.v;
  std::copy(f.g.begin(), f.g.end(), grad);
  if constexpr (O == 2) std::copy(f.h.begin(), f.h.end(), hess);
}

template <int O>
void BaselineProblem::row_of_order(const Row& r, const double* q, int nq, double* phi, double* grad,
                                   double* hess) const {
  switch (nq) {
    case 2:
      row_derivatives<2, O>(r, q, phi, grad, hess);
      break;
    case 3:
      row_derivatives<3, O>(r, q, phi, grad, hess);
      break;
    default:
      row_derivatives<4, O>(r, q, phi, grad, hess);
      break;
  }
}

bool BaselineProblem::row_local(const Row& r, const double* x, double* phi, double* grad,
                                double* hess) const {
  double q[kMaxQ];
  const int nq = row_quantities(r, x, q);
  // Without a Hessian to fill, first-order numbers (the same value and gradient, bit for bit).
  if (hess)
    row_of_order<2>(r, q, nq, phi, grad, hess);
  else
    row_of_order<1>(r, q, nq, phi, grad, nullptr);
  return std::isfinite(*phi);
}

bool BaselineProblem::eval_g(const double* x, double* g) const {
  double q[kMaxQ];
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    row_quantities(rows_[j], x, q);
    g[j] = row_phi(rows_[j], q);
    if (!std::isfinite(g[j])) return false;
  }
  return true;
}

bool BaselineProblem::eval_jac_g(const double* x, double* values) const {
  const int k = basis_.order();
  double phi = 0.0, grad[kMaxQ];
  for (const Row& r : rows_) {
    if (!row_local(r, x, &phi, grad, nullptr)) return false;
    const int na = num_axes(r.kind);
    for (int a = 0; a < na; ++a)
      for (int i = 0; i < k; ++i) values[r.jac_offset + a * k + i] = grad[a] * r.w[i];
    if (uses_t(r.kind)) values[r.jac_offset + na * k] = grad[na];
    for (std::size_t v = 0; v < r.vars.size(); ++v)
      if (!std::isfinite(values[r.jac_offset + v])) return false;
  }
  return true;
}

bool BaselineProblem::eval_h(const double* x, double obj_factor, const double* lambda,
                             double* values) const {
  (void)obj_factor;  // the cost T is linear
  std::fill(values, values + hessian_nnz(), 0.0);
  const int k = basis_.order();
  double phi = 0.0, grad[kMaxQ], H[kMaxQ * kMaxQ];
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    const Row& r = rows_[j];
    if (lambda[j] == 0.0) continue;
    if (!row_local(r, x, &phi, grad, H)) return false;
    const int na = num_axes(r.kind);
    const int nq = na + (uses_t(r.kind) ? 1 : 0);
    const int n = static_cast<int>(r.vars.size());
    // Local variable v is coefficient v % k of axis v / k (weight w[v % k]), or T (weight 1).
    const auto quantity = [&](int v) { return v < na * k ? v / k : na; };
    const auto weight = [&](int v) { return v < na * k ? r.w[v % k] : 1.0; };
    int t = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b <= a; ++b, ++t)
        values[r.hess_idx[t]] +=
            lambda[j] * weight(a) * H[quantity(a) * nq + quantity(b)] * weight(b);
  }
  for (int i = 0; i < hessian_nnz(); ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

double BaselineProblem::max_violation(const double* x, std::string* worst) const {
  std::vector<double> g(rows_.size()), lo(rows_.size()), hi(rows_.size());
  constraint_bounds(lo.data(), hi.data());
  double v = 0.0;
  if (!eval_g(x, g.data())) {
    if (worst) *worst = "non-finite";
    return std::numeric_limits<double>::infinity();
  }
  static const char* names[] = {"speed_h", "speed_v", "accel", "clearance"};
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    const double e = std::max(lo[j] - g[j], g[j] - hi[j]);
    if (e > v) {
      v = e;
      if (worst) *worst = names[static_cast<int>(rows_[j].kind)];
    }
  }
  const int n = num_variables();
  std::vector<double> xl(n), xh(n);
  variable_bounds(xl.data(), xh.data());
  for (int i = 0; i < n; ++i) {
    const double e = std::max(xl[i] - x[i], x[i] - xh[i]);
    if (e > v) {
      v = e;
      if (worst) *worst = "bounds";
    }
  }
  return v;
}

}  // namespace ofn::baseline
