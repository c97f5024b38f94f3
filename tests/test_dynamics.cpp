#include <gtest/gtest.h>

#include <cmath>

#include <fivebar/model/dynamics.hpp>
#include <fivebar/model/singularity.hpp>
#include "model_fixtures.hpp"

using namespace fivebar;
using fivebar::test::ifma_dynamics;
using fivebar::test::ifma_geometry;

namespace {

struct TaskDerivs {
  Mat2 k, kdot;
};
TaskDerivs task_derivs(const Geometry& g, const Pose& p, const Vec2& v) {
  const Mat2 a = matrix_a(p);
  const Vec2 b = matrix_b(g, p);
  TaskDerivs t;
  t.k = matrix_k(a, b);
  const Vec2 qd = t.k * v;
  t.kdot = matrix_k_dot(b, matrix_a_dot(g, p, v, qd), matrix_b_dot(g, p, v, qd), t.k);
  return t;
}

// State (c, v) of the task-space model; RK4 step with constant torque.
struct State {
  Vec2 c, v;
};
State deriv(const Geometry& g, const DynamicParams& dp, const State& s, const Vec2& tau, double smooth) {
  const IkmResult ik = inverse_kinematics(g, WorkingMode{}, s.c);
  EXPECT_TRUE(ik.ok());
  const TaskDerivs t = task_derivs(g, ik.pose, s.v);
  return State{s.v, forward_dynamics_task(dp, t.k, t.kdot, s.v, tau, smooth)};
}
State rk4(const Geometry& g, const DynamicParams& dp, const State& s, double h) {
  auto add = [](const State& a, const State& d, double f) { return State{a.c + f * d.c, a.v + f * d.v}; };
  const Vec2 tau = Vec2::Zero();
  const State k1 = deriv(g, dp, s, tau, 0), k2 = deriv(g, dp, add(s, k1, h / 2), tau, 0);
  const State k3 = deriv(g, dp, add(s, k2, h / 2), tau, 0), k4 = deriv(g, dp, add(s, k3, h), tau, 0);
  return State{s.c + h / 6 * (k1.c + 2 * k2.c + 2 * k3.c + k4.c), s.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
}
double energy(const Geometry& g, const DynamicParams& dp, const State& s) {
  const Pose p = inverse_kinematics(g, WorkingMode{}, s.c).pose;
  return kinetic_energy(dp, s.v, matrix_k(matrix_a(p), matrix_b(g, p)) * s.v);
}

}  // namespace

TEST(Dynamics, InverseThenForwardReturnsAcceleration) {
  const Geometry g = ifma_geometry();
  const DynamicParams dp = ifma_dynamics();
  for (const Vec2& c : {Vec2(0.0, 0.1), Vec2(0.05, 0.12), Vec2(-0.06, 0.25), Vec2(0.1, 0.05)}) {
    const Pose p = inverse_kinematics(g, WorkingMode{}, c).pose;
    const Vec2 v(0.2, -0.3), acc(1.5, 2.5);
    const JointMotion jm = joint_motion(g, p, v, acc);
    Vec2 tau;
    ASSERT_TRUE(inverse_dynamics_full(dp, matrix_a(p), matrix_b(g, p), jm.qd, jm.qdd, acc, 0.05, 1e6, tau));
    const TaskDerivs t = task_derivs(g, p, v);
    const Vec2 back = forward_dynamics_task(dp, t.k, t.kdot, v, tau, 0.05);
    EXPECT_LT((back - acc).norm() / acc.norm(), 1e-10) << c.transpose();
    // τ = M qdd + H (eq. 22-24) agrees with τ = w_b + B λ (eq. 1-2).
    Mat2 j, jdot, mm;
    Vec2 hh;
    const Mat2 a = matrix_a(p);
    const Vec2 b = matrix_b(g, p);
    ASSERT_TRUE(matrix_j(a, b, 1e6, j));
    ASSERT_TRUE(matrix_j_dot(a, matrix_a_dot(g, p, v, jm.qd), matrix_b_dot(g, p, v, jm.qd), j, 1e6, jdot));
    mass_and_bias(dp, j, jdot, jm.qd, 0.05, mm, hh);
    EXPECT_LT((mm * jm.qdd + hh - tau).norm() / tau.norm(), 1e-10);
  }
}

TEST(Dynamics, MassAndBiasMatchFiniteDifferenceOfJ) {
  // H's m3 Jᵀ J̇ qd term against J̇ from central differences of J along the motion.
  const Geometry g = ifma_geometry();
  const DynamicParams dp = ifma_dynamics();
  const Vec2 c0(0.02, 0.1), v(0.25, 0.1);
  const double h = 1e-6;
  auto j_at = [&](const Vec2& c) {
    const Pose p = inverse_kinematics(g, WorkingMode{}, c).pose;
    Mat2 j;
    EXPECT_TRUE(matrix_j(matrix_a(p), matrix_b(g, p), 1e6, j));
    return j;
  };
  const Mat2 j = j_at(c0), jdot_fd = (j_at(c0 + h * v) - j_at(c0 - h * v)) / (2 * h);
  const Vec2 qd = j.inverse() * v;
  Mat2 m;
  Vec2 hb;
  mass_and_bias(dp, j, jdot_fd, qd, 0.0, m, hb);
  const Pose p = inverse_kinematics(g, WorkingMode{}, c0).pose;
  Mat2 jdot;
  ASSERT_TRUE(matrix_j_dot(matrix_a(p), matrix_a_dot(g, p, v, qd), matrix_b_dot(g, p, v, qd), j, 1e6, jdot));
  Mat2 m2;
  Vec2 hb2;
  mass_and_bias(dp, j, jdot, qd, 0.0, m2, hb2);
  EXPECT_LT((m2 - m).norm() / m.norm(), 1e-14);
  EXPECT_LT((hb2 - hb).norm() / hb.norm(), 1e-6);
  EXPECT_NEAR(m(0, 0), dp.m3 * j.col(0).squaredNorm() + dp.zz1, 1e-12);
  EXPECT_NEAR(m(1, 1), dp.m3 * j.col(1).squaredNorm() + dp.zz2, 1e-12);  // zz2, not zz4 (eq. 23)
}

TEST(Dynamics, FullModelRefusesAtLocusReducedAndForwardStayFinite) {
  const Geometry g = ifma_geometry();
  const DynamicParams dp = ifma_dynamics();
  const NearestLocusPoint s = nearest_locus_point(g, WorkingMode{}, Vec2(0.0553, 0.2));
  ASSERT_TRUE(s.found);
  const Pose& p = s.pose;
  const Mat2 a = matrix_a(p);
  const Vec2 b = matrix_b(g, p);
  const Vec2 v = 0.4 * null_direction(a);  // crossing the locus along t_s
  // With w_p = 0 (ẍ = 0) at the crossing, the reduced model is exact: the regular forward model
  // driven by τ = w_b returns zero acceleration.
  const JointMotion jm = joint_motion(g, p, v, Vec2::Zero());
  Vec2 tau = Vec2::Constant(99.0);
  EXPECT_FALSE(inverse_dynamics_full(dp, a, b, jm.qd, jm.qdd, Vec2::Zero(), 0.05, 1e8, tau));
  EXPECT_EQ(tau, Vec2::Constant(99.0));
  tau = inverse_dynamics_reduced(dp, jm.qd, jm.qdd, 0.05);
  const TaskDerivs t = task_derivs(g, p, v);
  const Vec2 acc = forward_dynamics_task(dp, t.k, t.kdot, v, tau, 0.05);
  EXPECT_TRUE(acc.allFinite());
  EXPECT_LT(acc.norm(), 1e-10);
  // Any torque gives a finite acceleration at and across the locus, with no component along t_s
  // from the torque at the locus itself (Kᵀ loses rank there).
  const Vec2 ts = null_direction(a);
  const Vec2 acc1 = forward_dynamics_task(dp, t.k, t.kdot, Vec2::Zero(), Vec2(5.0, -3.0), 0.0);
  EXPECT_TRUE(acc1.allFinite());
  EXPECT_LT(std::abs(acc1.dot(ts)), 1e-9 * acc1.norm());
  for (double d : {-1e-3, -1e-6, 1e-6, 1e-3}) {
    const Pose q = inverse_kinematics(g, WorkingMode{}, p.c + d * ts).pose;
    const TaskDerivs tq = task_derivs(g, q, v);
    EXPECT_TRUE(forward_dynamics_task(dp, tq.k, tq.kdot, v, Vec2(5.0, -3.0), 0.05).allFinite());
  }
}

TEST(Dynamics, FreeMotionConservesEnergyAcrossLocus) {
  const Geometry g = ifma_geometry();
  DynamicParams dp = ifma_dynamics();
  dp.fs1 = dp.fs2 = dp.fv1 = dp.fv2 = 0.0;
  // Start 1 cm on the near side of the locus, moving across it.
  const NearestLocusPoint s = nearest_locus_point(g, WorkingMode{}, Vec2(0.0553, 0.2));
  const Vec2 ts = null_direction(matrix_a(s.pose));
  State st{s.pose.c - 0.01 * ts, 0.05 * ts};
  const int sign0 = assembly_sign(inverse_kinematics(g, WorkingMode{}, st.c).pose);
  const double e0 = energy(g, dp, st);
  int changes = 0, sign = sign0;
  const double h = 1e-4;
  for (int i = 0; i < 10000; ++i) {
    st = rk4(g, dp, st, h);
    const int sg = assembly_sign(inverse_kinematics(g, WorkingMode{}, st.c).pose);
    if (sg != sign) ++changes;
    sign = sg;
  }
  EXPECT_EQ(changes, 1);
  EXPECT_NE(sign, sign0);
  EXPECT_LT(std::abs(energy(g, dp, st) - e0) / e0, 1e-6);
}
