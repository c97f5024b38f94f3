// An independent plant with exact stick-slip friction (issue 28, tests/independent_plant.hpp):
// its own physics first (energy, work, the dead centre, stiction at rest), then the product's
// plant (sim/plant.cpp, NativeEngine) against it in closed loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/plant.hpp>
#include <fivebar/sim/simulate.hpp>
#include <fivebar/sim/trials.hpp>

#include "robot_fixtures.hpp"
#include "tests/independent_plant.hpp"

using namespace fivebar;
using fivebar::independent::Agreement;
using fivebar::independent::Vec4;
using fivebar::independent::IndependentPlant;

namespace {

constexpr double kTwoPi = 6.283185307179586476925;

PlantFriction no_friction() {
  PlantFriction f;
  f.model = FrictionModel::coulomb;
  for (JointFriction& j : f.joint) j = JointFriction{};
  return f;
}
PlantFriction exact_coulomb(const Robot& r) { return plant_friction(r, FrictionModel::coulomb, 0); }

// The Type 2 locus on the line y (default working mode): det A at IKM(x, y) changes sign between
// x = 0.03 and 0.08 on the bundled robot (NOTES: x ≈ 0.0553 at y = 0.2); bisection to the last bit.
Vec2 locus_point(const Robot& r, double y) {
  auto det = [&](double x) { return det_a(inverse_kinematics(r.geometry, r.working_mode, Vec2(x, y)).pose); };
  double lo = 0.03, hi = 0.08;
  const double slo = det(lo);
  EXPECT_LT(slo * det(hi), 0.0);
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (det(mid) * slo > 0 ? lo : hi) = mid;
  }
  return Vec2(0.5 * (lo + hi), y);
}
// t_s at a locus pose: perpendicular to the aligned distal links.
Vec2 null_dir(const Robot& r, const Vec2& x) {
  const Pose p = inverse_kinematics(r.geometry, r.working_mode, x).pose;
  return perp((p.c - p.b).normalized());
}
double link_angle(const Robot& r, const Pose& p) { return std::asin(det_a(p) / (r.geometry.l2 * r.geometry.l3)); }

struct OpenRun {
  int sign_changes = 0;
  double min_abs_angle = INFINITY;  // rad, over the steps' ends read at 1 ms
  independent::WorkLedger audit;
  Pose end;
  Vec4 velocity = Vec4::Zero();
  bool ok = true;
};
template <class Torque>
OpenRun run_open_loop(IndependentPlant& e, const Robot& r, double duration, Torque tau) {
  OpenRun run;
  const double dt = 1e-3;
  const long n = std::lround(duration / dt);
  for (long k = 0; k < n; ++k) {
    const AdvanceResult a = e.advance(tau((k + 0.5) * dt), dt);
    if (!a.ok) {
      run.ok = false;
      break;
    }
    run.sign_changes += a.sign_changes;
    run.min_abs_angle = std::min(run.min_abs_angle, std::abs(link_angle(r, e.sample().pose)));
  }
  run.audit = e.audit();
  run.end = e.sample().pose;
  run.velocity = e.velocity();
  return run;
}

}  // namespace

// The sign conventions the engine relies on (working mode by the sides of the legs, q̇ from the
// closure) against the library's IKM and K = B⁻¹A.
TEST(IndependentPlant, StateMatchesTheLibraryKinematics) {
  const Robot r = test::ifma();
  IndependentPlant e(r, exact_coulomb(r));
  const Vec2 x(0.1, 0.3), v(0.2, -0.1);
  ASSERT_TRUE(e.set_state(x, v, false, false));
  const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, x);
  const EngineSample s = e.sample();
  EXPECT_LT((s.pose.b - ik.pose.b).norm(), 1e-12);
  EXPECT_LT((s.pose.d - ik.pose.d).norm(), 1e-12);
  EXPECT_LT((s.pose.q - ik.pose.q).norm(), 1e-12);
  const Vec2 qd = matrix_k(matrix_a(ik.pose), matrix_b(r.geometry, ik.pose)) * v;
  EXPECT_LT((e.velocity().head<2>() - qd).norm(), 1e-12);
  // one step at rest changes nothing and leaves the closure exact
  ASSERT_TRUE(e.reset(x));
  ASSERT_TRUE(e.advance(Vec2::Zero(), 1e-3).ok);
  EXPECT_EQ(e.velocity().norm(), 0.0);
  EXPECT_LT(e.max_closure_error(), 1e-14);
}

// (a) No friction, no torque, from a nonzero velocity through the Type 2 crossing: the kinetic
// energy is conserved up to the first-order scheme's loss (the projection of v onto the
// constraint's tangent each step, O(h)), which halves with h.
TEST(IndependentPlant, FrictionlessMotionConservesEnergyThroughTheCrossing) {
  const Robot r = test::ifma();
  const Vec2 xs = locus_point(r, 0.2), ts = null_dir(r, xs);
  double loss[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    IndependentPlant e(r, no_friction(), 1e-5 / (1 << k));
    // 5 mm before the locus, moving across it at 0.1 m/s
    ASSERT_TRUE(e.set_state(xs - 0.005 * ts, 0.1 * ts, false, false));
    const double k0 = e.kinetic_energy();
    const OpenRun run = run_open_loop(e, r, 1.0, [](double) { return Vec2::Zero(); });
    ASSERT_TRUE(run.ok);
    EXPECT_EQ(run.sign_changes % 2, 1) << "crossed the set an odd number of times";
    EXPECT_GE(run.sign_changes, 1);
    loss[k] = (k0 - run.audit.kinetic) / k0;
    std::printf("h = %g s: relative kinetic energy change %.3e over 1 s, %d crossings, closure %.2e m\n", e.step_size(),
                -loss[k], run.sign_changes, e.max_closure_error());
    EXPECT_EQ(run.audit.actuator_work, 0.0);
    EXPECT_EQ(run.audit.friction_work(), 0.0);
    EXPECT_LT(e.max_closure_error(), 1e-12);
  }
  EXPECT_GE(loss[0], 0.0);  // the scheme can only lose energy here
  EXPECT_LT(loss[0], 1e-4);  // stated tolerance at h = 10 µs
  EXPECT_NEAR(loss[1] / loss[0], 0.5, 0.05) << "first order: the loss halves with h";
}

// (b) Friction work is never positive, and KE(t) − KE(0) = actuator work + friction work up to
// the scheme's O(h) error, shown by halving h; under a torque that makes the joints stick and slip.
TEST(IndependentPlant, WorkEnergyBalanceWithStickSlip) {
  const Robot r = test::ifma();
  const Vec2 xs = locus_point(r, 0.2), ts = null_dir(r, xs);
  double residual[2] = {0, 0}, scale = 0;
  long stuck_steps = 0;
  for (int k = 0; k < 2; ++k) {
    IndependentPlant e(r, exact_coulomb(r), 1e-5 / (1 << k));
    ASSERT_TRUE(e.set_state(xs - 0.01 * ts, 0.05 * ts, false, false));
    OpenRun run;
    const double dt = 1e-3;
    long stuck = 0;
    for (int j = 0; j < 1000 && run.ok; ++j) {
      const double t = (j + 0.5) * dt;
      // peaks above the breakaway (3.38 N·m), long stretches below it
      const Vec2 tau(4.5 * std::sin(kTwoPi * 1.5 * t), -4.0 * std::cos(kTwoPi * 1.1 * t));
      run.ok = e.advance(tau, dt).ok;
      stuck += e.stuck(0) + e.stuck(1);
      EXPECT_LE(e.audit().max_coulomb_power, 0.0);
      EXPECT_LE(e.audit().viscous_work, 0.0);
    }
    ASSERT_TRUE(run.ok);
    const independent::WorkLedger& a = e.audit();
    residual[k] = a.residual();
    scale = std::abs(a.actuator_work) + std::abs(a.friction_work());
    if (k == 0) stuck_steps = stuck;
    std::printf("h = %g s: KE %.6f -> %.6f J, actuator %.6f J, Coulomb %.6f J, viscous %.6f J, residual %.3e J, "
                "joint-periods stuck %ld\n",
                e.step_size(), a.kinetic0, a.kinetic, a.actuator_work, a.coulomb_work, a.viscous_work, a.residual(), stuck);
    EXPECT_LT(a.coulomb_work, 0.0);
  }
  EXPECT_GT(stuck_steps, 100) << "the torque must make the joints stick";
  EXPECT_LT(std::abs(residual[0]), 1e-3 * scale);
  EXPECT_LT(std::abs(residual[1]), 0.6 * std::abs(residual[0])) << "the balance's error is the scheme's, O(h)";
}

// (c) Both joints stopped (q̇ = 0, stuck) exactly on the Type 2 locus while the platform moves
// along t_s: locking them cannot last (NOTES "Joint friction at the dead centre"). They slip on,
// the platform crosses and comes to rest off the set, having lost its energy through friction work.
TEST(IndependentPlant, JointsStoppedOnTheLocusSlipOnAndThePlatformCrosses) {
  const Robot r = test::ifma();
  const Vec2 xs = locus_point(r, 0.2), ts = null_dir(r, xs);
  for (double speed : {0.1, -0.1, 0.02}) {
    IndependentPlant e(r, exact_coulomb(r));
    ASSERT_TRUE(e.set_state(xs, speed * ts, true, true));
    ASSERT_EQ(e.velocity().head<2>().norm(), 0.0);
    EXPECT_LT(std::abs(link_angle(r, e.sample().pose)), 1e-9);
    const Vec4 p0 = e.position();
    const double k0 = e.kinetic_energy();
    const OpenRun run = run_open_loop(e, r, 0.5, [](double) { return Vec2::Zero(); });
    ASSERT_TRUE(run.ok);
    std::printf("v = %+.2f m/s along t_s: %d sign changes, final link angle %.4f rad, |C - C0| %.3f mm, "
                "q moved %.2e, %.2e rad, KE %.2e J, friction work %.3e J of %.3e J\n",
                speed, run.sign_changes, link_angle(r, run.end), (run.end.c - xs).norm() * 1e3,
                std::abs(e.position()[0] - p0[0]), std::abs(e.position()[1] - p0[1]), run.audit.kinetic,
                run.audit.friction_work(), k0);
    EXPECT_LE(run.sign_changes, 1) << "the start is on the locus (to rounding): at most one change, leaving it";
    EXPECT_NE(assembly_sign(run.end), 0);
    // to the side t_s points: the assembly mode of xs + speed·ts
    const int expected = assembly_sign(inverse_kinematics(r.geometry, r.working_mode, xs + 1e-4 * speed * ts).pose);
    EXPECT_EQ(assembly_sign(run.end), expected);
    // It comes to rest where friction has taken its kinetic energy: the platform's offset δ from
    // the locus costs a joint rotation of order δ² (the joint domain's edge is tangent there), so
    // δ grows like the speed (5 mm at 0.1 m/s). Hand check of the ledger: Coulomb work = fs·|Δq|.
    EXPECT_GT((run.end.c - xs).norm(), 0.04 * std::abs(speed)) << "did not stop on the set";
    EXPECT_GT(std::abs(link_angle(r, run.end)), 0.1 * std::abs(speed)) << "did not stop on the set";
    EXPECT_EQ(run.velocity.norm(), 0.0) << "at rest (stuck) after 0.5 s";
    EXPECT_NEAR(run.audit.kinetic0 + run.audit.friction_work(), 0.0, 0.02 * k0) << "its energy went into friction work";
    const PlantFriction f = exact_coulomb(r);
    const double coulomb = f.joint[0].fs * std::abs(e.position()[0] - p0[0]) + f.joint[1].fs * std::abs(e.position()[1] - p0[1]);
    EXPECT_NEAR(-run.audit.coulomb_work, coulomb, 1e-3 * k0) << "each joint slipped one way";
  }
}

// (d) Stiction at rest (the paper's static check): with every |τ_i| below its breakaway the robot
// stays exactly at rest, away from the locus and on it; just above one breakaway it moves.
TEST(IndependentPlant, TorqueBelowBreakawayHoldsTheRobotAtRest) {
  const Robot r = test::ifma();
  const PlantFriction f = exact_coulomb(r);
  const Vec2 xs = locus_point(r, 0.2);
  for (const Vec2& x : {Vec2(0.1, 0.3), Vec2(0.0, 0.1), xs, Vec2(xs + Vec2(1e-4, 0))}) {
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        IndependentPlant e(r, f);
        ASSERT_TRUE(e.reset(x));
        const Vec2 tau(0.98 * sx * f.joint[0].breakaway, 0.98 * sy * f.joint[1].breakaway);
        const Vec4 p0 = e.position();
        for (int k = 0; k < 300; ++k) ASSERT_TRUE(e.advance(tau, 1e-3).ok);
        EXPECT_EQ(e.velocity().norm(), 0.0) << x.transpose() << " tau " << tau.transpose();
        EXPECT_LT((e.position() - p0).norm(), 1e-12);
        EXPECT_TRUE(e.stuck(0) && e.stuck(1));
      }
    }
    // Just above one breakaway, away from the locus, that joint slips. (At the locus the aligned
    // distal links carry load to the other joint: the dead centre holds more than one breakaway.)
    if ((x - xs).norm() < 1e-3) continue;
    for (int j = 0; j < 2; ++j) {
      IndependentPlant e(r, f);
      ASSERT_TRUE(e.reset(x));
      const Vec4 p0 = e.position();
      Vec2 tau = Vec2::Zero();
      tau[j] = 1.02 * f.joint[j].breakaway;
      for (int k = 0; k < 50; ++k) ASSERT_TRUE(e.advance(tau, 1e-3).ok);
      EXPECT_GT(std::abs(e.position()[j] - p0[j]), 1e-4) << "above the breakaway joint " << j + 1 << " slips, at " << x.transpose();
    }
  }
}

// Stiction at a stop: a slipping joint decelerated by a torque between fs and its breakaway comes
// to rest and stays there (the static level holds it); with breakaway = fs the same torque turns it
// back. Joint 2 starts stuck, the platform moving so that only joint 1 turns.
TEST(IndependentPlant, AJointStoppedByATorqueBelowItsBreakawaySticks) {
  const Robot r = test::ifma();
  for (int stiction = 0; stiction < 2; ++stiction) {
    Robot truth = r;
    if (!stiction) truth.friction.fs_static1 = truth.friction.fs_static2 = 0;  // breakaway = fs
    const PlantFriction f = exact_coulomb(truth);
    IndependentPlant e(truth, f);
    const Vec2 x(0.0, 0.25);
    const Pose p = inverse_kinematics(r.geometry, r.working_mode, x).pose;
    const Vec2 v = 0.02 * perp((p.c - p.d).normalized());  // (C − D)·v = 0: q̇2 = 0
    ASSERT_TRUE(e.set_state(x, v, false, true));
    const double qd0 = e.velocity()[0];
    ASSERT_GT(std::abs(qd0), 1e-3);
    const double level = 0.5 * (r.dynamics.fs1 + r.friction.fs_static1);  // between fs and the breakaway
    const Vec2 tau(qd0 > 0 ? -level : level, 0.0);
    for (int k = 0; k < 100; ++k) ASSERT_TRUE(e.advance(tau, 1e-3).ok);
    if (stiction) {
      EXPECT_TRUE(e.stuck(0) && e.stuck(1));
      EXPECT_EQ(e.velocity().norm(), 0.0);
    } else {
      EXPECT_FALSE(e.stuck(0));
      EXPECT_LT(e.velocity()[0] * qd0, 0.0) << "breakaway = fs: the torque turns joint 1 back";
    }
  }
}

namespace {

struct Study {
  long runs = 0, same_crossed = 0, errors_agree = 0;
  std::vector<Agreement> disagree;
};
// Generated crossings (seed 7) × one sampled plant each (trial 0, seed 1), exact Coulomb, the
// multi-model law: the product's NativeEngine against the independent plant.
Study agreement_study(long n, long first = 0) {
  const Robot r = test::ifma();
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  Study s;
  const std::vector<PlanRequest> problems = generate_problems(r, first + n, 7);
  const Robot truth = make_plant(r, sampled, 1, 0);
  for (size_t i = static_cast<size_t>(first); i < problems.size(); ++i) {
    const Result<Plan, PlanFailure> p = plan(r, problems[i]);
    EXPECT_TRUE(p.ok()) << p.error.message;
    if (!p.ok()) continue;
    Agreement a = independent::compare_engines(r, truth, p.value.trajectory, trial_options(o, 1, 0));
    a.crossing = static_cast<long>(i);
    ++s.runs;
    s.same_crossed += a.same_crossed();
    s.errors_agree += a.errors_agree();
    if (!a.same_crossed() || !a.errors_agree()) s.disagree.push_back(a);
  }
  return s;
}

}  // namespace

// The closed-loop errors of the independent plant are converged in its step: halving it moves the
// final errors by well under 0.1 mm (here: the first 10 generated crossings, nominal plant).
TEST(IndependentPlant, ClosedLoopFinalErrorsAreConvergedInTheStep) {
  const Robot r = test::ifma();
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  double worst = 0;
  for (const PlanRequest& rq : generate_problems(r, 10, 7)) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    ASSERT_TRUE(p.ok());
    const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.value.trajectory);
    double err[2];
    bool crossed[2];
    for (int k = 0; k < 2; ++k) {
      IndependentPlant e(r, exact_coulomb(r), 1e-5 / (1 << k));
      const independent::EngineRun run = independent::replay_on(r, r, e, ref, o);
      err[k] = run.report.final_error, crossed[k] = run.report.crossed;
    }
    EXPECT_EQ(crossed[0], crossed[1]);
    worst = std::max(worst, std::abs(err[0] - err[1]));
  }
  std::printf("largest change of a final error from h = 10 us to 5 us: %.4f mm\n", worst * 1e3);
  EXPECT_LT(worst, 0.02e-3);
}

// The README's jam example (issue 28): generated crossing p0 of generate_problems(bundled, 2, 7),
// nominal plant, exact Coulomb friction, the multi-model law. The independent plant crosses and
// ends within about 1 mm of the goal (the issue: 0.68 mm for an independent plant, 0.70 mm for
// MuJoCo).
TEST(IndependentPlant, JamExampleCrossesAndEndsNearTheGoal) {
  const Robot r = test::ifma();
  const PlanRequest rq = generate_problems(r, 2, 7)[0];
  const Result<Plan, PlanFailure> p = plan(r, rq);
  ASSERT_TRUE(p.ok());
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  const Agreement a = independent::compare_engines(r, r, p.value.trajectory, o);
  std::printf("jam example p0: independent %s, final error %.3f mm, final link angle %.3f rad; native (product) %s, "
              "%.3f mm, %.3f rad, %.2f s in the reduced model\n",
              a.independent.report.crossed ? "crossed" : "not crossed", a.independent.report.final_error * 1e3,
              a.independent.final_angle, a.native.report.crossed ? "crossed" : "not crossed",
              a.native.report.final_error * 1e3, a.native.final_angle, a.native.report.time_reduced);
  EXPECT_TRUE(a.independent.report.crossed);
  EXPECT_LT(a.independent.report.final_error, 1.0e-3);
  EXPECT_FALSE(a.independent.on_set);
  // its energy account in the report (engine.hpp): friction never pushes, no jump, the balance
  // closes to the first-order scheme's error
  const EnergyAudit& e = a.independent.report.energy;
  ASSERT_TRUE(e.available);
  EXPECT_LE(e.friction_work, 0.0);
  EXPECT_EQ(e.jumps, 0);
  EXPECT_LT(std::abs(e.residual()), 1e-4 * e.actuator_work);
  EXPECT_LE(a.independent.max_coulomb_power, 0.0);
}

// The product's plant on the same jam example must do what the physics does (the independent plant
// above): cross and end near the goal, not stay on the singular set. Expected to fail until the
// stick-slip logic of sim/plant.cpp is fixed (it stopped 110 mm short at the time of writing).
TEST(IndependentPlant, ProductAgreesOnTheJamExample) {
  const Robot r = test::ifma();
  const Result<Plan, PlanFailure> p = plan(r, generate_problems(r, 2, 7)[0]);
  ASSERT_TRUE(p.ok());
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  const Agreement a = independent::compare_engines(r, r, p.value.trajectory, o);
  EXPECT_FALSE(a.native.on_set) << "the product's plant stopped on the singular set, " << a.native.report.final_error * 1e3
                                << " mm from the goal";
  EXPECT_TRUE(a.same_crossed());
  EXPECT_TRUE(a.errors_agree()) << "native " << a.native.report.final_error * 1e3 << " mm, independent "
                                << a.independent.report.final_error * 1e3 << " mm";
}

// The comparison of bench/plant_agreement on 100 generated crossings × 1 sampled plant: the same
// crossing outcome in ≥ 98 %, final errors within max(0.5 mm, 20 %) in ≥ 95 %.
TEST(IndependentPlant, ProductAgreesOnGeneratedCrossings) {
  const auto t0 = std::chrono::steady_clock::now();
  const Study s = agreement_study(100);
  ASSERT_EQ(s.runs, 100);
  for (const Agreement& a : s.disagree)
    std::printf("disagree: p%ld: native %.3f mm%s%s, independent %.3f mm%s%s, slower joint at t_s %.3f rad/s\n", a.crossing,
                a.native.report.final_error * 1e3, a.native.report.crossed ? "" : " (not crossed)",
                a.native.on_set ? " (on the set)" : "", a.independent.report.final_error * 1e3,
                a.independent.report.crossed ? "" : " (not crossed)", a.independent.on_set ? " (on the set)" : "", a.slow_qd);
  std::printf("%ld runs: same crossed %ld, final errors agree %ld (%.1f s)\n", s.runs, s.same_crossed, s.errors_agree,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_GE(s.same_crossed, 98);
  EXPECT_GE(s.errors_agree, 95);
}
