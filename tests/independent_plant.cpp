// The independent plant of independent_plant.hpp: full coordinates, two holonomic constraints,
// Moreau–Jean time stepping with friction impulses bounded by the levels times the step.
#include "tests/independent_plant.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fivebar/sim/plant.hpp>

namespace fivebar::independent {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kModeTolerance = 1e-9;  // relative violation of a mode's conditions accepted

inline int sign_of(double x) { return (x > 0) - (x < 0); }

// x = S⁺ e for a symmetric positive semi-definite 2×2 S: the inverse when S is regular to
// `rel` (det > rel · trace²), else the least-norm solution on its dominant eigenvector.
Vec2 solve_sym2(double s00, double s01, double s11, const Vec2& e, double rel) {
  const double det = s00 * s11 - s01 * s01, tr = s00 + s11;
  if (det > rel * tr * tr) return Vec2(s11 * e.x() - s01 * e.y(), s00 * e.y() - s01 * e.x()) / det;
  if (!(tr > 0)) return Vec2::Zero();
  const double half = 0.5 * (s00 - s11), l = 0.5 * tr + std::sqrt(half * half + s01 * s01);
  // eigenvector of l: (s01, l - s00) or (l - s11, s01), whichever is the better conditioned
  Vec2 n = std::abs(l - s00) > std::abs(l - s11) ? Vec2(s01, l - s00) : Vec2(l - s11, s01);
  const double nn = n.norm();
  if (!(nn > 0)) n = Vec2(1, 0);
  else n /= nn;
  return n * (n.dot(e) / l);
}

// One mode combination's solution of the step (independent_plant.hpp).
struct ModeSolution {
  Vec4 u = Vec4::Zero();
  double mu[2] = {0, 0};  // N·m·s, friction impulse of each joint
  double violation = 0;   // of the mode's conditions, relative to the impulse bound
};

// One mode combination, modes 0 stuck, ±1 slipping that way: a slipping joint's friction impulse
// is −mode·slip, a stuck joint's is what keeps q̇⁺ = 0 and must lie within ±stick. A joint with no
// friction at all (stick 0) always "slips", with none.
ModeSolution solve_mode(const Eigen::Matrix<double, 2, 4>& g, const Vec4& base, const double w[4], const double slip[2],
                        const double stick[2], const int mode[2]) {
  ModeSolution s;
  Vec4 rhs = base;
  bool free[4] = {mode[0] != 0, mode[1] != 0, true, true};
  for (int i = 0; i < 2; ++i)
    if (mode[i] != 0) rhs[i] -= mode[i] * slip[i];
  double s00 = 0, s01 = 0, s11 = 0;
  Vec2 e = Vec2::Zero();  // G_F v⁺_F = 0 with v⁺_F = v_free,F + W_F⁻¹ G_Fᵀ Λ
  for (int j = 0; j < 4; ++j) {
    if (!free[j]) continue;
    const double iw = 1.0 / w[j], g0 = g(0, j), g1 = g(1, j);
    s00 += g0 * g0 * iw, s01 += g0 * g1 * iw, s11 += g1 * g1 * iw;
    e.x() -= g0 * rhs[j] * iw, e.y() -= g1 * rhs[j] * iw;
  }
  const Vec2 lambda = solve_sym2(s00, s01, s11, e, 1e-12);
  const Vec4 gl = g.transpose() * lambda;
  for (int j = 0; j < 4; ++j) s.u[j] = free[j] ? (rhs[j] + gl[j]) / w[j] : 0.0;
  for (int i = 0; i < 2; ++i) {
    const double scale = stick[i] > 0 ? stick[i] : 1.0;
    if (mode[i] == 0) {
      s.mu[i] = -rhs[i] - gl[i];  // W v⁺ = rhs + Gᵀ Λ + μ e_i with v⁺_i = 0
      s.violation = std::max(s.violation, (std::abs(s.mu[i]) - stick[i]) / scale);
    } else {
      s.mu[i] = -mode[i] * slip[i];
      if (stick[i] > 0) s.violation = std::max(s.violation, -mode[i] * s.u[i] * w[i] / scale);
    }
  }
  return s;
}

}  // namespace

IndependentPlant::IndependentPlant(const Robot& truth, const PlantFriction& friction, double step)
    : r_(truth), a_x_(-0.5 * truth.geometry.a), e_x_(0.5 * truth.geometry.a), h_max_(step > 0 ? step : kDefaultStep) {
  const DynamicParams& d = truth.dynamics;
  m_[0] = d.zz1, m_[1] = d.zz2, m_[2] = d.m3, m_[3] = d.m3;
  for (int i = 0; i < 2; ++i) {
    const JointFriction& j = friction.joint[i];
    fv_[i] = j.fv, fs_[i] = j.fs;
    // tanh is no plant model here: the set-valued sign, stiction at fs (independent_plant.hpp).
    const bool exact = friction.model != FrictionModel::tanh;
    brk_[i] = exact ? std::max(j.breakaway, j.fs) : j.fs;
    vs_[i] = exact ? j.vs : 0.0;
  }
}

void IndependentPlant::gradients() {
  const Geometry& g = r_.geometry;
  const Vec2 cb = f_.c - f_.b, cd = f_.c - f_.d;
  const double b1 = cross(f_.b - Vec2(a_x_, 0), cb), b2 = cross(f_.d - Vec2(e_x_, 0), cd);
  f_.g << -b1, 0, cb.x(), cb.y(), 0, -b2, cd.x(), cd.y();
  f_.phi = Vec2(cb.squaredNorm() - g.l2 * g.l2, cd.squaredNorm() - g.l3 * g.l3);
}

void IndependentPlant::frame() {
  const Geometry& g = r_.geometry;
  f_.b = Vec2(a_x_ + g.l1 * std::cos(p_[0]), g.l1 * std::sin(p_[0]));
  f_.d = Vec2(e_x_ + g.l4 * std::cos(p_[1]), g.l4 * std::sin(p_[1]));
  f_.c = p_.tail<2>();
  gradients();
}

void IndependentPlant::project() {
  // Least change in the metric W = M + h Fv (h: the largest step): Δp = W_F⁻¹ G_Fᵀ Λ, G Δp = −φ/2
  // (g is half the gradient), over the free coordinates, or all of them when those cannot close.
  double w[4];
  for (int j = 0; j < 4; ++j) w[j] = m_[j] + (j < 2 ? h_max_ * fv_[j] : 0.0);
  for (int it = 0; it < 2; ++it) {
    if (std::abs(f_.phi.x()) + std::abs(f_.phi.y()) < 1e-18) return;
    for (int pass = 0; pass < 2; ++pass) {
      bool free[4] = {pass == 1 || !stuck_[0], pass == 1 || !stuck_[1], true, true};
      double s00 = 0, s01 = 0, s11 = 0;
      for (int j = 0; j < 4; ++j) {
        if (!free[j]) continue;
        const double iw = 1.0 / w[j], g0 = f_.g(0, j), g1 = f_.g(1, j);
        s00 += g0 * g0 * iw, s01 += g0 * g1 * iw, s11 += g1 * g1 * iw;
      }
      const double det = s00 * s11 - s01 * s01, tr = s00 + s11;
      if (pass == 0 && !(det > 1e-8 * tr * tr)) continue;  // both stuck at the locus: use all
      const Vec2 lambda = solve_sym2(s00, s01, s11, -0.5 * f_.phi, 1e-14);
      Vec4 dp = f_.g.transpose() * lambda;
      for (int j = 0; j < 4; ++j) dp[j] = free[j] ? dp[j] / w[j] : 0.0;
      p_ += dp;
      // The elbows to first order in the tiny Δq (|Δq| ~ h²|v|², the next frame() is exact).
      f_.b += perp(f_.b - Vec2(a_x_, 0)) * dp[0];
      f_.d += perp(f_.d - Vec2(e_x_, 0)) * dp[1];
      f_.c = p_.tail<2>();
      gradients();
      break;
    }
  }
}

bool IndependentPlant::finish_state() {
  frame();
  project();
  const Geometry& g = r_.geometry;
  max_closure_ = std::max({max_closure_, std::abs((f_.c - f_.b).norm() - g.l2), std::abs((f_.c - f_.d).norm() - g.l3)});
  // The working mode is the truth's as long as no leg passed a Type 1 pose (stretched or folded):
  // leg 1 = +1 is B left of A→C, leg 2 = −1 is D right of E→C.
  const Vec2 a(a_x_, 0), e(e_x_, 0);
  const int leg1 = sign_of(cross(f_.c - a, f_.b - a)), leg2 = sign_of(cross(f_.c - e, f_.d - e));
  if (leg1 != r_.working_mode.leg1 || leg2 != r_.working_mode.leg2) return false;
  return std::isfinite(p_.sum()) && std::isfinite(u_.sum());
}

bool IndependentPlant::reset(const Vec2& x) {
  const IkmResult ik = inverse_kinematics(r_.geometry, r_.working_mode, x);
  if (!ik.ok()) return false;
  p_ << ik.pose.q, x;
  u_.setZero();
  for (int i = 0; i < 2; ++i) stuck_[i] = brk_[i] > 0, mode_[i] = 0, stuck_steps_[i] = 0;
  audit_ = WorkLedger{};
  max_closure_ = 0, steps_ = 0, fallbacks_ = 0;
  if (!finish_state()) return false;
  sign_ = sign_of(cross(f_.c - f_.b, f_.c - f_.d));
  return true;
}

bool IndependentPlant::set_state(const Vec2& x, const Vec2& v, bool stuck1, bool stuck2) {
  if (!reset(x)) return false;
  // b_i q̇_i = (C − B_i)·v (the closure differentiated: g_i · u = 0)
  const double b1 = -f_.g(0, 0), b2 = -f_.g(1, 1);
  const double scale = r_.geometry.l1 * r_.geometry.l2;
  if (std::abs(b1) < 1e-9 * scale || std::abs(b2) < 1e-9 * scale) return false;
  u_ << (f_.c - f_.b).dot(v) / b1, (f_.c - f_.d).dot(v) / b2, v;
  const bool st[2] = {stuck1, stuck2};
  for (int i = 0; i < 2; ++i) {
    stuck_[i] = st[i] && brk_[i] > 0;
    if (stuck_[i]) u_[i] = 0;  // a stuck joint does not move (the caller asked for q̇_i = 0)
    mode_[i] = stuck_[i] ? 0 : sign_of(u_[i]);
  }
  audit_.kinetic0 = audit_.kinetic = audit_.peak_kinetic = kinetic_energy();
  return true;
}

double IndependentPlant::kinetic_energy() const {
  double k = 0;
  for (int j = 0; j < 4; ++j) k += 0.5 * m_[j] * u_[j] * u_[j];
  return k;
}

EngineSample IndependentPlant::sample() const {
  EngineSample s;
  // q as the IKM states it, in [-π, π] (p_ keeps the unwrapped angles)
  s.pose.q = Vec2(std::remainder(p_[0], kTwoPi), std::remainder(p_[1], kTwoPi));
  s.pose.b = f_.b, s.pose.d = f_.d, s.pose.c = f_.c;
  s.v = u_.tail<2>();
  return s;
}

void IndependentPlant::step_problem(const Vec2& tau, double h, double w[4], Vec4& base, double slip[2],
                                    double stick[2]) const {
  for (int j = 0; j < 4; ++j) {
    w[j] = m_[j] + (j < 2 ? h * fv_[j] : 0.0);  // viscous friction implicit
    base[j] = m_[j] * u_[j] + (j < 2 ? h * tau[j] : 0.0);
  }
  // Each joint's two impulse bounds: h × the kinetic level at its start speed (fs, or the
  // Stribeck curve; at rest that is the breakaway for Stribeck, fs for Coulomb) while it slips, and
  // h × the breakaway while it is at rest at the step's end.
  for (int i = 0; i < 2; ++i) {
    double level = fs_[i];
    if (vs_[i] > 0) {
      const double r = u_[i] / vs_[i];
      level = fs_[i] + (brk_[i] - fs_[i]) * std::exp(-r * r);
    }
    slip[i] = h * level, stick[i] = h * brk_[i];
  }
}

int IndependentPlant::consistent_modes(const Vec2& tau, double h, int modes[9][2]) const {
  double w[4], slip[2], stick[2];
  Vec4 base;
  step_problem(tau, h, w, base, slip, stick);
  int n = 0;
  for (int m0 = -1; m0 <= 1; ++m0) {
    if (stick[0] <= 0 && m0 != 1) continue;
    for (int m1 = -1; m1 <= 1; ++m1) {
      if (stick[1] <= 0 && m1 != 1) continue;
      const int m[2] = {m0, m1};
      if (solve_mode(f_.g, base, w, slip, stick, m).violation <= kModeTolerance) modes[n][0] = m0, modes[n][1] = m1, ++n;
    }
  }
  return n;
}

bool IndependentPlant::step(const Vec2& tau, double h) {
  double w[4], slip[2], stick[2];
  Vec4 base;
  step_problem(tau, h, w, base, slip, stick);
  // The mode combinations consistent with the law (independent_plant.hpp); with stiction there may
  // be more than one, and stiction decides: a joint at rest stays at rest, then a slipping one that
  // can be held stops. Fast path: the last step's modes still consistent, every slipping joint too
  // fast to be stopped within the step (that takes an impulse ≥ w_i |q̇_i⁺|).
  // Order: the joints stuck at the start that stay stuck, then the joints stuck, then (a tie, at
  // the dead centre: "this one stuck, that one slipping" either way round) the joint stuck longest.
  auto priority = [&](const int m[2]) {
    long key = 0;
    for (int i = 0; i < 2; ++i)
      if (stick[i] > 0 && m[i] == 0) key += (stuck_[i] ? 2 : 1) * (1L << 40) + std::min(stuck_steps_[i], 1L << 38);
    return key;
  };
  int mode[2] = {stick[0] > 0 ? mode_[0] : 1, stick[1] > 0 ? mode_[1] : 1};
  ModeSolution s = solve_mode(f_.g, base, w, slip, stick, mode);
  bool fast = s.violation <= kModeTolerance;
  for (int i = 0; i < 2 && fast; ++i)
    if (mode[i] != 0 && stick[i] > 0 && std::abs(s.u[i]) * w[i] <= 4 * (stick[i] + slip[i])) fast = false;
  if (!fast) {
    ModeSolution best = s;
    int best_mode[2] = {mode[0], mode[1]};
    long best_key = s.violation <= kModeTolerance ? priority(mode) : -1;
    for (int m0 = -1; m0 <= 1; ++m0) {
      if (stick[0] <= 0 && m0 != 1) continue;
      for (int m1 = -1; m1 <= 1; ++m1) {
        if (stick[1] <= 0 && m1 != 1) continue;
        const int m[2] = {m0, m1};
        if (m0 == mode[0] && m1 == mode[1]) continue;
        const ModeSolution t = solve_mode(f_.g, base, w, slip, stick, m);
        const bool ok = t.violation <= kModeTolerance;
        const long key = ok ? priority(m) : -1;
        if (key > best_key || (key < 0 && best_key < 0 && t.violation < best.violation))
          best = t, best_mode[0] = m0, best_mode[1] = m1, best_key = key;
      }
    }
    if (best_key < 0) ++fallbacks_;
    s = best, mode[0] = best_mode[0], mode[1] = best_mode[1];
  }
  // Energy ledger (impulses times v⁺)
  const double before = audit_.kinetic, work_before = audit_.actuator_work + audit_.friction_work();
  for (int i = 0; i < 2; ++i) {
    audit_.actuator_work += h * tau[i] * s.u[i];
    audit_.viscous_work -= h * fv_[i] * s.u[i] * s.u[i];
    const double wc = s.mu[i] * s.u[i];
    audit_.coulomb_work += wc;
    audit_.max_coulomb_power = std::max(audit_.max_coulomb_power, wc / h);
  }
  u_ = s.u;
  p_ += h * u_;
  for (int i = 0; i < 2; ++i) {
    mode_[i] = stick[i] > 0 ? mode[i] : 0;
    stuck_[i] = stick[i] > 0 && mode[i] == 0;
    stuck_steps_[i] = stuck_[i] ? stuck_steps_[i] + 1 : 0;
  }
  ++steps_;
  if (!finish_state()) return false;
  audit_.kinetic = kinetic_energy();
  const double step_residual = std::abs(audit_.kinetic - before - (audit_.actuator_work + audit_.friction_work() - work_before));
  audit_.max_step_residual = std::max(audit_.max_step_residual, step_residual);
  audit_.jumps += step_residual > kJumpLevel;
  return true;
}

EnergyAudit IndependentPlant::energy() const {
  EnergyAudit e;
  e.available = true;
  e.kinetic_start = audit_.kinetic0;
  e.kinetic_end = audit_.kinetic;
  e.peak_kinetic = audit_.peak_kinetic;
  e.actuator_work = audit_.actuator_work;
  e.friction_work = audit_.friction_work();
  e.max_residual = audit_.max_residual;
  e.jumps = audit_.jumps;
  e.max_jump = audit_.max_step_residual;
  return e;
}

AdvanceResult IndependentPlant::advance(const Vec2& tau, double dt) {
  AdvanceResult r;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / h_max_ - 1e-9)));
  const double h = dt / n;
  for (int j = 0; j < n; ++j) {
    if (!step(tau, h)) return r.ok = false, r.why = "the end-effector left the workspace (a leg passed a Type 1 pose)", r;
    const int s = sign_of(cross(f_.c - f_.b, f_.c - f_.d));
    if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = (j + 1) * h;
    if (s != 0) sign_ = s;
  }
  audit_.peak_kinetic = std::max(audit_.peak_kinetic, audit_.kinetic);
  audit_.max_residual = std::max(audit_.max_residual, std::abs(audit_.residual()));
  return r;
}

EngineRun replay_on(const Robot& model, const Robot& truth, PlantEngine& engine, const ReferenceTrajectory& ref,
                    const SimOptions& o) {
  EngineRun run;
  const auto t0 = std::chrono::steady_clock::now();
  Result<SimReport, SimError> r = simulate(model, truth, engine, ref, o);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) {
    std::fprintf(stderr, "replay refused: %s: %s\n", r.error.field.c_str(), r.error.message.c_str());
    std::abort();
  }
  run.report = std::move(r.value);
  const Pose p = engine.sample().pose;
  const Geometry& g = truth.geometry;
  run.final_angle = std::abs(std::asin(std::clamp(det_a(p) / (g.l2 * g.l3), -1.0, 1.0)));
  run.on_set = !run.report.within_tolerance && run.final_angle < kOnSetAngle;
  return run;
}

Agreement compare_engines(const Robot& model, const Robot& truth, const Trajectory& trajectory, const SimOptions& o,
                          double step) {
  Agreement a;
  Sample s;
  if (sample_at(model, trajectory, trajectory.poly.ts, s)) a.slow_qd = std::min(std::abs(s.qd.x()), std::abs(s.qd.y()));
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(trajectory);
  const PlantFriction f = plant_friction(truth, o.plant_friction, o.plant_friction_smoothing);
  NativeEngine native(truth, f, auto_substeps(o));
  a.native = replay_on(model, truth, native, ref, o);
  a.independent = replay_independent(model, truth, ref, o, step);
  return a;
}

EngineRun replay_independent(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref, const SimOptions& o,
                             double step) {
  IndependentPlant e(truth, plant_friction(truth, o.plant_friction, o.plant_friction_smoothing), step);
  EngineRun run = replay_on(model, truth, e, ref, o);
  run.energy_residual = e.audit().residual();
  run.max_coulomb_power = e.audit().max_coulomb_power;
  run.actuator_work = e.audit().actuator_work;
  run.fallbacks = e.fallbacks();
  return run;
}

}  // namespace fivebar::independent
