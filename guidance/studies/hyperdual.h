// Second-order forward-mode numbers over a fixed number of variables: value, gradient and full
// Hessian. The study problems write each constraint row once as a function of the 13 node
// quantities (position, velocity, acceleration, jerk, t_f) and get exact first and second
// derivatives from it (Ipopt's exact-Hessian mode).
#pragma once

#include <array>
#include <cmath>

namespace ofn::studies {

template <int N>
struct HD {
  double v = 0.0;
  std::array<double, N> g{};
  std::array<double, N * N> h{};

  HD() = default;
  HD(double value) : v(value) {}  // NOLINT: constants mix with variables
  static HD variable(double value, int i) {
    HD x(value);
    x.g[i] = 1.0;
    return x;
  }
};

/// f(x) given f, f', f'' at x.v (the chain rule for any scalar function).
template <int N>
HD<N> compose(const HD<N>& x, double f, double df, double d2f) {
  HD<N> r(f);
  for (int i = 0; i < N; ++i) r.g[i] = df * x.g[i];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) r.h[i * N + j] = df * x.h[i * N + j] + d2f * x.g[i] * x.g[j];
  }
  return r;
}

template <int N>
HD<N> operator+(const HD<N>& a, const HD<N>& b) {
  HD<N> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int i = 0; i < N * N; ++i) r.h[i] = a.h[i] + b.h[i];
  return r;
}
template <int N>
HD<N> operator-(const HD<N>& a, const HD<N>& b) {
  HD<N> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  for (int i = 0; i < N * N; ++i) r.h[i] = a.h[i] - b.h[i];
  return r;
}
template <int N>
HD<N> operator-(const HD<N>& a) {
  return HD<N>(0.0) - a;
}
template <int N>
HD<N> operator*(const HD<N>& a, const HD<N>& b) {
  HD<N> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      r.h[i * N + j] =
          a.v * b.h[i * N + j] + b.v * a.h[i * N + j] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
    }
  }
  return r;
}
template <int N>
HD<N> operator*(double s, const HD<N>& a) {
  HD<N> r(s * a.v);
  for (int i = 0; i < N; ++i) r.g[i] = s * a.g[i];
  for (int i = 0; i < N * N; ++i) r.h[i] = s * a.h[i];
  return r;
}
template <int N>
HD<N> operator/(const HD<N>& a, const HD<N>& b) {
  const double ib = 1.0 / b.v;
  return a * compose(b, ib, -ib * ib, 2.0 * ib * ib * ib);
}
template <int N>
HD<N> sq(const HD<N>& a) {
  return a * a;
}
/// x^p for a real p; x.v > 0 unless p is a non-negative integer.
template <int N>
HD<N> pow(const HD<N>& x, double p) {
  const double f = std::pow(x.v, p);
  const double df = p * std::pow(x.v, p - 1.0);
  const double d2f = p * (p - 1.0) * std::pow(x.v, p - 2.0);
  return compose(x, f, df, d2f);
}
template <int N>
HD<N> sqrt(const HD<N>& x) {
  const double s = std::sqrt(x.v);
  return compose(x, s, 0.5 / s, -0.25 / (s * x.v));
}

}  // namespace ofn::studies
