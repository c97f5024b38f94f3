#include <fivebar/model/dynamics.hpp>

#include <cmath>

namespace fivebar {
namespace {
inline double sgn(double x, double smoothing) {
  if (smoothing > 0) return std::tanh(x / smoothing);
  return static_cast<double>((x > 0) - (x < 0));
}
}  // namespace

Vec2 friction(const DynamicParams& p, const Vec2& qd, double smoothing) {
  return Vec2(p.fv1 * qd.x() + p.fs1 * sgn(qd.x(), smoothing), p.fv2 * qd.y() + p.fs2 * sgn(qd.y(), smoothing));
}

Vec2 wrench_legs(const DynamicParams& p, const Vec2& qd, const Vec2& qdd, double smoothing) {
  return Vec2(p.zz1 * qdd.x(), p.zz2 * qdd.y()) + friction(p, qd, smoothing);
}

bool inverse_dynamics_full(const DynamicParams& p, const Mat2& a, const Vec2& b, const Vec2& qd,
                           const Vec2& qdd, const Vec2& acc, double smoothing, double max_cond, Vec2& tau) {
  if (!(cond(a) <= max_cond)) return false;
  tau = inverse_dynamics_full(p, a, b, qd, qdd, acc, smoothing);
  return true;
}

Vec2 inverse_dynamics_full(const DynamicParams& p, const Mat2& a, const Vec2& b, const Vec2& qd, const Vec2& qdd,
                           const Vec2& acc, double smoothing) {
  const Vec2 lambda = a.transpose().inverse() * wrench_platform(p, acc);  // eq. 2
  return wrench_legs(p, qd, qdd, smoothing) + b.cwiseProduct(lambda);    // eq. 1, B diagonal
}

void mass_and_bias(const DynamicParams& p, const Mat2& j, const Mat2& j_dot, const Vec2& qd, double smoothing,
                   Mat2& m, Vec2& h) {
  m = p.m3 * j.transpose() * j;  // eq. 23
  m(0, 0) += p.zz1;
  m(1, 1) += p.zz2;
  h = p.m3 * j.transpose() * (j_dot * qd) + friction(p, qd, smoothing);  // eq. 24
}

Vec2 forward_dynamics_task(const DynamicParams& p, const Mat2& k, const Mat2& k_dot, const Vec2& v,
                           const Vec2& tau, double smoothing) {
  const Vec2 z(p.zz1, p.zz2);
  const Vec2 qd = k * v;
  Mat2 mass = k.transpose() * z.asDiagonal() * k;
  mass(0, 0) += p.m3;
  mass(1, 1) += p.m3;
  const Vec2 rhs = k.transpose() * (tau - friction(p, qd, smoothing) - z.cwiseProduct(k_dot * v));
  return mass.inverse() * rhs;  // SPD, eigenvalues ≥ m3
}

double kinetic_energy(const DynamicParams& p, const Vec2& v, const Vec2& qd) {
  return 0.5 * p.m3 * v.squaredNorm() + 0.5 * (p.zz1 * qd.x() * qd.x() + p.zz2 * qd.y() * qd.y());
}

}  // namespace fivebar
