// Chains of crossings (planner/chain.hpp, docs/chains.md): joins, the w_p conditions of each
// crossing, det A sign changes, refusals, and the docs' cycle replayed in closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/chain.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/sim/simulate.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

namespace {

using test::ifma;

// The docs' cycle (docs/chains.md): out of the large aspect (#0, +1) into the inner oval (#1, -1)
// through its upper locus arc at (0.0553109645, 0.2), and back out through its lower arc at x = 0
// (y by bisection on det A along x = 0, to 1e-12 m), down to (0, -0.1).
ChainRequest cycle() {
  ChainRequest c;
  c.start = Vec2(0.1, 0.3);
  c.singular = {Vec2(0.0553109645, 0.2), Vec2(0.0, -0.028738366462)};
  c.via = {Vec2(0.0, 0.1)};
  c.end = Vec2(0.0, -0.1);
  c.duration = 2.0;
  return c;
}

// Three crossings with given times: the cycle, then back into the oval through its lower arc near
// x = 0.06, to (0.03, 0.05).
ChainRequest three(const Robot& r) {
  ChainRequest c = cycle();
  const NearestLocusPoint p3 = nearest_locus_point(r.geometry, r.working_mode, Vec2(0.06, -0.02));
  c.singular.push_back(p3.pose.c);
  c.via.push_back(Vec2(0.0, -0.1));
  c.end = Vec2(0.03, 0.05);
  c.duration = 3.2;
  c.via_time = {1.0, 2.2};
  c.t_cross = {0.4, 1.55, 2.75};
  return c;
}

int det_sign(const Robot& r, const Vec2& x) {
  const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, x);
  EXPECT_TRUE(ik.ok()) << x.transpose();
  return det_a(ik.pose) > 0 ? 1 : -1;
}

}  // namespace

TEST(Chain, CycleIsPlannedWithItsAssemblySequence) {
  const Robot r = ifma();
  const Result<ChainPlan, PlanFailure> res = plan_chain(r, cycle());
  ASSERT_TRUE(res.ok()) << res.error.field << ": " << res.error.message;
  const ChainPlan& ch = res.value;
  ASSERT_EQ(ch.segments.size(), 2u);
  EXPECT_EQ(ch.assembly, (std::vector<int>{+1, -1, +1}));
  EXPECT_EQ(ch.t0, (std::vector<double>{0.0, 1.0}));  // equal segments by default
  EXPECT_EQ(ch.crossing_times(), (std::vector<double>{0.5, 1.5}));  // each segment's middle
  EXPECT_EQ(ch.duration(), 2.0);
  for (size_t k = 0; k < 2; ++k) {
    const Plan& p = ch.segments[k];
    EXPECT_EQ(p.check.crossings, 1) << k;
    // The checker's sign change lies on its 10 kHz grid: within one grid step of t_s.
    EXPECT_NEAR(p.check.crossing_time, 0.5, 1e-4) << k;
    EXPECT_EQ(p.trajectory.crossing.start_assembly, ch.assembly[k]);
    EXPECT_EQ(p.trajectory.crossing.end_assembly, ch.assembly[k + 1]);
  }
}

TEST(Chain, OneCrossingIsThePlannersPlan) {
  const Robot r = ifma();
  ChainRequest c;
  c.start = Vec2(0.1, 0.3);
  c.singular = {Vec2(0.0553109645, 0.2)};
  c.end = Vec2(0.0, 0.1);
  const Result<ChainPlan, PlanFailure> ch = plan_chain(r, c);
  const Result<Plan, PlanFailure> p = plan(r, PlanRequest{});  // the bundled example, the same request
  ASSERT_TRUE(ch.ok() && p.ok());
  EXPECT_EQ(ch.value.segments[0].trajectory.poly.cx, p.value.trajectory.poly.cx);
  EXPECT_EQ(ch.value.segments[0].trajectory.poly.cy, p.value.trajectory.poly.cy);
}

TEST(Chain, JoinsAreContinuousInPositionVelocityAndAcceleration) {
  // Both sides of a via are at rest with zero acceleration (rest_acceleration): the conditions
  // are solved to ≤ 1e-12 of their terms (tests/test_planner.cpp kTermTol, measured 3.5e-14), and
  // the terms here are below 1 in m, m/s and m/s² over segments of 1 s; so 1e-12 absolute
  // (measured: 1.8e-15 on the cycle, 4.9e-14 on the three crossings).
  const Robot r = ifma();
  for (const ChainRequest& c : {cycle(), three(r)}) {
    const Result<ChainPlan, PlanFailure> res = plan_chain(r, c);
    ASSERT_TRUE(res.ok()) << res.error.message;
    const ChainPlan& ch = res.value;
    double worst = 0;
    for (size_t k = 0; k + 1 < ch.segments.size(); ++k) {
      const CrossingPolynomial& a = ch.segments[k].trajectory.poly;
      const CrossingPolynomial& b = ch.segments[k + 1].trajectory.poly;
      EXPECT_EQ(ch.t0[k + 1], c.via_time.empty() ? c.duration * static_cast<double>(k + 1) / static_cast<double>(ch.segments.size())
                                                 : c.via_time[k]);
      EXPECT_NEAR(ch.t0[k] + a.tf, ch.t0[k + 1], 1e-15);
      for (int order = 0; order <= 2; ++order) {
        const Vec2 left = a.derivative(a.tf, order), right = b.derivative(0.0, order);
        EXPECT_LE((left - right).cwiseAbs().maxCoeff(), 1e-12) << "via " << k + 1 << " order " << order;
        worst = std::max(worst, (left - right).cwiseAbs().maxCoeff());
        if (order == 0) EXPECT_LE((right - c.via[k]).cwiseAbs().maxCoeff(), 1e-12);
        else EXPECT_LE(right.cwiseAbs().maxCoeff(), 1e-12);  // a stop: ẋ = ẍ = 0
      }
    }
    std::printf("largest jump at a via over x, xd, xdd: %.3g\n", worst);
  }
}

TEST(Chain, EachCrossingHasTheWpConditionsOfEq14AtItsOwnTime) {
  // As tests/test_planner.cpp: x(t) = Σ c_k ((t - ts)/T)^k, so x(ts) = P and ẍ = x⃛ = x⁗ = 0 at
  // ts (w_p = m3 ẍ and its first two derivatives, eq. 14) are single coefficients, exact.
  const Robot r = ifma();
  const ChainRequest c = three(r);
  const Result<ChainPlan, PlanFailure> res = plan_chain(r, c);
  ASSERT_TRUE(res.ok()) << res.error.message;
  const ChainPlan& ch = res.value;
  const std::vector<double> tc = ch.crossing_times();
  for (size_t k = 0; k < ch.segments.size(); ++k) {
    const CrossingPolynomial& p = ch.segments[k].trajectory.poly;
    EXPECT_NEAR(tc[k], c.t_cross[k], 1e-15) << k;  // at its own time
    EXPECT_EQ(p.cx[0], c.singular[k].x());
    EXPECT_EQ(p.cy[0], c.singular[k].y());
    for (int i = 2; i <= 4; ++i) {
      EXPECT_EQ(p.cx[static_cast<size_t>(i)], 0.0) << k << " " << i;
      EXPECT_EQ(p.cy[static_cast<size_t>(i)], 0.0) << k << " " << i;
    }
    // And through the chain's own clock: the segment that holds t_k, its ẍ there.
    EXPECT_EQ(ch.segment_at(tc[k]), static_cast<int>(k));
    const double local = tc[k] - ch.t0[k];
    EXPECT_LE(p.derivative(local, 2).norm() * r.dynamics.m3, 1e-12);  // w_p (N)
    EXPECT_GT(p.derivative(local, 1).norm(), 0.05) << k;  // it crosses at speed (m/s)
  }
}

TEST(Chain, SampledDetASignChangesExactlyAtThePlannedCrossings) {
  const Robot r = ifma();
  for (const ChainRequest& c : {cycle(), three(r)}) {
    const Result<ChainPlan, PlanFailure> res = plan_chain(r, c);
    ASSERT_TRUE(res.ok()) << res.error.message;
    const double rate = 10000;
    std::vector<Sample> s;
    ASSERT_TRUE(sample_chain(r, res.value, rate, s));
    const std::vector<double> tc = res.value.crossing_times();
    std::vector<std::pair<double, double>> changes;  // the two sample times around each sign change
    int last = det_sign(r, s[0].x);
    EXPECT_EQ(last, res.value.assembly.front());
    for (size_t i = 1; i < s.size(); ++i) {
      const int sg = det_sign(r, s[i].x);
      if (sg != last) changes.emplace_back(s[i - 1].t, s[i].t);
      last = sg;
    }
    EXPECT_EQ(last, res.value.assembly.back());
    ASSERT_EQ(changes.size(), tc.size());
    // t_k within the step where the sign changes (a t_k on the grid is the singular sample itself,
    // of either sign at rounding level: 1e-12 s of slack for the times).
    for (size_t k = 0; k < tc.size(); ++k) {
      EXPECT_LE(changes[k].first, tc[k] + 1e-12) << k;
      EXPECT_GE(changes[k].second, tc[k] - 1e-12) << k;
    }
  }
}

TEST(Chain, SamplesAreOneSequenceAcrossTheJoins) {
  const Robot r = ifma();
  const Result<ChainPlan, PlanFailure> res = plan_chain(r, three(r));
  ASSERT_TRUE(res.ok());
  std::vector<Sample> s;
  ASSERT_TRUE(sample_chain(r, res.value, 250.0, s));
  ASSERT_EQ(s.size(), 801u);  // 3.2 s at 250 Hz, both ends included
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].k, static_cast<long>(i));
    EXPECT_EQ(s[i].t, static_cast<double>(i) / 250.0);
  }
  // Joins at 1.0 s and 2.2 s are grid rows, once each, at the via at rest.
  for (const auto& [row, via] : {std::pair<size_t, Vec2>{250, Vec2(0.0, 0.1)}, {550, Vec2(0.0, -0.1)}}) {
    EXPECT_LE((s[row].x - via).norm(), 1e-12) << row;
    EXPECT_LE(s[row].xd.norm(), 1e-12) << row;
    EXPECT_LE(s[row].xdd.norm(), 1e-12) << row;
  }
  // A rate off the joins: a last row at t_f and nothing duplicated.
  ASSERT_TRUE(sample_chain(r, res.value, 256.0, s));
  ASSERT_EQ(s.size(), 821u);  // k = 0..819 at k/256 (3.2 s is 819.2 periods), then t_f
  EXPECT_EQ(s.back().t, 3.2);
  EXPECT_EQ(s.back().k, 820);
  EXPECT_LE(s.back().xd.norm(), 1e-12);
  for (size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i - 1].t, s[i].t);
}

TEST(Chain, RefusalsNameTheInputTheValueAndTheSegment) {
  const Robot r = ifma();
  auto refused = [&](const ChainRequest& c, PlanFailure kind, const char* field, long index, std::vector<std::string> words,
                     const Robot& robot) {
    const Result<ChainPlan, PlanFailure> res = plan_chain(robot, c);
    ASSERT_FALSE(res.ok()) << field;
    EXPECT_EQ(res.error.kind, kind) << res.error.message;
    EXPECT_EQ(res.error.field, field) << res.error.message;
    EXPECT_EQ(res.error.index, index) << res.error.message;
    for (const std::string& w : words) EXPECT_NE(res.error.message.find(w), std::string::npos) << w << " in: " << res.error.message;
  };
  ChainRequest c = cycle();
  c.via.clear();
  refused(c, PlanFailure::bad_input, "ChainRequest::via", -1, {"2 crossing point(s) need exactly 1 via(s)", "got 0"}, r);
  c = cycle();
  c.singular.clear(), c.via.clear();
  refused(c, PlanFailure::bad_input, "ChainRequest::singular", -1, {"at least one crossing point"}, r);
  c = cycle();
  c.via = {Vec2(0.5, 0.5)};
  refused(c, PlanFailure::unreachable, "ChainRequest::via", 0, {"via 1", "(0.5, 0.5)", "out of reach by 411.225 mm"}, r);
  // Just inside leg 1's outer circle (1e-5 m): reachable, but B nearly singular (Type 1).
  const Vec2 near_t1 = Vec2(-r.geometry.a / 2, 0) + (r.geometry.l1 + r.geometry.l2 - 1e-5) * Vec2(0.5, std::sqrt(0.75));
  const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, near_t1);
  ASSERT_TRUE(ik.ok());
  ASSERT_GT(cond_b(r.geometry, ik.pose), r.control.max_cond_b);
  c = cycle();
  c.via = {near_t1};
  refused(c, PlanFailure::unreachable, "ChainRequest::via", 0, {"via 1", "too close to a Type 1 singularity", "> max_cond_b 10"}, r);
  // Consecutive waypoints on the same side: the via is in the large aspect, like the start.
  c = cycle();
  c.via = {Vec2(-0.1, 0.3)};
  refused(c, PlanFailure::same_assembly_mode, "ChainRequest::via", 0,
          {"segment 1 of 2", "start and via 1 are in the same assembly mode (+1)", "(start +1, via 1 +1, end +1)"}, r);
  // Times.
  c = three(r);
  c.via_time = {1.2, 1.0};
  refused(c, PlanFailure::bad_input, "ChainRequest::via_time", 1, {"via 2 at 1 s", "increase strictly"}, r);
  c = three(r);
  c.t_cross = {0.4, 2.3, 2.75};
  refused(c, PlanFailure::bad_input, "ChainRequest::t_cross", 1, {"2nd crossing time 2.3 s", "between 1 s (via 1) and 2.2 s (via 2)"}, r);
  c = three(r);
  c.t_cross = {0.4, 1.5};
  refused(c, PlanFailure::bad_input, "ChainRequest::t_cross", -1, {"2 time(s) for 3 crossing point(s)"}, r);
  // A segment's own refusal: off the locus in segment 2.
  c = cycle();
  c.singular[1] = Vec2(0.05, -0.03);
  refused(c, PlanFailure::off_locus, "ChainRequest::singular", 1, {"segment 2 of 2", "(0.05, -0.03) is 7.9931 mm from the Type 2 locus"}, r);
  // Motion limits: the path checker of each segment (its peak |q1d| is 2.03 rad/s in segment 2).
  Robot lim = r;
  lim.limits.joint_velocity = {1.5, 1.5};
  refused(cycle(), PlanFailure::validation_failed, "trajectory", 1,
          {"segment 2 of 2", "times from the segment's start", "exceeds its limit 1.5 rad/s"}, lim);
  const Result<ChainPlan, PlanFailure> v = plan_chain(lim, cycle());
  EXPECT_EQ(v.value.segments.size(), 2u);  // the planned one, then the refused one
  // Limits that hold are checked on every segment.
  lim.limits.joint_velocity = {3.0, 3.0};
  lim.limits.joint_acceleration = {50.0, 50.0};
  const Result<ChainPlan, PlanFailure> ok = plan_chain(lim, cycle());
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  for (const Plan& p : ok.value.segments) {
    EXPECT_TRUE(p.check.limits_checked);
    EXPECT_LE(p.check.peak_qd.maxCoeff(), 3.0);
    EXPECT_LE(p.check.peak_qdd.maxCoeff(), 50.0);
  }
}

TEST(Chain, CycleReplaysInClosedLoopWithBothCrossings) {
  // The samples at the control rate, as fivebar-sim replays a CSV (no recorded crossing: the
  // simulator counts the reference's own det A sign changes).
  const Robot r = ifma();
  const Result<ChainPlan, PlanFailure> res = plan_chain(r, cycle());
  ASSERT_TRUE(res.ok());
  RecordedTrajectory rec;
  ASSERT_TRUE(sample_chain(r, res.value, r.control.control_rate, rec.samples));
  rec.has_joint_columns = rec.has_torque_columns = rec.has_friction_columns = true;
  rec.working_mode = r.working_mode;
  const SimOptions so = sim_options(r);
  const Result<ReferenceTrajectory, SimError> ref = make_reference(r, rec, so.sensing_rate);
  ASSERT_TRUE(ref.ok()) << ref.error.message;
  const Result<SimReport, SimError> rep = simulate(r, r, ref.value, so);
  ASSERT_TRUE(rep.ok()) << rep.error.message;
  const SimReport& s = rep.value;
  EXPECT_TRUE(s.validated);
  EXPECT_EQ(s.planned_crossings, 2);
  EXPECT_EQ(s.plant_crossings, 2);
  EXPECT_EQ(s.final_assembly, +1);
  EXPECT_LE(s.final_error, so.tolerance);
  EXPECT_EQ(s.saturated_steps, 0);
  // The monitor decides both passages crossed, near the planned times, and raises no alarm.
  ASSERT_EQ(s.passages.size(), 2u);
  const double planned[2] = {0.5, 1.5};
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(s.passages[i].passage.outcome, PassageOutcome::crossed) << i;
    EXPECT_NEAR(s.passages[i].passage.t_decided, planned[i], 0.05) << i;  // CrossingAlarm's default slack
  }
  EXPECT_FALSE(s.alarm);
}
