// Robust crossings (README "Robust crossings", docs/robust.md): the box of systematic errors, the
// plant's alignment margin against a brute force over the log, the free-coefficient moves against
// the crossing conditions and their exact energy, BOBYQA on known minima, and design_robust: bad
// options, its in-sample and certified figures against direct Monte Carlo runs, independence of
// the thread count, and the "no improvement" outcome.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include <fivebar/pipeline/robust.hpp>
#include <fivebar/problems/design.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/sim/trials.hpp>
#include "robot_fixtures.hpp"

using namespace fivebar;
using namespace fivebar::pipeline;

namespace {

using test::ifma;

PlantSpec spec(const std::string& text) {
  const Result<PlantSpec, SimError> s = parse_plant_spec(text);
  EXPECT_TRUE(s.ok()) << text << ": " << s.error.message;
  return s.value;
}

Plan example_plan(const Robot& r, int degree = 0) {
  PlanRequest rq;  // the bundled example
  rq.degree = degree;
  const Result<Plan, PlanFailure> p = plan(r, rq);
  EXPECT_TRUE(p.ok()) << p.error.message;
  return p.value;
}

// ∫ ‖d²x/dw²‖² dw over [w(0), w(t_f)] (Simpson, 4000 panels: exact to ~1e-12 for these degrees).
double energy(const CrossingPolynomial& p) {
  const double w0 = -p.ts / p.tscale, w1 = (p.tf - p.ts) / p.tscale;
  const int n = 4000;
  auto f = [&](double w) {
    const double t = p.ts + w * p.tscale;
    return p.derivative(t, 2).squaredNorm() * std::pow(p.tscale, 4);  // d²x/dw² = T² ẍ
  };
  double s = f(w0) + f(w1);
  const double h = (w1 - w0) / n;
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(w0 + i * h);
  return s * h / 3;
}

}  // namespace

// --- the box of systematic errors -------------------------------------------------------------

TEST(BoxPlants, CornersAreEveryCombinationAndTheInsideIsUniformInTheBox) {
  const Robot r = ifma();
  const PlantSpec s = spec("box:m3=0.10,zz=0.05,fs=0.05,fv=0.05");
  ASSERT_EQ(s.kind, PlantSpec::Kind::box);
  EXPECT_EQ(s.groups, 4);
  ASSERT_EQ(s.corners(), 16);
  const DynamicParams& d = r.dynamics;
  std::set<std::vector<int>> seen;
  for (long i = 0; i < 16; ++i) {
    const Robot p = make_plant(r, s, 7, i);
    const DynamicParams& q = p.dynamics;
    const double f[7] = {q.m3 / d.m3, q.zz1 / d.zz1, q.zz2 / d.zz2, q.fs1 / d.fs1, q.fs2 / d.fs2, q.fv1 / d.fv1, q.fv2 / d.fv2};
    const double e[7] = {0.10, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
    std::vector<int> signs;
    for (int k = 0; k < 7; ++k) {
      EXPECT_NEAR(std::abs(f[k] - 1), e[k], 1e-12) << "corner " << i << " parameter " << k;
      signs.push_back(f[k] > 1 ? 1 : -1);
    }
    EXPECT_EQ(signs[1], signs[2]);  // zz moves both joints together
    EXPECT_EQ(signs[3], signs[4]);
    EXPECT_EQ(signs[5], signs[6]);
    seen.insert(signs);
    EXPECT_EQ(make_plant(r, s, 99, i).dynamics.m3, q.m3);  // corners do not depend on the seed
    EXPECT_NEAR(p.friction.fs_static1 / r.friction.fs_static1, f[3], 1e-12);  // breakaway scaled with fs
    EXPECT_EQ(p.geometry.l2, r.geometry.l2);                                   // lengths exact
  }
  EXPECT_EQ(seen.size(), 16u);
  // Inside: within the box; different seeds give different plants; the mean of m3's factor ~ 1.
  double sum = 0;
  const int n = 4000;
  for (long i = 16; i < 16 + n; ++i) {
    const double f = make_plant(r, s, 7, i).dynamics.m3 / d.m3;
    EXPECT_LE(std::abs(f - 1), 0.10 + 1e-15);
    sum += f;
  }
  EXPECT_NEAR(sum / n, 1.0, 4 * 0.10 / std::sqrt(3.0 * n));  // σ of U(-e, e) is e/√3
  EXPECT_NE(make_plant(r, s, 7, 20).dynamics.m3, make_plant(r, s, 8, 20).dynamics.m3);
}

TEST(BoxPlants, BadBoxesAreRefusedWithTheReason) {
  for (const char* bad : {"box:m3=0.6", "box:m3=-0.1", "box:m3=x", "box:", "box:m3=0.1,m3=0.2", "box:zz=0.1,zz1=0.1",
                          "box:mass=0.1", "box:m3"}) {
    const Result<PlantSpec, SimError> s = parse_plant_spec(bad);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_EQ(s.error.field, "PlantSpec") << bad;
  }
  EXPECT_NE(parse_plant_spec("box:m3=0.6").error.message.find("[0, 0.5]"), std::string::npos);
  EXPECT_TRUE(parse_plant_spec("realistic+box:fs=0.2").ok());
  EXPECT_EQ(spec("box:m3=0,fs=0.1").groups, 1);  // a zero error is no group
}

// --- the plant's alignment margin ---------------------------------------------------------------

// The report's min_alignment against the smallest margin over the log's true joints, computed here
// from the joint angles and the plant's lengths (an independent route: B and D from q).
TEST(AlignmentMargin, EqualsTheBruteForceOverTheLogAndSeparatesCrossingFromTurningBack) {
  const Robot r = ifma();
  const Plan p = example_plan(r);
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const Robot truth = make_plant(r, spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05"), 0, 0);
  for (ControllerKind law : {ControllerKind::multi_model, ControllerKind::single_model}) {
    SimOptions o = sim_options(r, law);
    std::vector<SimLogRow> log;
    const Result<SimReport, SimError> rep = simulate(r, truth, ref, o, &log);
    ASSERT_TRUE(rep.ok());
    const Geometry& g = truth.geometry;
    double brute = 1e300;
    for (const SimLogRow& row : log) {
      const Vec2 b(-g.a / 2 + g.l1 * std::cos(row.q.x()), g.l1 * std::sin(row.q.x()));
      const Vec2 dd(g.a / 2 + g.l4 * std::cos(row.q.y()), g.l4 * std::sin(row.q.y()));
      const double n = (dd - b).norm();
      brute = std::min(brute, std::min(g.l2 + g.l3 - n, n - std::abs(g.l2 - g.l3)));
    }
    EXPECT_NEAR(rep.value.min_alignment, brute, 1e-12) << to_string(law);
    if (law == ControllerKind::multi_model) {
      EXPECT_TRUE(rep.value.crossed);
      // It passed through the set between two 1 ms readings: the margin touches 0 quadratically,
      // m ≈ |ṁ-side curvature| (v Δt)² / 2, well under a millimetre at these speeds.
      EXPECT_LT(rep.value.min_alignment, 1e-4);
    } else {
      EXPECT_FALSE(rep.value.crossed);  // the turn-back
      EXPECT_GT(rep.value.min_alignment, 1e-4);
    }
  }
}

// --- the free coefficients -------------------------------------------------------------------

TEST(FreeCoefficients, MovesKeepEveryConditionAndAddExactlyTheirSquaredNormToTheEnergy) {
  const Robot r = ifma();
  PlanRequest rq;
  rq.degree = 12;
  const Plan cf = example_plan(r, 12);
  const problems::FreeCoefficients fc = problems::free_coefficients(r, cf);
  ASSERT_EQ(fc.count, 6);  // 3 per axis at degree 12 with zero end accelerations
  EXPECT_NEAR(fc.energy, energy(cf.trajectory.poly), 1e-9 * fc.energy);
  const Result<Plan, PlanFailure> same = problems::plan_with_free_coefficients(r, rq, {}, {});
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same.value.trajectory.poly.cx, cf.trajectory.poly.cx);
  const double scale = 0.05 * std::sqrt(fc.energy);
  for (int k = 0; k < 6; ++k) {
    std::vector<double> z(6, 0.0);
    z[static_cast<size_t>(k)] = scale * (k % 2 ? -1 : 1);
    z[static_cast<size_t>((k + 1) % 6)] = 0.5 * scale;
    const Result<Plan, PlanFailure> m = problems::plan_with_free_coefficients(r, rq, {}, z);
    ASSERT_TRUE(m.ok()) << m.error.message;
    const CrossingPolynomial& q = m.value.trajectory.poly;
    // Paper eq. 25 ends at rest (with zero accelerations) and eq. 14 at t_s: x(t_s) = the point,
    // ẍ = x⃛ = x⁗ = 0 there (w_p = 0 and two derivatives).
    for (double t : {0.0, q.tf}) {
      EXPECT_LT(q.derivative(t, 1).norm(), 1e-12);
      EXPECT_LT(q.derivative(t, 2).norm(), 1e-10);
    }
    EXPECT_LT((q.position(0.0) - rq.start).norm(), 1e-12);
    EXPECT_LT((q.position(q.tf) - rq.end).norm(), 1e-12);
    EXPECT_LT((q.position(q.ts) - rq.singular).norm(), 1e-12);
    for (int d = 2; d <= 4; ++d) EXPECT_LT(q.derivative(q.ts, d).norm(), 1e-9) << "order " << d;
    // The closed form is the minimum of the energy and Nᵀ Q N = I: E(c_p + N z) = E(c_p) + |z|².
    double z2 = 0;
    for (double v : z) z2 += v * v;
    EXPECT_NEAR(energy(q), fc.energy + z2, 1e-8 * fc.energy) << k;
    EXPECT_EQ(m.value.check.crossings, 1);  // the path checker ran on the moved path
  }
  // A move the checker refuses (a huge one leaves the workspace) is validation_failed, not ok.
  const Result<Plan, PlanFailure> far = problems::plan_with_free_coefficients(r, rq, {}, std::vector<double>(6, 50 * std::sqrt(fc.energy)));
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.error.kind, PlanFailure::validation_failed);
  EXPECT_FALSE(problems::plan_with_free_coefficients(r, rq, {}, std::vector<double>(5, 0.0)).ok());
}

// --- BOBYQA -----------------------------------------------------------------------------------

TEST(MinimizeInBox, FindsAnInteriorMinimumAndOneOnTheBound) {
  int calls = 0;
  const std::function<double(const double*)> f = [&](const double* x) {
    ++calls;
    return std::pow(x[0] - 0.3, 2) + 2 * std::pow(x[1] - 0.7, 2) + 0.5 * (x[0] - 0.3) * (x[1] - 0.7) + std::pow(x[2] + 0.2, 2);
  };
  const problems::BoxMinimizeResult r = problems::minimize_in_box(f, {0.5, 0.5, 0.5}, {0, 0, 0}, {1, 1, 1});
  ASSERT_FALSE(r.unavailable) << r.message;
  EXPECT_TRUE(r.converged) << r.status;
  EXPECT_NEAR(r.x[0], 0.3, 2e-3);
  EXPECT_NEAR(r.x[1], 0.7, 2e-3);
  EXPECT_NEAR(r.x[2], 0.0, 1e-9);  // the unconstrained minimum -0.2 is outside: on the bound
  EXPECT_EQ(r.evaluations, calls);
  problems::BoxMinimizeOptions few;
  few.max_evaluations = 10;
  const problems::BoxMinimizeResult capped = problems::minimize_in_box(f, {0.5, 0.5, 0.5}, {0, 0, 0}, {1, 1, 1}, few);
  EXPECT_FALSE(capped.converged);
  EXPECT_LE(capped.evaluations, 10);
}

// --- the certification's paired test ------------------------------------------------------------

TEST(SignTest, IsTheExactBinomialTailAtEverySize) {
  // Small n: the tail summed from the binomial coefficients directly.
  for (long n = 0; n <= 40; ++n)
    for (long k = 0; k <= n + 1; ++k) {
      double p = 0, c = 1;  // C(n, i)
      for (long i = 0; i <= n; ++i) {
        if (i >= k) p += c;
        c = c * static_cast<double>(n - i) / static_cast<double>(i + 1);
      }
      p = k <= 0 ? 1.0 : p / std::pow(2.0, static_cast<double>(n));
      EXPECT_NEAR(sign_test(k, n), p, 1e-12 * std::max(p, 1e-300)) << k << " of " << n;
    }
  EXPECT_EQ(sign_test(4, 4), 0.0625);  // "4 gained, 0 lost": not significant at 5 %
  EXPECT_NEAR(sign_test(1100, 1100), std::ldexp(1.0, -1100), 1e-9 * std::ldexp(1.0, -1100));  // 0.5^n: representable
  EXPECT_LT(sign_test(5, 5), 0.05);
  // Large n (0.5^n underflows beyond 1074): against the normal approximation with continuity
  // correction, which is within 1 % of the tail there.
  for (long n : {2000L, 5000L, 100000L}) {
    const double sd = std::sqrt(n / 4.0);
    for (double z : {0.0, 1.0, 2.0, 3.0}) {
      const long k = static_cast<long>(std::ceil(n / 2.0 + z * sd));
      const double approx = 0.5 * std::erfc((k - 0.5 - n / 2.0) / sd / std::sqrt(2.0));
      EXPECT_NEAR(sign_test(k, n), approx, 0.01 * approx) << k << " of " << n;
    }
    EXPECT_LT(sign_test(n / 2 + 10 * static_cast<long>(sd), n), 1e-20);  // far in the tail, not NaN
  }
}

// --- design_robust ------------------------------------------------------------------------------

TEST(DesignRobust, BadOptionsAreRefusedNamingTheOption) {
  const Robot r = ifma();
  auto refused = [&](RobustOptions o, const char* field) {
    const Result<RobustResult, Failure> d = design_robust(r, PlanRequest{}, {}, o);
    EXPECT_FALSE(d.ok()) << field;
    EXPECT_EQ(d.error.kind, Failure::bad_input) << field;
    EXPECT_EQ(d.error.field, field) << d.error.message;
  };
  RobustOptions o;
  o.trials = 19;
  refused(o, "RobustOptions::trials");
  o = RobustOptions{};
  o.certify_trials = 999;
  refused(o, "RobustOptions::certify_trials");
  o = RobustOptions{};
  o.budget = 0;
  refused(o, "RobustOptions::budget");
  o = RobustOptions{};
  o.sigma_min = 0.9, o.sigma_max = 0.1;
  refused(o, "RobustOptions::sigma_min");
  o = RobustOptions{};
  o.plants = spec("nominal");
  refused(o, "RobustOptions::plants");
  o = RobustOptions{};
  o.plants = spec("box:m3=0,fs=0");
  refused(o, "RobustOptions::plants");
  o = RobustOptions{};
  o.plants = spec("box:m3=0.1,zz1=0.1,zz2=0.1,fs1=0.1,fs2=0.1");  // 32 corners
  o.trials = 20;
  refused(o, "RobustOptions::trials");
  o = RobustOptions{};
  o.duration_min = 2, o.duration_max = 1;
  refused(o, "RobustOptions::duration_min");
  o = RobustOptions{};
  o.cond_min = 0.5, o.cond_max = 40;
  refused(o, "RobustOptions::cond_min");
  o = RobustOptions{};
  o.degree = 9;
  refused(o, "RobustOptions::degree");
  o = RobustOptions{};
  o.seed = 5, o.certify_seed = 5;
  refused(o, "RobustOptions::certify_seed");
  o = RobustOptions{};
  o.plants = spec("realistic+sampled");  // the profile belongs in RobustOptions::profile
  refused(o, "RobustOptions::plants");
  o = RobustOptions{};
  o.max_evaluations = 1;
  refused(o, "RobustOptions::max_evaluations");
  // A robot known exactly: every sampled plant would be the nominal one.
  Robot exact = r;
  exact.uncertainty = DynamicParams{0, 0, 0, 0, 0, 0, 0};
  exact.precision = Geometry{};
  exact.friction_uncertainty = FrictionParams{};
  const Result<RobustResult, Failure> d = design_robust(exact, PlanRequest{}, {}, RobustOptions{});
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.error.field, "RobustOptions::plants");

}

// A generated crossing (fivebar-plan --generate 1 --seed 14) whose closed form turns back on a
// few per cent of the +10/+5 % box.
// The candidate's in-sample counts dominate the closed form's (the rule that made it a candidate).
bool dominates_in_sample(const RobustSummary& s) {
  const DesignRates &c = s.in_sample_candidate, &f = s.in_sample_closed_form;
  return c.crossed_safe >= f.crossed_safe && c.validated >= f.validated &&
         (c.crossed_safe > f.crossed_safe || c.validated > f.validated);
}

PlanRequest generated_14() {
  PlanRequest rq;
  rq.start = Vec2(-0.12178922992718727, 0.091659727357006296);
  rq.singular = Vec2(-0.090401377982997216, 0.18580136201929109);
  rq.end = Vec2(-0.034497492939945695, 0.35347397406305614);
  rq.t_cross = 0.35934070143473512;
  rq.duration = 0.99935076966163494;
  return rq;
}

// The search's figures are what a direct Monte Carlo of the same plans gives: the closed form's and
// the candidate's, in-sample and on the certification sample; the same for 1 and 2 threads; the
// written plan is the certified candidate's, with its threshold.
TEST(DesignRobust, FiguresAreThoseOfDirectMonteCarloRunsAndDoNotDependOnJobs) {
  const Robot r = ifma();
  const PlanRequest rq = generated_14();
  RobustOptions o;
  o.plants = spec("box:m3=0.10,zz=0.05,fs=0.05,fv=0.05");
  o.trials = 40;
  o.max_evaluations = 16;
  o.budget = 600;  // the evaluation count binds, never the time: reproducible
  const Result<RobustResult, Failure> a = design_robust(r, rq, {}, o);
  ASSERT_TRUE(a.ok()) << a.error.message;
  o.jobs = 2;
  const Result<RobustResult, Failure> b = design_robust(r, rq, {}, o);
  ASSERT_TRUE(b.ok()) << b.error.message;
  const RobustSummary& s = a.value.summary;
  EXPECT_EQ(s.evaluations, 16);
  EXPECT_EQ(s.stop, "evaluations");
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.variables, 2 + 6);
  EXPECT_NE(s.certify_seed, s.seed);
  EXPECT_EQ(s.corners, 16);
  const RobustSummary& t = b.value.summary;
  EXPECT_EQ(t.evaluations, s.evaluations);
  EXPECT_EQ(t.candidate.t_cross, s.candidate.t_cross);
  EXPECT_EQ(t.candidate.cond_threshold, s.candidate.cond_threshold);
  EXPECT_EQ(t.candidate.z, s.candidate.z);
  EXPECT_EQ(t.certified_candidate.validated, s.certified_candidate.validated);
  EXPECT_EQ(t.in_sample_best.score, s.in_sample_best.score);
  EXPECT_EQ(t.p_value, s.p_value);

  auto direct = [&](const Plan& p, double threshold, long n, std::uint64_t seed) {
    Robot rc = r;
    rc.control.cond_threshold = threshold;
    const Result<TrialsSummary, SimError> tr =
        run_trials(rc, o.plants, ReferenceTrajectory::from_trajectory(p.trajectory), sim_options(rc), n, seed, 2);
    EXPECT_TRUE(tr.ok());
    return tr.value;
  };
  auto crossed_safe = [](const TrialsSummary& tr) {
    long n = 0;
    for (const SimReport& rep : tr.reports) n += rep.passed(VerdictPart::crossed) && rep.passed(VerdictPart::safe);
    return n;
  };
  const Result<Plan, PlanFailure> cfp = plan(r, rq);
  ASSERT_TRUE(cfp.ok());
  const Plan& cf = cfp.value;
  const TrialsSummary in_cf = direct(cf, r.control.cond_threshold, o.trials, o.seed);
  EXPECT_EQ(s.in_sample_closed_form.validated, in_cf.successes);
  EXPECT_EQ(s.in_sample_closed_form.passed, in_cf.passed);
  EXPECT_EQ(s.in_sample_closed_form.crossed_safe, crossed_safe(in_cf));
  const TrialsSummary cert_cf = direct(cf, r.control.cond_threshold, o.certify_trials, s.certify_seed);
  EXPECT_EQ(s.certified_closed_form.validated, cert_cf.successes);
  EXPECT_EQ(s.certified_closed_form.passed, cert_cf.passed);
  EXPECT_EQ(s.certified_closed_form.trials, 1000);
  // This crossing's closed form fails on some box plants and the search finds a certified gain
  // (measured: 964 -> 1000 crossed of 1000 with 10 candidates): the candidate is written.
  ASSERT_TRUE(s.certified);
  ASSERT_TRUE(s.improved) << s.message;
  EXPECT_LT(s.p_value, 0.05);
  EXPECT_EQ(a.value.cond_threshold, s.candidate.cond_threshold);
  EXPECT_NEAR(a.value.plan.request.t_cross, s.candidate.t_cross, 1e-12);
  const TrialsSummary cert = direct(a.value.plan, a.value.cond_threshold, o.certify_trials, s.certify_seed);
  EXPECT_EQ(s.certified_candidate.validated, cert.successes);
  EXPECT_EQ(s.certified_candidate.passed, cert.passed);
  EXPECT_EQ(s.certified_candidate.crossed_safe, crossed_safe(cert));
  // The paired counts from the two direct runs: per plant the level 0 (not crossed or unsafe), 1
  // (crossed and safe) or 2 (validated); the sign test (checked on its own in SignTest) on them.
  long gained = 0, lost = 0;
  auto level = [](const SimReport& x) {
    return (x.passed(VerdictPart::crossed) && x.passed(VerdictPart::safe) ? 1 : 0) + (x.validated ? 1 : 0);
  };
  for (size_t i = 0; i < cert.reports.size(); ++i) {
    const int la = level(cert_cf.reports[i]), lb = level(cert.reports[i]);
    gained += lb > la, lost += la > lb;
  }
  EXPECT_EQ(s.gained, gained);
  EXPECT_EQ(s.lost, lost);
  EXPECT_EQ(s.p_value, sign_test(gained, gained + lost));
  // Dominance on the certification plants, as written.
  EXPECT_GE(s.certified_candidate.crossed_safe, s.certified_closed_form.crossed_safe);
  EXPECT_GE(s.certified_candidate.validated, s.certified_closed_form.validated);
  EXPECT_GE(s.in_sample_best.score, s.in_sample_closed_form.score);
  EXPECT_TRUE(dominates_in_sample(s));
  EXPECT_LT(s.in_sample_closed_form.score, 1.0);  // some in-sample trial failed
}

// Generated crossing 1 (--generate 2 --seed 14): candidates that dominate the closed form on 20
// in-sample plants but not on the 1000 fresh ones. Measured: with the box, crossed and safe
// 565 -> 535 (p = 1); with the realistic profile, validated 684 -> 863 (p ~ 5e-20) but crossed and
// safe 952 -> 933: a significant gain in one measure that loses the other is not written either.
TEST(DesignRobust, ACandidateTheCertificationRejectsIsRecordedButNotWritten) {
  const Robot r = ifma();
  PlanRequest rq;
  rq.start = Vec2(-0.14464336040704701, 0.090145418329136778);
  rq.singular = Vec2(-0.18401072358843906, 0.058134232479040288);
  rq.end = Vec2(-0.25454263265812471, 0.00078190133131883727);
  rq.t_cross = 0.4781221348622714;
  rq.duration = 1.3347420406691621;
  const Result<Plan, PlanFailure> cf = plan(r, rq);
  ASSERT_TRUE(cf.ok());
  for (const char* profile : {"ideal", "realistic"}) {
    RobustOptions o;
    o.plants = spec(std::string(profile) == "ideal" ? "box:m3=0.10,zz=0.05,fs=0.05,fv=0.05" : "sampled");
    o.profile = *parse_plant_profile(profile);
    o.trials = 20;
    o.max_evaluations = 16;
    o.budget = 600;
    o.jobs = 2;
    const Result<RobustResult, Failure> d = design_robust(r, rq, {}, o);
    ASSERT_TRUE(d.ok()) << d.error.message;
    const RobustSummary& s = d.value.summary;
    ASSERT_TRUE(s.certified) << profile << ": " << s.message;  // a candidate dominated in-sample
    EXPECT_TRUE(dominates_in_sample(s)) << profile;
    EXPECT_FALSE(s.improved) << profile << ": " << s.message;
    EXPECT_NE(s.message.find("did not hold"), std::string::npos) << s.message;
    const bool dominated = s.certified_candidate.crossed_safe >= s.certified_closed_form.crossed_safe &&
                           s.certified_candidate.validated >= s.certified_closed_form.validated;
    EXPECT_TRUE(!dominated || s.p_value >= 0.05) << profile;  // why it was rejected
    // The written plan and threshold are the closed form's; the candidate is kept for the record.
    EXPECT_EQ(d.value.plan.trajectory.poly.cx, cf.value.trajectory.poly.cx);
    EXPECT_EQ(d.value.cond_threshold, r.control.cond_threshold);
    EXPECT_EQ(s.chosen.cond_threshold, s.closed_form.cond_threshold);
    EXPECT_FALSE(s.candidate.cond_threshold == s.closed_form.cond_threshold && s.candidate.t_cross == s.closed_form.t_cross &&
                 s.candidate.z.empty());
  }
}

// Plants that the closed form already brings home every time: nothing to gain, the closed form is
// written and the message says so.
TEST(DesignRobust, NoGainKeepsTheClosedFormAndSaysSo) {
  const Robot r = ifma();
  RobustOptions o;
  o.plants = spec("box:m3=0.01");
  o.trials = 20;
  o.max_evaluations = 6;
  o.budget = 600;
  const Result<RobustResult, Failure> d = design_robust(r, PlanRequest{}, {}, o);
  ASSERT_TRUE(d.ok()) << d.error.message;
  const RobustSummary& s = d.value.summary;
  EXPECT_EQ(s.in_sample_closed_form.validated, 20);
  EXPECT_FALSE(s.improved);
  EXPECT_FALSE(s.certified);
  EXPECT_NE(s.message.find("no improvement found"), std::string::npos) << s.message;
  EXPECT_EQ(d.value.cond_threshold, r.control.cond_threshold);
  EXPECT_EQ(d.value.plan.trajectory.poly.cx, example_plan(r).trajectory.poly.cx);
  EXPECT_EQ(s.certified_closed_form.trials, 1000);  // the closed form is still certified
}
