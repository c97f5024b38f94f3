// A scalar carrying its value, gradient and (symmetric, lower-triangle) Hessian with respect to N
// inputs: forward-mode second-order differentiation for point_outputs (problems/point_model.hpp)
// in CrossingProblem::hessian. The same derivatives as a Jet of Jets, with the symmetry used and
// the sparsity: `n` counts the leading inputs a value depends on (derivatives beyond are zero),
// so that with inputs ordered x, v, ẍ the kinematics of the position (elbows, A, B) work on 2
// inputs, not 6 (bench/README.md "Issue 15").
#pragma once

#include <cmath>

namespace fivebar::problems {

template <int N>
struct SecondOrder {
  static constexpr int kH = N * (N + 1) / 2;  // h[i (i + 1) / 2 + j], j ≤ i
  double v = 0.0;
  int n = 0;  // g[i], h[i][j] are zero for i ≥ n
  double g[N] = {};
  double h[kH] = {};

  SecondOrder() = default;
  SecondOrder(double value) : v(value) {}  // a constant (implicit, as a double is in the model)
  static SecondOrder input(double value, int index) {
    SecondOrder s(value);
    s.g[index] = 1.0;
    s.n = index + 1;
    return s;
  }
  double hessian(int i, int j) const { return i >= j ? h[i * (i + 1) / 2 + j] : h[j * (j + 1) / 2 + i]; }

  // f(a) from f(a.v), f'(a.v), f''(a.v).
  SecondOrder apply(double f, double d1, double d2) const {
    SecondOrder r(f);
    r.n = n;
    for (int i = 0; i < n; ++i) r.g[i] = d1 * g[i];
    for (int i = 0, k = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) r.h[k] = d1 * h[k] + d2 * g[i] * g[j];
    return r;
  }

  SecondOrder& operator+=(const SecondOrder& b) {
    v += b.v;
    if (b.n > n) n = b.n;
    for (int i = 0; i < b.n; ++i) g[i] += b.g[i];
    for (int k = 0; k < b.n * (b.n + 1) / 2; ++k) h[k] += b.h[k];
    return *this;
  }
  SecondOrder& operator-=(const SecondOrder& b) {
    v -= b.v;
    if (b.n > n) n = b.n;
    for (int i = 0; i < b.n; ++i) g[i] -= b.g[i];
    for (int k = 0; k < b.n * (b.n + 1) / 2; ++k) h[k] -= b.h[k];
    return *this;
  }
  SecondOrder& operator*=(double c) {
    v *= c;
    for (int i = 0; i < n; ++i) g[i] *= c;
    for (int k = 0; k < n * (n + 1) / 2; ++k) h[k] *= c;
    return *this;
  }
  SecondOrder operator-() const {
    SecondOrder r = *this;
    r *= -1.0;
    return r;
  }
};

template <int N>
SecondOrder<N> operator+(SecondOrder<N> a, const SecondOrder<N>& b) { return a += b; }
template <int N>
SecondOrder<N> operator-(SecondOrder<N> a, const SecondOrder<N>& b) { return a -= b; }
template <int N>
SecondOrder<N> operator+(SecondOrder<N> a, double c) { a.v += c; return a; }
template <int N>
SecondOrder<N> operator+(double c, SecondOrder<N> a) { a.v += c; return a; }
template <int N>
SecondOrder<N> operator-(SecondOrder<N> a, double c) { a.v -= c; return a; }
template <int N>
SecondOrder<N> operator-(double c, const SecondOrder<N>& a) { return -a + c; }
template <int N>
SecondOrder<N> operator*(SecondOrder<N> a, double c) { return a *= c; }
template <int N>
SecondOrder<N> operator*(double c, SecondOrder<N> a) { return a *= c; }
template <int N>
SecondOrder<N> operator/(SecondOrder<N> a, double c) { return a *= 1.0 / c; }

template <int N>
SecondOrder<N> operator*(const SecondOrder<N>& a, const SecondOrder<N>& b) {
  SecondOrder<N> r(a.v * b.v);
  r.n = a.n > b.n ? a.n : b.n;
  for (int i = 0; i < r.n; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  for (int i = 0, k = 0; i < r.n; ++i)
    for (int j = 0; j <= i; ++j, ++k) r.h[k] = a.v * b.h[k] + b.v * a.h[k] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
  return r;
}
template <int N>
SecondOrder<N> operator/(const SecondOrder<N>& a, const SecondOrder<N>& b) {
  const double inv = 1.0 / b.v;
  return a * b.apply(inv, -inv * inv, 2.0 * inv * inv * inv);
}

template <int N>
SecondOrder<N> sqrt(const SecondOrder<N>& a) {
  const double s = std::sqrt(a.v);
  return a.apply(s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N>
SecondOrder<N> tanh(const SecondOrder<N>& a) {
  const double t = std::tanh(a.v), d = 1.0 - t * t;
  return a.apply(t, d, -2.0 * t * d);
}

template <int N>
bool operator<(const SecondOrder<N>& a, double c) { return a.v < c; }
template <int N>
bool operator>(const SecondOrder<N>& a, double c) { return a.v > c; }

}  // namespace fivebar::problems
