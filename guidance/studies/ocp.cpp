#include "guidance/studies/ocp.h"
#include "core/config.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ofn::studies {

MultiPhaseOcp::MultiPhaseOcp(std::vector<PhaseSpec> phases) {
  if (phases.empty())
    throw core::ConfigError(core::in_code("MultiPhaseOcp"), "phases",
                            "expected at least one phase");
  for (const PhaseSpec& s : phases) {
    // The derivative scratch of a node is sized for 3 k + 1 <= 37 local variables.
    if (s.spline.order < 5 || s.spline.order > 12)
      throw core::ConfigError(core::in_code("MultiPhaseOcp"), "spline.order",
                              "expected an order in [5, 12]");
    if (s.nodes < 2)
      throw core::ConfigError(core::in_code("MultiPhaseOcp"), "nodes", "expected at least 2 nodes");
    Phase ph{s, intoptoa::BSpline(s.spline), 0, 0, 0, 0, {}, {}};
    ph.p = ph.basis.num_coefficients();
    ph.offset = n_var_;
    n_var_ += 3 * ph.p + 1;
    const int k = ph.basis.order();
    ph.first.resize(s.nodes);
    ph.b.assign(static_cast<std::size_t>(s.nodes) * 4 * k, 0.0);
    for (int j = 0; j < s.nodes; ++j) {
      const double tau = static_cast<double>(j) / (s.nodes - 1);
      ph.first[j] = ph.basis.eval_basis(tau, 3, &ph.b[static_cast<std::size_t>(j) * 4 * k]);
    }
    append_hull_nodes(ph);
    append_command_nodes(ph);
    phases_.push_back(std::move(ph));
  }
}

// Control points of the derivatives: for order k on knots t, the first derivative is a spline
// of order k - 1 on t[1 .. p + k - 2] with c'_i = (k - 1) (c_{i+1} - c_i) / (t_{i+k} - t_{i+1});
// applied three times. D[r] (rows p - r, columns p) maps c to the r-th derivative's points.
void MultiPhaseOcp::append_hull_nodes(Phase& ph) {
  const int k = ph.basis.order(), p = ph.p;
  const std::vector<double>& t = ph.basis.knots();
  std::vector<std::vector<double>> D(4);
  D[0].assign(static_cast<std::size_t>(p) * p, 0.0);
  for (int i = 0; i < p; ++i) D[0][static_cast<std::size_t>(i) * p + i] = 1.0;
  for (int r = 1; r < 4; ++r) {
    const int kr = k - (r - 1);  // order of the spline being differentiated
    const int rows = p - r;
    D[r].assign(static_cast<std::size_t>(std::max(rows, 0)) * p, 0.0);
    for (int i = 0; i < rows; ++i) {
      // knots of level r-1 are t[r-1 ..]: t_{i+kr} - t_{i+1} there is t[r-1+i+kr] - t[r+i]
      const double den = t[r - 1 + i + kr] - t[r + i];
      const double f = den > 0.0 ? (kr - 1) / den : 0.0;
      for (int c = 0; c < p; ++c) {
        D[r][static_cast<std::size_t>(i) * p + c] =
            f * (D[r - 1][static_cast<std::size_t>(i + 1) * p + c] -
                 D[r - 1][static_cast<std::size_t>(i) * p + c]);
      }
    }
  }
  for (int i = 0; i + 1 < p; ++i) {
    const int first = std::min(i, p - k);
    ph.first.push_back(first);
    const std::size_t base = ph.b.size();
    ph.b.resize(base + 4 * k, 0.0);
    for (int r = 0; r < 4; ++r) {
      if (i >= p - r) continue;  // this derivative has fewer points
      for (int c = 0; c < k; ++c) {
        ph.b[base + r * k + c] = D[r][static_cast<std::size_t>(i) * p + first + c];
      }
    }
  }
}

// Control points of the second and third derivatives in the basis of order k - 2 and
// smoothness s - 3 on the same breakpoints (it holds both exactly): by interpolation at that
// basis's Greville abscissae. Each point depends on the coefficients active on one piece (or at
// one breakpoint), i.e. on k consecutive coefficients; that is checked.
void MultiPhaseOcp::append_command_nodes(Phase& ph) {
  const intoptoa::BSplineSpec& sp = ph.spec.spline;
  const int k = sp.order, p = ph.p;
  ph.cmd_first = static_cast<int>(ph.first.size());
  if (sp.smoothness < 3) return;
  const intoptoa::BSpline target(intoptoa::BSplineSpec{k - 2, sp.smoothness - 3, sp.intervals});
  const int q = target.num_coefficients(), kt = target.order();
  const std::vector<double>& tk = target.knots();
  Eigen::MatrixXd B(q, q), P2 = Eigen::MatrixXd::Zero(q, p), P3 = Eigen::MatrixXd::Zero(q, p);
  for (int j = 0; j < q; ++j) {
    double g = 0.0;
    for (int m = 1; m < kt; ++m) g += tk[j + m];
    g = kt > 1 ? g / (kt - 1) : 0.5 * (tk[j] + tk[j + 1]);
    for (int i = 0; i < q; ++i) B(j, i) = target.basis(i, g, 0);
    for (int c = 0; c < p; ++c) {
      P2(j, c) = ph.basis.basis(c, g, 2);
      P3(j, c) = ph.basis.basis(c, g, 3);
    }
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(B);
  const Eigen::MatrixXd M2 = lu.solve(P2), M3 = lu.solve(P3);
  for (int i = 0; i < q; ++i) {
    const double big = std::max(M2.row(i).cwiseAbs().maxCoeff(), M3.row(i).cwiseAbs().maxCoeff());
    int lo = p, hi = -1;
    for (int c = 0; c < p; ++c) {
      if (std::abs(M2(i, c)) > 1e-10 * big || std::abs(M3(i, c)) > 1e-10 * big) {
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
    }
    if (hi < 0) hi = lo = 0;
    if (hi - lo >= k) throw std::logic_error("MultiPhaseOcp: command point spans > k coefficients");
    const int first = std::min(lo, p - k);
    ph.first.push_back(first);
    const std::size_t base = ph.b.size();
    ph.b.resize(base + 4 * k, 0.0);
    for (int c = 0; c < k; ++c) {
      ph.b[base + 2 * k + c] = M2(i, first + c);
      ph.b[base + 3 * k + c] = M3(i, first + c);
    }
  }
  ph.cmd_points = q;
}

int MultiPhaseOcp::add_command_hull_rows(int phase, const RowFn& f, double lo, double hi) {
  const Phase& ph = phases_[phase];
  if (ph.cmd_points == 0) {
    throw core::ConfigError(core::in_code("MultiPhaseOcp"), "spline.smoothness",
                            "expected smoothness >= 3 for command hull rows");
  }
  for (int i = 0; i < ph.cmd_points; ++i) add_row(phase, ph.cmd_first + i, f, lo, hi);
  return ph.cmd_points;
}

int MultiPhaseOcp::add_hull_rows(int phase, const RowFn& f, double lo, double hi, int deriv) {
  if (deriv < 1 || deriv > 3)
    throw core::ConfigError(core::in_code("MultiPhaseOcp"), "deriv",
                            "expected a hull derivative in 1..3");
  const int n = hull_points(phase, deriv);
  for (int i = 0; i < n; ++i) add_row(phase, num_nodes(phase) + i, f, lo, hi);
  return n;
}

int MultiPhaseOcp::local_var(int phase, int node, int l) const {
  const Phase& ph = phases_[phase];
  const int k = ph.basis.order();
  if (l == 3 * k) return t_index(phase);
  return ph.offset + (l / k) * ph.p + ph.first[node] + l % k;
}

int MultiPhaseOcp::hess_entry(int a, int b) {
  const std::pair<int, int> key{std::max(a, b), std::min(a, b)};
  auto it = hess_map_.find(key);
  if (it != hess_map_.end()) return it->second;
  const int idx = static_cast<int>(hess_pairs_.size());
  hess_map_.emplace(key, idx);
  hess_pairs_.push_back(key);
  return idx;
}

int MultiPhaseOcp::add_row(int phase, int node, RowFn f, double lo, double hi) {
  if (node < 0) node = num_nodes(phase) - 1;
  Row r;
  r.kind = 0;
  r.phase = phase;
  r.node = node;
  r.f = std::move(f);
  r.lo = lo;
  r.hi = hi;
  r.jac = jac_nnz_;
  const int L = local_size(phase);
  jac_nnz_ += L;
  r.hess.resize(static_cast<std::size_t>(L) * (L + 1) / 2);
  for (int a = 0; a < L; ++a) {
    for (int b = 0; b <= a; ++b) {
      r.hess[a * (a + 1) / 2 + b] =
          hess_entry(local_var(phase, node, a), local_var(phase, node, b));
    }
  }
  rows_.push_back(std::move(r));
  return static_cast<int>(rows_.size()) - 1;
}

void MultiPhaseOcp::add_path_rows(int phase, const RowFn& f, double lo, double hi, int first,
                                  int last) {
  if (last < 0) last = num_nodes(phase) - 1;
  for (int j = first; j <= last; ++j) add_row(phase, j, f, lo, hi);
}

int MultiPhaseOcp::add_link(int phase_a, int node_a, int phase_b, int node_b, int i) {
  if (node_a < 0) node_a = num_nodes(phase_a) - 1;
  if (node_b < 0) node_b = num_nodes(phase_b) - 1;
  if (phase_a == phase_b)
    throw core::ConfigError(core::in_code("MultiPhaseOcp"), "phase_b",
                            "expected a link between two phases");
  if (i < 0 || i > 8)
    throw core::ConfigError(core::in_code("MultiPhaseOcp"), "i",
                            "expected a kinematic index in 0..8");
  Row r;
  r.kind = 1;
  r.phase = phase_a;
  r.node = node_a;
  r.phase_b = phase_b;
  r.node_b = node_b;
  r.qi = i;
  r.jac = jac_nnz_;
  const int La = local_size(phase_a), Lb = local_size(phase_b);
  jac_nnz_ += La + Lb;
  for (int l = 0; l < La; ++l) {
    r.hess.push_back(hess_entry(local_var(phase_a, node_a, l), t_index(phase_a)));
  }
  for (int l = 0; l < Lb; ++l) {
    r.hess.push_back(hess_entry(local_var(phase_b, node_b, l), t_index(phase_b)));
  }
  rows_.push_back(std::move(r));
  return static_cast<int>(rows_.size()) - 1;
}

void MultiPhaseOcp::fix_output(int phase, int d, double value) {
  fixed_.emplace_back(phases_[phase].offset + d * phases_[phase].p, value);
  fixed_.emplace_back(-phases_[phase].p, 0.0);  // count marker
}

void MultiPhaseOcp::add_cost(int phase, int node, RowFn f, double weight) {
  if (node < 0) node = num_nodes(phase) - 1;
  Row r;
  r.phase = phase;
  r.node = node;
  r.f = std::move(f);
  r.weight = weight;
  const int L = local_size(phase);
  r.hess.resize(static_cast<std::size_t>(L) * (L + 1) / 2);
  for (int a = 0; a < L; ++a) {
    for (int b = 0; b <= a; ++b) {
      r.hess[a * (a + 1) / 2 + b] =
          hess_entry(local_var(phase, node, a), local_var(phase, node, b));
    }
  }
  costs_.push_back(std::move(r));
}

void MultiPhaseOcp::node_values(const double* x, int phase, int node, double* q) const {
  const Phase& ph = phases_[phase];
  const int k = ph.basis.order();
  const double T = x[t_index(phase)];
  const double* b = &ph.b[static_cast<std::size_t>(node) * 4 * k];
  double scale = 1.0;
  for (int r = 0; r < 4; ++r) {
    for (int d = 0; d < 3; ++d) {
      const double* c = x + ph.offset + d * ph.p + ph.first[node];
      double s = 0.0;
      for (int i = 0; i < k; ++i) s += b[r * k + i] * c[i];
      q[r * 3 + d] = s * scale;
    }
    scale /= T;
  }
  q[kT] = T;
}

void MultiPhaseOcp::seeded(const double* x, int phase, int node, Q& out) const {
  double q[kQ];
  node_values(x, phase, node, q);
  for (int i = 0; i < kQ; ++i) out[i] = Hq::variable(q[i], i);
}

// Chain rule from q to the local variables z = (c_x(k), c_y(k), c_z(k), T).
void MultiPhaseOcp::local_derivatives(const double* x, int phase, int node, const Hq& val,
                                      double* gz, double* hz) const {
  const Phase& ph = phases_[phase];
  const int k = ph.basis.order();
  const int L = 3 * k + 1;
  const double T = x[t_index(phase)];
  double q[kQ];
  node_values(x, phase, node, q);
  const double* b = &ph.b[static_cast<std::size_t>(node) * 4 * k];
  // J (kQ x L), dense.
  double J[kQ][3 * 12 + 1] = {};
  double tpow[5] = {1.0, 1.0 / T, 1.0 / (T * T), 1.0 / (T * T * T), 1.0 / (T * T * T * T)};
  for (int r = 0; r < 4; ++r) {
    for (int d = 0; d < 3; ++d) {
      const int m = r * 3 + d;
      for (int i = 0; i < k; ++i) J[m][d * k + i] = b[r * k + i] * tpow[r];
      J[m][3 * k] = -r * q[m] / T;
    }
  }
  J[kT][3 * k] = 1.0;
  for (int l = 0; l < L; ++l) {
    double s = 0.0;
    for (int m = 0; m < kQ; ++m) s += val.g[m] * J[m][l];
    gz[l] = s;
  }
  if (hz == nullptr) return;
  // H_z = J^T H_q J + sum_m g_m d2q_m.
  double HJ[kQ][3 * 12 + 1];
  for (int m = 0; m < kQ; ++m) {
    for (int l = 0; l < L; ++l) {
      double s = 0.0;
      for (int n = 0; n < kQ; ++n) s += val.h[m * kQ + n] * J[n][l];
      HJ[m][l] = s;
    }
  }
  for (int a = 0; a < L; ++a) {
    for (int c = 0; c <= a; ++c) {
      double s = 0.0;
      for (int m = 0; m < kQ; ++m) s += J[m][a] * HJ[m][c];
      hz[a * L + c] = s;
    }
  }
  for (int r = 1; r < 4; ++r) {
    for (int d = 0; d < 3; ++d) {
      const int m = r * 3 + d;
      const double gm = val.g[m];
      if (gm == 0.0) continue;
      for (int i = 0; i < k; ++i)
        hz[(3 * k) * L + d * k + i] += gm * (-r * b[r * k + i] * tpow[r + 1]);
      hz[(3 * k) * L + 3 * k] += gm * r * (r + 1) * q[m] * tpow[2];
    }
  }
}

// Derivatives of the single quantity q_qi (gz over L, hz: the L entries of row T (l, T)).
void MultiPhaseOcp::link_derivatives(const double* x, int phase, int node, int qi, double* gz,
                                     double* hz) const {
  const Phase& ph = phases_[phase];
  const int k = ph.basis.order();
  const double T = x[t_index(phase)];
  double q[kQ];
  node_values(x, phase, node, q);
  const double* b = &ph.b[static_cast<std::size_t>(node) * 4 * k];
  const int r = qi / 3, d = qi % 3;
  const double tr = std::pow(T, -r);
  for (int l = 0; l < 3 * k + 1; ++l) gz[l] = 0.0;
  for (int i = 0; i < k; ++i) gz[d * k + i] = b[r * k + i] * tr;
  gz[3 * k] = -r * q[qi] / T;
  if (hz == nullptr) return;
  for (int l = 0; l < 3 * k + 1; ++l) hz[l] = 0.0;
  for (int i = 0; i < k; ++i) hz[d * k + i] = -r * b[r * k + i] * tr / T;
  hz[3 * k] = r * (r + 1) * q[qi] / (T * T);
}

int MultiPhaseOcp::jacobian_nnz() const {
  return jac_nnz_;
}
int MultiPhaseOcp::hessian_nnz() const {
  return static_cast<int>(hess_pairs_.size());
}

void MultiPhaseOcp::variable_bounds(double* lo, double* hi) const {
  for (int i = 0; i < n_var_; ++i) {
    lo[i] = -1e20;
    hi[i] = 1e20;
  }
  for (std::size_t f = 0; f + 1 < fixed_.size(); f += 2) {
    for (int i = 0; i < -fixed_[f + 1].first; ++i) {
      lo[fixed_[f].first + i] = hi[fixed_[f].first + i] = fixed_[f].second;
    }
  }
  for (int p = 0; p < num_phases(); ++p) {
    lo[t_index(p)] = phases_[p].spec.t_min;
    hi[t_index(p)] = phases_[p].spec.t_max;
  }
}

void MultiPhaseOcp::constraint_bounds(double* lo, double* hi) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    lo[i] = rows_[i].lo;
    hi[i] = rows_[i].hi;
  }
}

void MultiPhaseOcp::jacobian_structure(int* rows, int* cols) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const Row& r = rows_[i];
    int e = r.jac;
    const int La = local_size(r.phase);
    for (int l = 0; l < La; ++l, ++e) {
      rows[e] = static_cast<int>(i);
      cols[e] = local_var(r.phase, r.node, l);
    }
    if (r.kind == 1) {
      for (int l = 0; l < local_size(r.phase_b); ++l, ++e) {
        rows[e] = static_cast<int>(i);
        cols[e] = local_var(r.phase_b, r.node_b, l);
      }
    }
  }
}

void MultiPhaseOcp::hessian_structure(int* rows, int* cols) const {
  for (std::size_t i = 0; i < hess_pairs_.size(); ++i) {
    rows[i] = hess_pairs_[i].first;
    cols[i] = hess_pairs_[i].second;
  }
}

bool MultiPhaseOcp::eval_f(const double* x, double* f) const {
  double s = 0.0;
  for (int p = 0; p < num_phases(); ++p) s += phases_[p].spec.time_weight * x[t_index(p)];
  Q q;
  for (const Row& c : costs_) {
    seeded(x, c.phase, c.node, q);
    s += c.weight * c.f(q).v;
  }
  *f = s;
  return std::isfinite(s);
}

bool MultiPhaseOcp::eval_grad_f(const double* x, double* grad) const {
  for (int i = 0; i < n_var_; ++i) grad[i] = 0.0;
  for (int p = 0; p < num_phases(); ++p) grad[t_index(p)] += phases_[p].spec.time_weight;
  Q q;
  double gz[3 * 12 + 1];
  for (const Row& c : costs_) {
    seeded(x, c.phase, c.node, q);
    const Hq v = c.f(q);
    local_derivatives(x, c.phase, c.node, v, gz, nullptr);
    for (int l = 0; l < local_size(c.phase); ++l)
      grad[local_var(c.phase, c.node, l)] += c.weight * gz[l];
  }
  for (int i = 0; i < n_var_; ++i) {
    if (!std::isfinite(grad[i])) return false;
  }
  return true;
}

bool MultiPhaseOcp::eval_g(const double* x, double* g) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    g[i] = row_value(x, static_cast<int>(i));
    if (!std::isfinite(g[i])) return false;
  }
  return true;
}

double MultiPhaseOcp::row_value(const double* x, int i) const {
  const Row& r = rows_[i];
  if (r.kind == 1) {
    double qa[kQ], qb[kQ];
    node_values(x, r.phase, r.node, qa);
    node_values(x, r.phase_b, r.node_b, qb);
    return qa[r.qi] - qb[r.qi];
  }
  Q q;
  seeded(x, r.phase, r.node, q);
  return r.f(q).v;
}

bool MultiPhaseOcp::eval_jac_g(const double* x, double* values) const {
  Q q;
  double gz[3 * 12 + 1];
  for (const Row& r : rows_) {
    int e = r.jac;
    if (r.kind == 1) {
      link_derivatives(x, r.phase, r.node, r.qi, gz, nullptr);
      for (int l = 0; l < local_size(r.phase); ++l) values[e++] = gz[l];
      link_derivatives(x, r.phase_b, r.node_b, r.qi, gz, nullptr);
      for (int l = 0; l < local_size(r.phase_b); ++l) values[e++] = -gz[l];
      continue;
    }
    seeded(x, r.phase, r.node, q);
    const Hq v = r.f(q);
    local_derivatives(x, r.phase, r.node, v, gz, nullptr);
    for (int l = 0; l < local_size(r.phase); ++l) values[e++] = gz[l];
  }
  for (int i = 0; i < jac_nnz_; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

bool MultiPhaseOcp::eval_h(const double* x, double obj_factor, const double* lambda,
                           double* values) const {
  const int nh = hessian_nnz();
  for (int i = 0; i < nh; ++i) values[i] = 0.0;
  Q q;
  // Local sizes are at most 3 k + 1 = 37 (k <= 12): the scratch is on the stack, no allocation.
  constexpr int kMaxL = 3 * 12 + 1;
  double gz[kMaxL];
  double hz[kMaxL * kMaxL];
  auto node_term = [&](const Row& r, double w) {
    if (w == 0.0) return;
    seeded(x, r.phase, r.node, q);
    const Hq v = r.f(q);
    const int L = local_size(r.phase);
    std::fill(hz, hz + L * L, 0.0);
    local_derivatives(x, r.phase, r.node, v, gz, hz);
    for (int a = 0; a < L; ++a) {
      for (int b = 0; b <= a; ++b) {
        values[r.hess[a * (a + 1) / 2 + b]] += w * hz[a * L + b];
      }
    }
  };
  for (const Row& c : costs_) node_term(c, obj_factor * c.weight);
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const Row& r = rows_[i];
    if (r.kind == 0) {
      node_term(r, lambda[i]);
      continue;
    }
    const int La = local_size(r.phase), Lb = local_size(r.phase_b);
    link_derivatives(x, r.phase, r.node, r.qi, gz, hz);
    for (int l = 0; l < La; ++l) values[r.hess[l]] += lambda[i] * hz[l];
    link_derivatives(x, r.phase_b, r.node_b, r.qi, gz, hz);
    for (int l = 0; l < Lb; ++l) values[r.hess[La + l]] -= lambda[i] * hz[l];
  }
  for (int i = 0; i < nh; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

std::vector<double> MultiPhaseOcp::guess(
    const std::function<std::array<double, 3>(int, double)>& path,
    const std::vector<double>& durations) const {
  std::vector<double> x(n_var_, 0.0);
  for (int p = 0; p < num_phases(); ++p) {
    const Phase& ph = phases_[p];
    const int n = 4 * ph.p;
    std::vector<double> t(n), y[3];
    for (int d = 0; d < 3; ++d) y[d].resize(n);
    for (int j = 0; j < n; ++j) {
      t[j] = static_cast<double>(j) / (n - 1);
      const auto pt = path(p, t[j]);
      for (int d = 0; d < 3; ++d) y[d][j] = pt[d];
    }
    for (int d = 0; d < 3; ++d) {
      const auto c = intoptoa::fit_bspline(ph.basis, t, y[d]);
      for (int i = 0; i < ph.p; ++i) x[ph.offset + d * ph.p + i] = c[i];
    }
    x[t_index(p)] = durations[p];
  }
  for (std::size_t f = 0; f + 1 < fixed_.size(); f += 2) {
    for (int i = 0; i < -fixed_[f + 1].first; ++i) x[fixed_[f].first + i] = fixed_[f].second;
  }
  return x;
}

std::array<double, kQ> MultiPhaseOcp::quantities(const double* x, int phase, double tau) const {
  const Phase& ph = phases_[phase];
  const double T = x[t_index(phase)];
  std::array<double, kQ> q{};
  for (int r = 0; r < 4; ++r) {
    for (int d = 0; d < 3; ++d) {
      q[r * 3 + d] = ph.basis.eval(x + ph.offset + d * ph.p, tau, r) * std::pow(T, -r);
    }
  }
  q[kT] = T;
  return q;
}

}  // namespace ofn::studies
