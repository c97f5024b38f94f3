// Motion limits in the path checker (README "Limits"): the fast pass (node values, Lipschitz
// bounds of q, q̇, q̈ between nodes, bisection) must find exactly the maxima and decide exactly
// what evaluating every point of the 10 kHz grid decides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Brute force: every grid point through sample_at (the same route as the CSV's rows).
struct GridMax {
  double qd[2] = {0, 0}, qdd[2] = {0, 0}, speed = 0;
  double qmin[2] = {1e300, 1e300}, qmax[2] = {-1e300, -1e300};
  int n = 0;
};
GridMax brute(const Robot& robot, const Trajectory& traj, double rate = kMinGridRate) {
  GridMax m;
  m.n = static_cast<int>(std::ceil(traj.poly.tf * rate));
  const double dt = traj.poly.tf / m.n;
  Sample s;
  for (int i = 0; i <= m.n; ++i) {
    EXPECT_TRUE(sample_at(robot, traj, i * dt, s));
    for (int j = 0; j < 2; ++j) {
      m.qd[j] = std::max(m.qd[j], std::abs(s.qd[j]));
      m.qdd[j] = std::max(m.qdd[j], std::abs(s.qdd[j]));
      m.qmin[j] = std::min(m.qmin[j], s.q[j]);
      m.qmax[j] = std::max(m.qmax[j], s.q[j]);
    }
    m.speed = std::max(m.speed, s.xd.norm());
  }
  return m;
}

// The quantity at t (0: |q̇_j|, 1: |q̈_j|, 2: |ẋ|): where the checker says the peak is, the value
// must be the grid's maximum (to rounding: a flat peak may tie over several points).
double value_at(const Robot& robot, const Trajectory& traj, double t, int what, int j) {
  Sample s;
  EXPECT_TRUE(sample_at(robot, traj, t, s));
  return what == 0 ? std::abs(s.qd[j]) : what == 1 ? std::abs(s.qdd[j]) : s.xd.norm();
}

std::vector<PlanRequest> requests(const Robot& robot) {
  std::vector<PlanRequest> out;
  out.push_back(PlanRequest{});  // the bundled example
  PlanRequest slow;
  slow.duration = 3.0, slow.t_cross = 1.2;
  out.push_back(slow);
  PlanRequest long_plan;  // past the 8192 nodes the checker keeps: its nodes are evaluated twice
  long_plan.duration = 60.0, long_plan.t_cross = 30.0;
  out.push_back(long_plan);
  for (const PlanRequest& rq : generate_problems(robot, 30, 23)) out.push_back(rq);
  return out;
}

Result<PathCheck, PlanFailure> check_with(Robot robot, const Trajectory& traj, const Limits& lm) {
  robot.limits = lm;
  return check_path(robot, traj);
}

}  // namespace

// With every limit set (finite, far above the path), the checker reports the grid's exact maxima.
TEST(Limits, PeaksAreExactlyTheGridMaxima) {
  const Robot robot = test::ifma();
  int checked = 0, wrapped = 0;
  for (const PlanRequest& rq : requests(robot)) {
    const Result<Plan, PlanFailure> p = plan(robot, rq);
    if (!p.ok()) continue;
    const Trajectory& traj = p.value.trajectory;
    const GridMax m = brute(robot, traj);
    Limits lm;
    lm.joint_velocity = {1e3, 1e3};
    lm.joint_acceleration = {1e6, 1e6};
    lm.task_speed = 1e2;
    for (int j = 0; j < 2; ++j) lm.joint_min[j] = m.qmin[j] - 0.5, lm.joint_max[j] = m.qmax[j] + 0.5;
    const Result<PathCheck, PlanFailure> c = check_with(robot, traj, lm);
    ASSERT_TRUE(c.ok()) << c.error.message;
    ASSERT_TRUE(c.value.limits_checked);
    // sample_at and the checker evaluate the same formulas through the same IKM: equal to rounding.
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(c.value.peak_qd[j], m.qd[j], 1e-12 * m.qd[j]) << "joint " << j + 1 << " t_s " << rq.t_cross;
      EXPECT_NEAR(c.value.peak_qdd[j], m.qdd[j], 1e-12 * m.qdd[j]) << "joint " << j + 1;
      // The range margin: the nearer end of [min, max] over the grid (a range of 2π or more,
      // for an angle that passes ±π, is no range).
      if (m.qmax[j] - m.qmin[j] + 1 < 2 * kPi) {
        EXPECT_NEAR(c.value.min_range_margin[j], 0.5, 1e-12) << "joint " << j + 1;
      } else {
        EXPECT_EQ(c.value.min_range_margin[j], INFINITY);
        ++wrapped;
      }
    }
    EXPECT_NEAR(c.value.peak_speed, m.speed, 1e-12 * m.speed);
    // Without limits the pass does not run (and costs nothing).
    EXPECT_FALSE(p.value.check.limits_checked);
    ++checked;
  }
  EXPECT_GE(checked, 25);
  EXPECT_LE(wrapped, 2);
}

// Each limit just below and just above the grid's maximum: refused with its kind, time and joint,
// or accepted, exactly as the brute force decides.
TEST(Limits, DecisionsMatchEveryGridPoint) {
  const Robot robot = test::ifma();
  int refused = 0, checked = 0;
  for (const PlanRequest& rq : requests(robot)) {
    const Result<Plan, PlanFailure> p = plan(robot, rq);
    if (!p.ok()) continue;
    const Trajectory& traj = p.value.trajectory;
    const GridMax m = brute(robot, traj);
    ++checked;
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      for (int j = 0; j < 2; ++j) {
        Limits lm;
        lm.joint_velocity[j] = f * m.qd[j];
        Result<PathCheck, PlanFailure> c = check_with(robot, traj, lm);
        EXPECT_EQ(c.ok(), f > 1) << c.error.message;
        if (!c.ok()) {
          ++refused;
          EXPECT_EQ(c.value.violation, PathViolation::joint_velocity);
          EXPECT_EQ(c.value.limit_joint, j);
          EXPECT_NEAR(value_at(robot, traj, c.value.limit_time, 0, j), m.qd[j], 1e-12 * m.qd[j]);
          EXPECT_NE(c.error.message.find("joint " + std::to_string(j + 1) + " velocity"), std::string::npos) << c.error.message;
        }
        lm = Limits{};
        lm.joint_acceleration[j] = f * m.qdd[j];
        c = check_with(robot, traj, lm);
        EXPECT_EQ(c.ok(), f > 1) << c.error.message;
        if (!c.ok()) {
          EXPECT_EQ(c.value.violation, PathViolation::joint_acceleration);
          EXPECT_EQ(c.value.limit_joint, j);
          EXPECT_NEAR(value_at(robot, traj, c.value.limit_time, 1, j), m.qdd[j], 1e-12 * m.qdd[j]);
        }
        // Ranges, also written shifted by 2π (the angle is compared modulo 2π).
        for (double shift : {0.0, 2 * kPi, -2 * kPi}) {
          lm = Limits{};
          const double lo = m.qmin[j] + shift, hi = m.qmax[j] + shift, w = hi - lo;
          if (std::abs(lo) > 7 || std::abs(hi) > 7) continue;
          lm.joint_min[j] = f > 1 ? lo - 1e-9 * w : lo + 1e-9 * w;
          lm.joint_max[j] = hi + 1e-9 * w;
          c = check_with(robot, traj, lm);
          EXPECT_EQ(c.ok(), f > 1) << "shift " << shift << ": " << c.error.message;
          if (!c.ok()) {
            EXPECT_EQ(c.value.violation, PathViolation::joint_range);
          }
        }
      }
      Limits lm;
      lm.task_speed = f * m.speed;
      const Result<PathCheck, PlanFailure> c = check_with(robot, traj, lm);
      EXPECT_EQ(c.ok(), f > 1) << c.error.message;
      if (!c.ok()) {
        EXPECT_EQ(c.value.violation, PathViolation::task_speed);
        EXPECT_NEAR(value_at(robot, traj, c.value.limit_time, 2, 0), m.speed, 1e-12 * m.speed);
      }
    }
  }
  EXPECT_GE(checked, 25);
  EXPECT_GE(refused, 50);
}

// The refusal's suggested duration is the same path slowed down: q̇ ∝ 1/t_f, q̈ ∝ 1/t_f².
TEST(Limits, SuggestedDurationMeetsTheLimit) {
  const Robot robot = test::ifma();
  const Plan p = plan(robot, PlanRequest{}).value;
  const GridMax m = brute(robot, p.trajectory);
  for (int kind = 0; kind < 2; ++kind) {
    Robot r = robot;
    if (kind == 0) r.limits.joint_velocity = {0.8 * m.qd[0], 0.8 * m.qd[1]};
    else r.limits.joint_acceleration = {0.6 * m.qdd[0], 0.6 * m.qdd[1]};
    const Result<Plan, PlanFailure> refused = plan(r, PlanRequest{});
    ASSERT_EQ(refused.error.kind, PlanFailure::validation_failed);
    const double k = kind == 0 ? 1 / 0.8 : std::sqrt(1 / 0.6);
    PlanRequest slower;
    slower.duration *= k * (1 + 1e-5);
    slower.t_cross *= k * (1 + 1e-5);
    const Result<Plan, PlanFailure> ok = plan(r, slower);
    EXPECT_TRUE(ok.ok()) << ok.error.message;
    char want[64];
    std::snprintf(want, sizeof want, "t_f = %.6g s", slower.duration);
    EXPECT_NE(refused.error.message.find(want), std::string::npos) << refused.error.message << " / " << want;
  }
}
