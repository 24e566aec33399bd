#include "vehicle/nn.h"

#include <cmath>

namespace ofn::vehicle {

AdaptiveNetwork::AdaptiveNetwork(int inputs, int outputs, const NnParams& p)
    : n_in_(inputs), n_out_(outputs), p_(p) {
  V_.resize(n_in_ + 1, p_.hidden);
  W_.resize(p_.hidden + 1, n_out_);
  xb_.resize(n_in_ + 1);
  z_.resize(p_.hidden);
  s_.resize(p_.hidden + 1);
  ds_.resize(p_.hidden);
  out_.resize(n_out_);
  wr_.resize(p_.hidden);
  sr_.resize(p_.hidden + 1);
  reset();
}

void AdaptiveNetwork::reset() {
  W_.setZero();
  // Deterministic spread of the input weights: each neuron gets a distinct bias (threshold)
  // in [-1, 1] and a sparse, alternating-sign pattern on the inputs, so the hidden neurons are
  // not identical at the start (identical neurons would receive identical updates forever).
  V_.setZero();
  for (int j = 0; j < p_.hidden; ++j) {
    V_(0, j) = p_.hidden > 1 ? -1.0 + 2.0 * j / (p_.hidden - 1) : 0.0;
    for (int i = 0; i < n_in_; ++i) {
      const int k = (i + 2 * j) % 5;
      V_(i + 1, j) = (k == 0) ? 0.5 : (k == 2 ? -0.5 : 0.1 * ((i + j) % 2 ? 1.0 : -1.0));
    }
  }
  s_.setZero();
  ds_.setZero();
  out_.setZero();
}

const Eigen::VectorXd& AdaptiveNetwork::evaluate(const Eigen::VectorXd& x) {
  xb_[0] = 1.0;
  xb_.tail(n_in_) = x;
  z_.noalias() = V_.transpose() * xb_;
  s_[0] = 1.0;
  const double a = p_.activation_gain;
  for (int j = 0; j < p_.hidden; ++j) {
    const double sj = 1.0 / (1.0 + std::exp(-a * z_[j]));
    s_[j + 1] = sj;
    ds_[j] = a * sj * (1.0 - sj);
  }
  out_.noalias() = W_.transpose() * s_;
  return out_;
}

void AdaptiveNetwork::adapt(const Eigen::VectorXd& r, double e_norm, double dt) {
  // sigma - sigma' V^T xbar (bias entry: 1).
  sr_[0] = s_[0];
  for (int j = 0; j < p_.hidden; ++j) sr_[j + 1] = s_[j + 1] - ds_[j] * z_[j];
  // sigma'^T W r (hidden entries only; the bias row of W has no input weights behind it),
  // computed before W changes.
  wr_.noalias() = W_.bottomRows(p_.hidden) * r;
  wr_.array() *= ds_.array();
  const double k = p_.e_mod * e_norm;
  W_ *= 1.0 - dt * p_.gamma_w * k;
  W_.noalias() -= (dt * p_.gamma_w) * sr_ * r.transpose();
  V_ *= 1.0 - dt * p_.gamma_v * k;
  V_.noalias() -= (dt * p_.gamma_v) * xb_ * wr_.transpose();
}

void AdaptiveNetwork::robust_term(const Eigen::VectorXd& r, Eigen::VectorXd& out) const {
  const double z = std::sqrt(W_.squaredNorm() + V_.squaredNorm());
  out = (-p_.robust_gain * (z + p_.z_bar)) * r;
}

}  // namespace ofn::vehicle
