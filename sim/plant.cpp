#include <fivebar/sim/plant.hpp>

#include <fivebar/model/dynamics.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace fivebar {
namespace {

PlantFriction tanh_friction(const Robot& r, double smoothing) { return plant_friction(r, FrictionModel::tanh, smoothing); }

// Bisection of a mode switch inside one step: to this fraction of the step (1e-12 s at 1 ms).
constexpr int kBisections = 30;
// Switches located in one call of advance(); beyond, the step is taken as it is (a stick-slip
// chatter faster than this is below the model's resolution).
constexpr int kMaxSwitchesPerStep = 16;
// A joint is at rest for the choice of modes when |q̇| ≤ kRestSpeed + kRestTime·|q̈|: a located
// switch leaves it within 2⁻³⁰ of a step of its zero (about 1e-12 s at 1 ms), kRestTime is ten
// times that at 1 ms steps; kRestSpeed absorbs rounding.
constexpr double kRestSpeed = 1e-9;   // rad/s
constexpr double kRestTime = 1e-11;   // s

double jump_tolerance(double kinetic) { return Plant::kJumpTolerance + 1e-9 * kinetic; }

void add_jump(PlantWork* w, double de, double kinetic) {
  if (!w) return;
  w->max_jump = std::max(w->max_jump, std::abs(de));
  if (std::abs(de) > jump_tolerance(kinetic)) ++w->jumps;
}

}  // namespace

Plant::Plant(const Robot& truth, double friction_smoothing) : r_(truth), f_(tanh_friction(truth, friction_smoothing)) {}
Plant::Plant(const Robot& truth, const PlantFriction& friction) : r_(truth), f_(friction) {}

PlantEval Plant::evaluate(const PlantState& s, const Vec2& tau) const {
  const IkmResult ik = inverse_kinematics_elbows(r_.geometry, r_.working_mode, s.x);
  if (!ik.ok()) return PlantEval{};
  return evaluate(ik.pose, s, tau);
}

PlantEval Plant::evaluate(const Pose& pose, const PlantState& s, const Vec2& tau) const {
  PlantEval e;
  e.ok = true;
  e.pose = pose;
  const Mat2 a = matrix_a(e.pose);
  const Vec2 b = matrix_b(r_.geometry, e.pose);
  e.k = matrix_k(a, b);  // regular at Type 2
  e.qd = e.k * s.v;
  const Mat2 k_dot = matrix_k_dot(b, matrix_a_dot(r_.geometry, e.pose, s.v, e.qd),
                                  matrix_b_dot(r_.geometry, e.pose, s.v, e.qd), e.k);
  if (!exact()) {
    // forward_dynamics_task's arithmetic, with the friction torque kept for the energy account
    // (one evaluation of the two tanh).
    e.tau_f = fivebar::friction(r_.dynamics, e.qd, f_.smoothing);
    const Vec2 z(r_.dynamics.zz1, r_.dynamics.zz2);
    Mat2 mass = e.k.transpose() * z.asDiagonal() * e.k;
    mass(0, 0) += r_.dynamics.m3;
    mass(1, 1) += r_.dynamics.m3;
    e.acc = mass.inverse() * (e.k.transpose() * (tau - e.tau_f - z.cwiseProduct(k_dot * s.v)));  // SPD, ≥ m3
    return e;  // qdd is left 0: only the exact models' choice of modes reads it
  }
  // The same model with the friction of the modes: slipping joints fv q̇ + sign · kinetic level,
  // stuck joints whatever torque keeps q̈ = 0 (q̈ = K v̇ + K̇ v).
  const Vec2 z(r_.dynamics.zz1, r_.dynamics.zz2);
  Mat2 mass = e.k.transpose() * z.asDiagonal() * e.k;
  mass(0, 0) += r_.dynamics.m3;
  mass(1, 1) += r_.dynamics.m3;
  const Mat2 m_inv = mass.inverse();  // SPD, eigenvalues ≥ m3
  const Vec2 kdv = k_dot * s.v;
  Vec2 u = tau - z.cwiseProduct(kdv);
  for (int i = 0; i < 2; ++i)
    if (s.slip[i] != 0) e.tau_f[i] = f_.joint[i].fv * e.qd[i] + s.slip[i] * f_.joint[i].kinetic(std::abs(e.qd[i]));
  u -= e.tau_f;
  if (s.slip[0] == 0 || s.slip[1] == 0) {
    const Mat2 g = e.k * m_inv * e.k.transpose();  // q̈ = G u + K̇ v
    const Vec2 r = g * u + kdv;
    if (s.slip[0] == 0 && s.slip[1] == 0) {
      const double det = g.determinant();
      // G is singular exactly at Type 2 poses (K is): the holding torques then have a free part;
      // take the least-norm one.
      e.held = std::abs(det) > 1e-12 * g.squaredNorm() ? Vec2(g.inverse() * r)
                                                        : Vec2(g.completeOrthogonalDecomposition().solve(r));
    } else {
      const int i = s.slip[0] == 0 ? 0 : 1;
      e.held[i] = g(i, i) > 0 ? r[i] / g(i, i) : 0.0;
    }
    u -= e.held;
    e.tau_f += e.held;
  }
  e.acc = m_inv * (e.k.transpose() * u);
  e.qdd = e.k * e.acc + kdv;
  for (int i = 0; i < 2; ++i)
    if (s.slip[i] == 0) e.qdd[i] = 0;  // exactly, by the holding torque
  return e;
}

double Plant::kinetic_energy(const PlantState& s, const PlantEval& e) const {
  return fivebar::kinetic_energy(r_.dynamics, s.v, e.qd);
}

bool Plant::step(PlantState& s, const Vec2& tau, double h, const Pose* pose, PlantWork* work) const {
  const PlantEval k1 = pose ? evaluate(*pose, s, tau) : evaluate(s, tau);
  if (!k1.ok) return false;
  PlantState t = s;
  t.x = s.x + 0.5 * h * s.v, t.v = s.v + 0.5 * h * k1.acc;
  const PlantEval k2 = evaluate(t, tau);
  if (!k2.ok) return false;
  const Vec2 v2 = t.v;
  t.x = s.x + 0.5 * h * v2, t.v = s.v + 0.5 * h * k2.acc;
  const PlantEval k3 = evaluate(t, tau);
  if (!k3.ok) return false;
  const Vec2 v3 = t.v;
  t.x = s.x + h * v3, t.v = s.v + h * k3.acc;
  const PlantEval k4 = evaluate(t, tau);
  if (!k4.ok) return false;
  const Vec2 v4 = t.v;
  s.x += h / 6.0 * (s.v + 2.0 * v2 + 2.0 * v3 + v4);
  s.v += h / 6.0 * (k1.acc + 2.0 * k2.acc + 2.0 * k3.acc + k4.acc);
  if (work) {  // the powers τ·q̇ and −τ_f·q̇ as two more states of the same RK4 step
    const Vec2 qd = (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd) / 6.0;
    work->actuator += h * tau.dot(qd);
    work->friction -= h / 6.0 * (k1.tau_f.dot(k1.qd) + 2.0 * k2.tau_f.dot(k2.qd) + 2.0 * k3.tau_f.dot(k3.qd) +
                                 k4.tau_f.dot(k4.qd));
  }
  return true;
}

bool Plant::switched(const PlantState& t, const PlantEval& e) const {
  for (int i = 0; i < 2; ++i) {
    if (t.slip[i] != 0 ? e.qd[i] * t.slip[i] < 0 : std::abs(e.held[i]) > f_.joint[i].breakaway) return true;
  }
  return false;
}

double Plant::hold_stuck(PlantState& s, const PlantEval& e) const {
  const bool s0 = s.slip[0] == 0, s1 = s.slip[1] == 0;
  if (!s0 && !s1) return 0.0;
  // The impulse through the stuck joints that zeroes their q̇: Δv = −M⁻¹ K_Sᵀ (K_S M⁻¹ K_Sᵀ)⁺ K_S v,
  // the mass-orthogonal projection onto {K_S v = 0}, which removes ½ (K_S v)ᵀ (K_S M⁻¹ K_Sᵀ)⁺ (K_S v).
  const Vec2 z(r_.dynamics.zz1, r_.dynamics.zz2);
  Mat2 mass = e.k.transpose() * z.asDiagonal() * e.k;
  mass(0, 0) += r_.dynamics.m3;
  mass(1, 1) += r_.dynamics.m3;
  const Mat2 m_inv = mass.inverse();  // SPD, eigenvalues ≥ m3
  const double before = kinetic_energy(s, e);
  if (s0 && s1) {
    // With both joints fixed the platform is fixed too: the DKM's solutions are isolated, at the
    // Type 2 locus as well (a double root). So both stuck means at rest, and only a platform
    // already at rest can be held so (the caller rejects the choice otherwise).
    s.v.setZero();
  } else {
    const int i = s0 ? 0 : 1;
    const Vec2 row = e.k.row(i).transpose();
    const double gi = row.dot(m_inv * row);
    if (gi > 0) s.v -= m_inv * row * (row.dot(s.v) / gi);
  }
  const Vec2 qd = e.k * s.v;
  return before - fivebar::kinetic_energy(r_.dynamics, s.v, qd);
}

PlantEval Plant::select_modes(PlantState& s, const Vec2& tau, const Pose& pose, PlantWork* work) const {
  return select_modes(s, tau, evaluate(pose, s, tau), work);
}

PlantEval Plant::select_modes(PlantState& s, const Vec2& tau, const PlantEval& e0, PlantWork* work) const {
  if (!e0.ok) return e0;
  const Pose& pose = e0.pose;
  bool rest[2];
  for (int i = 0; i < 2; ++i) rest[i] = std::abs(e0.qd[i]) <= kRestSpeed + kRestTime * std::abs(e0.qdd[i]);
  // The common case first: the modes in force are admissible (a stuck joint at rest and held
  // within its breakaway, both stuck only with the platform at rest; a slipping joint moving its
  // way), so the enumeration below would choose them again.
  {
    bool keep = !(s.slip[0] == 0 && s.slip[1] == 0) || kinetic_energy(s, e0) <= jump_tolerance(0.0);
    for (int i = 0; i < 2 && keep; ++i)
      keep = s.slip[i] == 0 ? rest[i] && std::abs(e0.held[i]) <= f_.joint[i].breakaway
                            : e0.qd[i] * s.slip[i] > 0 && !rest[i];
    if (keep) return e0;
  }
  // Candidates per joint: a joint moving slips its way (whatever its mode said); a joint at rest
  // may stick or slip either way.
  int options[2][3], count[2];
  for (int i = 0; i < 2; ++i) {
    const double qd = e0.qd[i];
    if (rest[i]) {
      options[i][0] = 0, options[i][1] = 1, options[i][2] = -1, count[i] = 3;
    } else {
      options[i][0] = qd > 0 ? 1 : -1, count[i] = 1;
    }
  }
  const double kinetic = kinetic_energy(s, e0);
  PlantState best_state = s;
  PlantEval best;
  double best_violation = INFINITY;
  // Most stuck first: 2, 1, 0 joints held.
  for (int held = 2; held >= 0; --held) {
    for (int a = 0; a < count[0]; ++a) {
      for (int b = 0; b < count[1]; ++b) {
        const int m0 = options[0][a], m1 = options[1][b];
        if ((m0 == 0) + (m1 == 0) != held) continue;
        PlantState t = s;
        t.slip[0] = m0, t.slip[1] = m1;
        double removed = 0.0;
        if (held > 0) {
          removed = hold_stuck(t, e0);
          // Holding these joints would stop motion that is still there: not a stop friction can make.
          if (removed > jump_tolerance(kinetic)) continue;
        }
        const PlantEval e = evaluate(pose, t, tau);
        if (!e.ok) continue;
        // How far the choice is from admissible (N·m for holding, rad/s² × zz for slipping).
        double violation = 0.0;
        for (int i = 0; i < 2; ++i) {
          if (t.slip[i] == 0) {
            violation += std::max(0.0, std::abs(e.held[i]) - f_.joint[i].breakaway);
          } else if (rest[i]) {
            const double zz = i == 0 ? r_.dynamics.zz1 : r_.dynamics.zz2;
            violation += std::max(0.0, -t.slip[i] * e.qdd[i] * zz);
          }
        }
        if (violation == 0.0) {
          if (work) work->friction -= removed;
          add_jump(work, removed, kinetic);
          s = t;
          return e;
        }
        if (violation < best_violation) best_violation = violation, best_state = t, best = e;
      }
    }
  }
  // No choice is exactly admissible (rounding at a boundary): the nearest one.
  if (!(best_violation < INFINITY)) return e0;
  if (work) {
    PlantState probe = s;
    probe.slip[0] = best_state.slip[0], probe.slip[1] = best_state.slip[1];
    const double removed = best_state.slip[0] == 0 || best_state.slip[1] == 0 ? hold_stuck(probe, e0) : 0.0;
    work->friction -= removed;
    add_jump(work, removed, kinetic);
  }
  s = best_state;
  return best;
}

bool Plant::advance(PlantState& s, const Vec2& tau, double h, const Pose* pose, int* switches, PlantWork* work) const {
  if (!exact()) return step(s, tau, h, pose, work);
  // Modes at the start (the torque may just have changed).
  PlantEval e = pose ? evaluate(*pose, s, tau) : evaluate(s, tau);
  if (!e.ok) return false;
  {
    const int m0 = s.slip[0], m1 = s.slip[1];
    e = select_modes(s, tau, e, work);
    if (!e.ok) return false;
    if (switches && (m0 != s.slip[0] || m1 != s.slip[1])) ++*switches;
  }
  double left = h;
  for (int n = 0; left > 0; ++n) {
    PlantState t = s;
    PlantWork w;
    if (!step(t, tau, left, &e.pose, &w)) return false;
    PlantEval et = evaluate(t, tau);
    if (!et.ok) return false;
    if (n >= kMaxSwitchesPerStep || !switched(t, et)) {
      if (work) work->actuator += w.actuator, work->friction += w.friction;
      if (n >= kMaxSwitchesPerStep) {
        // Past the guard the modes are chosen afresh at the end of the step (counted: the step
        // between may have integrated a joint past a switch).
        if (work) ++work->guard_hits;
        select_modes(t, tau, et, work);
      } else if (t.slip[0] == 0 || t.slip[1] == 0) {
        // RK4 keeps a stuck joint's q̇ at zero to its truncation error: remove that drift.
        const double kinetic = kinetic_energy(t, et);
        const double removed = hold_stuck(t, et);
        if (work) work->friction -= removed;
        add_jump(work, removed, kinetic);
      }
      s = t;
      return true;
    }
    // Locate the first switch in (0, left] by bisection on the step length.
    double lo = 0, hi = left;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      PlantState m = s;
      if (!step(m, tau, mid, &e.pose)) return false;
      const PlantEval em = evaluate(m, tau);
      if (!em.ok) return false;
      (switched(m, em) ? hi : lo) = mid;
    }
    t = s;
    if (!step(t, tau, hi, &e.pose, work)) return false;
    et = evaluate(t, tau);
    if (!et.ok) return false;
    // The modes after the switch, chosen together.
    et = select_modes(t, tau, et, work);
    if (!et.ok) return false;
    if (switches) ++*switches;
    s = t;
    e = et;
    left -= hi;
  }
  return true;
}

NativeEngine::NativeEngine(const Robot& truth, double friction_smoothing, int substeps)
    : NativeEngine(truth, tanh_friction(truth, friction_smoothing), substeps) {}
NativeEngine::NativeEngine(const Robot& truth, const PlantFriction& friction, int substeps)
    : plant_(truth, friction), substeps_(substeps < 1 ? 1 : substeps) {}

bool NativeEngine::reset(const Vec2& x) {
  const IkmResult ik = inverse_kinematics(plant_.robot().geometry, plant_.robot().working_mode, x);
  if (!ik.ok()) return false;
  s_ = PlantState{x, Vec2::Zero(), {0, 0}};
  pose_ = ik.pose;
  sign_ = assembly_sign(pose_);
  work_ = PlantWork{};
  kinetic_start_ = kinetic_ = peak_kinetic_ = max_residual_ = 0.0;
  return true;
}

EnergyAudit NativeEngine::energy() const {
  EnergyAudit a;
  a.available = true;
  a.kinetic_start = kinetic_start_;
  a.kinetic_end = kinetic_;
  a.peak_kinetic = peak_kinetic_;
  a.actuator_work = work_.actuator;
  a.friction_work = work_.friction;
  a.max_residual = max_residual_;
  a.jumps = work_.jumps;
  a.max_jump = work_.max_jump;
  a.unresolved_steps = work_.guard_hits;
  return a;
}

AdvanceResult NativeEngine::advance(const Vec2& tau, double dt) {
  AdvanceResult r;
  const Robot& t = plant_.robot();
  const double h = dt / substeps_;
  Pose elbows = pose_;
  int switches = 0;
  // A period that fails leaves the state and the energy account as they were at its start (the
  // last sensing instant), so that the account stays balanced for the report.
  const PlantState start = s_;
  const PlantWork work_start = work_;
  const auto fail = [&] {
    s_ = start, work_ = work_start;
    r.ok = false, r.why = "the end-effector left the workspace";
    return r;
  };
  for (int j = 0; j < substeps_; ++j) {
    if (j > 0) {
      const IkmResult e = inverse_kinematics_elbows(t.geometry, t.working_mode, s_.x);
      if (!e.ok()) return fail();
      elbows = e.pose;
      // The sign after the last substep is read by sample() at the next sensing instant.
      const int s = assembly_sign(e.pose);
      if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = j * h;
      if (s != 0) sign_ = s;
    }
    if (!plant_.advance(s_, tau, h, &elbows, &switches, &work_) || !std::isfinite(s_.x.x()) || !std::isfinite(s_.x.y()))
      return fail();
  }
  const IkmResult ik = inverse_kinematics(t.geometry, t.working_mode, s_.x);
  if (!ik.ok()) return fail();
  switches_ += switches;
  pose_ = ik.pose;
  const int s = assembly_sign(pose_);
  if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = dt;
  if (s != 0) sign_ = s;
  // The energy account at the sensing instant (K is regular at Type 2).
  const Vec2 qd = matrix_k(matrix_a(pose_), matrix_b(t.geometry, pose_)) * s_.v;
  kinetic_ = kinetic_energy(t.dynamics, s_.v, qd);
  peak_kinetic_ = std::max(peak_kinetic_, kinetic_);
  max_residual_ = std::max(max_residual_, std::abs(kinetic_ - kinetic_start_ - work_.actuator - work_.friction));
  return r;
}

}  // namespace fivebar
