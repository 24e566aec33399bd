// A sparse nonlinear program, independent of any solver (like ifopt's core): the horizon problem
// implements it and the Ipopt adapter (ipopt/) consumes it. Header only, so the adapter does not
// link the problem's library.
//
//   min f(x)  subject to  x_lo <= x <= x_hi,  g_lo <= g(x) <= g_hi
//
// Jacobian and Hessian are in triplet form with a fixed structure. The Hessian is that of the
// Lagrangian sigma f + sum_i lambda_i g_i, lower triangle only (row >= col). Evaluations return
// false when a value is not finite (the solver then backtracks or fails with a status).
#pragma once

namespace ofn::intoptoa {

/// Interface of a sparse NLP; all arrays are caller-allocated with the sizes given by the counts.
class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual int jacobian_nnz() const = 0;
  virtual int hessian_nnz() const = 0;  ///< lower triangle
  virtual void variable_bounds(double* lo, double* hi) const = 0;
  virtual void constraint_bounds(double* lo, double* hi) const = 0;
  virtual void jacobian_structure(int* rows, int* cols) const = 0;
  virtual void hessian_structure(int* rows, int* cols) const = 0;
  virtual bool eval_f(const double* x, double* f) const = 0;
  virtual bool eval_grad_f(const double* x, double* grad) const = 0;
  virtual bool eval_g(const double* x, double* g) const = 0;
  virtual bool eval_jac_g(const double* x, double* values) const = 0;
  virtual bool eval_h(const double* x, double obj_factor, const double* lambda,
                      double* values) const = 0;
};

}  // namespace ofn::intoptoa
