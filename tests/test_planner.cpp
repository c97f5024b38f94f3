#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/planner/segment.hpp>
#include <fivebar/model/random.hpp>

#include "robot_fixtures.hpp"

using namespace fivebar;

namespace {

using test::ifma;

// The bundled example: the locus point at y = 0.2 (x found by bisection on det A, to 1e-10 m).
PlanRequest example() {
  PlanRequest rq;
  rq.start = Vec2(0.1, 0.3);
  rq.singular = Vec2(0.0553109645, 0.2);
  rq.end = Vec2(0.0, 0.1);
  rq.rest_acceleration = false;  // the paper's eq. 25 ends, on which these cases were measured
  return rq;
}

CrossingConditions conditions(double ts, double tf) {
  CrossingConditions c;
  c.start = Vec2(0.1, 0.3);
  c.singular = Vec2(0.0553109645, 0.2);
  c.end = Vec2(0.0, 0.1);
  c.ts = ts;
  c.tf = tf;
  return c;
}

// Relative residual of a condition: |value - want| / max(1, scale of the terms).
void expect_condition(double value, double want, double scale, const char* what, double ts) {
  EXPECT_LE(std::abs(value - want), 1e-9 * std::max(1.0, scale)) << what << " at ts = " << ts;
}

}  // namespace

TEST(CrossingPolynomial, AllConditionsHoldForEveryCrossingTime) {
  for (double sigma : {0.5, 0.05, 0.1, 0.2, 0.37, 0.8, 0.9, 0.95}) {
    for (bool rest : {false, true}) {
      CrossingConditions c = conditions(sigma * 1.0, 1.0);
      c.rest_acceleration = rest;
      const int deg = default_degree(c);
      EXPECT_EQ(deg, rest ? 10 : 8);
      const Result<CrossingPolynomial, PlanFailure> r = solve_crossing(c, deg);
      ASSERT_TRUE(r.ok()) << r.error.message;
      const CrossingPolynomial& p = r.value;
      // Scale of the derivative conditions: the largest coefficient times T^-order.
      const double cmax = std::max(p.cx.cwiseAbs().maxCoeff(), p.cy.cwiseAbs().maxCoeff());
      for (int axis = 0; axis < 2; ++axis) {
        expect_condition(p.derivative(0, 0)[axis], c.start[axis], cmax, "x(0)", sigma);
        expect_condition(p.derivative(1, 0)[axis], c.end[axis], cmax, "x(tf)", sigma);
        expect_condition(p.derivative(c.ts, 0)[axis], c.singular[axis], cmax, "x(ts)", sigma);
        expect_condition(p.derivative(0, 1)[axis] * p.tscale, 0, cmax * 8, "xd(0)", sigma);
        expect_condition(p.derivative(1, 1)[axis] * p.tscale, 0, cmax * 8, "xd(tf)", sigma);
        if (rest) {
          expect_condition(p.derivative(0, 2)[axis] * p.tscale * p.tscale, 0, cmax * 56, "xdd(0)", sigma);
          expect_condition(p.derivative(1, 2)[axis] * p.tscale * p.tscale, 0, cmax * 56, "xdd(tf)", sigma);
        }
        // ẍ = x⃛ = x⁗ = 0 at ts (eq. 14 with two derivatives): single coefficients in w, exact.
        for (int k = 2; k <= 4; ++k) EXPECT_EQ(axis == 0 ? p.cx[k] : p.cy[k], 0.0);
        EXPECT_EQ(axis == 0 ? p.cx[0] : p.cy[0], c.singular[axis]);
        for (int order = 2; order <= 4; ++order)
          expect_condition(p.derivative(c.ts, order)[axis] * std::pow(p.tscale, order), 0, cmax, "criterion", sigma);
      }
    }
  }
}

namespace {

// Conditions of the second robot (data/fivebar_small.yaml): across its best-conditioned locus point
// along t_s (as in Plan.SecondRobotGeometryPlansToo).
NearestLocusPoint small_robot_crossing(const Robot& robot) {
  const auto curves = type2_locus(robot.geometry, robot.working_mode);
  const LocusCurve* longest = &curves.at(0);
  for (const auto& c : curves)
    if (c.points.size() > longest->points.size()) longest = &c;
  NearestLocusPoint best;
  double best_cb = 1e300;
  for (size_t i = 0; i < longest->points.size(); i += 10) {
    const NearestLocusPoint n = nearest_locus_point(robot.geometry, robot.working_mode, longest->points[i]);
    const double cb = cond_b(robot.geometry, n.pose);
    if (n.found && cb < best_cb) best_cb = cb, best = n;
  }
  return best;
}

// d^order/dt^order of the polynomial at t, and the sum of the magnitudes of the terms Horner adds
// up for it: floating-point evaluation of Σ c_k w^k errs by at most ~2·deg·2^-53 times that sum
// (Higham, Accuracy and Stability, eq. 5.3), so no representation in this basis can do better.
std::pair<Vec2, Vec2> value_and_terms(const CrossingPolynomial& p, double t, int order) {
  const double w = (t - p.ts) / p.tscale;
  Vec2 terms = Vec2::Zero();
  for (int k = order; k <= p.degree(); ++k) {
    double f = 1;
    for (int j = 0; j < order; ++j) f *= (k - j);
    terms += f * std::pow(std::abs(w), k - order) * Vec2(std::abs(p.cx[k]), std::abs(p.cy[k]));
  }
  return {p.derivative(t, order), terms / std::pow(p.tscale, order)};
}

// 1e-12 of the terms: 300 times the measured worst case (3.5e-14 over all criteria, degrees 8..14
// and t_s/t_f in [1e-3, 0.999]) and 3 orders below the 1e-9; above the ~3e-15 floor.
constexpr double kTermTol = 1e-12;
void expect_holds(const CrossingPolynomial& p, double t, int order, const Vec2& want, const char* what) {
  const auto [v, terms] = value_and_terms(p, t, order);
  for (int axis = 0; axis < 2; ++axis)
    EXPECT_LE(std::abs(v[axis] - want[axis]), kTermTol * std::max(terms[axis], std::abs(want[axis])))
        << what << " axis " << axis << " at ts/tf = " << p.ts / p.tf << " (value " << v[axis] << ", terms "
        << terms[axis] << ")";
}

}  // namespace

TEST(CrossingPolynomial, EveryCrossingTimeFromOnePermilleToTheEndIsSolvedAccurately) {
  // ts/tf from 1e-3 to 0.999 on the bundled example and on the second robot, with and without
  // rest acceleration, both criteria: every condition holds to 1e-12 of its own terms (so the
  // start pose next to an early ts holds to ~1e-14 m although the polynomial swings ~1e11 m away
  // later, which is the physics: see the README), and the conditions at ts are exact.
  const Robot small = test::small_robot();
  const NearestLocusPoint sp = small_robot_crossing(small);
  const Vec2 sdir = null_direction(matrix_a(sp.pose));
  std::vector<CrossingConditions> bases;
  bases.push_back(conditions(0.5, 1.0));
  CrossingConditions sc = conditions(0.5, 1.0);
  sc.start = sp.pose.c - 0.02 * sdir;
  sc.singular = sp.pose.c;
  sc.end = sp.pose.c + 0.02 * sdir;
  sc.tf = 0.8;
  bases.push_back(sc);
  int solved = 0;
  for (const CrossingConditions& base : bases)
    for (int variant = 0; variant < 3; ++variant)
      for (double sigma : {1e-3, 2e-3, 5e-3, 0.01, 0.02, 0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 0.95, 0.98, 0.99, 0.995, 0.998,
                           0.999}) {
        CrossingConditions c = base;
        c.ts = sigma * c.tf;
        c.rest_acceleration = variant == 1;
        if (variant == 2) c.criterion = Criterion::reciprocal, c.null_direction = sdir;
        const Result<CrossingPolynomial, PlanFailure> r = solve_crossing(c, default_degree(c));
        ASSERT_TRUE(r.ok()) << sigma << ": " << r.error.message;
        ++solved;
        const CrossingPolynomial& p = r.value;
        expect_holds(p, 0, 0, c.start, "x(0)");
        expect_holds(p, c.tf, 0, c.end, "x(tf)");
        expect_holds(p, 0, 1, Vec2::Zero(), "xd(0)");
        expect_holds(p, c.tf, 1, Vec2::Zero(), "xd(tf)");
        if (c.rest_acceleration) {
          expect_holds(p, 0, 2, Vec2::Zero(), "xdd(0)");
          expect_holds(p, c.tf, 2, Vec2::Zero(), "xdd(tf)");
        }
        // At ts the conditions are single coefficients in w and hold exactly.
        EXPECT_EQ(p.cx[0], c.singular.x());
        EXPECT_EQ(p.cy[0], c.singular.y());
        for (int k = 2; k <= 4; ++k) {
          const Vec2 ck(p.cx[k], p.cy[k]);
          if (c.criterion == Criterion::wp_zero) {
            EXPECT_EQ(ck.x(), 0.0);
            EXPECT_EQ(ck.y(), 0.0);
          } else {
            EXPECT_LE(std::abs(sdir.dot(ck)), 1e-15 * ck.norm()) << k;  // t_sᵀ dⁱw_p/dtⁱ = 0 (eq. 7-8)
          }
        }
      }
  EXPECT_EQ(solved, 2 * 3 * 17);
}

TEST(CrossingPolynomial, TheAnswerIsUniqueLinearInTheDataAndTimeSymmetric) {
  // A unique minimiser of ∫‖ẍ‖² under linear conditions is a linear function of the data: the
  // solution for the sum of two requests is the sum of the solutions. And reversing time
  // (start <-> end, ts -> tf - ts) must give the same polynomial read backwards, although the
  // solver then meets the cluster of conditions at the other end.
  for (double sigma : {1e-3, 0.01, 0.1, 0.5, 0.9, 0.999}) {
    CrossingConditions a = conditions(sigma, 1.0), b = conditions(sigma, 1.0), ab = conditions(sigma, 1.0);
    b.start = Vec2(-0.02, 0.17), b.singular = Vec2(0.01, 0.21), b.end = Vec2(0.05, 0.25);
    ab.start = a.start + b.start, ab.singular = a.singular + b.singular, ab.end = a.end + b.end;
    const CrossingPolynomial pa = solve_crossing(a, 8).value, pb = solve_crossing(b, 8).value;
    const Result<CrossingPolynomial, PlanFailure> pab = solve_crossing(ab, 8);
    ASSERT_TRUE(pab.ok()) << pab.error.message;
    for (int k = 0; k <= 8; ++k) {
      const double scale = std::abs(pa.cx[k]) + std::abs(pb.cx[k]) + std::abs(pa.cy[k]) + std::abs(pb.cy[k]);
      EXPECT_LE(std::abs(pa.cx[k] + pb.cx[k] - pab.value.cx[k]), 1e-12 * scale) << sigma << " x" << k;
      EXPECT_LE(std::abs(pa.cy[k] + pb.cy[k] - pab.value.cy[k]), 1e-12 * scale) << sigma << " y" << k;
    }
    CrossingConditions rev = a;
    std::swap(rev.start, rev.end);
    rev.ts = 1.0 - sigma;
    const Result<CrossingPolynomial, PlanFailure> pr = solve_crossing(rev, 8);
    ASSERT_TRUE(pr.ok()) << pr.error.message;
    for (double t : {0.0, 0.3 * sigma, sigma, 0.5, 0.9, 1.0}) {
      const auto [v, terms] = value_and_terms(pa, t, 0);
      const Vec2 back = pr.value.derivative(1.0 - t, 0);
      for (int axis = 0; axis < 2; ++axis)
        EXPECT_LE(std::abs(back[axis] - v[axis]), kTermTol * std::max(terms[axis], 1e-3)) << sigma << " t " << t;
    }
  }
}

TEST(CrossingPolynomial, DegreeSevenIsSingularAtHalfTimeAsNotesSay) {
  // With 8 coefficients for 8 conditions the system is singular at ts = tf/2 (README "Where the physics and the paper disagree").
  const Result<CrossingPolynomial, PlanFailure> r = solve_crossing(conditions(0.5, 1.0), 7);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, PlanFailure::ill_posed);
  EXPECT_NE(r.error.message.find("dependent"), std::string::npos) << r.error.message;
  // ... and square (unique) away from it.
  EXPECT_TRUE(solve_crossing(conditions(0.4, 1.0), 7).ok());
}

TEST(CrossingPolynomial, FreeCoefficientMinimisesAcceleration) {
  // Perturbing the solution along the null space of the conditions raises ∫‖ẍ‖².
  const CrossingConditions c = conditions(0.5, 1.0);
  const CrossingPolynomial p = solve_crossing(c, 8).value;
  auto cost = [&](const CrossingPolynomial& q) {
    double s = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) s += q.derivative((i + 0.5) / n, 2).squaredNorm() / n;
    return s;
  };
  const CrossingSystem sys = crossing_system(c, 8);
  DynVector coeffs(18);
  coeffs << p.cx, p.cy;
  EXPECT_LT((sys.e * coeffs - sys.r).norm(), 1e-12);
  // The degree-9 solution has one more free coefficient per axis, so it can only be cheaper.
  const CrossingPolynomial p9 = solve_crossing(c, 9).value;
  EXPECT_LE(cost(p9), cost(p) * (1 + 1e-9));
  // Perturb the degree-8 one along its null space (x8 and y8 shift, conditions re-solved).
  for (double eps : {-1e-3, 1e-3}) {
    Eigen::FullPivLU<DynMatrix> lu(sys.e);
    const DynMatrix ns = lu.kernel();
    ASSERT_EQ(ns.cols(), 2);
    for (int k = 0; k < 2; ++k) {
      CrossingPolynomial q = p;
      const DynVector d = coeffs + eps * ns.col(k) / ns.col(k).norm();
      q.cx = d.head(9);
      q.cy = d.tail(9);
      EXPECT_GT(cost(q), cost(p));
    }
  }
}

TEST(CrossingPolynomial, ReciprocalCriterionOnlyConstrainsTheNullDirection) {
  CrossingConditions c = conditions(0.5, 1.0);
  c.criterion = Criterion::reciprocal;
  c.null_direction = Vec2(0.6, 0.8);
  const Result<CrossingPolynomial, PlanFailure> r = solve_crossing(c, default_degree(c));
  ASSERT_TRUE(r.ok()) << r.error.message;
  for (int order = 2; order <= 4; ++order) {
    const Vec2 d = r.value.derivative(0.5, order);
    EXPECT_LT(std::abs(c.null_direction.dot(d)), 1e-9 * std::max(1.0, d.norm())) << order;
  }
  // It leaves freedom: the acceleration across t_s need not vanish, and since every wp-zero
  // polynomial of the same degree also meets it, its minimum ∫‖ẍ‖² can only be lower.
  const CrossingPolynomial wp = solve_crossing(conditions(0.5, 1.0), 8).value;
  EXPECT_GT(r.value.derivative(0.5, 2).norm(), 1e-3);
  auto cost = [](const CrossingPolynomial& q) {
    double sum = 0;
    for (int i = 0; i < 4000; ++i) sum += q.derivative((i + 0.5) / 4000, 2).squaredNorm() / 4000;
    return sum;
  };
  EXPECT_LT(cost(r.value), cost(wp));
}

TEST(Plan, BundledExamplePlansValidatesAndSamples) {
  const Robot robot = ifma();
  const Result<Plan, PlanFailure> r = plan(robot, example());
  ASSERT_TRUE(r.ok()) << r.error.message;
  const Plan& p = r.value;
  EXPECT_EQ(p.check.crossings, 1);
  EXPECT_NEAR(p.check.crossing_time, 0.5, 1e-4);
  EXPECT_EQ(p.trajectory.crossing.start_assembly, -p.trajectory.crossing.end_assembly);
  std::vector<Sample> s;
  sample(robot, p.trajectory, 1000.0, s);
  ASSERT_EQ(s.size(), 1001u);
  EXPECT_DOUBLE_EQ(s.back().t, 1.0);
  const Geometry& g = robot.geometry;
  int reduced = 0;
  for (const Sample& x : s) {
    // Loop closure of the sampled joints with the sampled pose.
    const Vec2 b = joint_a(g) + g.l1 * Vec2(std::cos(x.q.x()), std::sin(x.q.x()));
    const Vec2 d = joint_e(g) + g.l4 * Vec2(std::cos(x.q.y()), std::sin(x.q.y()));
    EXPECT_NEAR((x.x - b).norm(), g.l2, 1e-9);
    EXPECT_NEAR((x.x - d).norm(), g.l3, 1e-9);
    EXPECT_EQ(x.model, x.cond_a > robot.control.cond_threshold ? 2 : 1);
    reduced += x.model == 2;
    EXPECT_TRUE(x.tau.allFinite());
  }
  EXPECT_GT(reduced, 0);
  // The reduced model is used in one interval only, around ts (no near-graze elsewhere).
  int first = -1, last = -1;
  for (int k = 0; k < static_cast<int>(s.size()); ++k)
    if (s[k].model == 2) last = k, first = first < 0 ? k : first;
  EXPECT_EQ(last - first + 1, reduced);
  EXPECT_LE(first, 500);
  EXPECT_GE(last, 500);
  // The sample at ts is on the locus, in the reduced model, with zero platform acceleration.
  const Sample& mid = s[500];
  EXPECT_EQ(mid.model, 2);
  EXPECT_LT(mid.xdd.norm(), 1e-9);
  EXPECT_GT(mid.cond_a, 1e8);
  // qd, qdd against central differences of q (and of qd).
  const double h = 1e-5;
  for (double t : {0.1, 0.37, 0.5, 0.52, 0.9}) {
    Sample a, m, b;
    ASSERT_TRUE(sample_at(robot, p.trajectory, t - h, a));
    ASSERT_TRUE(sample_at(robot, p.trajectory, t, m));
    ASSERT_TRUE(sample_at(robot, p.trajectory, t + h, b));
    EXPECT_LT(((b.q - a.q) / (2 * h) - m.qd).norm(), 1e-6 * std::max(1.0, m.qd.norm())) << t;
    EXPECT_LT(((b.qd - a.qd) / (2 * h) - m.qdd).norm(), 1e-5 * std::max(1.0, m.qdd.norm())) << t;
  }
}

TEST(Plan, PaperEquation26GetsAClearAnswer) {
  PlanRequest rq = example();
  rq.start = Vec2(0.1, 0.34);
  rq.singular = Vec2(0.05475, 0.2);
  const Result<Plan, PlanFailure> r = plan(ifma(), rq);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, PlanFailure::unreachable);
  EXPECT_EQ(r.error.field, "PlanRequest::start");
  // |C - A| = 0.41681 m > l1 + l2 = 0.40180 m: out by 15.008 mm (README "Where the physics and the paper disagree").
  EXPECT_NE(r.error.message.find("0.41681"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("15.008 mm"), std::string::npos) << r.error.message;
  // With a reachable start, the paper's singular point is reported off the locus...
  rq.start = Vec2(0.1, 0.3);
  const Result<Plan, PlanFailure> off = plan(ifma(), rq);
  ASSERT_FALSE(off.ok());
  EXPECT_EQ(off.error.kind, PlanFailure::off_locus);
  EXPECT_NE(off.error.message.find("0.1538 mm"), std::string::npos) << off.error.message;
  EXPECT_NE(off.error.message.find("PlanOptions::snap"), std::string::npos);
  // ... and snap moves it there and plans.
  PlanOptions po;
  po.snap = true;
  const Result<Plan, PlanFailure> snapped = plan(ifma(), rq, po);
  ASSERT_TRUE(snapped.ok()) << snapped.error.message;
  EXPECT_NEAR(snapped.value.snapped_by, 1.538e-4, 1e-7);
  EXPECT_LT(nearest_locus_point(ifma().geometry, WorkingMode{}, snapped.value.request.singular).distance, 1e-12);
}

TEST(Plan, RequestErrorsNameTheInput) {
  const Robot robot = ifma();
  struct Case {
    PlanRequest rq;
    PlanFailure kind;
    const char* field;
    const char* text;
    PlanOptions po = {};
  };
  std::vector<Case> cases;
  PlanRequest rq = example();
  rq.end = Vec2(0.1, 0.25);  // same side as the start
  cases.push_back({rq, PlanFailure::same_assembly_mode, "PlanRequest::end", "same assembly mode"});
  rq = example();
  rq.t_cross = 1.0;
  cases.push_back({rq, PlanFailure::bad_input, "PlanRequest::t_cross", "strictly between"});
  rq = example();
  rq.start = Vec2(std::nan(""), 0.3);
  cases.push_back({rq, PlanFailure::bad_input, "PlanRequest::start", "not a finite"});
  rq = example();
  rq.degree = 7;
  cases.push_back({rq, PlanFailure::bad_input, "PlanRequest::degree", "must be in 8..15"});
  rq = example();
  rq.end = Vec2(0.2822 / 2, 0.01);  // 1 cm above E: leg 2 folded too far
  cases.push_back({rq, PlanFailure::unreachable, "PlanRequest::end", "leg 2"});
  rq = example();
  rq.duration = 3600, rq.t_cross = 1800;
  PlanOptions fine;
  fine.grid_rate = 1e7;  // 3.6e10 grid points
  cases.push_back({rq, PlanFailure::bad_input, "PlanOptions::grid_rate", "more than 1e9 grid points", fine});
  rq = example();
  rq.t_cross = 0.05;  // the polynomial then wanders back and forth across the locus
  cases.push_back({rq, PlanFailure::validation_failed, "trajectory", "crosses the Type 2 locus"});
  for (const Case& c : cases) {
    const Result<Plan, PlanFailure> r = plan(robot, c.rq, c.po);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error.kind, c.kind) << r.error.message;
    EXPECT_EQ(r.error.field, c.field) << r.error.message;
    EXPECT_NE(r.error.message.find(c.text), std::string::npos) << r.error.message;
  }
}

TEST(Plan, ExtremeCrossingTimesWhereThePathIsValid) {
  // ts near 0 and near tf solve exactly; whether the path stays valid is the grid's call. Short,
  // nearby poses keep the path valid for ts/tf = 0.2 and 0.8.
  const Robot robot = ifma();
  for (double ts : {0.2, 0.5, 0.8}) {
    PlanRequest rq = example();
    rq.start = Vec2(0.06, 0.23);
    rq.end = Vec2(0.05, 0.17);
    rq.t_cross = ts;
    const Result<Plan, PlanFailure> r = plan(robot, rq);
    ASSERT_TRUE(r.ok()) << ts << ": " << r.error.message;
    EXPECT_NEAR(r.value.check.crossing_time, ts, 1e-4);
  }
}

// The default ends are at rest with zero acceleration (README "Trajectory ends"): the first and last
// samples have ẍ = 0, q̈ = 0 and τ = 0 (no gravity in the plane, friction tanh(0) = 0), so a
// controller sees no torque step when it starts or stops. The paper's ends (eq. 25) do have one.
// Over 40 generated crossings of the bundled robot and the example.
TEST(Plan, DefaultEndsHaveZeroAccelerationAndTorque) {
  const Robot robot = ifma();
  std::vector<PlanRequest> problems = generate_problems(robot, 40, 7);
  ASSERT_EQ(problems.size(), 40u);
  problems.push_back(PlanRequest{});
  std::vector<double> paper_start;  // |ẍ(0)| with the paper's ends
  for (const PlanRequest& rq : problems) {
    ASSERT_TRUE(rq.rest_acceleration);
    const Result<Plan, PlanFailure> r = plan(robot, rq);
    ASSERT_TRUE(r.ok()) << r.error.message;
    EXPECT_EQ(r.value.request.degree, 10);
    for (double t : {0.0, rq.duration}) {
      Sample s;
      ASSERT_TRUE(sample_at(robot, r.value.trajectory, t, s));
      // Rounding of a degree-10 polynomial's terms (|c_k| ≤ ~1 m): 1e-12 m/s², and through the
      // dynamics (inertias ~0.01-0.4 kg·m²) 1e-11 N·m.
      EXPECT_LE(s.xdd.cwiseAbs().maxCoeff(), 1e-11) << "t = " << t;
      EXPECT_LE(s.qdd.cwiseAbs().maxCoeff(), 1e-10) << "t = " << t;
      EXPECT_LE(s.tau.cwiseAbs().maxCoeff(), 1e-10) << "t = " << t;
      EXPECT_LE(s.tau_friction.cwiseAbs().maxCoeff(), 1e-10) << "t = " << t;
    }
    PlanRequest paper = rq;
    paper.rest_acceleration = false, paper.degree = 0;
    const Result<Plan, PlanFailure> p = plan(robot, paper);
    if (!p.ok()) continue;  // the paper's ends may take a path the checker refuses
    EXPECT_EQ(p.value.request.degree, 8);
    Sample s;
    ASSERT_TRUE(sample_at(robot, p.value.trajectory, 0.0, s));
    paper_start.push_back(s.xdd.norm());
  }
  ASSERT_GE(paper_start.size(), 30u);
  std::sort(paper_start.begin(), paper_start.end());
  EXPECT_GT(paper_start[paper_start.size() / 2], 0.5);  // m/s²: the paper's ends start with a step in acceleration
}

// Without a crossing point the planner takes the meeting of the straight segment with the locus
// (README "Choosing the crossing point"). Oracle: the sign of det A at 20 001 points of each of
// 300 random segments; the fast scan (1024 points, then bisection) finds the same number of
// meetings wherever the oracle's are more than 1/1024 of the segment apart, and each point it
// returns is on the locus (cond A > 1e8) within 1e-9 m of the segment.
TEST(Plan, SegmentCrossingsAgreeWithABruteForceScan) {
  const Robot robot = ifma();
  Rng rng = Rng::stream(11, 0);
  int compared = 0, with_meetings = 0, multiple = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a(rng.uniform(-0.2, 0.25), rng.uniform(0.0, 0.35)), b(rng.uniform(-0.2, 0.25), rng.uniform(0.0, 0.35));
    const SegmentCrossings sc = segment_crossings(robot, a, b);
    constexpr int kFine = 20000;
    std::vector<double> changes;
    bool inside = true;
    double prev = 0;
    for (int k = 0; k <= kFine && inside; ++k) {
      const double s = static_cast<double>(k) / kFine;
      const IkmResult ik = inverse_kinematics(robot.geometry, robot.working_mode, a + s * (b - a));
      if (!ik.ok()) {
        inside = false;
        break;
      }
      const double d = det_a(ik.pose);
      if (k > 0 && (d > 0) != (prev > 0)) changes.push_back(s);
      prev = d;
    }
    if (!inside) {
      EXPECT_FALSE(sc.inside) << i;
      continue;
    }
    ASSERT_TRUE(sc.inside) << i;
    bool separated = true;
    for (size_t j = 1; j < changes.size(); ++j) separated &= changes[j] - changes[j - 1] > 2.0 / 1024;
    if (!separated) continue;
    ++compared;
    ASSERT_EQ(sc.points.size(), changes.size()) << i;
    with_meetings += !changes.empty();
    multiple += changes.size() > 1;
    for (size_t j = 0; j < changes.size(); ++j) {
      EXPECT_NEAR(sc.s[j], changes[j], 1.0 / kFine) << i;
      const Vec2 p = sc.points[j], u = (b - a).normalized();
      EXPECT_LE(std::abs((p - a).x() * u.y() - (p - a).y() * u.x()), 1e-9) << i;  // on the segment's line
      const IkmResult ik = inverse_kinematics(robot.geometry, robot.working_mode, p);
      ASSERT_TRUE(ik.ok());
      EXPECT_GT(cond(matrix_a(ik.pose)), 1e8) << i;
    }
  }
  std::printf("compared %d, with meetings %d, several %d\n", compared, with_meetings, multiple);
  EXPECT_GE(compared, 50);
  EXPECT_GE(with_meetings, 20);
  EXPECT_GE(multiple, 3);
}

TEST(Plan, SecondRobotGeometryPlansToo) {
  // Any five-bar geometry: the made-up small robot, crossing its own locus along t_s.
  const Robot robot = test::small_robot();
  const auto curves = type2_locus(robot.geometry, robot.working_mode);
  ASSERT_FALSE(curves.empty());
  // A locus point well clear of Type 1: the best-conditioned point of the longest curve.
  const LocusCurve* longest = &curves[0];
  for (const auto& c : curves)
    if (c.points.size() > longest->points.size()) longest = &c;
  NearestLocusPoint best;
  double best_cb = 1e300;
  for (size_t i = 0; i < longest->points.size(); i += 10) {
    const NearestLocusPoint n = nearest_locus_point(robot.geometry, robot.working_mode, longest->points[i]);
    const double cb = cond_b(robot.geometry, n.pose);
    if (n.found && cb < best_cb) best_cb = cb, best = n;
  }
  ASSERT_LT(best_cb, 3.0);
  const Vec2 ts = null_direction(matrix_a(best.pose));
  PlanRequest rq;
  rq.singular = best.pose.c;
  rq.start = best.pose.c - 0.02 * ts;
  rq.end = best.pose.c + 0.02 * ts;
  const Result<Plan, PlanFailure> r = plan(robot, rq);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.value.check.crossings, 1);
  EXPECT_EQ(r.value.trajectory.crossing.start_assembly, -r.value.trajectory.crossing.end_assembly);
}

TEST(Plan, NearGrazeOfTheLocusAwayFromTsIsRejected) {
  // With ts = 0.158 s the bundled example crosses at ts and later swings back to within cond(A) ≈ 30
  // of the locus (t ≈ 0.68 s) without crossing it: one crossing, but a second interval in the
  // reduced model, where w_p ≠ 0. The grid check must reject it and say where.
  const Robot robot = ifma();
  PlanRequest rq = example();
  rq.t_cross = 0.158;
  const Result<Plan, PlanFailure> r = plan(robot, rq);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, PlanFailure::validation_failed);
  EXPECT_EQ(r.error.field, "trajectory");
  EXPECT_EQ(r.value.check.violation, PathViolation::graze);
  EXPECT_NE(r.error.message.find("comes close to the Type 2 locus"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("without crossing it"), std::string::npos) << r.error.message;
  double t = 0;
  ASSERT_EQ(std::sscanf(r.error.message.c_str(), "at t = %lf s", &t), 1) << r.error.message;
  EXPECT_GT(t, 0.6);
  EXPECT_LT(t, 0.75);
  // Independently: on the same polynomial cond(A) first exceeds the threshold at the reported grid
  // time, in the end's assembly mode (no second crossing there).
  CrossingConditions c = conditions(0.158, 1.0);
  const CrossingPolynomial p = solve_crossing(c, 8).value;
  auto cond_at = [&](double tt, int& sign) {
    const IkmResult ik = inverse_kinematics(robot.geometry, robot.working_mode, p.derivative(tt, 0));
    sign = assembly_sign(ik.pose);
    return cond(matrix_a(ik.pose));
  };
  int sign = 0, sign_before = 0;
  EXPECT_GT(cond_at(t, sign), robot.control.cond_threshold);
  EXPECT_LE(cond_at(t - 1e-4, sign_before), robot.control.cond_threshold);
  const IkmResult end = inverse_kinematics(robot.geometry, robot.working_mode, c.end);
  EXPECT_EQ(sign, assembly_sign(end.pose));
  EXPECT_EQ(sign_before, sign);
  // Without the graze (a threshold it never reaches) the same path has exactly one crossing, at ts:
  // before this check the planner accepted it and only counted the graze in time_reduced.
  Robot lax = robot;
  lax.control.cond_threshold = 1e6;
  const Result<Plan, PlanFailure> ok = plan(lax, rq);
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.value.check.crossings, 1);
  EXPECT_NEAR(ok.value.check.crossing_time, 0.158, 1e-4);
}

namespace {

// The grid check as it was first written: every point of the 10 kHz grid through the full IKM,
// in time order (reachability, Type 1, cond(A) runs, det A sign). plan() now skips most points
// with a rigorous bound; it must find exactly what this finds.
struct Reference {
  bool ok = true;
  std::string kind;  // which check failed first
  double t = 0;      // its reported time
  PathCheck check;
};
Reference reference_check(const Robot& robot, const PlanRequest& rq) {
  const Geometry& g = robot.geometry;
  const WorkingMode mode = robot.working_mode;
  CrossingConditions cc;
  cc.start = rq.start, cc.singular = rq.singular, cc.end = rq.end, cc.ts = rq.t_cross, cc.tf = rq.duration;
  cc.rest_acceleration = rq.rest_acceleration;
  const CrossingPolynomial poly = solve_crossing(cc, default_degree(cc)).value;
  Reference ref;
  PathCheck& ck = ref.check;
  auto fail = [&](const char* kind, double t) {
    ref.ok = false, ref.kind = kind, ref.t = t;
    return ref;
  };
  const int n = static_cast<int>(std::ceil(rq.duration * PlanOptions{}.grid_rate));
  const double dt = rq.duration / n;
  ck.min_margin = 1e300;
  int sign = assembly_sign(inverse_kinematics(g, mode, rq.start).pose);
  double min_sin2 = 1.0;
  bool in_run = false, ts_run_done = false;
  int run_start = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    Vec2 x, v, a;
    poly.evaluate(t, x, v, a);
    const IkmResult r = inverse_kinematics_elbows(g, mode, x);
    if (!r.ok()) return fail("leaves the workspace", t);
    ck.min_margin = std::min(ck.min_margin, r.margin);
    const double s = 1.0 / cond_b(g, r.pose);
    min_sin2 = std::min(min_sin2, s * s);
    if (cond_b(g, r.pose) > robot.control.max_cond_b) return fail("Type 1", t);
    const bool high = cond(matrix_a(r.pose)) > robot.control.cond_threshold;
    if (high) ck.time_reduced += (i == 0 || i == n) ? dt / 2 : dt;
    if (high && !in_run) in_run = true, run_start = i;
    if (in_run && (!high || i == n)) {
      in_run = false;
      const double t_end = high ? t : t - dt;
      if (run_start * dt - dt <= rq.t_cross && rq.t_cross <= t_end + dt && !ts_run_done) ts_run_done = true;
      else return fail("comes close to the Type 2 locus", run_start * dt);
    }
    const int sg = assembly_sign(r.pose);
    if (sg != 0 && sg != sign) {
      ++ck.crossings;
      ck.crossing_time = t - dt / 2;
      sign = sg;
      if (ck.crossings > 1 || std::abs(ck.crossing_time - rq.t_cross) > dt) return fail("crosses the Type 2 locus", ck.crossing_time);
    }
  }
  ck.max_cond_b = 1.0 / std::sqrt(min_sin2);
  if (ck.crossings != 1) return fail("does not cross", 0);
  return ref;
}

void expect_same_verdict(const Robot& robot, const PlanRequest& rq, int& failures_seen) {
  const Reference ref = reference_check(robot, rq);
  const Result<Plan, PlanFailure> r = plan(robot, rq);
  ASSERT_EQ(r.ok(), ref.ok) << "ts " << rq.t_cross << ": " << (r.ok() ? "plan ok" : r.error.message) << " / reference "
                            << ref.kind << " at " << ref.t;
  if (!ref.ok) {
    ++failures_seen;
    EXPECT_EQ(r.error.kind, PlanFailure::validation_failed);
    EXPECT_NE(r.error.message.find(ref.kind), std::string::npos) << r.error.message << " / reference " << ref.kind;
    if (ref.kind != "does not cross") {
      char at[32];
      std::snprintf(at, sizeof at, "at t = %.4f s", ref.t);
      EXPECT_EQ(r.error.message.rfind(at, 0), 0u) << r.error.message << " / reference " << at;
    }
    return;
  }
  const PathCheck& a = r.value.check;
  EXPECT_EQ(a.crossings, ref.check.crossings);
  EXPECT_EQ(a.crossing_time, ref.check.crossing_time);
  EXPECT_EQ(a.time_reduced, ref.check.time_reduced) << rq.t_cross;
  EXPECT_NEAR(a.min_margin, ref.check.min_margin, 1e-12);  // |C - P| from d.norm() vs sqrt(d²)
  EXPECT_NEAR(a.max_cond_b, ref.check.max_cond_b, 1e-9 * ref.check.max_cond_b);  // sin θ from B vs from cos θ
}

}  // namespace

TEST(Plan, GridCheckFindsExactlyWhatTheFullGridFinds) {
  // Every kind of outcome: valid plans, second crossings, near-grazes, Type 1 and workspace exits,
  // on the bundled example over ts, with rest acceleration, and on the second robot.
  const Robot robot = ifma();
  int failures = 0, cases = 0;
  for (int rest = 0; rest < 2; ++rest)
    for (int k = 2; k <= 98; ++k) {
      PlanRequest rq = example();
      rq.t_cross = k / 100.0;
      rq.rest_acceleration = rest;
      expect_same_verdict(robot, rq, failures);
      ++cases;
    }
  for (double ts : {0.156, 0.157, 0.158, 0.159, 0.16}) {  // around the graze of NearGrazeOfTheLocus...
    PlanRequest rq = example();
    rq.t_cross = ts;
    expect_same_verdict(robot, rq, failures);
    ++cases;
  }
  // Grazes shorter than the 64-point node spacing (0 to 4.5 ms above the threshold, near the end of
  // the graze band at ts ≈ 0.1582959 s): only the interval proofs can find these between nodes.
  int short_grazes = 0;
  for (double ts : {0.1582959, 0.1582958, 0.158295, 0.158293}) {
    PlanRequest rq = example();
    rq.t_cross = ts;
    expect_same_verdict(robot, rq, failures);
    short_grazes += reference_check(robot, rq).kind == "comes close to the Type 2 locus";
    ++cases;
  }
  EXPECT_GE(short_grazes, 3);
  const Robot small = test::small_robot();
  const NearestLocusPoint sp = small_robot_crossing(small);
  const Vec2 dir = null_direction(matrix_a(sp.pose));
  for (double reach : {0.02, 0.05, 0.08})
    for (int k = 1; k <= 9; ++k) {
      PlanRequest rq;
      rq.singular = sp.pose.c, rq.start = sp.pose.c - reach * dir, rq.end = sp.pose.c + reach * perp(dir) * 0.3 + reach * dir;
      rq.t_cross = k / 10.0;
      if (!plan(small, rq).ok() && plan(small, rq).error.kind != PlanFailure::validation_failed) continue;
      expect_same_verdict(small, rq, failures);
      ++cases;
    }
  EXPECT_GT(cases, 200);
  EXPECT_GT(failures, 50);
  EXPECT_LT(failures, cases - 20);
}

// ---------------------------------------------------------------------------------------------
// The path checker on its own (planner/check.hpp)

// With torque accounting every grid point goes through sample_at: the peak, ∫‖τ‖² dt and the
// extremes must be exactly those of a loop over every point, and the geometric verdict and its
// measures the same as without it.
TEST(PathCheck, TorqueAccountingMatchesEveryGridPoint) {
  const Robot robot = ifma();
  std::vector<PlanRequest> requests;
  for (double ts : {0.3, 0.5, 0.6}) {
    PlanRequest rq = example();
    rq.t_cross = ts;
    requests.push_back(rq);
  }
  for (const PlanRequest& rq : generate_problems(robot, 4, 11)) requests.push_back(rq);
  ASSERT_GE(requests.size(), 6u);
  const Geometry& g = robot.geometry;
  for (const PlanRequest& rq : requests) {
    const Result<Plan, PlanFailure> p = plan(robot, rq);
    ASSERT_TRUE(p.ok()) << p.error.message;
    const Trajectory& traj = p.value.trajectory;
    PathCheckOptions o;
    o.torques = true;
    const Result<PathCheck, PlanFailure> c = check_path(robot, traj, o);
    ASSERT_TRUE(c.ok()) << c.error.message;
    // Every point of the 10 kHz grid (at least kMinGridIntervals intervals).
    const int n = std::max(static_cast<int>(std::ceil(traj.poly.tf * o.grid_rate)), kMinGridIntervals);
    const double dt = traj.poly.tf / n;
    Vec2 peak = Vec2::Zero();
    double integral = 0, margin = 1e300, min_sin = 1;
    Sample s;
    for (int i = 0; i <= n; ++i) {
      ASSERT_TRUE(sample_at(robot, traj, i * dt, s));
      peak = peak.cwiseMax(s.tau.cwiseAbs());
      integral += (i == 0 || i == n ? 0.5 : 1.0) * dt * s.tau.squaredNorm();
      const IkmResult ik = inverse_kinematics_elbows(g, traj.mode, s.x);
      margin = std::min(margin, ik.margin);
      min_sin = std::min(min_sin, 1.0 / cond_b(g, ik.pose));
    }
    EXPECT_EQ(c.value.peak_tau, peak);
    EXPECT_EQ(c.value.integral_tau2, integral);
    EXPECT_EQ(c.value.min_margin, margin);
    EXPECT_NEAR(c.value.max_cond_b, 1.0 / min_sin, 1e-12 * c.value.max_cond_b);
    EXPECT_EQ(c.value.torque_excess, peak.maxCoeff() - o.torque_limit);
    // The planner's own check accounts torques too (issue 33: the summary's peaks are the checker's).
    const PathCheck& plain = p.value.check;
    EXPECT_EQ(plain.crossings, c.value.crossings);
    EXPECT_EQ(plain.crossing_time, c.value.crossing_time);
    EXPECT_EQ(plain.time_reduced, c.value.time_reduced);
    EXPECT_NEAR(plain.min_margin, c.value.min_margin, 1e-12);
    EXPECT_NEAR(plain.max_cond_b, c.value.max_cond_b, 1e-9 * c.value.max_cond_b);
    EXPECT_EQ(plain.peak_tau, c.value.peak_tau);
    // Without torques: the same verdict and measures (extremes bounded instead of evaluated).
    PathCheckOptions bounded;
    const Result<PathCheck, PlanFailure> b = check_path(robot, traj, bounded);
    ASSERT_TRUE(b.ok()) << b.error.message;
    EXPECT_EQ(b.value.crossing_time, c.value.crossing_time);
    EXPECT_NEAR(b.value.min_margin, c.value.min_margin, 1e-12);
    EXPECT_NEAR(b.value.max_cond_b, c.value.max_cond_b, 1e-9 * c.value.max_cond_b);
    EXPECT_EQ(b.value.peak_tau, Vec2::Zero());  // not accounted
    // The limit, just below and just above the peak.
    o.torque_limit = 0.999 * peak.maxCoeff();
    const Result<PathCheck, PlanFailure> over = check_path(robot, traj, o);
    ASSERT_FALSE(over.ok());
    EXPECT_EQ(over.error.kind, PlanFailure::validation_failed);
    EXPECT_EQ(over.value.violation, PathViolation::torque);
    EXPECT_NE(over.error.message.find("exceeds the torque limit"), std::string::npos) << over.error.message;
    o.torque_limit = 1.001 * peak.maxCoeff();
    EXPECT_TRUE(check_path(robot, traj, o).ok());
  }
}

// A very short plan (issue 33): 0.1 ms on a 10 kHz grid would be its two ends only, at rest, with
// every peak 0; the grid has at least kMinGridIntervals intervals, so its peaks are those of every
// point of that grid, and a joint velocity limit is checked on them.
TEST(PathCheck, VeryShortPlansAreResolved) {
  Robot robot = ifma();
  PlanRequest rq = example();
  rq.duration = 1e-4, rq.t_cross = 5e-5;
  const Result<Plan, PlanFailure> p = plan(robot, rq);
  ASSERT_TRUE(p.ok()) << p.error.message;
  const Trajectory& traj = p.value.trajectory;
  const int n = kMinGridIntervals;
  Vec2 peak_tau = Vec2::Zero(), peak_qd = Vec2::Zero();
  Sample s;
  for (int i = 0; i <= n; ++i) {
    ASSERT_TRUE(sample_at(robot, traj, i * (traj.poly.tf / n), s));
    peak_tau = peak_tau.cwiseMax(s.tau.cwiseAbs());
    peak_qd = peak_qd.cwiseMax(s.qd.cwiseAbs());
  }
  EXPECT_EQ(p.value.check.peak_tau, peak_tau);
  EXPECT_EQ(p.value.check.peak_qd, peak_qd);
  EXPECT_GT(peak_qd.maxCoeff(), 1e4);   // rad/s: 13238 at 1 MHz
  EXPECT_GT(peak_tau.maxCoeff(), 1e7);  // N·m
  robot.limits.joint_velocity = {3, 3};
  const Result<Plan, PlanFailure> limited = plan(robot, rq);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.value.check.violation, PathViolation::joint_velocity);
  EXPECT_NEAR(limited.value.check.limit_value, peak_qd.maxCoeff(), 1e-9 * peak_qd.maxCoeff());
}

TEST(PathCheck, ViolationKindsAndOptions) {
  const Robot robot = ifma();
  PlanRequest rq = example();
  // The kinds the optimiser branches on, from plans the planner refuses.
  rq.t_cross = 0.158;  // a near-graze (NearGrazeOfTheLocusAwayFromTsIsRejected)
  EXPECT_EQ(plan(robot, rq).value.check.violation, PathViolation::graze);
  rq.t_cross = 0.05;  // wanders back and forth across the locus
  EXPECT_EQ(plan(robot, rq).value.check.violation, PathViolation::crossing);
  for (PathViolation v : {PathViolation::none, PathViolation::workspace, PathViolation::type1, PathViolation::crossing,
                          PathViolation::no_crossing, PathViolation::graze, PathViolation::torque})
    EXPECT_EQ(parse_path_violation(to_string(v)), v);
  // Options: the grid must be at least 10 kHz.
  const Plan p = plan(robot, example()).value;
  PathCheckOptions o;
  o.grid_rate = 5000;
  const Result<PathCheck, PlanFailure> c = check_path(robot, p.trajectory, o);
  EXPECT_EQ(c.error.kind, PlanFailure::bad_input);
  EXPECT_EQ(c.error.field, "PathCheckOptions::grid_rate");
}

// validate() holds each range rule of a request and of the options once; plan() applies it.
TEST(Validate, RequestAndOptionRules) {
  struct Case {
    void (*change)(PlanRequest&, PlanOptions&);
    const char* field;
    const char* text;
  };
  const Case cases[] = {
      {[](PlanRequest& r, PlanOptions&) { r.end.x() = INFINITY; }, "PlanRequest::end", "not a finite pose"},
      {[](PlanRequest& r, PlanOptions&) { r.duration = 0; }, "PlanRequest::duration", "(0, 3600]"},
      {[](PlanRequest& r, PlanOptions&) { r.duration = 4000, r.t_cross = 1; }, "PlanRequest::duration", "(0, 3600]"},
      {[](PlanRequest& r, PlanOptions&) { r.t_cross = -0.1; }, "PlanRequest::t_cross", "strictly between 0"},
      {[](PlanRequest& r, PlanOptions&) { r.vanish = 7; }, "PlanRequest::vanish", "7 must be 0..6"},
      {[](PlanRequest& r, PlanOptions&) { r.degree = 16; }, "PlanRequest::degree", "16 must be in 8..15"},
      {[](PlanRequest& r, PlanOptions&) { r.rest_acceleration = true, r.degree = 9; }, "PlanRequest::degree",
       "9 must be in 10..15"},
      {[](PlanRequest&, PlanOptions& o) { o.grid_rate = 9999; }, "PlanOptions::grid_rate", "[10 kHz, 10 MHz]"},
      {[](PlanRequest&, PlanOptions& o) { o.locus_tolerance = 0; }, "PlanOptions::locus_tolerance", "must be > 0"},
      {[](PlanRequest&, PlanOptions& o) { o.locus_tolerance = NAN; }, "PlanOptions::locus_tolerance", "must be > 0"},
  };
  const Robot robot = ifma();
  EXPECT_TRUE(validate(example()).ok());
  EXPECT_TRUE(validate(PlanOptions{}).ok());
  for (const Case& c : cases) {
    PlanRequest rq = example();
    PlanOptions po;
    c.change(rq, po);
    const Result<void, PlanFailure> v = validate(rq).ok() ? validate(po) : validate(rq);
    EXPECT_FALSE(v.ok()) << c.field;
    EXPECT_EQ(v.error.kind, PlanFailure::bad_input);
    EXPECT_EQ(v.error.field, c.field);
    EXPECT_NE(v.error.message.find(c.text), std::string::npos) << v.error.message;
    const Result<Plan, PlanFailure> p = plan(robot, rq, po);  // the planner refuses the same way
    EXPECT_EQ(p.error.field, c.field);
    EXPECT_EQ(p.error.message, v.error.message);
  }
  for (PlanFailure f : {PlanFailure::ok, PlanFailure::bad_input, PlanFailure::unreachable, PlanFailure::off_locus,
                        PlanFailure::same_assembly_mode, PlanFailure::ill_posed, PlanFailure::validation_failed})
    EXPECT_EQ(parse_plan_failure(to_string(f)), f);
  EXPECT_EQ(parse_criterion("reciprocal"), Criterion::reciprocal);
  EXPECT_EQ(parse_criterion(to_string(Criterion::wp_zero)), Criterion::wp_zero);
  EXPECT_FALSE(parse_criterion("wp_zero"));
}
