// The MuJoCo engine against the native task-space plant (issue 13, docs/mujoco.md). MuJoCo knows
// nothing of A, B, K or J: agreement checks the native plant (README "Simulation") and the MJCF.
// Open-loop input: the planner's feedforward torque at the midpoint of each 1 ms sensing period,
// held over it (ZOH at 1 kHz through advance()): both engines integrate the same held torque.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/mujoco.hpp>
#include <fivebar/sim/simulate.hpp>
#include <fivebar/sim/trials.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

#ifndef FIVEBAR_HAVE_MUJOCO
#define REQUIRE_MUJOCO() GTEST_SKIP() << "skipped: built without MuJoCo (FIVEBAR_WITH_MUJOCO=OFF)"
#else
#define REQUIRE_MUJOCO() (void)0
#endif

namespace {

using test::ifma;

constexpr double kSensing = 1000.0;  // Hz, the bundled robot's sensing rate: the ZOH period

Robot without_coulomb(Robot r) {
  r.dynamics.fs1 = r.dynamics.fs2 = 0;
  return r;
}

Plan example_plan(const Robot& r) {  // fivebar-plan --start 0.1,0.3 --singular 0.0553,0.2 --snap --end 0,0.1
  PlanRequest rq;
  rq.singular = Vec2(0.0553, 0.2);
  PlanOptions po;
  po.snap = true;
  const Result<Plan, PlanFailure> p = plan(r, rq, po);
  EXPECT_TRUE(p.ok()) << p.error.message;
  return p.value;
}

// Feedforward torques of `r` (its model switch at cond_threshold) at the midpoints of the periods.
std::vector<Vec2> open_loop_torques(const Robot& r, const Plan& p, double duration) {
  std::vector<Vec2> tau;
  const long n = std::lround(duration * kSensing);
  for (long k = 0; k < n; ++k) {
    const double t = (k + 0.5) / kSensing;
    Sample s;
    if (t < p.trajectory.duration()) {
      EXPECT_TRUE(sample_at(r, p.trajectory, t, s));
    }
    tau.push_back(t < p.trajectory.duration() ? s.tau : Vec2::Zero());
  }
  return tau;
}

std::unique_ptr<PlantEngine> mujoco(const Robot& r, MujocoOptions o = {}) {
  Result<std::unique_ptr<PlantEngine>, SimError> e = make_mujoco_engine(r, o);
  EXPECT_TRUE(e.ok()) << e.error.field << ": " << e.error.message;
  return std::move(e.value);
}

struct Replay {
  std::vector<Pose> poses;  // at the sensing instants, k = 0..n
  std::vector<int> crossings_at;  // periods in which the assembly mode changed
  std::vector<double> crossing_times;  // s, at the engine's own step
  double max_closure = 0;
};
Replay replay(PlantEngine& e, const Vec2& x0, const std::vector<Vec2>& tau) {
  Replay run;
  EXPECT_TRUE(e.reset(x0));
  run.poses.push_back(e.sample().pose);
  for (size_t k = 0; k < tau.size(); ++k) {
    const AdvanceResult a = e.advance(tau[k], 1.0 / kSensing);
    EXPECT_TRUE(a.ok) << (a.why ? a.why : "");
    if (!a.ok) break;
    for (int i = 0; i < a.sign_changes; ++i) {
      run.crossings_at.push_back(static_cast<int>(k));
      run.crossing_times.push_back(k / kSensing + a.last_change);
    }
    run.poses.push_back(e.sample().pose);
#ifdef FIVEBAR_HAVE_MUJOCO
    if (auto* m = dynamic_cast<MujocoEngine*>(&e)) run.max_closure = std::max(run.max_closure, m->closure_error());
#endif
  }
  return run;
}

}  // namespace

TEST(MujocoModel, TheMjcfCarriesTheRobotsParameters) {
  // Needs no MuJoCo: the generator is always built.
  const Robot r = ifma();
  Vec2 x;
  ASSERT_TRUE(closed_pose_for(r, x));
  std::printf("closed pose (%.6g, %.6g) m\n", x.x(), x.y());
  const std::string xml = mujoco_model_xml(r, x);
  for (const char* s : {"gravity=\"0 0 0\"", "integrator=\"RK4\"", "solver=\"Newton\"", "tolerance=\"9.9999999999999998e-13\"",
                        "solref=\"0.00020000000000000001 1\"", "<connect name=\"C\" body1=\"dist3\" body2=\"platform\"",
                        "damping=\"6.7599999999999998\"", "frictionloss=\"2.9399999999999999\"",
                        "diaginertia=\"0.0091500000000000001 0.0091500000000000001 0.0183\"", "ctrllimited=\"false\""})
    EXPECT_NE(xml.find(s), std::string::npos) << s << "\n" << xml;
  EXPECT_EQ(mujoco_model_xml(r, Vec2(5.0, 5.0)), "") << "an unreachable pose";
  MujocoOptions o;
  o.friction = MujocoFriction::none;
  EXPECT_NE(mujoco_model_xml(r, x, o).find("frictionloss=\"0\""), std::string::npos);
}

TEST(MujocoModel, OptionsAndRobotAreValidated) {
  const Robot r = ifma();
  auto refused = [&](MujocoOptions o, const char* field) {
    const Result<std::unique_ptr<PlantEngine>, SimError> e = make_mujoco_engine(r, o);
    EXPECT_FALSE(e.ok()) << field;
    return e.error;
  };
  MujocoOptions o;
  o.solref_factor = 1.0;
  Error<SimError> e = refused(o, "solref");
  EXPECT_EQ(e.field, "MujocoOptions::solref_factor");
  EXPECT_NE(e.message.find("1 must be in [2, 1e4]"), std::string::npos) << e.message;
  o = {};
  o.integrator = "rk5";
  EXPECT_EQ(refused(o, "integrator").field, "MujocoOptions::integrator");
  o = {};
  o.closed_pose = Vec2(1.0, 1.0);
  e = refused(o, "closed pose");
#ifdef FIVEBAR_HAVE_MUJOCO
  EXPECT_EQ(e.field, "MujocoOptions::closed_pose");
  EXPECT_NE(e.message.find("(1, 1) m is out of reach of leg 1"), std::string::npos) << e.message;
  Robot bad = r;
  bad.dynamics.zz1 = 0;
  const Result<std::unique_ptr<PlantEngine>, SimError> z = make_mujoco_engine(bad, {});
  EXPECT_EQ(z.error.field, "Robot::dynamics.zz1");
  EXPECT_NE(z.error.message.find("0 kg·m² must be >= 1e-07"), std::string::npos) << z.error.message;
#else
  EXPECT_EQ(e.field, "engine");
  EXPECT_NE(e.message.find("FIVEBAR_WITH_MUJOCO=OFF"), std::string::npos) << e.message;
#endif
}

TEST(Mujoco, OpenLoopCrossingAgreesWithTheNativePlant) {
  REQUIRE_MUJOCO();
  // fs = 0 in plant and torques, so that both engines integrate the same smooth model (MuJoCo's
  // frictionloss is a different friction model from tanh). 1 s of the bundled crossing.
  const Robot r = without_coulomb(ifma());
  const Plan p = example_plan(r);
  const std::vector<Vec2> tau = open_loop_torques(r, p, 1.0);
  const Vec2 x0 = p.trajectory.poly.position(0.0);
  // The native plant at 100 RK4 substeps per period (1e-5 s) is converged far below a µm.
  NativeEngine native_engine(r, 0.0, 100);
  const Replay native = replay(native_engine, x0, tau);
  std::unique_ptr<PlantEngine> mj = mujoco(r);
  ASSERT_TRUE(mj);
  const Replay mujoco_run = replay(*mj, x0, tau);
  ASSERT_EQ(native.poses.size(), tau.size() + 1);
  ASSERT_EQ(mujoco_run.poses.size(), tau.size() + 1);
  double max_dc = 0, max_dq = 0;
  for (size_t k = 0; k < native.poses.size(); ++k) {
    max_dc = std::max(max_dc, (native.poses[k].c - mujoco_run.poses[k].c).norm());
    max_dq = std::max(max_dq, (native.poses[k].q - mujoco_run.poses[k].q).norm());
  }
  // Issue 13's measured facts: ~1 µm over the 1 s crossing; 10 µm is 1 % of the verdict's tolerance.
  EXPECT_LT(max_dc, 10e-6);
  // One crossing on both, at the same instant up to the engines' time resolution. The plan crosses
  // at t_s = 0.5 s, itself a sensing instant, where C is within the engines' sub-µm difference of
  // the locus: which of the two periods it falls in is not decided by the physics (measured: native
  // at the end of period 499, MuJoCo at its first step of period 500). So the instants are compared:
  // within two MuJoCo steps (2e-4 s) of each other, and within one period of t_s.
  ASSERT_EQ(native.crossings_at.size(), 1u);
  ASSERT_EQ(mujoco_run.crossings_at.size(), 1u);
  EXPECT_NEAR(native.crossing_times[0], mujoco_run.crossing_times[0], 2e-4);
  EXPECT_NEAR(mujoco_run.crossing_times[0], p.trajectory.crossing.time, 1.0 / kSensing);
  EXPECT_LE(std::abs(native.crossings_at[0] - mujoco_run.crossings_at[0]), 1);
  // The connect held to 5 µm at every sample (solref 2 × timestep, solimp 0.9999).
  EXPECT_LT(mujoco_run.max_closure, 5e-6);
  std::printf("open loop, 1 s: max |dC| = %.3g m, max |dq| = %.3g rad, crossing at %.5f s in period %d "
              "(native %.5f s, %d), max closure %.3g m, end %.3g m from the plan's end\n",
              max_dc, max_dq, mujoco_run.crossing_times[0], mujoco_run.crossings_at[0], native.crossing_times[0],
              native.crossings_at[0], mujoco_run.max_closure,
              (mujoco_run.poses.back().c - p.trajectory.poly.position(1.0)).norm());
  RecordProperty("max_dc", std::to_string(max_dc));
  RecordProperty("max_closure", std::to_string(mujoco_run.max_closure));
}

TEST(Mujoco, FreeMotionThroughTheLocusConservesEnergy) {
  REQUIRE_MUJOCO();
  // Damping 0, fs 0: the plan's torques up to 0.45 s (C approaching the locus), then τ = 0 for
  // 0.5 s: the platform coasts through the Type 2 locus. MuJoCo's own kinetic energy ½ q̇ᵀ M q̇
  // must stay constant; what the soft connect dissipates or injects is the drift.
#ifdef FIVEBAR_HAVE_MUJOCO
  Robot r = without_coulomb(ifma());
  r.dynamics.fv1 = r.dynamics.fv2 = 0;
  const Plan p = example_plan(r);
  std::vector<Vec2> tau = open_loop_torques(r, p, 0.45);
  const size_t push = tau.size();
  tau.resize(push + 500, Vec2::Zero());
  std::unique_ptr<PlantEngine> e = mujoco(r);
  ASSERT_TRUE(e);
  auto& m = dynamic_cast<MujocoEngine&>(*e);
  ASSERT_TRUE(m.reset(p.trajectory.poly.position(0.0)));
  double e0 = 0, drift = 0;
  int crossings = 0;
  for (size_t k = 0; k < tau.size(); ++k) {
    const AdvanceResult a = m.advance(tau[k], 1.0 / kSensing);
    ASSERT_TRUE(a.ok) << a.why;
    if (k + 1 < push) continue;
    crossings += a.sign_changes;
    const double en = m.kinetic_energy();
    if (k + 1 == push) e0 = en;
    drift = std::max(drift, std::abs(en - e0) / e0);
  }
  EXPECT_EQ(crossings, 1) << "the free motion should pass the locus";
  EXPECT_LT(drift, 1e-4);
  std::printf("free motion, 0.5 s: E0 = %.6g J, max relative drift %.3g\n", e0, drift);
  RecordProperty("energy_drift", std::to_string(drift));
#endif
}

namespace {

struct Verdicts {
  SimReport native, mujoco;
  bool native_stuck = false;  // both joints of the native plant held by static friction at the end
};
// The native plant with exact Coulomb friction and stiction at the Coulomb level (breakaway = fs):
// MuJoCo's frictionloss model.
Verdicts both(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref, const SimOptions& o,
              MujocoOptions mo = {}) {
  Verdicts v;
  Robot plain = truth;
  plain.friction = FrictionParams{};  // breakaway = max(0, fs) = fs
  NativeEngine ne(plain, plant_friction(plain, FrictionModel::coulomb, 0.0), auto_substeps(o));
  Result<SimReport, SimError> a = simulate(model, truth, ne, ref, o);
  EXPECT_TRUE(a.ok()) << a.error.message;
  v.native = a.value;
  v.native_stuck = ne.state().slip[0] == 0 && ne.state().slip[1] == 0;
  std::unique_ptr<PlantEngine> me = mujoco(truth, mo);
  if (!me) return v;
  Result<SimReport, SimError> b = simulate(model, truth, *me, ref, o);
  EXPECT_TRUE(b.ok()) << b.error.message;
  v.mujoco = b.value;
  return v;
}

// The verdict's parts (issue 13 "Verdict"): a five-bar's workspace border is its Type 1 locus (a leg
// stretched or folded), so leaving the workspace (the native plant's IKM fails there) and Type 1
// (MuJoCo's linkage cannot leave, cond(B) grows) are one event: "not safe".
int verdict_class(const SimReport& r) {
  return r.failure == SimFailure::workspace ? static_cast<int>(SimFailure::type1) : static_cast<int>(r.failure);
}

Robot scaled(const Robot& r) {  // the model errors: m3 +10 %, inertias +5 %, friction +5 %
  return make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0);
}

}  // namespace

// The multi-model closed loop (sim_options(robot)) on the two engines, plant with the issue's
// model errors, on the bundled example and 20 generated crossings, each part of the verdict apart.
// Two friction settings, the same physics on both engines: fs = 0, and exact Coulomb friction with
// stiction at the Coulomb level (native `coulomb` with breakaway = fs; MuJoCo's frictionloss).
// The single-model law is replayed with fs = 0 as a verdict that fails.
TEST(Mujoco, ClosedLoopVerdictsAgreeOnTheBundledAndGeneratedCrossings) {
  REQUIRE_MUJOCO();
  const Robot r = ifma();
  std::vector<Plan> plans{example_plan(r)};
  for (const PlanRequest& rq : generate_problems(r, 20, 13)) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    ASSERT_TRUE(p.ok()) << p.error.message;
    plans.push_back(p.value);
  }
  ASSERT_EQ(plans.size(), 21u);
  int runs = 0, compared = 0, same_crossed = 0, same_accurate = 0, validated[2] = {0, 0};
  int single_failed = 0;
  double max_dfinal = 0, max_dfinal_coulomb = 0;  // m, runs that reach the goal region on both engines
  for (size_t i = 0; i < plans.size(); ++i) {
    const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plans[i].trajectory);
    for (int coulomb = 0; coulomb < 2; ++coulomb) {
      const Robot model = coulomb ? r : without_coulomb(r), truth = scaled(model);
      SimOptions o = sim_options(model);
      o.plant_friction = FrictionModel::coulomb;  // 1 ms steps between located stick-slip switches
      const Verdicts v = both(model, truth, ref, o);
      ++runs;
      // Safe on both (a five-bar's workspace border is its Type 1 locus: the native plant's IKM
      // fails there, MuJoCo's linkage cannot leave and reports Type 1), then crossed on both.
      const bool safe = v.native.passed(VerdictPart::safe);
      EXPECT_EQ(safe, v.mujoco.passed(VerdictPart::safe)) << "plan " << i << (coulomb ? " exact Coulomb" : " fs = 0");
      if (!safe || !v.mujoco.passed(VerdictPart::safe)) continue;
      ++compared;
      same_crossed += v.native.passed(VerdictPart::crossed) == v.mujoco.passed(VerdictPart::crossed);
      EXPECT_EQ(v.native.passed(VerdictPart::crossed), v.mujoco.passed(VerdictPart::crossed)) << "plan " << i;
      // Accurate the same on both. (Before the plant's stick-slip correction, issue 28, two runs
      // differed and were put down to MuJoCo's soft frictionloss creeping on: they were the native
      // plant's impulsive stops.) Final errors within 0.05 mm of the tolerance may fall either side
      // (the engines' final errors at the goal differ by < 6 µm with exact Coulomb, measured).
      if (std::abs(v.native.final_error - o.tolerance) < 5e-5 || std::abs(v.mujoco.final_error - o.tolerance) < 5e-5) continue;
      same_accurate += v.native.passed(VerdictPart::accurate) == v.mujoco.passed(VerdictPart::accurate);
      EXPECT_EQ(v.native.passed(VerdictPart::accurate), v.mujoco.passed(VerdictPart::accurate))
          << "plan " << i << ": native " << v.native.final_error << " m, mujoco " << v.mujoco.final_error << " m";
      if (v.native.passed(VerdictPart::accurate) && v.mujoco.passed(VerdictPart::accurate))
        (coulomb ? max_dfinal_coulomb : max_dfinal) =
            std::max(coulomb ? max_dfinal_coulomb : max_dfinal, std::abs(v.native.final_error - v.mujoco.final_error));
      validated[coulomb] += v.mujoco.validated;
      std::printf("plan %2zu %s: native %-11s %8.4f mm%s, mujoco %-11s %8.4f mm\n", i, coulomb ? "Coulomb" : "fs = 0 ",
                  to_string(v.native.failure), v.native.final_error * 1e3, v.native_stuck ? " (stuck)" : "",
                  to_string(v.mujoco.failure), v.mujoco.final_error * 1e3);
    }
    if (i < 6) {  // the single model turns back (test_sim's RandomCrossingsWithModelErrors) on both
      const Robot model = without_coulomb(r);
      SimOptions o = sim_options(model, ControllerKind::single_model);
      o.plant_friction = FrictionModel::coulomb;
      const Verdicts v = both(model, scaled(model), ref, o);
      EXPECT_EQ(verdict_class(v.native), verdict_class(v.mujoco)) << "single model, plan " << i;
      single_failed += !v.mujoco.validated;
    }
  }
  // fs = 0: the same smooth model on both, so the final errors differ by no more than the open-loop
  // bound (10 µm). Exact Coulomb: switches located to 1e-12 s on one side, MuJoCo's 0.1 ms steps on
  // the other: within a twentieth of the tolerance. Most runs are safe on both.
  EXPECT_LT(max_dfinal, 10e-6);
  EXPECT_LT(max_dfinal_coulomb, 5e-5);
  EXPECT_GE(compared, runs * 3 / 4);
  std::printf("closed loop: %d/%d runs safe on both engines; crossed the same in %d/%d, accurate the same in %d; "
              "validated (mujoco) fs = 0: %d/21, exact Coulomb: %d/21; single model failed %d/6; max |d "
              "final error| fs = 0: %.3g m, exact Coulomb: %.3g m\n",
              compared, runs, same_crossed, compared, same_accurate, validated[0], validated[1], single_failed,
              max_dfinal, max_dfinal_coulomb);
  RecordProperty("same_crossed", std::to_string(same_crossed) + "/" + std::to_string(compared));
}
