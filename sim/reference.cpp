#include <fivebar/sim/reference.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fivebar {

ReferenceTrajectory ReferenceTrajectory::from_polynomial(const CrossingPolynomial& poly) {
  ReferenceTrajectory r;
  r.has_poly_ = true;
  r.poly_ = poly;
  r.t0_ = 0.0;
  r.t1_ = poly.tf;
  return r;
}

ReferenceTrajectory ReferenceTrajectory::from_samples(std::vector<Sample> samples) {
  ReferenceTrajectory r;
  r.samples_ = std::move(samples);
  r.t0_ = r.samples_.front().t;
  r.t1_ = r.samples_.back().t;
  return r;
}

void ReferenceTrajectory::evaluate(double t, Vec2& x, Vec2& v, Vec2& a) const {
  if (t < t0_ || t > t1_) {  // before the start or after the end: at rest there
    const double te = t < t0_ ? t0_ : t1_;
    if (has_poly_) poly_.evaluate(te, x, v, a);
    else x = (t < t0_ ? samples_.front() : samples_.back()).x;
    v.setZero();
    a.setZero();
    return;
  }
  if (has_poly_) {
    poly_.evaluate(t, x, v, a);
    return;
  }
  if (t == t1_) {
    const Sample& s = samples_.back();
    x = s.x, v = s.xd, a = s.xdd;
    return;
  }
  // Quintic Hermite on [t_i, t_i+1] matching x, ẋ, ẍ at both ends.
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double tt, const Sample& s) { return tt < s.t; });
  const Sample& s0 = *(it - 1);
  const Sample& s1 = *it;
  const double h = s1.t - s0.t, u = (t - s0.t) / h;
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  // Basis functions and their first two derivatives in u.
  const double h0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h1 = u - 6 * u3 + 8 * u4 - 3 * u5,
               h2 = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), h3 = 10 * u3 - 15 * u4 + 6 * u5,
               h4 = -4 * u3 + 7 * u4 - 3 * u5, h5 = 0.5 * (u3 - 2 * u4 + u5);
  const double d0 = -30 * u2 + 60 * u3 - 30 * u4, d1 = 1 - 18 * u2 + 32 * u3 - 15 * u4,
               d2 = 0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4), d3 = -d0,
               d4 = -12 * u2 + 28 * u3 - 15 * u4, d5 = 0.5 * (3 * u2 - 8 * u3 + 5 * u4);
  const double e0 = -60 * u + 180 * u2 - 120 * u3, e1 = -36 * u + 96 * u2 - 60 * u3,
               e2 = 0.5 * (2 - 18 * u + 36 * u2 - 20 * u3), e3 = -e0,
               e4 = -24 * u + 84 * u2 - 60 * u3, e5 = 0.5 * (6 * u - 24 * u2 + 20 * u3);
  const Vec2 p0 = s0.x, v0 = s0.xd * h, a0 = s0.xdd * h * h, p1 = s1.x, v1 = s1.xd * h, a1 = s1.xdd * h * h;
  x = h0 * p0 + h1 * v0 + h2 * a0 + h3 * p1 + h4 * v1 + h5 * a1;
  v = (d0 * p0 + d1 * v0 + d2 * a0 + d3 * p1 + d4 * v1 + d5 * a1) / h;
  a = (e0 * p0 + e1 * v0 + e2 * a0 + e3 * p1 + e4 * v1 + e5 * a1) / (h * h);
}

ReferenceCheck check_reference(const Robot& robot, const std::vector<Sample>& samples,
                               const ReferenceTrajectory& ref, double rate) {
  ReferenceCheck c;
  char buf[256];
  // At rest at both ends (1e-6 m/s: rounding in a user's file, far below any motion): the replay
  // starts from rest and holds the end pose after it.
  for (const bool first : {true, false}) {
    if (samples.empty()) break;
    const Sample& s = first ? samples.front() : samples.back();
    if (s.xd.norm() <= 1e-6) continue;
    c.ok = false;
    c.sample_index = first ? 0 : static_cast<long>(samples.size()) - 1;
    c.time = s.t;
    std::snprintf(buf, sizeof buf, "the trajectory does not %s at rest: |(xd, yd)| = %.3g m/s at t = %g s",
                  first ? "start" : "end", s.xd.norm(), s.t);
    c.message = buf;
    return c;
  }
  if (!samples.empty() && !(samples.back().t - samples.front().t <= 3600.0)) {
    c.ok = false;
    c.sample_index = static_cast<long>(samples.size()) - 1;
    c.time = samples.back().t;
    std::snprintf(buf, sizeof buf, "the trajectory lasts %g s; at most 3600 s can be replayed",
                  samples.back().t - samples.front().t);
    c.message = buf;
    return c;
  }
  for (size_t i = 0; i < samples.size(); ++i) {
    const IkmResult r = inverse_kinematics_elbows(robot.geometry, robot.working_mode, samples[i].x);
    if (!r.ok()) {
      c.ok = false;
      c.sample_index = static_cast<long>(i);
      c.time = samples[i].t;
      std::snprintf(buf, sizeof buf, "(%.6g, %.6g) at t = %g s is out of reach of %s (working mode %s) by %.3f mm",
                    samples[i].x.x(), samples[i].x.y(), samples[i].t, robot.name.c_str(),
                    to_string(robot.working_mode).c_str(), r.violation * 1e3);
      c.message = buf;
      return c;
    }
  }
  const long n = static_cast<long>(std::ceil((ref.t_end() - ref.t_begin()) * rate));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(ref.t_end(), ref.t_begin() + k / rate);
    Vec2 x, v, a;
    ref.evaluate(t, x, v, a);
    const IkmResult r = inverse_kinematics_elbows(robot.geometry, robot.working_mode, x);
    if (!r.ok()) {
      c.ok = false;
      c.time = t;
      std::snprintf(buf, sizeof buf, "between samples, the interpolated path reaches (%.6g, %.6g) at t = %g s, out of reach by %.3f mm",
                    x.x(), x.y(), t, r.violation * 1e3);
      c.message = buf;
      return c;
    }
  }
  return c;
}

}  // namespace fivebar
