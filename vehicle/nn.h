// Single-hidden-layer neural network of the adaptive controller (Johnson & Kannan 2005; thesis
// §4.3.1): nu_ad = W^T sigma(V^T xbar), sigmoid hidden layer with a bias unit on both layers,
// weights adapted on-line with the training signal r = (E^T P B)^T, e-modification and a
// robustifying term.
//
// Update laws (integrated with forward Euler at the controller rate), Gamma_W, Gamma_V learning
// rates, kappa the e-modification gain, |E| the norm of the tracking-error vector:
//   W' = -Gamma_W [ (sigma - sigma' V^T xbar) r^T + kappa |E| W ]
//   V' = -Gamma_V [ xbar r^T W^T sigma'             + kappa |E| V ]
//   nu_ad = W^T sigma(V^T xbar) - K_r (|Z|_F + Zbar) r       (robustifying term)
// where sigma' is the (hidden x hidden) diagonal Jacobian of sigma (with a zero row for the
// bias unit) and Z = blockdiag(W, V). Units: inputs are dimensionless (the caller scales them);
// outputs in the pseudo-control units (m/s^2 outer, rad/s^2 inner).
#pragma once

#include <Eigen/Core>

namespace ofn::vehicle {

/// Constant settings of the network.
struct NnParams {
  int hidden = 10;               ///< hidden neurons (plus one bias unit)
  double activation_gain = 1.0;  ///< a in sigma(z) = 1 / (1 + exp(-a z)) [-]
  double gamma_w = 2.0;          ///< output-layer learning rate [-]
  double gamma_v = 1.0;          ///< input-layer learning rate [-]
  double e_mod = 0.5;            ///< e-modification gain kappa [-]
  /// K_r of the robustifying term [-]. On by default (it is part of the cited law); 0.1 from the
  /// robustness cases of docs/controller.md (0.05-0.2 all reduce the reference error slightly).
  double robust_gain = 0.1;
  double z_bar = 10.0;        ///< bound on the ideal weights' norm in the robust term [-]
  double weight_limit = 1e3;  ///< |Z|_F above this is a failure (divergence guard) [-]
};

/// The network: fixed input and output sizes, no allocation after construction.
class AdaptiveNetwork {
 public:
  /// `inputs` excludes the bias (added internally); `outputs` = pseudo-control channels.
  AdaptiveNetwork(int inputs, int outputs, const NnParams& p);

  /// Zero output weights; input weights from a fixed deterministic pattern (small, spread so
  /// the hidden neurons differ). Deterministic: no random numbers.
  void reset();
  /// Forward pass with input x (size inputs()); stores the activations for `adapt`.
  /// Returns W^T sigma (without the robustifying term).
  const Eigen::VectorXd& evaluate(const Eigen::VectorXd& x);
  /// One Euler step of length dt [s] of the update laws with the training signal r (size
  /// outputs()) and tracking-error norm e_norm, using the activations of the last evaluate().
  void adapt(const Eigen::VectorXd& r, double e_norm, double dt);
  /// Robustifying term -K_r (|Z|_F + Zbar) r (size outputs()), written into `out`.
  void robust_term(const Eigen::VectorXd& r, Eigen::VectorXd& out) const;

  int inputs() const { return n_in_; }
  int outputs() const { return n_out_; }
  /// Frobenius norms of W and V.
  double w_norm() const { return W_.norm(); }
  double v_norm() const { return V_.norm(); }
  bool finite() const { return W_.allFinite() && V_.allFinite(); }
  const Eigen::MatrixXd& W() const { return W_; }
  const Eigen::MatrixXd& V() const { return V_; }
  const NnParams& params() const { return p_; }

 private:
  const int n_in_;
  const int n_out_;
  const NnParams p_;
  Eigen::MatrixXd V_;   ///< (inputs+1) x hidden
  Eigen::MatrixXd W_;   ///< (hidden+1) x outputs
  Eigen::VectorXd xb_;  ///< [1; x]
  Eigen::VectorXd z_;   ///< V^T xbar
  Eigen::VectorXd s_;   ///< [1; sigma(z)]
  Eigen::VectorXd ds_;  ///< sigma'(z) (diagonal)
  Eigen::VectorXd out_;
  Eigen::VectorXd wr_;  ///< W r without the bias row, then scaled by sigma'
  Eigen::VectorXd sr_;  ///< (sigma - sigma' z) with the bias entry
};

}  // namespace ofn::vehicle
