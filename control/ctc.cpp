#include <fivebar/control/ctc.hpp>

#include <algorithm>
#include <cmath>

#include <fivebar/model/dynamics.hpp>

namespace fivebar {

CtcOptions ctc_options(const Robot& robot, ControllerKind kind) {
  CtcOptions o;
  o.kind = kind;
  o.kp = robot.control.kp;
  o.kd = robot.control.kd;
  o.cond_threshold = robot.control.cond_threshold;
  o.torque_limit = robot.control.torque_limit;
  o.coulomb_smoothing = robot.control.coulomb_smoothing;
  o.friction_compensation = robot.control.friction_compensation;
  o.ki = robot.control.ki;
  o.integral_limit = robot.control.integral_limit;
  return o;
}

CtcLaw::CtcLaw(const Robot& model, const CtcOptions& options)
    : g_(model.geometry), p_(model.dynamics), rigid_(p_), viscous_(p_), coulomb_(p_), opt_(options) {
  rigid_.fs1 = rigid_.fs2 = rigid_.fv1 = rigid_.fv2 = 0;
  viscous_.fs1 = viscous_.fs2 = 0;
  coulomb_.fv1 = coulomb_.fv2 = 0;
}

CtcCommand CtcLaw::step(const CtcReference& ref, const CtcMeasurement& m) const { return compute(ref, m, Vec2::Zero()); }

CtcCommand CtcLaw::step(const CtcReference& ref, const CtcMeasurement& m, CtcState& st, double dt) const {
  if (!(opt_.ki > 0)) return compute(ref, m, Vec2::Zero());
  const Vec2 e = ref.q - m.q;
  Vec2 next = st.integral + dt * e;
  CtcCommand c = compute(ref, m, opt_.ki * next);
  // Anti-windup: a saturated joint keeps its integral unless the error drives it back.
  for (int i = 0; i < 2; ++i) {
    if (c.saturated && std::abs(c.tau_commanded[i]) > opt_.torque_limit && e[i] * c.tau_commanded[i] > 0) next[i] = st.integral[i];
    next[i] = std::clamp(next[i], -opt_.integral_limit, opt_.integral_limit);
  }
  st.integral = next;
  return c;
}

CtcCommand CtcLaw::compute(const CtcReference& ref, const CtcMeasurement& m, const Vec2& integral) const {
  CtcCommand c;
  // Pose estimate: the DKM solution nearest the desired pose (Sec. III-A). Outside the DKM's
  // domain the distal links cannot close; the nearest closed pose is the aligned (singular) one.
  Pose p;
  if (m.assembly == 0) {
    c.dkm_ok = direct_kinematics_nearest(g_, m.q, ref.x, p);
  } else {  // the tracked assembly mode: c[0] has sign +1, c[1] sign -1 (model/kinematics.hpp)
    const DkmResult r = direct_kinematics(g_, m.q);
    c.dkm_ok = r.ok();
    if (c.dkm_ok) p.c = r.c[m.assembly > 0 ? 0 : 1], p.q = m.q, p.b = r.b, p.d = r.d;
  }
  if (!c.dkm_ok) {
    const DkmResult r = direct_kinematics(g_, m.q);
    p.q = m.q;
    p.b = r.b;
    p.d = r.d;
    const double bd = (r.d - r.b).norm();
    p.c = bd > 0 ? Vec2(r.b + (g_.l2 / (g_.l2 + g_.l3)) * (r.d - r.b)) : r.b;
  }
  c.x_estimate = p.c;
  const Mat2 a = matrix_a(p);
  const Vec2 b = matrix_b(g_, p);
  c.cond_a = c.dkm_ok ? cond(a) : std::numeric_limits<double>::infinity();

  const Vec2 qdd = ref.qdd + opt_.kd * (ref.qd - m.qd) + opt_.kp * (ref.q - m.q) + integral;  // eq. 11 (+ ki ∫e)
  // The friction term τ_f of eq. 15-16 at the chosen velocity; the rest of the model without it.
  Vec2 tau_f = Vec2::Zero();
  switch (opt_.friction_compensation) {
    case FrictionCompensation::measured: tau_f = friction(p_, m.qd, opt_.coulomb_smoothing); break;
    case FrictionCompensation::desired: tau_f = friction(p_, ref.qd, opt_.coulomb_smoothing); break;
    case FrictionCompensation::none: break;
    case FrictionCompensation::desired_error: {
      const Vec2 slide = ref.qd + (opt_.kp / opt_.kd) * (ref.q - m.q);
      tau_f = friction(viscous_, ref.qd, opt_.coulomb_smoothing) + friction(coulomb_, slide, opt_.coulomb_smoothing);
      break;
    }
  }
  const bool full = opt_.kind == ControllerKind::single_model || c.cond_a <= opt_.cond_threshold;
  if (full) {
    // eq. 15 with ẍ = J q̈ + J̇ q̇ (eq. 21), J = A⁻¹B. For the single-model law A may be
    // (numerically) singular here: that is the degeneracy the paper describes, reported as is.
    const double inf = std::numeric_limits<double>::infinity();
    Mat2 j = Mat2::Zero(), j_dot = Mat2::Zero();
    matrix_j(a, b, inf, j);
    const Vec2 v = j * m.qd;
    matrix_j_dot(a, matrix_a_dot(g_, p, v, m.qd), matrix_b_dot(g_, p, v, m.qd), j, inf, j_dot);
    const Vec2 acc = j * qdd + j_dot * m.qd;
    inverse_dynamics_full(rigid_, a, b, m.qd, qdd, acc, opt_.coulomb_smoothing, inf, c.tau_commanded);
    c.tau_commanded += tau_f;
    c.model = 1;
  } else {
    c.tau_commanded = inverse_dynamics_reduced(rigid_, m.qd, qdd, opt_.coulomb_smoothing) + tau_f;  // eq. 16
    c.model = 2;
  }
  c.finite = std::isfinite(c.tau_commanded.x()) && std::isfinite(c.tau_commanded.y());
  const double lim = opt_.torque_limit;
  for (int i = 0; i < 2; ++i) {
    const double t = c.tau_commanded[i];
    if (std::isnan(t)) {
      c.tau[i] = 0.0;  // no usable command; the simulator stops on !finite
    } else {
      c.tau[i] = std::clamp(t, -lim, lim);
      c.saturated |= std::abs(t) > lim;
    }
  }
  return c;
}

}  // namespace fivebar
