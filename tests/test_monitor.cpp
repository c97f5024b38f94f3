// The crossing monitor (control/monitor.hpp, README "Crossing monitor"): decisions from the
// measured joints alone, against the truth of the planner's path and of the simulated plant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <fivebar/control/monitor.hpp>
#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/sim/simulate.hpp>
#include <fivebar/sim/trials.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

namespace {

using test::ifma;

// The monitor over a plan's joints sampled at `rate`, optionally quantised: its decisions.
std::vector<Passage> watch(const Robot& r, const Trajectory& traj, double rate, double resolution, int& final_assembly) {
  MonitorOptions mo;
  mo.encoder_resolution = resolution;
  CrossingMonitor m(r.geometry, mo);
  m.reset(traj.crossing.start_assembly);
  std::vector<Passage> out;
  const long n = std::lround(traj.duration() * rate);
  for (long k = 0; k <= n; ++k) {
    Sample s;
    const double t = k / rate;
    EXPECT_TRUE(sample_at(r, traj, t, s));
    Vec2 q = s.q;
    if (resolution > 0) q = Vec2(resolution * std::round(q.x() / resolution), resolution * std::round(q.y() / resolution));
    if (const MonitorStatus st = m.update(q, t); st.decided) out.push_back(*st.decided);
  }
  final_assembly = m.assembly();
  return out;
}

// |∂m/∂q1| + |∂m/∂q2| and the margins agree with finite differences and with direct_kinematics' |BD|.
TEST(Monitor, MarginsAndGradientAgreeWithFiniteDifferences) {
  const Robot r = ifma();
  const CrossingMonitor m(r.geometry);
  for (const Vec2& q : {Vec2(1.1, 1.0), Vec2(0.6, 2.0), Vec2(1.9, 1.4)}) {
    double e = 0, f = 0, g = 0;
    m.margins(q, e, f, g);
    const DkmResult d = direct_kinematics(r.geometry, q);
    EXPECT_NEAR(e, r.geometry.l2 + r.geometry.l3 - (d.d - d.b).norm(), 1e-15);
    const double h = 1e-6;
    double e1, e2, e3, e4, dummy;
    m.margins(q + Vec2(h, 0), e1, dummy, dummy);
    m.margins(q - Vec2(h, 0), e2, dummy, dummy);
    m.margins(q + Vec2(0, h), e3, dummy, dummy);
    m.margins(q - Vec2(0, h), e4, dummy, dummy);
    EXPECT_NEAR(g, std::abs((e1 - e2) / (2 * h)) + std::abs((e3 - e4) / (2 * h)), 1e-8);
  }
}

// The planner's paths (the example and 40 generated crossings, at 1 kHz): one passage each,
// crossed, ending in the planned assembly mode; with ideal and with 16384-count encoders.
TEST(Monitor, PlannedCrossingsAreCrossed) {
  const Robot r = ifma();
  std::vector<PlanRequest> problems = generate_problems(r, 40, 3);
  problems.push_back(PlanRequest{});
  int quantised_ambiguous = 0;
  for (const PlanRequest& rq : problems) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    ASSERT_TRUE(p.ok()) << p.error.message;
    const Trajectory& tr = p.value.trajectory;
    for (double res : {0.0, 2 * M_PI / 16384}) {
      int fin = 0;
      const std::vector<Passage> ps = watch(r, tr, 1000, res, fin);
      ASSERT_GE(ps.size(), 1u);
      if (res > 0 && ps.back().outcome == PassageOutcome::ambiguous) {
        ++quantised_ambiguous;
        continue;
      }
      EXPECT_EQ(ps.size(), 1u) << "res " << res;
      for (const Passage& x : ps)
        if (ps.size() > 1) std::printf("  %s t_min %.4f decided %.4f min %.3g vertex %.3g sigma %.3g\n", to_string(x.outcome), x.t_min, x.t_decided, x.margin_min, x.margin_vertex, x.sigma);
      EXPECT_EQ(ps.back().outcome, PassageOutcome::crossed) << "res " << res << ", vertex " << ps.back().margin_vertex
                                                             << " m, sigma " << ps.back().sigma;
      EXPECT_EQ(fin, tr.crossing.end_assembly) << "res " << res;
      // Ideal encoders: the sample nearest the crossing; 16384 counts: the margin stays within a
      // count of 0 for some 10 ms around it, the middle of that run.
      EXPECT_NEAR(ps.back().t_min, tr.crossing.time, res > 0 ? 0.02 : 1e-3);
    }
  }
  EXPECT_EQ(quantised_ambiguous, 0);
}

// The bundled example's locus point, and t_s there.
Pose locus_point(const Robot& r, Vec2& t_s) {
  const NearestLocusPoint s = nearest_locus_point(r.geometry, r.working_mode, Vec2(0.0553109645, 0.2));
  EXPECT_TRUE(s.found);
  t_s = null_direction(matrix_a(s.pose));
  return s.pose;
}

// The monitor over a task-space path x(t) sampled at 1 kHz for `ms` readings (joints by the IKM).
template <class Path>
std::vector<Passage> watch_path(const Robot& r, CrossingMonitor& m, int ms, Path x_of) {
  std::vector<Passage> ps;
  for (int k = 0; k <= ms; ++k) {
    const double t = k / 1000.0;
    const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, x_of(t));
    EXPECT_TRUE(ik.ok());
    if (const MonitorStatus st = m.update(ik.pose.q, t); st.decided) ps.push_back(*st.decided);
  }
  return ps;
}

// A crossing exactly on the locus with the velocity along the null direction of A (the joints
// stop there: A v = B q̇ = 0): a straight line through the singular pose, crossed.
TEST(Monitor, CrossingAlongTheNullDirectionIsCrossed) {
  const Robot r = ifma();
  Vec2 t_s;
  const Pose s = locus_point(r, t_s);
  const auto x_of = [&](double t) { return Vec2(s.c + (t - 0.1) * 0.2 * t_s); };  // 0.2 m/s, on the locus at 0.1 s
  const int before = assembly_sign(inverse_kinematics(r.geometry, r.working_mode, x_of(0)).pose);
  const Vec2 q0 = inverse_kinematics(r.geometry, r.working_mode, x_of(0.1 - 5e-6)).pose.q;
  const Vec2 q1 = inverse_kinematics(r.geometry, r.working_mode, x_of(0.1 + 5e-6)).pose.q;
  EXPECT_LT((q1 - q0).norm() / 1e-5, 1e-3 * 0.2);  // rad/s: the joints stand still as it crosses
  CrossingMonitor m(r.geometry);
  m.reset(before);
  const std::vector<Passage> ps = watch_path(r, m, 400, x_of);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].outcome, PassageOutcome::crossed) << ps[0].margin_vertex;
  EXPECT_EQ(m.assembly(), -before);
}

// A turn-back 0.45 mm from the set (7 model_error) seen through 16384-count encoders, as the
// realistic sensing profile's are: each reading is off by up to a noise bound s (≈ 7.8e-5 m here,
// half a count through |∂m/∂q|), and the smallest lies up to s low, below model_error + 6 s: by the
// smallest reading it would not be turned back. The least-squares vertex over the readings within
// 3 s of the smallest, with its bound s·√(xᵀ(XᵀX)⁻¹x·N/N_d) (N_d readings that changed), is turned
// back for each of 20 encoder zero offsets (sub-count shifts of the quantisation grid), within 3
// of its bounds of the true closest approach plus 2 %: the path's offset along t_s is
// u0 + ½ α τ², so m ∝ u² has a quartic part (≈ 15 % of the rise at the fit's edge here) that
// pulls the fitted vertex low by 3/35 of it, about 1 % of the clearance.
TEST(Monitor, QuantisedTurnBackIsTurnedBack) {
  const Robot r = ifma();
  Vec2 t_s;
  const Pose s = locus_point(r, t_s);
  const double res = 2 * M_PI / 16384, alpha = 2.0;  // m/s² along t_s
  MonitorOptions mo;
  mo.encoder_resolution = res;
  mo.model_error = sim_options(r).monitor.model_error;
  CrossingMonitor m(r.geometry, mo);
  auto margin = [&](const Vec2& x) {
    double e = 0, f = 0, g = 0;
    m.margins(inverse_kinematics(r.geometry, r.working_mode, x).pose.q, e, f, g);
    return std::min(e, f);
  };
  double lo = 0, hi = 0.05;  // the offset u0 along t_s at which the margin is 4.5e-4 m
  for (int i = 0; i < 60; ++i) (margin(s.c + 0.5 * (lo + hi) * t_s) < 4.5e-4 ? lo : hi) = 0.5 * (lo + hi);
  const double u0 = lo, true_min = margin(s.c + u0 * t_s);
  double e0 = 0, f0 = 0, grad = 0;
  m.margins(inverse_kinematics(r.geometry, r.working_mode, s.c + u0 * t_s).pose.q, e0, f0, grad);
  const double reading_bound = mo.min_sigma + 0.5 * grad * res;  // s
  int below = 0;  // offsets whose smallest reading lies below the closest approach
  const int side = assembly_sign(inverse_kinematics(r.geometry, r.working_mode, s.c + u0 * t_s).pose);
  for (int phase = 0; phase < 20; ++phase) {
    m.reset(side);
    std::vector<Passage> ps;
    double smallest_reading = 1e9;
    for (int k = 0; k <= 400; ++k) {
      const double t = k / 1000.0, tau = t - 0.2;
      const Vec2 q = inverse_kinematics(r.geometry, r.working_mode, s.c + (u0 + 0.5 * alpha * tau * tau) * t_s).pose.q;
      const Vec2 zero(res * phase / 20, res * ((7 * phase) % 20) / 20);  // the encoders' zero offsets
      const Vec2 qm(res * std::round((q.x() + zero.x()) / res) - zero.x(), res * std::round((q.y() + zero.y()) / res) - zero.y());
      double e = 0, f = 0, g = 0;
      m.margins(qm, e, f, g);
      smallest_reading = std::min(smallest_reading, std::min(e, f));
      if (const MonitorStatus st = m.update(qm, t); st.decided) ps.push_back(*st.decided);
    }
    ASSERT_EQ(ps.size(), 1u) << "phase " << phase;
    const Passage& p = ps[0];
    EXPECT_EQ(p.outcome, PassageOutcome::turned_back) << "phase " << phase << ": vertex " << p.margin_vertex << " sigma " << p.sigma;
    EXPECT_GE(p.fit_samples, 5);
    EXPECT_LT(p.sigma, reading_bound);
    EXPECT_LT(smallest_reading, mo.model_error + mo.clear_sigmas * reading_bound);
    below += smallest_reading < true_min;
    EXPECT_NEAR(p.margin_vertex, true_min, 3 * p.sigma + 0.02 * true_min) << "phase " << phase;
    EXPECT_EQ(m.assembly(), side);
    if (phase < 3)
      std::printf("turn-back at %.3g m (s %.2g m), quantised: smallest reading %.3g m, vertex %.3g m ± %.2g (%d readings)\n",
                  true_min, reading_bound, smallest_reading, p.margin_vertex, p.sigma, p.fit_samples);
  }
  EXPECT_GT(below, 0);
}

// A robot resting on the locus: ambiguous, never crossed; the tracked mode is unchanged.
TEST(Monitor, RestingOnTheLocusIsAmbiguous) {
  const Robot r = ifma();
  Vec2 t_s;
  const Pose s = locus_point(r, t_s);
  CrossingMonitor m(r.geometry);
  m.reset(+1);
  const std::vector<Passage> ps = watch_path(r, m, 500, [&](double t) {  // approach for 0.1 s, slowing to rest on it
    const double u = std::min(t, 0.1);
    return Vec2(s.c + 0.2 * (u - 0.1) * (1 - (u - 0.1) / 0.2) * t_s);
  });
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].outcome, PassageOutcome::ambiguous);
  EXPECT_EQ(m.assembly(), +1);
}

// The case: the bundled example with m3 +10 %, zz, fs, fv +5 % under the single-model
// law turns back into its start aspect. From the simulated (ideal) encoders, the monitor says
// turned back within one control period (4 ms) of the plant's closest approach to the set.
TEST(Monitor, TurnBackIsDetectedWithinOneControlPeriod) {
  const Robot r = ifma();
  const Plan p = plan(r, PlanRequest{}).value;
  const Robot truth = make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0);
  SimOptions o = sim_options(r);
  o.law.kind = ControllerKind::single_model;
  std::vector<SimLogRow> log;
  const SimReport rep = simulate(r, truth, ReferenceTrajectory::from_trajectory(p.trajectory), o, &log).value;
  ASSERT_FALSE(rep.crossed) << "the case of the issue: the single-model law turns back";
  CrossingMonitor m(r.geometry);
  m.reset(p.trajectory.crossing.start_assembly);
  double true_min = 1e9, t_true_min = -1;
  std::vector<Passage> ps;
  for (const SimLogRow& row : log) {
    double e = 0, f = 0, g = 0;
    m.margins(row.q, e, f, g);
    if (std::min(e, f) < true_min) true_min = std::min(e, f), t_true_min = row.t;
    if (const MonitorStatus st = m.update(row.q, row.t); st.decided) ps.push_back(*st.decided);
  }
  ASSERT_FALSE(ps.empty());
  const Passage& first = ps.front();
  std::printf("turn-back: closest approach %.3g m at %.4f s; decided %s at %.4f s (vertex %.3g m)\n", true_min, t_true_min,
              to_string(first.outcome), first.t_decided, first.margin_vertex);
  EXPECT_EQ(first.outcome, PassageOutcome::turned_back);
  EXPECT_LE(first.t_decided - t_true_min, 1.0 / r.control.control_rate + 1e-9);
  EXPECT_EQ(m.assembly(), p.trajectory.crossing.start_assembly);
  for (const SimLogRow& row : log) EXPECT_EQ(row.assembly, p.trajectory.crossing.start_assembly) << "truth: never crossed";
}

// In the closed loop (sim/simulate.cpp): the nominal crossing has one passage, crossed, as the
// plant did, and no alarm; the turn-back raises the alarm at the decision, the monitor agrees with
// the plant, and the tracked branch keeps the law's pose estimate on the plant's side.
TEST(Monitor, InTheLoopTheDecisionsAreThePlants) {
  const Robot r = ifma();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  const SimReport nominal = simulate(r, r, ref, o).value;
  ASSERT_TRUE(nominal.validated);
  ASSERT_EQ(nominal.passages.size(), 1u);
  EXPECT_EQ(nominal.passages[0].passage.outcome, PassageOutcome::crossed);
  EXPECT_TRUE(nominal.passages[0].correct());
  EXPECT_FALSE(nominal.alarm);
  EXPECT_EQ(nominal.monitor_final_assembly, nominal.final_assembly);

  const Robot truth = make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0);
  o.law.kind = ControllerKind::single_model;
  std::vector<SimLogRow> log;
  const SimReport back = simulate(r, truth, ref, o, &log).value;
  ASSERT_FALSE(back.crossed);
  ASSERT_GE(back.passages.size(), 1u);
  EXPECT_EQ(back.passages[0].passage.outcome, PassageOutcome::turned_back);
  EXPECT_TRUE(back.passages[0].correct());
  EXPECT_TRUE(back.alarm);
  EXPECT_LE(back.alarm_time - back.passages[0].plant_closest, 1.0 / r.control.control_rate + 1e-9);
  // The paper's estimate follows the desired pose into the other aspect: 0.2 m off.
  double worst_nearest = 0;
  for (const SimLogRow& row : log) worst_nearest = std::max(worst_nearest, (row.x - row.x_des).norm());
  std::printf("turn-back, nearest-desired estimate: end-effector up to %.1f mm from the desired pose\n", worst_nearest * 1e3);
  // The hold reaction stops it on its own side: safe, and still not crossed.
  o.tracked_branch = true;
  o.on_alarm = AlarmReaction::hold;
  const SimReport held = simulate(r, truth, ref, o).value;
  EXPECT_TRUE(held.alarm);
  EXPECT_FALSE(held.crossed);
  EXPECT_TRUE(held.passed(VerdictPart::safe));
  EXPECT_EQ(held.final_assembly, p.trajectory.crossing.start_assembly);
}

// The plans of bench/monitor_study.cpp: the bundled example, then the generated crossings (seed 2026)
// that plan.
std::vector<Trajectory> study_plans(const Robot& r, int generated) {
  std::vector<PlanRequest> problems = generate_problems(r, generated, 2026);
  problems.insert(problems.begin(), PlanRequest{});
  std::vector<Trajectory> out;
  for (const PlanRequest& rq : problems)
    if (const Result<Plan, PlanFailure> p = plan(r, rq); p.ok()) out.push_back(p.value.trajectory);
  return out;
}

// One run of the monitor study (bench/monitor_study.cpp): study plan i on sampled plant k, with
// that study's plant and noise streams.
struct StudyRun {
  ReferenceTrajectory ref;
  SimReport report;
};
StudyRun study_run(const Robot& r, size_t i, long k, const SimOptions& o) {
  static const std::vector<Trajectory> plans = study_plans(r, 50);
  EXPECT_GT(plans.size(), i);
  StudyRun run{ReferenceTrajectory::from_trajectory(plans.at(i)), {}};
  run.report = simulate(r, make_plant(r, parse_plant_spec("sampled").value, 7 + i, k), run.ref, trial_options(o, 7 + i, k)).value;
  return run;
}

// A graze the kinematics cannot resolve (README "Crossing monitor"): study plan 10 under the
// single-model law on sampled plant 3 (ideal sensing) turns back, and its closest approach lies
// within model_error of the set, so the margin says crossed and, without the dynamic check, no
// alarm is raised: a missed failure. With the check the model's parameters, identified on the
// approach, fit the torques after the passage better on the start branch (the residual ratio
// above verify_ratio): the decision is revised to turned back at the end of the window
// (verify_end = 0.4 s after it), the tracked mode is the plant's, and the alarm is raised.
TEST(Monitor, DynamicCheckRevisesAGrazeTheMarginCallsCrossed) {
  const Robot r = ifma();
  SimOptions o = sim_options(r, ControllerKind::single_model);
  ASSERT_TRUE(o.monitor.verify);
  o.monitor.verify = false;
  const SimReport plain = study_run(r, 10, 3, o).report;
  ASSERT_FALSE(plain.crossed);
  ASSERT_LT(plain.stop_time, 0);  // ran to its end: a failed crossing the monitor should see
  ASSERT_EQ(plain.passages.size(), 1u);
  EXPECT_EQ(plain.passages[0].passage.outcome, PassageOutcome::crossed);
  EXPECT_LT(plain.passages[0].passage.margin_vertex, o.monitor.model_error);
  EXPECT_FALSE(plain.alarm) << "the miss the check is for";

  o.monitor.verify = true;
  const SimReport checked = study_run(r, 10, 3, o).report;
  ASSERT_EQ(checked.passages.size(), 1u);
  const Passage& p = checked.passages[0].passage;
  EXPECT_EQ(p.first_outcome, PassageOutcome::crossed);
  EXPECT_TRUE(p.revised);
  EXPECT_EQ(p.outcome, PassageOutcome::turned_back);
  EXPECT_GT(p.residual_ratio, o.monitor.verify_ratio);
  EXPECT_TRUE(checked.passages[0].correct());
  // The window closes at the first centre reading past verify_end; the centre lags a reading.
  EXPECT_GE(p.t_decided - p.t_first_decision, o.monitor.verify_end);
  EXPECT_LE(p.t_decided - p.t_first_decision, o.monitor.verify_end + 2.5 / r.control.sensing_rate);
  EXPECT_TRUE(checked.alarm);
  EXPECT_GE(checked.alarm_time, p.t_first_decision);
  EXPECT_EQ(checked.monitor_final_assembly, checked.final_assembly);
  std::printf("graze: vertex %.3g m (model_error %.3g m), residual ratio %.3g, revised %.3f s after the first decision\n",
              p.margin_vertex, o.monitor.model_error, p.residual_ratio, p.t_decided - p.t_first_decision);
}

// A passage whose approach is too short to identify the parameters is checked all the same
// (control/monitor.cpp, start_check: the ridge keeps p at the model's where the readings do not
// excite it): study plan 4 starts 13 mm from the set under the single-model law, and on sampled
// plant 1 it turns back within model_error. The approach gives fewer than 14 identification
// readings, the minimum of the previous version, which left this failure unchecked and missed.
TEST(Monitor, DynamicCheckRunsWithoutIdentification) {
  const Robot r = ifma();
  const SimOptions o = sim_options(r, ControllerKind::single_model);
  const StudyRun run = study_run(r, 4, 1, o);
  const SimReport& rep = run.report;
  ASSERT_FALSE(rep.crossed);
  ASSERT_LT(rep.stop_time, 0);
  ASSERT_EQ(rep.passages.size(), 1u);
  const Passage& p = rep.passages[0].passage;
  EXPECT_EQ(p.first_outcome, PassageOutcome::crossed);
  EXPECT_LT(p.margin_vertex, o.monitor.model_error);
  // Readings every verify_every-th sensing period with band < m before the passage decided.
  EXPECT_LT((p.t_enter - run.ref.t_begin()) * r.control.sensing_rate / o.monitor.verify_every, 14.0);
  EXPECT_TRUE(p.revised);
  EXPECT_GT(p.residual_ratio, o.monitor.verify_ratio);
  EXPECT_TRUE(rep.passages[0].correct());
  EXPECT_TRUE(rep.alarm);
  std::printf("short approach: entered the band at %.3f s, residual ratio %.3g\n", p.t_enter, p.residual_ratio);
}

// With require_confirmation a crossing stands only if the check confirms it (README "Crossing
// monitor"). Study plan 17 under the single-model law on sampled plant 8 turns back within
// model_error and leaves the set so slowly that both branches fit the torques alike: by default a
// missed failure (crossed, no alarm); with the option, the passage is re-issued ambiguous at the
// end of the window and the alarm is raised. The tracked mode stays the kinematic decision's.
TEST(Monitor, RequireConfirmationTurnsAnUnconfirmedCrossingAmbiguous) {
  const Robot r = ifma();
  SimOptions o = sim_options(r, ControllerKind::single_model);
  const SimReport plain = study_run(r, 17, 8, o).report;
  ASSERT_FALSE(plain.crossed);
  ASSERT_LT(plain.stop_time, 0);
  ASSERT_EQ(plain.passages.size(), 1u);
  const Passage& p0 = plain.passages[0].passage;
  EXPECT_EQ(p0.outcome, PassageOutcome::crossed);
  EXPECT_FALSE(p0.revised);
  EXPECT_GT(p0.residual_ratio * o.monitor.verify_ratio, 1.0);  // not confirmed
  EXPECT_LT(p0.residual_ratio, o.monitor.verify_ratio);        // nor revised
  EXPECT_FALSE(plain.alarm) << "the miss the option is for";

  o.monitor.require_confirmation = true;
  const SimReport strict = study_run(r, 17, 8, o).report;
  ASSERT_EQ(strict.passages.size(), 1u);
  const Passage& p = strict.passages[0].passage;
  EXPECT_TRUE(p.revised);
  EXPECT_EQ(p.first_outcome, PassageOutcome::crossed);
  EXPECT_EQ(p.outcome, PassageOutcome::ambiguous);
  EXPECT_EQ(p.residual_ratio, p0.residual_ratio);  // the same run up to the decision
  EXPECT_EQ(p.assembly_after, p0.assembly_after);
  EXPECT_TRUE(strict.alarm);
  EXPECT_GE(strict.alarm_time, p.t_first_decision + o.monitor.verify_end);
}

// The option keeps a crossing the check confirms, and only those: the bundled example under the
// multi-model law on 20 sampled plants crosses each time; with the option each passage stays
// crossed exactly when its default run's ratio is below 1 / verify_ratio, else it is ambiguous.
TEST(Monitor, RequireConfirmationKeepsConfirmedCrossings) {
  const Robot r = ifma();
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plan(r, PlanRequest{}).value.trajectory);
  SimOptions o = sim_options(r);
  SimOptions strict = o;
  strict.monitor.require_confirmation = true;
  int kept = 0;
  for (long k = 0; k < 20; ++k) {
    const Robot plant = make_plant(r, parse_plant_spec("sampled").value, 7, k);
    const SimReport a = simulate(r, plant, ref, trial_options(o, 7, k)).value;
    const SimReport b = simulate(r, plant, ref, trial_options(strict, 7, k)).value;
    ASSERT_EQ(a.passages.size(), 1u) << "plant " << k;
    ASSERT_EQ(b.passages.size(), 1u) << "plant " << k;
    ASSERT_TRUE(a.passages[0].correct()) << "plant " << k;
    const double ratio = a.passages[0].passage.residual_ratio;
    ASSERT_GT(ratio, 0.0) << "plant " << k;
    const bool confirmed = ratio * o.monitor.verify_ratio < 1;
    EXPECT_EQ(b.passages[0].passage.outcome, confirmed ? PassageOutcome::crossed : PassageOutcome::ambiguous) << "plant " << k;
    EXPECT_EQ(b.alarm, !confirmed) << "plant " << k;
    kept += confirmed;
  }
  std::printf("require_confirmation: %d of 20 crossings confirmed\n", kept);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, 20);
}

// A host that stops reading before a check's window is over ends it with finish(): the bundled
// plan's own joints and torques (the model's inverse dynamics, so the tracked branch fits; the
// torque of each reading is the plan's at the middle of the period before it, as the torque
// applied since the previous reading is meant), fed at 1 kHz up to `after` past the decision. At 0.05 s the window holds fewer than 8 usable
// readings: no ratio, and with require_confirmation the crossing is unconfirmed (ambiguous); at
// 0.3 s it holds enough, and the ratio confirms the crossing by far more than verify_ratio.
TEST(Monitor, FinishEndsACheckUnderWay) {
  const Robot r = ifma();
  const Plan p = plan(r, PlanRequest{}).value;
  for (const bool confirm : {false, true})
    for (const double after : {0.05, 0.3}) {
      MonitorOptions mo = sim_options(r).monitor;
      mo.require_confirmation = confirm;
      CrossingMonitor m(r.geometry, mo);
      m.reset(p.trajectory.crossing.start_assembly);
      double t = 0, t_decided = -1;
      for (int k = 0; k <= 1000; ++k) {
        t = k / 1000.0;
        Sample s, mid;
        ASSERT_TRUE(sample_at(r, p.trajectory, t, s));
        ASSERT_TRUE(sample_at(r, p.trajectory, std::max(t - 0.0005, 0.0), mid));
        const MonitorStatus st = m.update(s.q, t, mid.tau);
        if (st.decided) {
          ASSERT_LT(t_decided, 0) << "one passage";
          EXPECT_EQ(st.decided->outcome, PassageOutcome::crossed);
          t_decided = t;
        }
        if (t_decided >= 0 && t >= t_decided + after) break;
      }
      ASSERT_GE(t_decided, 0);
      const MonitorStatus f = m.finish(t);
      if (after < 0.1) {
        EXPECT_EQ(f.check_ratio, 0.0) << "fewer than 8 readings";
        EXPECT_EQ(f.decided.has_value(), confirm);
        if (confirm) {
          EXPECT_EQ(f.decided->outcome, PassageOutcome::ambiguous);
          EXPECT_EQ(f.decided->first_outcome, PassageOutcome::crossed);
          EXPECT_EQ(f.assembly, -p.trajectory.crossing.start_assembly) << "the tracked mode stays the kinematic decision's";
        }
      } else {
        EXPECT_GT(f.check_ratio, 0.0);
        EXPECT_LT(f.check_ratio * mo.verify_ratio, 1.0) << "confirmed";
        EXPECT_FALSE(f.decided.has_value());
        std::printf("finish after %.2f s: ratio %.3g\n", after, f.check_ratio);
      }
      EXPECT_EQ(m.finish(t).check_ratio, 0.0) << "ended once";
    }
}

// The option does not touch what the check revises or what the kinematics decided turned back:
// the graze of study plan 10 (sampled plant 3) is still revised to turned back, and the issue's
// turn-back (the bundled example, m3 +10 %, zz, fs, fv +5 %, single-model law) stays turned back.
TEST(Monitor, RequireConfirmationLeavesRevisionsAndTurnBacks) {
  const Robot r = ifma();
  SimOptions o = sim_options(r, ControllerKind::single_model);
  o.monitor.require_confirmation = true;
  const SimReport graze = study_run(r, 10, 3, o).report;
  ASSERT_EQ(graze.passages.size(), 1u);
  EXPECT_TRUE(graze.passages[0].passage.revised);
  EXPECT_EQ(graze.passages[0].passage.outcome, PassageOutcome::turned_back);
  EXPECT_TRUE(graze.passages[0].correct());
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plan(r, PlanRequest{}).value.trajectory);
  const SimReport back = simulate(r, make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0), ref, o).value;
  ASSERT_FALSE(back.crossed);
  ASSERT_EQ(back.passages.size(), 1u);
  EXPECT_EQ(back.passages[0].passage.outcome, PassageOutcome::turned_back);
  EXPECT_FALSE(back.passages[0].passage.revised);
  EXPECT_TRUE(back.passages[0].correct());
}

// The check leaves right decisions alone: the bundled example under the multi-model law on 20
// sampled plants crosses each time, and no decision is revised.
TEST(Monitor, DynamicCheckKeepsRightDecisions) {
  const Robot r = ifma();
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plan(r, PlanRequest{}).value.trajectory);
  const SimOptions o = sim_options(r);
  for (long k = 0; k < 20; ++k) {
    const SimReport rep = simulate(r, make_plant(r, parse_plant_spec("sampled").value, 7, k), ref, trial_options(o, 7, k)).value;
    ASSERT_TRUE(rep.crossed) << "plant " << k;
    ASSERT_EQ(rep.passages.size(), 1u) << "plant " << k;
    EXPECT_FALSE(rep.passages[0].passage.revised) << "plant " << k;
    EXPECT_TRUE(rep.passages[0].correct()) << "plant " << k;
    EXPECT_FALSE(rep.alarm) << "plant " << k;
  }
}

// A check that does not revise still reports its ratio (SimReport, README "Crossing monitor"):
// generated crossing 1 of seed 2026 under the multi-model law on 20 sampled plants, where the
// check's window has readings on both branches: every passage right, checked (ratio > 0) and
// below the revision level.
TEST(Monitor, DynamicCheckReportsItsRatioWithoutRevision) {
  const Robot r = ifma();
  const PlanRequest rq = generate_problems(r, 2, 2026)[1];
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plan(r, rq).value.trajectory);
  const SimOptions o = sim_options(r);
  for (long k = 0; k < 20; ++k) {
    const SimReport rep = simulate(r, make_plant(r, parse_plant_spec("sampled").value, 9, k), ref, trial_options(o, 9, k)).value;
    ASSERT_EQ(rep.passages.size(), 1u) << "plant " << k;
    const Passage& p = rep.passages[0].passage;
    EXPECT_TRUE(rep.passages[0].correct()) << "plant " << k;
    EXPECT_FALSE(p.revised) << "plant " << k;
    EXPECT_GT(p.residual_ratio, 0.0) << "plant " << k;
    EXPECT_LT(p.residual_ratio, o.monitor.verify_ratio) << "plant " << k;
  }
}

// The alarm a host reads (control/monitor.hpp): against a plan crossing at 0.5 s.
TEST(Monitor, AlarmComparesThePassagesWithThePlan) {
  const double plan[] = {0.5};
  auto passage = [](PassageOutcome o, double enter, double decided, int after) {
    MonitorStatus s;
    Passage p;
    p.outcome = o, p.t_enter = enter, p.t_decided = decided, p.assembly_after = after;
    s.decided = p, s.assembly = after;
    return s;
  };
  auto quiet = [](int assembly) {
    MonitorStatus s;
    s.assembly = assembly;
    return s;
  };
  CrossingAlarm a;
  a.set_plan(plan, 1);
  EXPECT_FALSE(a.update(quiet(+1), 0.40, +1));
  EXPECT_FALSE(a.update(passage(PassageOutcome::crossed, 0.45, 0.493, -1), 0.493, +1));  // 7 ms early: fine
  EXPECT_FALSE(a.update(quiet(-1), 0.499, +1));
  EXPECT_FALSE(a.update(quiet(-1), 0.6, -1));
  a.set_plan(plan, 1);
  EXPECT_TRUE(a.update(passage(PassageOutcome::turned_back, 0.45, 0.509, +1), 0.509, -1));  // the turn-back
  EXPECT_DOUBLE_EQ(a.time(), 0.509);
  EXPECT_TRUE(a.update(quiet(-1), 0.6, -1));  // latched
  a.set_plan(plan, 0);  // no crossing planned: a crossing is the failure
  EXPECT_TRUE(a.update(passage(PassageOutcome::crossed, 0.45, 0.5, -1), 0.5, +1));
  a.set_plan(plan, 1);
  EXPECT_TRUE(a.update(passage(PassageOutcome::ambiguous, 0.45, 0.7, +1), 0.7, -1));
  a.set_plan(plan, 1);  // the plan crossed, the robot never came near the set
  EXPECT_FALSE(a.update(quiet(+1), 0.52, -1));
  EXPECT_FALSE(a.update(quiet(+1), 0.57, -1));
  EXPECT_TRUE(a.update(quiet(+1), 0.571, -1));
  EXPECT_DOUBLE_EQ(a.time(), 0.571);
}

// Back and forth through the set within the band (a robot that crosses, reverses 1 mm past the
// locus and crosses back): two passages, both crossed, back in the start mode.
TEST(Monitor, CrossingBackWithinTheBandIsSeen) {
  const Robot r = ifma();
  Vec2 t_s;
  const Pose s = locus_point(r, t_s);
  const auto x_of = [&](double t) { return Vec2(s.c + 0.004 * std::cos(2 * M_PI * t) * t_s); };  // ±4 mm along t_s, 1 Hz
  const int before = assembly_sign(inverse_kinematics(r.geometry, r.working_mode, x_of(0)).pose);
  CrossingMonitor m(r.geometry);
  m.reset(before);
  const std::vector<Passage> ps = watch_path(r, m, 1000, x_of);
  double e = 0, f = 0, g = 0;
  m.margins(inverse_kinematics(r.geometry, r.working_mode, x_of(0.5)).pose.q, e, f, g);
  EXPECT_LT(std::min(e, f), 0.5 * m.options().band);  // the far point is inside the band: no exit between
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].outcome, PassageOutcome::crossed);
  EXPECT_EQ(ps[1].outcome, PassageOutcome::crossed);
  EXPECT_EQ(m.assembly(), before);
}

}  // namespace
