// Controller, plant and closed-loop tests. Seeds are fixed; bounds come from the physics (see
// each comment), and the measured figures are recorded as test properties and in the README.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <thread>
#include <vector>

#include <fivebar/control/ctc.hpp>
#include <fivebar/model/dynamics.hpp>
#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/sim/trials.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

namespace {

using test::ifma;

// replay() and trials_of() of options the tests know to be valid.
SimReport replay(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref, const SimOptions& o,
                 std::vector<SimLogRow>* log = nullptr) {
  const Result<SimReport, SimError> r = simulate(model, truth, ref, o, log);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.value;
}
TrialsSummary trials_of(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref, const SimOptions& o,
                        long n, std::uint64_t seed, int jobs) {
  const Result<TrialsSummary, SimError> r = run_trials(model, spec, ref, o, n, seed, jobs);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.value;
}

Plan example_plan(const Robot& r) {
  PlanRequest rq;  // the bundled example (defaults of PlanRequest)
  const Result<Plan, PlanFailure> p = plan(r, rq);
  EXPECT_TRUE(p.ok()) << p.error.message;
  return p.value;
}

Robot scaled_plant(const Robot& r) {  // the model errors: m3 +10 %, inertias +5 %, friction +5 %
  return make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0);
}

double peak_qd(const Robot& r, const Plan& p) {
  std::vector<Sample> s;
  sample(r, p.trajectory, 1000.0, s);
  double m = 0;
  for (const Sample& x : s) m = std::max(m, x.qd.cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reference trajectory

TEST(Reference, QuinticHermiteReproducesAQuinticExactly) {
  // Samples of a quintic: the interpolant between them must be that quintic.
  auto f = [](double t, int d) {
    const double c[6] = {0.1, -0.3, 0.7, 0.2, -1.1, 0.4};
    double s = 0;
    for (int k = d; k < 6; ++k) {
      double coef = c[k];
      for (int j = 0; j < d; ++j) coef *= k - j;
      s += coef * std::pow(t, k - d);
    }
    return s;
  };
  std::vector<Sample> samples;
  for (double t : {0.0, 0.13, 0.4, 0.55, 1.0}) {
    Sample s;
    s.t = t;
    s.x = Vec2(f(t, 0), -f(t, 0));
    s.xd = Vec2(f(t, 1), -f(t, 1));
    s.xdd = Vec2(f(t, 2), -f(t, 2));
    samples.push_back(s);
  }
  const ReferenceTrajectory ref = ReferenceTrajectory::from_samples(samples);
  for (double t = 0; t <= 1.0; t += 0.0371) {
    Vec2 x, v, a;
    ref.evaluate(t, x, v, a);
    EXPECT_NEAR(x.x(), f(t, 0), 1e-13);
    EXPECT_NEAR(v.x(), f(t, 1), 1e-12);
    EXPECT_NEAR(a.x(), f(t, 2), 1e-10);
    EXPECT_NEAR(a.y(), -f(t, 2), 1e-10);
  }
  Vec2 x, v, a;
  ref.evaluate(1.5, x, v, a);  // after the end: the end pose at rest
  EXPECT_EQ(x, samples.back().x);
  EXPECT_EQ(v, Vec2::Zero());
}

TEST(Reference, RejectsATrajectoryThatDoesNotStartAtRest) {
  const Robot r = ifma();
  std::vector<Sample> s(2);
  s[0].x = s[1].x = Vec2(0.0, 0.25);
  s[1].t = 0.1;
  s[0].xd = Vec2(0.01, 0);
  RecordedTrajectory rec;
  rec.samples = s;
  const Result<ReferenceTrajectory, SimError> c = make_reference(r, rec, 1000);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.error.kind, SimError::bad_trajectory);
  EXPECT_EQ(c.error.index, 0);
  EXPECT_NE(c.error.message.find("does not start at rest"), std::string::npos) << c.error.message;
}

// ---------------------------------------------------------------------------------------------
// Plant

TEST(Plant, PassiveFrictionlessMotionConservesEnergyThroughTheType2Locus) {
  // τ = 0, no friction: ½ m3 |v|² + ½ q̇ᵀ Z q̇ is a constant of the motion. Start beside the
  // locus, moving along t_s, so the plant passes through the singularity.
  Robot r = ifma();
  r.dynamics.fs1 = r.dynamics.fs2 = r.dynamics.fv1 = r.dynamics.fv2 = 0;
  const Vec2 xs(0.0553109645, 0.2);
  const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, xs);
  ASSERT_TRUE(ik.ok());
  const Vec2 ts = null_direction(matrix_a(ik.pose));
  const Plant plant(r, 0.0);
  PlantState s{xs - 0.004 * ts, 0.2 * ts};
  auto energy = [&](const PlantState& st) {
    const PlantEval e = plant.evaluate(st, Vec2::Zero());
    return kinetic_energy(r.dynamics, st.v, e.qd);
  };
  const double e0 = energy(s);
  const int sign0 = assembly_sign(inverse_kinematics_elbows(r.geometry, r.working_mode, s.x).pose);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(plant.step(s, Vec2::Zero(), 1e-4));
  const int sign1 = assembly_sign(inverse_kinematics_elbows(r.geometry, r.working_mode, s.x).pose);
  EXPECT_EQ(sign0 * sign1, -1) << "the passive motion should have crossed the locus";
  // RK4 at h = 0.1 ms over 0.1 s: local error O(h⁵); 1e-9 relative leaves a wide margin.
  EXPECT_NEAR(energy(s), e0, 1e-9 * e0);
}

// ---------------------------------------------------------------------------------------------
// Control law

TEST(Ctc, WithoutErrorItReproducesThePlannersFeedforward) {
  // e = ė = 0: eq. 13 reduces to the inverse model at the desired state, which is what the
  // planner's sample_at computes, with the same switch (full model far, reduced near).
  const Robot r = ifma();
  const Plan p = example_plan(r);
  for (auto kind : {ControllerKind::multi_model, ControllerKind::single_model}) {
    const CtcLaw law(r, ctc_options(r, kind));
    for (double t : {0.1, 0.3, 0.45, 0.7, 0.9}) {
      Sample s;
      ASSERT_TRUE(sample_at(r, p.trajectory, t, s));
      const CtcCommand c = law.step({s.x, s.q, s.qd, s.qdd}, {s.q, s.qd});
      if (s.model == 2 && kind == ControllerKind::single_model) continue;  // compared below
      EXPECT_EQ(c.model, s.model) << "t = " << t;
      EXPECT_NEAR(c.tau_commanded.x(), s.tau.x(), 1e-8) << "t = " << t;
      EXPECT_NEAR(c.tau_commanded.y(), s.tau.y(), 1e-8) << "t = " << t;
      EXPECT_NEAR(c.x_estimate.x(), s.x.x(), 1e-12);
      EXPECT_FALSE(c.saturated);
    }
  }
}

TEST(Ctc, AtTheCrossingTheSingleModelDegeneratesAndTheMultiModelDoesNot) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  // At the crossing, with a velocity error of 0.01 rad/s (a realistic estimation error): the
  // estimated pose is the singular one.
  Sample s;
  ASSERT_TRUE(sample_at(r, p.trajectory, p.request.t_cross, s));
  const Vec2 e_qd(0.01, -0.01);
  const CtcMeasurement m{s.q, s.qd - e_qd};
  const CtcCommand multi = CtcLaw(r, ctc_options(r, ControllerKind::multi_model)).step({s.x, s.q, s.qd, s.qdd}, m);
  const CtcCommand single = CtcLaw(r, ctc_options(r, ControllerKind::single_model)).step({s.x, s.q, s.qd, s.qdd}, m);
  EXPECT_EQ(multi.model, 2);
  EXPECT_GT(multi.cond_a, r.control.cond_threshold);
  // Reduced model: τ = Z q̈_c + τ_f(q̇) (eq. 16) with q̈_c of eq. 11.
  const Vec2 qdd_c = s.qdd + r.control.kd * e_qd;
  const Vec2 wb = wrench_legs(r.dynamics, m.qd, qdd_c, r.control.coulomb_smoothing);
  EXPECT_NEAR(multi.tau_commanded.x(), wb.x(), 1e-12);
  EXPECT_NEAR(multi.tau_commanded.y(), wb.y(), 1e-12);
  EXPECT_EQ(single.model, 1);
  // Jᵀ w_p with J = A⁻¹B near singular A: the commanded torque explodes (or is not finite).
  EXPECT_TRUE(!single.finite || single.tau_commanded.cwiseAbs().maxCoeff() > 100 * multi.tau_commanded.cwiseAbs().maxCoeff())
      << single.tau_commanded.transpose();
  EXPECT_TRUE(single.saturated);
  EXPECT_LE(single.tau.cwiseAbs().maxCoeff(), r.control.torque_limit);
}

TEST(Ctc, SaturatesAtTheLimitAndReportsBothTorques) {
  const Robot r = ifma();
  CtcOptions o = ctc_options(r, ControllerKind::multi_model);
  o.torque_limit = 1.0;
  const Plan p = example_plan(r);
  Sample s;
  ASSERT_TRUE(sample_at(r, p.trajectory, 0.2, s));
  const CtcCommand c = CtcLaw(r, o).step({s.x, s.q, s.qd, s.qdd}, {s.q, s.qd});
  EXPECT_TRUE(c.saturated);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c.tau_commanded[i], s.tau[i], 1e-8);  // commanded untouched (> 1 N·m here)
    EXPECT_EQ(c.tau[i], std::copysign(1.0, s.tau[i]));
  }
}

TEST(Ctc, MeasuredJointsOutsideTheDkmDomainUseTheReducedModel) {
  // Joints that pull B and D further apart than l2 + l3: no closed pose exists. The estimate is
  // the aligned (singular) pose, cond(A) = inf, and the multi-model law uses τ = w_b.
  const Robot r = ifma();
  const Plan p = example_plan(r);
  Sample s;
  ASSERT_TRUE(sample_at(r, p.trajectory, p.request.t_cross, s));
  const Vec2 q_apart = s.q + Vec2(0.01, -0.01);
  ASSERT_FALSE(direct_kinematics(r.geometry, q_apart).ok());
  const CtcCommand c = CtcLaw(r, ctc_options(r, ControllerKind::multi_model)).step({s.x, s.q, s.qd, s.qdd}, {q_apart, s.qd});
  EXPECT_FALSE(c.dkm_ok);
  EXPECT_EQ(c.model, 2);
  EXPECT_TRUE(c.finite);
}

// ---------------------------------------------------------------------------------------------
// Closed loop

TEST(Simulate, BundledCrossingIsValidatedOnTheNominalPlant) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const SimOptions o = sim_options(r);
  const SimReport rep = replay(r, r, ReferenceTrajectory::from_trajectory(p.trajectory), o);
  EXPECT_TRUE(rep.validated) << to_string(rep.failure) << " " << rep.stop_reason;
  EXPECT_TRUE(rep.crossed);
  EXPECT_EQ(rep.planned_crossings, 1);
  EXPECT_EQ(rep.plant_crossings, 1);
  EXPECT_EQ(rep.final_assembly, p.trajectory.crossing.end_assembly);
  EXPECT_NEAR(rep.crossing_time, p.request.t_cross, 0.02);
  EXPECT_EQ(rep.saturated_steps, 0);
  EXPECT_GT(rep.time_reduced, 0.0);
  // With the true model, tracking error comes only from the sensing and actuation timing: the
  // velocity estimate averages over one control period T (lag T/2) and the torque is held for T.
  // Each costs at most q̇_max T of joint error.
  const double bound = 2 * peak_qd(r, p) / o.control_rate;
  EXPECT_LT(rep.max_joint_error, bound);
  RecordProperty("peak_applied_tau1", std::to_string(rep.peak_applied.x()));
  RecordProperty("peak_applied_tau2", std::to_string(rep.peak_applied.y()));
  RecordProperty("rms_joint_error", std::to_string(rep.rms_joint_error));
  RecordProperty("final_error", std::to_string(rep.final_error));
}

TEST(Simulate, TrackingErrorShrinksWithTheControlPeriod) {
  // The same bound at 20 kHz sensing and control: the loop has no other error source.
  const Robot r = ifma();
  const Plan p = example_plan(r);
  SimOptions o = sim_options(r);
  o.control_rate = o.sensing_rate = 20000;
  const SimReport rep = replay(r, r, ReferenceTrajectory::from_trajectory(p.trajectory), o);
  EXPECT_TRUE(rep.validated);
  EXPECT_LT(rep.max_joint_error, 2 * peak_qd(r, p) / o.control_rate);
}

TEST(Simulate, WithModelErrorsTheMultiModelCrossesAndTheSingleModelTurnsBack) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  const SimReport multi = replay(r, scaled_plant(r), ref, o);
  o.law.kind = ControllerKind::single_model;
  const SimReport single = replay(r, scaled_plant(r), ref, o);
  EXPECT_TRUE(multi.validated) << to_string(multi.failure);
  EXPECT_FALSE(single.validated);
  EXPECT_EQ(single.failure, SimFailure::not_crossed);
  EXPECT_EQ(single.final_assembly, p.trajectory.crossing.start_assembly);  // it stayed in its start assembly mode
  // README "What the simulator shows": the joints track while the platform turns back: the same joint angles close in
  // the other assembly mode, so the joint error ends small while the platform is far away.
  EXPECT_LT(single.final_joint_error, 1e-3);
  EXPECT_GT(single.final_error, 0.1);
}

TEST(Simulate, WithoutATorqueLimitTheSingleModelCommandsOrdersOfMagnitudeMore) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  o.law.torque_limit = INFINITY;
  auto near_peak = [&](ControllerKind k) {  // peak |τ_cmd| where cond(A) > threshold
    o.law.kind = k;
    std::vector<SimLogRow> log;
    replay(r, r, ref, o, &log);
    double m = 0;
    for (const SimLogRow& row : log)
      if (row.cond_a > r.control.cond_threshold) m = std::max(m, row.tau_cmd.cwiseAbs().maxCoeff());
    return m;
  };
  const double multi = near_peak(ControllerKind::multi_model), single = near_peak(ControllerKind::single_model);
  EXPECT_GT(single, 100 * multi) << "single " << single << " multi " << multi;
  RecordProperty("near_crossing_peak_single", std::to_string(single));
  RecordProperty("near_crossing_peak_multi", std::to_string(multi));
}

TEST(Simulate, SampledPlantsMultiModelBeatsSingleModel) {
  // 200 plants drawn from the identification uncertainty (seed 1), same plants for both laws.
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  PlantSpec spec = parse_plant_spec("sampled").value;
  SimOptions o = sim_options(r);
  const TrialsSummary multi = trials_of(r, spec, ref, o, 200, 1, 2);
  o.law.kind = ControllerKind::single_model;
  const TrialsSummary single = trials_of(r, spec, ref, o, 200, 1, 2);
  // Disjoint Wilson 95 % intervals: the difference is not sampling noise.
  EXPECT_GT(multi.ci.lo, single.ci.hi) << multi.successes << " vs " << single.successes;
  RecordProperty("multi_validated", std::to_string(multi.successes));
  RecordProperty("single_validated", std::to_string(single.successes));
}

TEST(Simulate, RandomCrossingsWithModelErrors) {
  const Robot r = ifma();
  const std::vector<PlanRequest> problems = generate_problems(r, 6, 7);
  ASSERT_EQ(problems.size(), 6u);
  int multi_ok = 0, single_ok = 0;
  for (const PlanRequest& rq : problems) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    ASSERT_TRUE(p.ok()) << p.error.message;
    const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.value.trajectory);
    SimOptions o = sim_options(r);
    EXPECT_TRUE(replay(r, r, ref, o).validated) << "nominal plant";
    multi_ok += replay(r, scaled_plant(r), ref, o).validated;
    o.law.kind = ControllerKind::single_model;
    single_ok += replay(r, scaled_plant(r), ref, o).validated;
  }
  EXPECT_EQ(multi_ok, 6);
  EXPECT_LT(single_ok, multi_ok);
  RecordProperty("single_validated_of_6", std::to_string(single_ok));
}

TEST(Simulate, HalvingTheStepChangesTheFinalStateByFarLessThanTheTolerance) {
  // Convergence of RK4 at the default step (0.5 ms at 0.05 rad/s friction smoothing): the verdict
  // depends on the final error at 1 mm, so 1e-6 m (1/1000 of it) is the accuracy we need.
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  EXPECT_EQ(auto_substeps(o), 2);  // 0.5 ms (README convergence study: 1 ms is not converged on random crossings)
  std::vector<SimLogRow> coarse, fine;
  for (auto* plant : {new Robot(r), new Robot(scaled_plant(r))}) {
    o.substeps = 2;
    replay(r, *plant, ref, o, &coarse);
    o.substeps = 4;
    replay(r, *plant, ref, o, &fine);
    ASSERT_EQ(coarse.size(), fine.size());
    EXPECT_LT((coarse.back().x - fine.back().x).norm(), 1e-6);
    delete plant;
  }
}

TEST(Simulate, SharperPlantFrictionLeavesTheRobotStuckFurtherFromTheGoal) {
  // The controller compensates tanh(q̇ / 0.05) · fs; a plant with sharper Coulomb friction is
  // under-compensated at low speed and sticks before the goal (README, "Friction").
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  const SimReport matched = replay(r, r, ref, o);
  o.plant_friction_smoothing = 0.005;
  const SimReport sharp = replay(r, r, ref, o);
  EXPECT_TRUE(sharp.crossed);
  EXPECT_GT(sharp.final_error, 5 * matched.final_error);
  RecordProperty("final_error_sharp_friction", std::to_string(sharp.final_error));
}

namespace {
// The same three poses with a degree-5 polynomial per axis: x, ẋ at both ends and x(ts) (five
// conditions), the sixth coefficient at minimum ∫‖ẍ‖² as the planner does, and no condition on
// w_p at ts.
CrossingPolynomial degree5_through(const Plan& ex) {
  CrossingPolynomial q;
  q.ts = ex.trajectory.poly.ts, q.tscale = ex.trajectory.poly.tscale, q.tf = ex.trajectory.poly.tf;
  const double w0 = -q.ts / q.tscale, w1 = (q.tf - q.ts) / q.tscale;
  Eigen::Matrix<double, 5, 6> m;
  Eigen::Matrix<double, 6, 6> hess;  // ∫ ẍ² dw in w: c_j c_k j(j-1) k(k-1) w^(j+k-4)
  for (int k = 0; k < 6; ++k) {
    m(0, k) = std::pow(w0, k);
    m(1, k) = k * std::pow(w0, std::max(0, k - 1));
    m(2, k) = k == 0;
    m(3, k) = std::pow(w1, k);
    m(4, k) = k * std::pow(w1, std::max(0, k - 1));
    for (int j = 0; j < 6; ++j) {
      const int e = j + k - 3;
      hess(j, k) = j < 2 || k < 2 ? 0.0 : j * (j - 1) * k * (k - 1) * (std::pow(w1, e) - std::pow(w0, e)) / e;
    }
  }
  // KKT system of min cᵀ H c subject to M c = rhs.
  Eigen::Matrix<double, 11, 11> kkt = Eigen::Matrix<double, 11, 11>::Zero();
  kkt.topLeftCorner<6, 6>() = 2 * hess;
  kkt.topRightCorner<6, 5>() = m.transpose();
  kkt.bottomLeftCorner<5, 6>() = m;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, 11, 1> rhs = Eigen::Matrix<double, 11, 1>::Zero();
    rhs.tail<5>() << ex.request.start[axis], 0, ex.request.singular[axis], ex.request.end[axis], 0;
    const Eigen::Matrix<double, 11, 1> sol = kkt.fullPivLu().solve(rhs);
    (axis == 0 ? q.cx : q.cy) = sol.head<6>();
  }
  return q;
}
}  // namespace

TEST(Simulate, ADegreeFiveTrajectoryViolatesTheCriterion) {
  // The bundled poses crossed at ts = 0.4 s (at 0.5 s the example is symmetric in y and a
  // degree-5 path happens to meet t_sᵀẍ ≈ 0 almost exactly).
  const Robot r = ifma();
  PlanRequest rq;
  rq.t_cross = 0.4;
  const Result<Plan, PlanFailure> planned = plan(r, rq);
  ASSERT_TRUE(planned.ok()) << planned.error.message;
  const Plan& ex = planned.value;
  const CrossingPolynomial q = degree5_through(ex);
  EXPECT_NEAR((q.derivative(0, 0) - ex.request.start).norm(), 0, 1e-12);
  EXPECT_NEAR((q.derivative(q.ts, 0) - ex.request.singular).norm(), 0, 1e-12);
  EXPECT_NEAR((q.derivative(q.tf, 0) - ex.request.end).norm(), 0, 1e-12);
  EXPECT_NEAR(q.derivative(0, 1).norm(), 0, 1e-12);
  EXPECT_NEAR(q.derivative(q.tf, 1).norm(), 0, 1e-12);
  // The crossing criterion does not hold: w_p = m3 ẍ ≠ 0 at ts, also along t_s (eq. 7).
  const Vec2 acc_ts = q.derivative(q.ts, 2);
  const double along_ts = std::abs(ex.trajectory.crossing.null_direction.dot(acc_ts));
  EXPECT_GT(along_ts, 0.1);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(Trajectory{q, r.working_mode, {}});
  SimOptions o = sim_options(r);
  const SimReport multi = replay(r, r, ref, o);
  o.law.kind = ControllerKind::single_model;
  o.law.torque_limit = INFINITY;
  const SimReport single = replay(r, r, ref, o);
  // What the simulator shows (README): the multi-model law still crosses (the reduced model
  // ignores w_p near the locus and the platform coasts through); the single model's command
  // explodes.
  EXPECT_TRUE(multi.validated) << to_string(multi.failure);
  EXPECT_GT(single.peak_commanded.maxCoeff(), 100 * multi.peak_commanded.maxCoeff());
  RecordProperty("deg5_xdd_ts", std::to_string(acc_ts.norm()));
  RecordProperty("deg5_ts_xdd_ts", std::to_string(along_ts));
}

// ---------------------------------------------------------------------------------------------
// Monte Carlo machinery

TEST(Trials, ResultsDoNotDependOnTheNumberOfJobs) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  const TrialsSummary a = trials_of(r, spec, ref, sim_options(r), 16, 42, 1);
  const TrialsSummary b = trials_of(r, spec, ref, sim_options(r), 16, 42, 2);
  ASSERT_EQ(a.reports.size(), b.reports.size());
  for (size_t i = 0; i < a.reports.size(); ++i) {
    EXPECT_EQ(a.reports[i].final_error, b.reports[i].final_error);
    EXPECT_EQ(a.plant_dynamics[i].m3, b.plant_dynamics[i].m3);
    EXPECT_EQ(a.plant_geometry[i].l2, b.plant_geometry[i].l2);
  }
  EXPECT_EQ(a.successes, b.successes);
}

TEST(Trials, SampledPlantsFollowTheUncertaintyTruncatedAtThreeSigma) {
  const Robot r = ifma();
  const PlantSpec spec = parse_plant_spec("sampled").value;
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double z = (make_plant(r, spec, 3, i).dynamics.m3 - r.dynamics.m3) / r.uncertainty.m3;
    ASSERT_LE(std::abs(z), 3.0);
    sum += z;
    sum2 += z * z;
  }
  // Mean 0 ± 4 standard errors (1/√n); variance of N(0,1) truncated at 3σ is 0.9733 ± 4·√(2/n).
  EXPECT_NEAR(sum / n, 0.0, 4 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 0.9733, 4 * std::sqrt(2.0 / n));
  EXPECT_NE(make_plant(r, spec, 3, 0).dynamics.m3, make_plant(r, spec, 3, 1).dynamics.m3);
  EXPECT_EQ(make_plant(r, spec, 3, 5).dynamics.fv2, make_plant(r, spec, 3, 5).dynamics.fv2);
}

TEST(Trials, WilsonIntervalMatchesPublishedValues) {
  // Wilson (1927) / Newcombe (1998) table: 0/10 -> [0, 0.2775], 5/10 -> [0.2366, 0.7634],
  // 81/263 -> [0.2553, 0.3662].
  Interval i = wilson_interval(0, 10);
  EXPECT_NEAR(i.lo, 0.0, 1e-4);
  EXPECT_NEAR(i.hi, 0.2775, 1e-4);
  i = wilson_interval(5, 10);
  EXPECT_NEAR(i.lo, 0.2366, 1e-4);
  EXPECT_NEAR(i.hi, 0.7634, 1e-4);
  i = wilson_interval(81, 263);
  EXPECT_NEAR(i.lo, 0.2553, 1e-4);
  EXPECT_NEAR(i.hi, 0.3662, 1e-4);
}

TEST(Trials, PlantSpecParsing) {
  const Result<PlantSpec, SimError> s = parse_plant_spec("scaled:m3=1.1,zz=1.05,fs1=0.95,fv=1.05");
  ASSERT_TRUE(s.ok()) << s.error.message;
  EXPECT_EQ(s.value.factors.m3, 1.1);
  EXPECT_EQ(s.value.factors.zz1, 1.05);
  EXPECT_EQ(s.value.factors.zz2, 1.05);
  EXPECT_EQ(s.value.factors.fs1, 0.95);
  EXPECT_EQ(s.value.factors.fs2, 1.0);
  for (const char* bad : {"scaled:", "scaled:m4=1", "scaled:m3=-1", "scaled:m3=x", "scaled:m3", "sampledx", "scaled:m3=nan",
                          "scaled:m3=1.1,m3=0.9", "scaled:zz=1.1,zz1=1.2", "scaled:m3=1.1,m3"}) {
    const Result<PlantSpec, SimError> b = parse_plant_spec(bad);
    EXPECT_FALSE(b.ok()) << bad;
    EXPECT_EQ(b.error.field, "PlantSpec");
    EXPECT_EQ(b.error.kind, SimError::bad_option);
  }
}

// ---------------------------------------------------------------------------------------------
// The library's checks of a replay (formerly fivebar-sim's): options, and the recorded trajectory
// against the robot.

TEST(Simulate, OptionsAreValidated) {
  const Robot r = ifma();
  EXPECT_TRUE(validate(sim_options(r)).ok());
  struct Case {
    void (*change)(SimOptions&);
    const char* field;
    const char* text;
  };
  const Case cases[] = {
      {[](SimOptions& o) { o.law.cond_threshold = 0.5; }, "CtcOptions::cond_threshold", "0.5 must be > 1"},
      {[](SimOptions& o) { o.law.torque_limit = 0; }, "CtcOptions::torque_limit", "must be > 0"},
      {[](SimOptions& o) { o.sensing_rate = 625; }, "SimOptions::sensing_rate", "sensing_rate / control_rate = 2.5 must be an integer"},
      {[](SimOptions& o) { o.sensing_rate = 250 * 65; }, "SimOptions::sensing_rate", "must be an integer in 1..64"},
      {[](SimOptions& o) { o.hold = -1; }, "SimOptions::hold", "[0, 3600]"},
      {[](SimOptions& o) { o.tolerance = NAN; }, "SimOptions::tolerance", "must be > 0"},
      {[](SimOptions& o) { o.substeps = 1001; }, "SimOptions::substeps", "1..1000"},
      {[](SimOptions& o) { o.encoder_resolution = 0.2; }, "SimOptions::encoder_resolution", "[1e-9, 0.1)"},
      // A denormal count made q / count overflow: the replay "diverged" instead of refusing.
      {[](SimOptions& o) { o.encoder_resolution = 1e-320; }, "SimOptions::encoder_resolution", "must be 0 (ideal) or"},
      // The crossing monitor's dynamic check (on in sim_options): its window, rate and ratio.
      {[](SimOptions& o) { o.monitor.fit_sigmas = 0; }, "MonitorOptions::fit_sigmas", "(0, 100]"},
      {[](SimOptions& o) { o.monitor.id_top = 0.001; }, "MonitorOptions::id_top", "(band, 1]"},
      {[](SimOptions& o) { o.monitor.verify_every = 0; }, "MonitorOptions::verify_every", "1..1000"},
      {[](SimOptions& o) { o.monitor.verify_end = 0.01; }, "MonitorOptions::verify_end", "0 <= start < end <= 10"},
      {[](SimOptions& o) { o.monitor.verify_ratio = NAN; }, "MonitorOptions::verify_ratio", "finite ratio > 1"},
      {[](SimOptions& o) { o.monitor.verify = false, o.monitor.require_confirmation = true; }, "MonitorOptions::require_confirmation", "needs the dynamic check"},
      {[](SimOptions& o) { o.monitor.coulomb_smoothing = -1; }, "MonitorOptions::coulomb_smoothing", "[0, 10]"},
  };
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  for (const Case& c : cases) {
    SimOptions o = sim_options(r);
    c.change(o);
    const Result<void, SimError> v = validate(o);
    EXPECT_EQ(v.error.kind, SimError::bad_option) << c.field;
    EXPECT_EQ(v.error.field, c.field);
    EXPECT_NE(v.error.message.find(c.text), std::string::npos) << v.error.message;
    EXPECT_EQ(simulate(r, r, ref, o).error.field, c.field);  // simulate and run_trials refuse alike
    EXPECT_EQ(run_trials(r, parse_plant_spec("sampled").value, ref, o, 2, 1, 1).error.field, c.field);
  }
  EXPECT_EQ(run_trials(r, parse_plant_spec("sampled").value, ref, sim_options(r), 0, 1, 1).error.field, "trials");
}

// A replay's length is bounded before it starts (a log of 3.6e9 rows would not fit in memory).
TEST(Simulate, ReplayLengthIsBounded) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  std::vector<SimLogRow> log;
  o.hold = 3600, o.sensing_rate = 1e6, o.control_rate = 1e6 / 64;  // ~3.6e9 periods
  Result<SimReport, SimError> s = simulate(r, r, ref, o);
  EXPECT_EQ(s.error.field, "SimOptions::hold");
  EXPECT_NE(s.error.message.find("more than 1e+08"), std::string::npos) << s.error.message;
  // Monte Carlo alike (its trials were default reports, "0/N validated", before it checked).
  EXPECT_EQ(run_trials(r, parse_plant_spec("sampled").value, ref, o, 3, 1, 1).error.field, "SimOptions::hold");
  o.hold = 10;  // 1.1e7 periods: a replay, but more log rows than kMaxLogRows
  EXPECT_EQ(simulate(r, r, ref, o, &log).error.field, "SimOptions::log");
  EXPECT_TRUE(log.empty());
  o.hold = 0.5, o.sensing_rate = 1000, o.control_rate = 250;
  ASSERT_TRUE(simulate(r, r, ref, o, &log).ok());
  EXPECT_EQ(log.size(), static_cast<size_t>(std::lround((p.trajectory.duration() + 0.5) * 1000)) + 1);
}

TEST(Reference, RecordedTrajectoryMustFitTheRobot) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  RecordedTrajectory rec;
  sample(r, p.trajectory, 250.0, rec.samples);
  rec.has_joint_columns = true;
  rec.working_mode = p.trajectory.mode;
  rec.polynomial = p.trajectory.poly;
  rec.crossing = p.trajectory.crossing;
  const Result<ReferenceTrajectory, SimError> ok = make_reference(r, rec, 1000);
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  ASSERT_NE(ok.value.crossing(), nullptr);  // the replay judges against the recorded crossing
  EXPECT_EQ(ok.value.crossing()->end_assembly, p.trajectory.crossing.end_assembly);
  // Another working mode recorded than the robot's.
  RecordedTrajectory other = rec;
  other.working_mode = WorkingMode{-1, +1};
  Result<ReferenceTrajectory, SimError> e = make_reference(r, other, 1000);
  EXPECT_EQ(e.error.kind, SimError::bad_trajectory);
  EXPECT_NE(e.error.message.find("was planned in working mode -+"), std::string::npos) << e.error.message;
  // A recorded crossing that this robot's path does not make.
  other = rec;
  Crossing swapped = p.trajectory.crossing;
  std::swap(swapped.start_assembly, swapped.end_assembly);
  other.crossing = swapped;
  e = make_reference(r, other, 1000);
  EXPECT_NE(e.error.message.find("records a crossing from assembly mode -1 to +1"), std::string::npos) << e.error.message;
  // Joint columns of another robot: the first sample that differs, by index.
  Robot longer = r;
  longer.geometry.l1 += 0.002;
  e = make_reference(longer, rec, 1000);
  EXPECT_EQ(e.error.index, 0);
  EXPECT_NE(e.error.message.find("planned for another robot or working mode"), std::string::npos) << e.error.message;
  // Samples only (a CSV): no crossing recorded, the verdict counts the reference's own sign changes.
  RecordedTrajectory csv;
  csv.samples = rec.samples;
  const Result<ReferenceTrajectory, SimError> s = make_reference(r, csv, 1000);
  ASSERT_TRUE(s.ok()) << s.error.message;
  EXPECT_EQ(s.value.crossing(), nullptr);
  const SimReport a = replay(r, r, s.value, sim_options(r)), b = replay(r, r, ok.value, sim_options(r));
  EXPECT_EQ(a.planned_crossings, b.planned_crossings);
  EXPECT_EQ(a.planned_final_assembly, b.planned_final_assembly);
  EXPECT_TRUE(a.validated && b.validated);
}

// --- exact friction with stiction (README "Friction and the integration step") ---
namespace {
PlantState at_rest(const Robot& r, const Vec2& x) {
  PlantState s;
  s.x = x;
  EXPECT_TRUE(inverse_kinematics(r.geometry, r.working_mode, x).ok());
  return s;
}
Vec2 joints(const Robot& r, const PlantState& s) { return inverse_kinematics(r.geometry, r.working_mode, s.x).pose.q; }
}  // namespace

TEST(Friction, AStuckRobotStaysStuckBelowTheBreakawayTorqueAndSlipsAboveIt) {
  const Robot r = ifma();  // breakaway 3.38 / 3.39 N·m (robot file), fs 2.94 / 2.95
  const Plant plant(r, plant_friction(r, FrictionModel::coulomb, 0));
  const Vec2 x0(0.0, 0.25);
  // At rest with both joints stuck, the holding torque is the applied torque itself (q̇ = 0, so
  // q̈ = G(τ - τ_f) = 0 needs τ_f = τ): 0.99 of the breakaway on both joints moves nothing.
  PlantState s = at_rest(r, x0);
  const Vec2 below(0.99 * r.friction.fs_static1, -0.99 * r.friction.fs_static2);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.advance(s, below, 1e-3));
  EXPECT_EQ(s.slip[0], 0);
  EXPECT_EQ(s.slip[1], 0);
  EXPECT_LT((s.x - x0).norm(), 1e-15);
  // 1.01 of the breakaway on joint 1 only: it slips the way of the torque; joint 2 needs to hold
  // only the coupling torque, well below its breakaway, and its angle does not move.
  s = at_rest(r, x0);
  const Vec2 q0 = joints(r, s);
  const Vec2 above(1.01 * r.friction.fs_static1, 0.0);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(plant.advance(s, above, 1e-3));
  EXPECT_EQ(s.slip[0], 1);
  EXPECT_EQ(s.slip[1], 0);
  const Vec2 q1 = joints(r, s);
  EXPECT_GT(q1.x() - q0.x(), 1e-5);      // moved forwards
  EXPECT_LT(std::abs(q1.y() - q0.y()), 1e-9);  // held
}

TEST(Friction, ASlippingJointStopsAtALocatedInstantAndTheResultConvergesWithTheStep) {
  // Joint 2 held, joint 1 launched at 1 rad/s with no torque: friction stops it; the stop is an
  // event located by bisection, so with Coulomb friction the final pose converges like RK4 between
  // smooth pieces (order 4) as the step halves. The Stribeck curve adds a feature 0.02 rad/s wide
  // that the stopping joint crosses in ~0.2 ms, inside the last step: its error is first order,
  // and at the 1 ms default still 10× below the 10 µm the convergence study asks.
  const Robot r = ifma();
  const Vec2 x0(0.0, 0.25);
  const Pose p0 = inverse_kinematics(r.geometry, r.working_mode, x0).pose;
  const Mat2 k = matrix_k(matrix_a(p0), matrix_b(r.geometry, p0));
  auto run = [&](FrictionModel m, double h) {
    const Plant plant(r, plant_friction(r, m, 0));
    PlantState s = at_rest(r, x0);
    s.v = k.fullPivLu().solve(Vec2(1.0, 0.0));  // q̇ = K v = (1, 0)
    s.slip[0] = 1;
    int switches = 0;
    for (double t = 0; t < 0.2 - 1e-12; t += h) EXPECT_TRUE(plant.advance(s, Vec2::Zero(), h, nullptr, &switches));
    EXPECT_GE(switches, 1);
    EXPECT_EQ(s.slip[0], 0) << "the joint should have stopped and stuck";
    EXPECT_EQ(s.v.norm(), 0.0);
    return s.x;
  };
  for (FrictionModel m : {FrictionModel::coulomb, FrictionModel::stribeck}) {
    const Vec2 ref = run(m, 1.25e-4);
    const double ea = (run(m, 4e-3) - ref).norm(), ec = (run(m, 1e-3) - ref).norm();
    RecordProperty(std::string("error_1ms_") + to_string(m), std::to_string(ec));
    if (m == FrictionModel::coulomb) {
      EXPECT_LT(ec, 1e-9);
      EXPECT_GT(ea / ec, 50.0) << ea << " " << ec;  // order 4 would be 256; 50 leaves room for the located stop
    } else {
      EXPECT_LT(ec, 2e-6) << ea << " " << ec;
    }
  }
}

TEST(Trials, OneTrialAloneIsTheSameRunAsInTheMonteCarloWithVelocityNoise) {
  // fivebar-sim --trial I must replay trial I exactly, sensor noise included (trial_options).
  const Robot r = ifma();
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(example_plan(r).trajectory);
  const SimOptions o = with_profile(sim_options(r), PlantProfile::realistic);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  const Result<TrialsSummary, SimError> mc = run_trials(r, spec, ref, o, 4, 5, 2);
  ASSERT_TRUE(mc.ok());
  for (long i : {0L, 3L}) {
    const SimReport alone = simulate(r, make_plant(r, spec, 5, i), ref, trial_options(o, 5, i)).value;
    EXPECT_EQ(alone.final_error, mc.value.reports[static_cast<size_t>(i)].final_error) << "trial " << i;
    EXPECT_EQ(alone.rms_joint_error, mc.value.reports[static_cast<size_t>(i)].rms_joint_error);
  }
  // and the noise is there: another stream gives another run
  SimOptions other = trial_options(o, 5, 3);
  other.noise_seed += 1;
  EXPECT_NE(simulate(r, make_plant(r, spec, 5, 3), ref, other).value.rms_joint_error, mc.value.reports[3].rms_joint_error);
}

TEST(Trials, ProgressChangesNothingAndEndsAtTheTotal) {
  // README "Progress": every report from the calling thread, counts that only grow, the last one
  // complete; the same summary with or without it, for any jobs.
  const Robot r = ifma();
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(example_plan(r).trajectory);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  const TrialsSummary plain = trials_of(r, spec, ref, sim_options(r), 12, 4, 1);
  for (int jobs : {1, 3}) {
    std::vector<TrialsProgress> seen;
    const std::thread::id caller = std::this_thread::get_id();
    bool same_thread = true;
    const ProgressCallback<TrialsProgress> cb{[&](const TrialsProgress& p) {
                                                seen.push_back(p);
                                                same_thread = same_thread && std::this_thread::get_id() == caller;
                                              },
                                              0.0};
    const Result<TrialsSummary, SimError> t = run_trials(r, spec, ref, sim_options(r), 12, 4, jobs, cb);
    ASSERT_TRUE(t.ok());
    EXPECT_TRUE(same_thread);
    ASSERT_FALSE(seen.empty());
    for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].done, seen[i - 1].done);
    EXPECT_EQ(seen.back().done, 12);
    EXPECT_EQ(seen.back().total, 12);
    EXPECT_EQ(seen.back().successes, plain.successes);
    for (size_t i = 0; i < plain.reports.size(); ++i)
      EXPECT_EQ(t.value.reports[i].final_error, plain.reports[i].final_error) << "jobs " << jobs << ", trial " << i;
  }
}

// README "Limits": the true plant's motion against the model robot's limits, at every sensing
// instant: joint velocity and task speed in the effort part, the joint ranges in the safe part.
TEST(Simulate, TheTruePlantIsJudgedAgainstTheRobotsLimits) {
  Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  const SimReport free = replay(r, r, ref, o);
  EXPECT_EQ(free.peak_qd, Vec2::Zero());  // no limits: not measured
  r.limits.joint_velocity = {100.0, 100.0};
  const SimReport rep = replay(r, r, ref, o);
  EXPECT_TRUE(rep.validated);
  EXPECT_TRUE(rep.passed(VerdictPart::effort));
  // The nominal plant follows the plan: as in BundledCrossingIsValidatedOnTheNominalPlant, the
  // velocity estimate's lag (T/2) and the torque held for T each cost at most q̈_max T/2 of joint
  // speed, so the peaks differ by at most q̈_max T (measured: 1.334 against 1.324 rad/s).
  const double planned = peak_qd(r, p);
  std::vector<Sample> samples;
  sample(r, p.trajectory, 1000.0, samples);
  double qdd_max = 0;
  for (const Sample& x : samples) qdd_max = std::max(qdd_max, x.qdd.cwiseAbs().maxCoeff());
  EXPECT_NEAR(rep.peak_qd.maxCoeff(), planned, qdd_max / o.control_rate);
  EXPECT_GT(rep.peak_speed, 0.0);
  RecordProperty("plant_peak_qd", std::to_string(rep.peak_qd.maxCoeff()));
  RecordProperty("planned_peak_qd", std::to_string(planned));
  // A limit just below the plant's peak breaks the effort part (not the validation).
  const int j = rep.peak_qd[0] > rep.peak_qd[1] ? 0 : 1;
  r.limits.joint_velocity[j] = rep.peak_qd[j] * (1 - 1e-9);
  const SimReport over = replay(r, r, ref, o);
  EXPECT_TRUE(over.over_velocity);
  EXPECT_FALSE(over.passed(VerdictPart::effort));
  EXPECT_TRUE(over.validated);
  r.limits.joint_velocity[j] = rep.peak_qd[j] * (1 + 1e-9);
  EXPECT_TRUE(replay(r, r, ref, o).passed(VerdictPart::effort));
  r.limits.task_speed = 0.5 * rep.peak_speed;
  EXPECT_TRUE(replay(r, r, ref, o).over_speed);
  // A joint range the path leaves: unsafe, failure joint_range.
  r.limits = Limits{};
  Sample s0;
  sample_at(r, p.trajectory, 0.0, s0);
  r.limits.joint_min = {s0.q[0] - 0.01, -3.0};
  r.limits.joint_max = {s0.q[0] + 0.01, 3.0};
  const SimReport ranged = replay(r, r, ref, o);
  EXPECT_TRUE(ranged.out_of_range);
  EXPECT_LT(ranged.min_range_margin[0], 0.0);
  EXPECT_FALSE(ranged.passed(VerdictPart::safe));
  EXPECT_EQ(ranged.failure, SimFailure::joint_range);
  EXPECT_FALSE(ranged.validated);
}

// ---------------------------------------------------------------------------------------------
// Energy account and the dead centre (docs/simulation.md, "Energy audit")

namespace {
// Runs of the energy tests: generated crossings (seed 7) on sampled plants, one plant model each.
struct EnergyRun {
  SimReport report;
  double work = 0;  // J, |actuator work| + |friction work|
};
EnergyRun energy_run(const Robot& r, const PlanRequest& rq, long plant, FrictionModel f, int substeps = 0) {
  const Result<Plan, PlanFailure> p = plan(r, rq);
  EXPECT_TRUE(p.ok()) << p.error.message;
  SimOptions o = sim_options(r);
  o.plant_friction = f;
  o.substeps = substeps;
  EnergyRun e;
  e.report = replay(r, make_plant(r, parse_plant_spec("sampled").value, 11, plant),
                    ReferenceTrajectory::from_trajectory(p.value.trajectory), o);
  e.work = std::abs(e.report.energy.actuator_work) + std::abs(e.report.energy.friction_work);
  return e;
}
}  // namespace

TEST(Energy, TheWorkEnergyBalanceClosesAndNoSwitchJumpsTheKineticEnergy) {
  // E_k(end) − E_k(0) = actuator work + friction work, each integrated with the RK4 stages: the
  // residual is the integrator's error, O(h⁴) between located switches, so halving the step
  // divides it by ~16 (≥ 6 asked: the switches located to 1e-12 of a step add a little). No mode
  // switch or drift correction may change E_k at an instant (jumps), and friction never adds
  // energy. 12 generated crossings × 2 sampled plants × the three plant friction models.
  const Robot r = ifma();
  const std::vector<PlanRequest> problems = generate_problems(r, 12, 7);
  double worst = 0;
  long runs = 0;
  for (FrictionModel f : {FrictionModel::coulomb, FrictionModel::stribeck, FrictionModel::tanh}) {
    for (size_t i = 0; i < problems.size(); ++i) {
      for (long k = 0; k < 2; ++k) {
        const EnergyRun e = energy_run(r, problems[i], k, f);
        const EnergyAudit& a = e.report.energy;
        ASSERT_TRUE(a.available);
        EXPECT_EQ(a.jumps, 0) << to_string(f) << " problem " << i << " plant " << k << ", largest " << a.max_jump << " J";
        EXPECT_LE(a.max_jump, Plant::kJumpTolerance + 1e-9 * a.peak_kinetic);
        EXPECT_LE(a.friction_work, 0.0);
        EXPECT_GT(a.actuator_work, 0.0);
        // The plant ends at rest (hold of 0.5 s): most of the actuator work went into friction.
        EXPECT_LT(a.kinetic_end, 1e-3 * a.actuator_work);
        EXPECT_LT(std::abs(a.residual()), 1e-5 * e.work) << to_string(f) << " problem " << i << " plant " << k;
        worst = std::max(worst, std::abs(a.residual()) / e.work);
        ++runs;
      }
    }
  }
  RecordProperty("worst_relative_residual", std::to_string(worst));
  RecordProperty("runs", std::to_string(runs));
  // Order of the residual: the same run at half the step.
  for (FrictionModel f : {FrictionModel::coulomb, FrictionModel::tanh}) {
    const EnergyRun a = energy_run(r, problems[0], 0, f, f == FrictionModel::tanh ? 2 : 1);
    const EnergyRun b = energy_run(r, problems[0], 0, f, f == FrictionModel::tanh ? 4 : 2);
    EXPECT_GT(std::abs(a.report.energy.residual()), 6 * std::abs(b.report.energy.residual())) << to_string(f);
  }
}

TEST(Friction, AJointThatStopsOnTheType2LocusSlipsOnAndThePlatformCrosses) {
  // The dead centre: at the locus the distal links are aligned and K has a null direction t_s, so
  // the platform can move along it while both joints are at rest. With joint 1 stuck and joint 2
  // slipping, q̇2 = K₂ v passes through zero right there. Holding both joints would stop the
  // platform at once, which bounded friction cannot do: joint 2 must slip on, and the platform
  // crosses, losing energy only through the joints' friction work (finite power).
  const Robot r = ifma();
  const Plant plant(r, plant_friction(r, FrictionModel::coulomb, 0));
  const Vec2 xs(0.0553109645, 0.2);  // on the locus (NOTES: x ≈ 0.0553 at y = 0.2)
  const Pose ps = inverse_kinematics(r.geometry, r.working_mode, xs).pose;
  const Vec2 ts = null_direction(matrix_a(ps));
  const Mat2 ks = matrix_k(matrix_a(ps), matrix_b(r.geometry, ps));
  ASSERT_LT((ks * ts).norm(), 1e-6 * ks.norm());
  // Start 2 mm before the locus along t_s at 0.2 m/s with joint 1 held: v is chosen in null(K₁)
  // there (joint 1 at rest), so joint 2 slips and decelerates to zero at the locus.
  PlantState s;
  s.x = xs - 0.002 * ts;
  const Pose p0 = inverse_kinematics(r.geometry, r.working_mode, s.x).pose;
  const Mat2 k0 = matrix_k(matrix_a(p0), matrix_b(r.geometry, p0));
  Vec2 n1(-k0(0, 1), k0(0, 0));  // K₁ n1 = 0
  n1.normalize();
  if (n1.dot(ts) < 0) n1 = -n1;
  s.v = 0.2 * n1;
  const double qd2 = (k0 * s.v).y();
  s.slip[0] = 0;
  s.slip[1] = qd2 > 0 ? 1 : -1;
  const int sign0 = assembly_sign(p0);
  PlantWork w;
  int switches = 0;
  const double e0 = plant.kinetic_energy(s, plant.evaluate(s, Vec2::Zero()));
  bool crossed = false;
  double e_prev = e0, min_ratio = 1;
  for (int k = 0; k < 400; ++k) {  // 40 ms, τ = 0, steps of 0.1 ms (the balance to 1e-9 below)
    ASSERT_TRUE(plant.advance(s, Vec2::Zero(), 1e-4, nullptr, &switches, &w));
    const Pose p = inverse_kinematics(r.geometry, r.working_mode, s.x).pose;
    crossed = crossed || assembly_sign(p) == -sign0;
    const double e = plant.kinetic_energy(s, plant.evaluate(s, Vec2::Zero()));
    // Friction power is at most Σ breakaway·|q̇| + fv q̇²: over 0.1 ms a fraction of E_k, never all.
    min_ratio = std::min(min_ratio, e / e_prev);
    e_prev = e;
  }
  EXPECT_TRUE(crossed) << "the platform stopped on the locus";
  EXPECT_GE(switches, 1) << "joint 2 should have reached q̇ = 0 at the locus";
  EXPECT_EQ(w.jumps, 0);
  EXPECT_GT(min_ratio, 0.9) << "kinetic energy fell by a tenth in 0.1 ms";
  EXPECT_GT(s.v.norm(), 0.02) << "the platform came to rest within 40 ms";
  const double e1 = plant.kinetic_energy(s, plant.evaluate(s, Vec2::Zero()));
  // RK4 at 0.1 ms: the residual is ~1e-4 of the 6e-10 J measured at 1 ms (order 4).
  EXPECT_NEAR(e1 - e0, w.friction, 1e-9 * e0) << "the only work is friction's (τ = 0)";
  EXPECT_LT(w.friction, 0.0);
}

TEST(Friction, TheDeadCentreExampleCrossesAndEndsAtTheGoal) {
  // Generated crossing p0 of seed 7 on the nominal plant with exact Coulomb friction: the product
  // once stopped it on the singular set 110 mm short (an impulsive stop). It crosses, and the final
  // error is the same at 1, 2 and 4 steps per millisecond to 1e-9 m (located switches, RK4).
  const Robot r = ifma();
  const PlanRequest rq = generate_problems(r, 2, 7)[0];
  const Result<Plan, PlanFailure> p = plan(r, rq);
  ASSERT_TRUE(p.ok());
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.value.trajectory);
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  double first = -1;
  for (int n : {1, 2, 4}) {
    o.substeps = n;
    const SimReport rep = replay(r, r, ref, o);
    EXPECT_TRUE(rep.crossed) << n;
    EXPECT_EQ(rep.energy.jumps, 0);
    EXPECT_LT(rep.final_error, 1e-3) << n;
    if (first < 0) first = rep.final_error;
    EXPECT_NEAR(rep.final_error, first, 1e-9) << n;
    RecordProperty("final_error_" + std::to_string(n), std::to_string(rep.final_error));
  }
}

TEST(Friction, AMovingStateLabelledStuckSlipsAndKeepsItsEnergy) {
  // An embedder's state with a velocity but the default modes {0, 0} ("a plant at rest starts
  // stuck"): holding both joints would need the platform at rest, so the plant does not stop it
  // by projection; both joints slip their way and the energy falls only by friction work.
  const Robot r = ifma();
  const Plant plant(r, plant_friction(r, FrictionModel::coulomb, 0));
  PlantState s = at_rest(r, Vec2(0.0, 0.25));
  s.v = Vec2(0.2, 0.0);
  const double e0 = plant.kinetic_energy(s, plant.evaluate(s, Vec2::Zero()));
  PlantWork w;
  ASSERT_TRUE(plant.advance(s, Vec2::Zero(), 1e-4, nullptr, nullptr, &w));
  EXPECT_NE(s.slip[0], 0);
  EXPECT_NE(s.slip[1], 0);
  EXPECT_EQ(w.jumps, 0);
  const double e1 = plant.kinetic_energy(s, plant.evaluate(s, Vec2::Zero()));
  // 0.1 ms of Coulomb friction (≤ 3.4 N·m per joint at |q̇| ≲ 1.5 rad/s) takes at most ~1 mJ of
  // the 8 mJ; a stop would take it all.
  EXPECT_GT(e1, 0.8 * e0);
  EXPECT_NEAR(e1 - e0, w.friction, 1e-9 * e0);
}

TEST(Energy, ARunCutShortAtTheWorkspaceEdgeKeepsItsAccountBalanced) {
  // Generated crossing 123 (seed 7) on its sampled plant 123 runs into the workspace edge on the
  // tanh plant (docs/simulation.md, convergence study): the period that fails leaves the account
  // at the last sensing instant, so the balance still closes to the integrator's error.
  const Robot r = ifma();
  const PlanRequest rq = generate_problems(r, 124, 7)[123];
  const Result<Plan, PlanFailure> p = plan(r, rq);
  ASSERT_TRUE(p.ok());
  const SimReport rep = replay(r, make_plant(r, parse_plant_spec("sampled").value, 1, 123),
                               ReferenceTrajectory::from_trajectory(p.value.trajectory), sim_options(r));
  ASSERT_FALSE(rep.passed(VerdictPart::safe));
  ASSERT_GE(rep.stop_time, 0.0);
  const EnergyAudit& a = rep.energy;
  const double work = std::abs(a.actuator_work) + std::abs(a.friction_work);
  EXPECT_LT(std::abs(a.residual()), 1e-5 * work) << a.residual() << " J of " << work << " J";
  EXPECT_LE(a.max_residual, 1e-5 * work);
}
