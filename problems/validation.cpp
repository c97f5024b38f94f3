#include "problems/validation.hpp"

#include "planner/format.hpp"

#include <cmath>
#include <cstdio>

namespace fivebar::problems {
GridCheck check_on_grid(const Robot& robot, const Plan& ref, const CrossingPolynomial& poly, double torque_limit,
                        double rate) {
  GridCheck out;
  const Geometry& g = robot.geometry;
  const int n = static_cast<int>(std::ceil(poly.tf * rate));
  const double dt = poly.tf / n;
  PlanCheck& ck = out.check;
  ck.min_margin = 1e300;
  int sign = ref.start_assembly;
  const double inv_l12 = 1.0 / (g.l1 * g.l2 * g.l1 * g.l2), inv_l43 = 1.0 / (g.l4 * g.l3 * g.l4 * g.l3);
  const double min_sin2_allowed = 1.0 / (robot.control.max_cond_b * robot.control.max_cond_b);
  auto fail = [&](double t, const std::string& why) {
    if (out.message.empty()) out.message = fmt("at t = %.4f s the path ", t) + why;
  };
  Sample s;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    if (!sample_at(robot, ref.mode, poly, t, s)) {  // IKM failed
      fail(t, "leaves the workspace at " + point(s.x));
      break;
    }
    const IkmResult r = inverse_kinematics_elbows(g, ref.mode, s.x);
    ck.min_margin = std::min(ck.min_margin, r.margin);
    const Vec2 bd = matrix_b(g, r.pose);
    const double sin2 = std::min(bd.x() * bd.x() * inv_l12, bd.y() * bd.y() * inv_l43);
    out.min_sin2 = std::min(out.min_sin2, sin2);
    if (sin2 < min_sin2_allowed)
      fail(t, "reaches " + point(s.x) + fmt(", too close to a Type 1 singularity: cond(B) = %.4g", 1.0 / std::sqrt(sin2)) +
                  fmt(" > max_cond_b %g", robot.control.max_cond_b));
    if (s.model == 2) ck.time_reduced += (i == 0 || i == n) ? dt / 2 : dt;
    const int sg = assembly_sign(r.pose);
    if (sg != 0 && sg != sign) {
      ++ck.crossings;
      ck.crossing_time = t - dt / 2;
      sign = sg;
      if (ck.crossings > 1 || std::abs(ck.crossing_time - poly.ts) > dt)
        fail(ck.crossing_time, "crosses the Type 2 locus at " + point(s.x) + " (crossing " + std::to_string(ck.crossings) +
                                   "); " + fmt("the only crossing must be at t_s = %.6g s", poly.ts));
    }
    const Vec2 at = s.tau.cwiseAbs();
    if (at.maxCoeff() > out.peak_tau.maxCoeff()) out.peak_time = t;
    out.peak_tau = out.peak_tau.cwiseMax(at);
    out.integral_tau2 += (i == 0 || i == n ? 0.5 : 1.0) * dt * s.tau.squaredNorm();
  }
  ck.max_cond_b = out.min_sin2 > 0 ? 1.0 / std::sqrt(out.min_sin2) : 1e300;
  if (out.message.empty() && ck.crossings != 1)
    out.message = fmt("does not cross the Type 2 locus at t_s = %.6g s (it only touches it)", poly.ts);
  out.torque_excess = out.peak_tau.maxCoeff() - torque_limit;
  if (out.message.empty() && out.torque_excess > 0)
    out.message = fmt("at t = %.4f s the feedforward torque ", out.peak_time) + fmt("%.4g N·m", out.peak_tau.maxCoeff()) +
                  fmt(" exceeds the torque limit %.4g N·m", torque_limit);
  out.ok = out.message.empty();
  return out;
}

}  // namespace fivebar::problems
