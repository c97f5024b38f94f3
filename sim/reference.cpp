#include <fivebar/sim/reference.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fivebar {

ReferenceTrajectory ReferenceTrajectory::from_trajectory(const Trajectory& traj) {
  ReferenceTrajectory r;
  r.has_poly_ = true;
  r.poly_ = traj.poly;
  r.crossing_ = traj.crossing;
  r.has_crossing_ = traj.crossing.start_assembly != 0 && traj.crossing.end_assembly != 0;
  r.t0_ = 0.0;
  r.t1_ = traj.poly.tf;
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

Result<ReferenceTrajectory, SimError> make_reference(const Robot& robot, const RecordedTrajectory& rec, double rate) {
  using R = Result<ReferenceTrajectory, SimError>;
  const std::vector<Sample>& samples = rec.samples;
  char buf[320];
  auto bad = [&](long index) { return R::failure(SimError::bad_trajectory, "trajectory", buf, index); };
  const Geometry& g = robot.geometry;
  const WorkingMode mode = robot.working_mode;
  if (samples.size() < 2) {
    std::snprintf(buf, sizeof buf, "has %zu sample(s), need at least 2", samples.size());
    return bad(-1);
  }
  if (rec.working_mode && *rec.working_mode != mode) {
    std::snprintf(buf, sizeof buf,
                  "was planned in working mode %s, but %s is in working mode %s: the trajectory was planned for "
                  "another working mode",
                  to_string(*rec.working_mode).c_str(), robot.name.c_str(), to_string(mode).c_str());
    return bad(-1);
  }
  if (rec.has_joint_columns) {  // the file's joints must be this robot's IKM of its poses
    for (size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      const IkmResult r = inverse_kinematics(g, mode, s.x);
      if (r.ok() && (r.pose.q - s.q).cwiseAbs().maxCoeff() > 1e-6) {
        std::snprintf(buf, sizeof buf,
                      "q = (%.6f, %.6f) rad but %s (working mode %s) needs (%.6f, %.6f) rad at (%.6g, %.6g): the "
                      "trajectory was planned for another robot or working mode",
                      s.q.x(), s.q.y(), robot.name.c_str(), to_string(mode).c_str(), r.pose.q.x(), r.pose.q.y(),
                      s.x.x(), s.x.y());
        return bad(static_cast<long>(i));
      }
    }
  }
  // At rest at both ends (1e-6 m/s: rounding in a user's file, far below any motion): the replay
  // starts from rest and holds the end pose after it.
  for (const bool first : {true, false}) {
    const Sample& s = first ? samples.front() : samples.back();
    if (s.xd.norm() <= 1e-6) continue;
    std::snprintf(buf, sizeof buf, "the trajectory does not %s at rest: |(xd, yd)| = %.3g m/s at t = %g s",
                  first ? "start" : "end", s.xd.norm(), s.t);
    return bad(first ? 0 : static_cast<long>(samples.size()) - 1);
  }
  if (!(samples.back().t - samples.front().t <= 3600.0)) {
    std::snprintf(buf, sizeof buf, "the trajectory lasts %g s; at most 3600 s can be replayed",
                  samples.back().t - samples.front().t);
    return bad(static_cast<long>(samples.size()) - 1);
  }
  for (size_t i = 0; i < samples.size(); ++i) {
    const IkmResult r = inverse_kinematics_elbows(g, mode, samples[i].x);
    if (!r.ok()) {
      std::snprintf(buf, sizeof buf, "(%.6g, %.6g) at t = %g s is out of reach of %s (working mode %s) by %.3f mm",
                    samples[i].x.x(), samples[i].x.y(), samples[i].t, robot.name.c_str(), to_string(mode).c_str(),
                    r.violation * 1e3);
      return bad(static_cast<long>(i));
    }
  }
  ReferenceTrajectory ref = ReferenceTrajectory::from_samples(samples);
  if (std::optional<Trajectory> exact = rec.exact()) {
    exact->mode = mode;
    ref = ReferenceTrajectory::from_trajectory(*exact);
  } else if (rec.crossing) {
    ref.set_crossing(*rec.crossing);
  }
  const long n = static_cast<long>(std::ceil((ref.t_end() - ref.t_begin()) * rate));
  int first_sign = 0, last_sign = 0;
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(ref.t_end(), ref.t_begin() + k / rate);
    Vec2 x, v, a;
    ref.evaluate(t, x, v, a);
    const IkmResult r = inverse_kinematics_elbows(g, mode, x);
    if (!r.ok()) {
      std::snprintf(buf, sizeof buf,
                    "between samples, the interpolated path reaches (%.6g, %.6g) at t = %g s, out of reach by %.3f mm",
                    x.x(), x.y(), t, r.violation * 1e3);
      return bad(-1);
    }
    const int s = assembly_sign(r.pose);
    if (k == 0) first_sign = s;
    last_sign = s;
  }
  // A recorded crossing must be the one this robot sees along the path (else the verdict would
  // judge the plant against a crossing that the reference does not make).
  if (const Crossing* c = ref.crossing(); c && (first_sign != c->start_assembly || last_sign != c->end_assembly)) {
    std::snprintf(buf, sizeof buf,
                  "records a crossing from assembly mode %+d to %+d, but on %s (working mode %s) the path goes from "
                  "%+d to %+d: the trajectory was planned for another robot or working mode",
                  c->start_assembly, c->end_assembly, robot.name.c_str(), to_string(mode).c_str(), first_sign, last_sign);
    return bad(-1);
  }
  return R::success(ref);
}

}  // namespace fivebar
