// The baseline's rest-to-rest leg problem (see baseline_problem.h).
#include "guidance/baseline/baseline_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace ofn::baseline {

namespace {

constexpr double kDiscEps = 1e-3;  // [m] smoothing of |p - c| at a disc's centre
constexpr double kInf = 1e19;      // Ipopt's infinity

double sgn(double v) {
  return v < 0.0 ? -1.0 : 1.0;
}

}  // namespace

double footprint_distance(const Obstacle& o, const Eigen::Vector2d& p, Eigen::Vector2d* grad) {
  const Eigen::Vector2d d = p - o.center_W;
  if (o.footprint == Obstacle::Footprint::kDisc) {
    const double r = std::sqrt(d.squaredNorm() + kDiscEps * kDiscEps);
    if (grad) *grad = d / r;
    return r - o.radius;
  }
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const Eigen::Vector2d q(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const double ax = std::abs(q.x()) - o.half_size.x();
  const double ay = std::abs(q.y()) - o.half_size.y();
  double dist = 0.0;
  Eigen::Vector2d gl = Eigen::Vector2d::Zero();
  if (ax > 0.0 || ay > 0.0) {
    const double ox = std::max(ax, 0.0), oy = std::max(ay, 0.0);
    dist = std::hypot(ox, oy);
    gl = Eigen::Vector2d(sgn(q.x()) * ox / dist, sgn(q.y()) * oy / dist);
  } else if (ax > ay) {
    dist = ax;
    gl = Eigen::Vector2d(sgn(q.x()), 0.0);
  } else {
    dist = ay;
    gl = Eigen::Vector2d(0.0, sgn(q.y()));
  }
  if (grad) *grad = Eigen::Vector2d(c * gl.x() - s * gl.y(), s * gl.x() + c * gl.y());
  return dist;
}

double clearance_measure(const Obstacle& o, const Eigen::Vector3d& p, double R, double V, double k,
                         Eigen::Vector3d* grad) {
  Eigen::Vector2d gxy;
  const double u = footprint_distance(o, p.head<2>(), &gxy) / R;
  double dz = 0.0, gz = 1.0;
  if (o.grounded || p.z() - o.z_max >= o.z_min - p.z()) {
    dz = p.z() - o.z_max;
  } else {
    dz = o.z_min - p.z();
    gz = -1.0;
  }
  const double w = dz / V;
  const double m = std::max(u, w);
  const double eu = std::exp(k * (u - m)), ew = std::exp(k * (w - m));
  const double S = eu + ew;
  if (grad) {
    const double su = eu / S, sw = ew / S;
    *grad = Eigen::Vector3d(su * gxy.x() / R, su * gxy.y() / R, sw * gz / V);
  }
  return m + std::log(S) / k;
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
    throw std::invalid_argument("baseline: spline order >= 3 and >= 5 coefficients needed");
  if (settings_.limit_subdivisions < 1 || settings_.clearance_points < 1)
    throw std::invalid_argument("baseline: limit_subdivisions and clearance_points must be >= 1");
  if (!(settings_.sharpness > 0.0) || !(settings_.t_min > 0.0) ||
      !(settings_.t_max > settings_.t_min))
    throw std::invalid_argument("baseline: sharpness > 0 and 0 < t_min < t_max needed");
  if (!(limits_.speed_horizontal > 0.0 && limits_.speed_vertical > 0.0 && limits_.accel > 0.0 &&
        limits_.clearance_horizontal > 0.0 && limits_.clearance_vertical > 0.0))
    throw std::invalid_argument("baseline: limits and clearances must be positive");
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
    throw std::invalid_argument("baseline: clearance_active has the wrong size");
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

bool BaselineProblem::row_local(const Row& r, const double* x, double* q, double* phi,
                                Eigen::VectorXd* grad, Eigen::MatrixXd* hess) const {
  const int k = basis_.order();
  const int na = num_axes(r.kind);
  for (int a = 0; a < na; ++a) {
    double s = 0.0;
    for (int i = 0; i < k; ++i) s += r.w[i] * x[r.vars[a * k + i]];
    q[a] = s;
  }
  const double T = x[3 * p_];
  const int nq = na + (uses_t(r.kind) ? 1 : 0);
  if (uses_t(r.kind)) q[na] = T;
  if (grad) grad->setZero(nq);
  if (hess) hess->setZero(nq, nq);
  switch (r.kind) {
    case Kind::kSpeedH: {
      const double S = q[0] * q[0] + q[1] * q[1];
      const double T2 = T * T, T3 = T2 * T, T4 = T3 * T;
      *phi = S / T2;
      if (grad) *grad << 2 * q[0] / T2, 2 * q[1] / T2, -2 * S / T3;
      if (hess) {
        (*hess)(0, 0) = (*hess)(1, 1) = 2 / T2;
        (*hess)(0, 2) = (*hess)(2, 0) = -4 * q[0] / T3;
        (*hess)(1, 2) = (*hess)(2, 1) = -4 * q[1] / T3;
        (*hess)(2, 2) = 6 * S / T4;
      }
      break;
    }
    case Kind::kSpeedV: {
      *phi = q[0] / T;
      if (grad) *grad << 1 / T, -q[0] / (T * T);
      if (hess) {
        (*hess)(0, 1) = (*hess)(1, 0) = -1 / (T * T);
        (*hess)(1, 1) = 2 * q[0] / (T * T * T);
      }
      break;
    }
    case Kind::kAccel: {
      const double S = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
      const double T4 = T * T * T * T, T5 = T4 * T, T6 = T5 * T;
      *phi = S / T4;
      if (grad) *grad << 2 * q[0] / T4, 2 * q[1] / T4, 2 * q[2] / T4, -4 * S / T5;
      if (hess) {
        for (int a = 0; a < 3; ++a) {
          (*hess)(a, a) = 2 / T4;
          (*hess)(a, 3) = (*hess)(3, a) = -8 * q[a] / T5;
        }
        (*hess)(3, 3) = 20 * S / T6;
      }
      break;
    }
    case Kind::kClearance: {
      const Obstacle& o = obstacles_[r.obstacle];
      const Eigen::Vector3d p(q[0], q[1], q[2]);
      Eigen::Vector3d g;
      *phi = clearance_measure(o, p, R_, V_, settings_.sharpness, &g);
      if (grad) *grad = g;
      if (hess) {
        const double h = settings_.hessian_step;
        for (int a = 0; a < 3; ++a) {
          Eigen::Vector3d pp = p, pm = p, gp, gm;
          pp[a] += h;
          pm[a] -= h;
          clearance_measure(o, pp, R_, V_, settings_.sharpness, &gp);
          clearance_measure(o, pm, R_, V_, settings_.sharpness, &gm);
          hess->col(a) = (gp - gm) / (2 * h);
        }
        *hess = 0.5 * (*hess + hess->transpose()).eval();
      }
      break;
    }
  }
  return std::isfinite(*phi);
}

bool BaselineProblem::eval_g(const double* x, double* g) const {
  double q[4];
  for (std::size_t j = 0; j < rows_.size(); ++j)
    if (!row_local(rows_[j], x, q, &g[j], nullptr, nullptr)) return false;
  return true;
}

bool BaselineProblem::eval_jac_g(const double* x, double* values) const {
  const int k = basis_.order();
  double q[4], phi = 0.0;
  Eigen::VectorXd grad;
  for (const Row& r : rows_) {
    if (!row_local(r, x, q, &phi, &grad, nullptr)) return false;
    const int na = num_axes(r.kind);
    for (int a = 0; a < na; ++a)
      for (int i = 0; i < k; ++i) values[r.jac_offset + a * k + i] = grad[a] * r.w[i];
    if (uses_t(r.kind)) values[r.jac_offset + na * k] = grad[na];
    if (!grad.allFinite()) return false;
  }
  return true;
}

bool BaselineProblem::eval_h(const double* x, double obj_factor, const double* lambda,
                             double* values) const {
  (void)obj_factor;  // the cost T is linear
  std::fill(values, values + hessian_nnz(), 0.0);
  const int k = basis_.order();
  double q[4], phi = 0.0;
  Eigen::MatrixXd H;
  std::vector<int> qi;
  std::vector<double> ji;
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    const Row& r = rows_[j];
    if (lambda[j] == 0.0) continue;
    if (!row_local(r, x, q, &phi, nullptr, &H)) return false;
    const int na = num_axes(r.kind);
    const int n = static_cast<int>(r.vars.size());
    qi.resize(n);
    ji.resize(n);
    for (int v = 0; v < n; ++v) {
      if (v < na * k) {
        qi[v] = v / k;
        ji[v] = r.w[v % k];
      } else {
        qi[v] = na;
        ji[v] = 1.0;
      }
    }
    int t = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b <= a; ++b, ++t)
        values[r.hess_idx[t]] += lambda[j] * ji[a] * H(qi[a], qi[b]) * ji[b];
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
