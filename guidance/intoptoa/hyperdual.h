// Second-order forward-mode numbers (hyper-dual numbers) over a fixed number N of variables:
// value, gradient and full Hessian. This is the one derivative strategy of ofnsim's NLPs: the
// receding-horizon problem (intoptoa/horizon_problem.cpp), the offline baseline
// (baseline/baseline_problem.cpp) and the chapter-3 multi-phase problems (studies/ocp.cpp) each
// write a constraint row or cost term once, as a function of a few local quantities (a node's
// position, velocity, acceleration, jerk and t_f), evaluate it on HD numbers seeded on the
// quantities it reads, and chain the exact gradient and Hessian to their variables. The tests
// check all three against one finite-difference harness (tests/nlp_check.h).
//
// Header only, no allocation: an HD<N> is 1 + N + N^2 doubles on the stack. HD<N, 1> carries the
// value and gradient only, for evaluations that need no Hessian (a Jacobian, a cost gradient);
// its value and gradient are those of HD<N> bit for bit. A function of one variable enters
// through compose() (value and first two derivatives), a function of two, such as a height
// surface given by its value, gradient and curvature, through compose2(). Constants mix with
// variables through the overloads with a double; scatter() adds a term's weighted derivatives
// into a larger gradient and Hessian.
#pragma once

#include <array>
#include <cmath>

namespace ofn::intoptoa {

/// A number with its gradient (and, for O = 2, its Hessian) over N variables.
template <int N, int O = 2>
struct HD {
  static_assert(O == 1 || O == 2, "order 1 (gradient) or 2 (gradient and Hessian)");
  double v = 0.0;
  std::array<double, N> g{};
  std::array<double, O == 2 ? N * N : 0> h{};

  HD() = default;
  HD(double value) : v(value) {}  // NOLINT: constants mix with variables
  static HD variable(double value, int i) {
    HD x(value);
    x.g[i] = 1.0;
    return x;
  }
};

/// The value of a number, double or HD (for code written once for both).
inline double value(double x) {
  return x;
}
template <int N, int O>
double value(const HD<N, O>& x) {
  return x.v;
}

/// f(x) given f, f', f'' at x.v (the chain rule for any scalar function).
template <int N, int O>
HD<N, O> compose(const HD<N, O>& x, double f, double df, double d2f) {
  HD<N, O> r(f);
  for (int i = 0; i < N; ++i) r.g[i] = df * x.g[i];
  if constexpr (O == 2) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) r.h[i * N + j] = df * x.h[i * N + j] + d2f * x.g[i] * x.g[j];
    }
  }
  return r;
}

template <int N, int O>
HD<N, O> operator+(const HD<N, O>& a, const HD<N, O>& b) {
  HD<N, O> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  if constexpr (O == 2)
    for (int i = 0; i < N * N; ++i) r.h[i] = a.h[i] + b.h[i];
  return r;
}
template <int N, int O>
HD<N, O> operator-(const HD<N, O>& a, const HD<N, O>& b) {
  HD<N, O> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  if constexpr (O == 2)
    for (int i = 0; i < N * N; ++i) r.h[i] = a.h[i] - b.h[i];
  return r;
}
template <int N, int O>
HD<N, O> operator-(const HD<N, O>& a) {
  return HD<N, O>(0.0) - a;
}
template <int N, int O>
HD<N, O> operator*(const HD<N, O>& a, const HD<N, O>& b) {
  HD<N, O> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  if constexpr (O == 2) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        r.h[i * N + j] =
            a.v * b.h[i * N + j] + b.v * a.h[i * N + j] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
      }
    }
  }
  return r;
}
template <int N, int O>
HD<N, O> operator*(double s, const HD<N, O>& a) {
  HD<N, O> r(s * a.v);
  for (int i = 0; i < N; ++i) r.g[i] = s * a.g[i];
  if constexpr (O == 2)
    for (int i = 0; i < N * N; ++i) r.h[i] = s * a.h[i];
  return r;
}
template <int N, int O>
HD<N, O> operator*(const HD<N, O>& a, double s) {
  return s * a;
}
template <int N, int O>
HD<N, O> operator+(const HD<N, O>& a, double s) {
  HD<N, O> r = a;
  r.v += s;
  return r;
}
template <int N, int O>
HD<N, O> operator+(double s, const HD<N, O>& a) {
  return a + s;
}
template <int N, int O>
HD<N, O> operator-(const HD<N, O>& a, double s) {
  return a + (-s);
}
template <int N, int O>
HD<N, O> operator-(double s, const HD<N, O>& a) {
  return s + (-1.0) * a;
}
template <int N, int O>
HD<N, O> operator/(const HD<N, O>& a, double s) {
  HD<N, O> r(a.v / s);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] / s;
  if constexpr (O == 2)
    for (int i = 0; i < N * N; ++i) r.h[i] = a.h[i] / s;
  return r;
}
template <int N, int O>
HD<N, O> operator/(const HD<N, O>& a, const HD<N, O>& b) {
  const double ib = 1.0 / b.v;
  return a * compose(b, ib, -ib * ib, 2.0 * ib * ib * ib);
}
template <int N, int O>
HD<N, O> sq(const HD<N, O>& a) {
  return a * a;
}
/// x^p for a real p; x.v > 0 unless p is a non-negative integer.
template <int N, int O>
HD<N, O> pow(const HD<N, O>& x, double p) {
  const double f = std::pow(x.v, p);
  const double df = p * std::pow(x.v, p - 1.0);
  const double d2f = p * (p - 1.0) * std::pow(x.v, p - 2.0);
  return compose(x, f, df, d2f);
}
template <int N, int O>
HD<N, O> sqrt(const HD<N, O>& x) {
  const double s = std::sqrt(x.v);
  return compose(x, s, 0.5 / s, -0.25 / (s * x.v));
}
template <int N, int O>
HD<N, O> exp(const HD<N, O>& x) {
  const double e = std::exp(x.v);
  return compose(x, e, e, e);
}
template <int N, int O>
HD<N, O> log(const HD<N, O>& x) {
  const double ix = 1.0 / x.v;
  return compose(x, std::log(x.v), ix, -ix * ix);
}

/// f(x, y) given f, its gradient (fx, fy) and Hessian (fxx, fxy, fyy) at (x.v, y.v).
template <int N, int O>
HD<N, O> compose2(const HD<N, O>& x, const HD<N, O>& y, double f, double fx, double fy, double fxx,
                  double fxy, double fyy) {
  HD<N, O> r(f);
  for (int i = 0; i < N; ++i) r.g[i] = fx * x.g[i] + fy * y.g[i];
  if constexpr (O == 2) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        const int ij = i * N + j;
        r.h[ij] = fx * x.h[ij] + fy * y.h[ij] + fxx * x.g[i] * x.g[j] +
                  fxy * (x.g[i] * y.g[j] + y.g[i] * x.g[j]) + fyy * y.g[i] * y.g[j];
      }
    }
  }
  return r;
}

/// Adds w times the gradient of f to g and, if H is not null (and O = 2), w times its Hessian to
/// the row-major ld x ld matrix H, at the slots idx[0..N) of the seeding.
template <int N, int O>
void scatter(const HD<N, O>& f, const int* idx, double w, double* g, double* H, int ld) {
  for (int i = 0; i < N; ++i) g[idx[i]] += w * f.g[i];
  if constexpr (O == 2) {
    if (H == nullptr) return;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) H[idx[i] * ld + idx[j]] += w * f.h[i * N + j];
    }
  }
}

}  // namespace ofn::intoptoa
