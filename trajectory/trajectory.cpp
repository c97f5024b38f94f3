#include <fivebar/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>

#include <fivebar/model/dynamics.hpp>

namespace fivebar {

bool sample_at(const Robot& robot, const Trajectory& traj, double t, Sample& s) {
  s.t = t;
  traj.poly.evaluate(t, s.x, s.xd, s.xdd);
  const IkmResult r = inverse_kinematics(robot.geometry, traj.mode, s.x);
  if (!r.ok()) return false;
  s.q = r.pose.q;
  const Mat2 a = matrix_a(r.pose);
  const Vec2 b = matrix_b(robot.geometry, r.pose);
  const JointMotion jm = joint_motion(robot.geometry, r.pose, a, b, s.xd, s.xdd);  // through K, never J
  s.qd = jm.qd;
  s.qdd = jm.qdd;
  s.cond_a = cond(a);
  const ControlParams& cp = robot.control;
  // Same switch as the controller: full model (eq. 15) up to the threshold, reduced (eq. 16) above.
  if (s.cond_a <= cp.cond_threshold) {
    s.tau = inverse_dynamics_full(robot.dynamics, a, b, s.qd, s.qdd, s.xdd, cp.coulomb_smoothing);
    s.model = 1;
  } else {
    s.tau = inverse_dynamics_reduced(robot.dynamics, s.qd, s.qdd, cp.coulomb_smoothing);
    s.model = 2;
  }
  s.tau_friction = friction(robot.dynamics, s.qd, cp.coulomb_smoothing);  // the part of tau both models add
  return true;
}

bool sample(const Robot& robot, const Trajectory& traj, double rate, std::vector<Sample>& out) {
  const double tf = traj.poly.tf;
  const long n = static_cast<long>(std::floor(tf * rate + 1e-9));
  out.clear();
  out.reserve(static_cast<size_t>(n) + 2);
  Sample s;
  bool ok = true;
  for (long k = 0; k <= n; ++k) {
    ok &= sample_at(robot, traj, std::min(tf, k / rate), s);
    s.k = k;
    out.push_back(s);
  }
  if (n / rate < tf - 1e-12) {
    ok &= sample_at(robot, traj, tf, s);
    s.k = n + 1;
    out.push_back(s);
  }
  return ok;
}

}  // namespace fivebar
