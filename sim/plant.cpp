#include <fivebar/sim/plant.hpp>

#include <fivebar/model/dynamics.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

namespace fivebar {
namespace {

PlantFriction tanh_friction(const Robot& r, double smoothing) { return plant_friction(r, FrictionModel::tanh, smoothing); }

// Bisection of a mode switch inside one step: to this fraction of the step (1e-12 s at 1 ms).
constexpr int kBisections = 30;
// Switches located in one call of advance(); beyond, the step is taken as it is (a stick-slip
// chatter faster than this is below the model's resolution).
constexpr int kMaxSwitchesPerStep = 16;

// v := v minus its part that moves the stuck joints (K_S v = 0 exactly after a stop).
void project_stuck(PlantState& s, const Mat2& k) {
  const bool s0 = s.slip[0] == 0, s1 = s.slip[1] == 0;
  if (s0 && s1) {
    // Both locked: only a motion in the null space of K remains (at a Type 2 pose).
    const Eigen::JacobiSVD<Mat2> svd(k, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec2 sv = svd.singularValues();
    const Vec2 n = svd.matrixV().col(1);
    s.v = sv(1) <= 1e-9 * sv(0) ? Vec2(n * n.dot(s.v)) : Vec2::Zero();
    return;
  }
  for (int i = 0; i < 2; ++i) {
    if (s.slip[i] != 0) continue;
    const Vec2 row = k.row(i).transpose();
    const double nn = row.squaredNorm();
    if (nn > 0) s.v -= row * (row.dot(s.v) / nn);
  }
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
    e.acc = forward_dynamics_task(r_.dynamics, e.k, k_dot, s.v, tau, f_.smoothing);
    return e;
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
    if (s.slip[i] != 0) u[i] -= f_.joint[i].fv * e.qd[i] + s.slip[i] * f_.joint[i].kinetic(std::abs(e.qd[i]));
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
  }
  e.acc = m_inv * (e.k.transpose() * u);
  return e;
}

bool Plant::step(PlantState& s, const Vec2& tau, double h, const Pose* pose) const {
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
  return true;
}

bool Plant::release(PlantState& s, const PlantEval& e) const {
  // The joint whose holding torque exceeds its breakaway level most slips first, towards that
  // torque; the other is then judged again with it slipping (the caller re-evaluates).
  int worst = -1;
  double excess = 0;
  for (int i = 0; i < 2; ++i) {
    const double x = s.slip[i] == 0 ? std::abs(e.held[i]) - f_.joint[i].breakaway : 0.0;
    if (x > excess) excess = x, worst = i;
  }
  if (worst < 0) return false;
  s.slip[worst] = e.held[worst] > 0 ? 1 : -1;
  return true;
}

bool Plant::switched(const PlantState& t, const PlantEval& e) const {
  for (int i = 0; i < 2; ++i) {
    if (t.slip[i] != 0 ? e.qd[i] * t.slip[i] < 0 : std::abs(e.held[i]) > f_.joint[i].breakaway) return true;
  }
  return false;
}

bool Plant::advance(PlantState& s, const Vec2& tau, double h, const Pose* pose, int* switches) const {
  if (!exact()) return step(s, tau, h, pose);
  // Modes at the start (the torque may just have changed): release what cannot be held.
  PlantEval e = pose ? evaluate(*pose, s, tau) : evaluate(s, tau);
  if (!e.ok) return false;
  for (int n = 0; n < 2 && release(s, e); ++n) {
    if (switches) ++*switches;
    e = evaluate(e.pose, s, tau);
  }
  double left = h;
  for (int n = 0; left > 0; ++n) {
    PlantState t = s;
    if (!step(t, tau, left, &e.pose)) return false;
    PlantEval et = evaluate(t, tau);
    if (!et.ok) return false;
    if (n >= kMaxSwitchesPerStep || !switched(t, et)) {
      // Past the guard, a joint that reversed stops here rather than slip on with its friction
      // pushing along its motion.
      for (int i = 0; i < 2; ++i)
        if (t.slip[i] != 0 && et.qd[i] * t.slip[i] < 0) t.slip[i] = 0;
      if (t.slip[0] == 0 || t.slip[1] == 0) project_stuck(t, et.k);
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
    if (!step(t, tau, hi, &e.pose)) return false;
    et = evaluate(t, tau);
    if (!et.ok) return false;
    // A slipping joint that reversed stops there (and sticks if it can be held); a stuck joint
    // that can no longer be held slips.
    for (int i = 0; i < 2; ++i)
      if (t.slip[i] != 0 && et.qd[i] * t.slip[i] < 0) t.slip[i] = 0;
    project_stuck(t, et.k);
    et = evaluate(et.pose, t, tau);
    for (int m = 0; m < 2 && release(t, et); ++m) et = evaluate(et.pose, t, tau);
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
  return true;
}

AdvanceResult NativeEngine::advance(const Vec2& tau, double dt) {
  AdvanceResult r;
  const Robot& t = plant_.robot();
  const double h = dt / substeps_;
  Pose elbows = pose_;
  int switches = 0;
  for (int j = 0; j < substeps_; ++j) {
    if (j > 0) {
      const IkmResult e = inverse_kinematics_elbows(t.geometry, t.working_mode, s_.x);
      if (!e.ok()) return r.ok = false, r.why = "the end-effector left the workspace", r;
      elbows = e.pose;
      // The sign after the last substep is read by sample() at the next sensing instant.
      const int s = assembly_sign(e.pose);
      if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = j * h;
      if (s != 0) sign_ = s;
    }
    if (!plant_.advance(s_, tau, h, &elbows, &switches) || !std::isfinite(s_.x.x()) || !std::isfinite(s_.x.y()))
      return r.ok = false, r.why = "the end-effector left the workspace", r;
  }
  switches_ += switches;
  const IkmResult ik = inverse_kinematics(t.geometry, t.working_mode, s_.x);
  if (!ik.ok()) return r.ok = false, r.why = "the end-effector left the workspace", r;
  pose_ = ik.pose;
  const int s = assembly_sign(pose_);
  if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = dt;
  if (s != 0) sign_ = s;
  return r;
}

}  // namespace fivebar
