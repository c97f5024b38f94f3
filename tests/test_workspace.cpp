#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <fivebar/model/workspace.hpp>
#include "model_fixtures.hpp"

using namespace fivebar;
using fivebar::test::ifma_geometry;

namespace {

// Independent Monte Carlo estimate with the IKM: N uniform points in the analysis grid's box,
// each classified by inverse_kinematics() (with joint angles, not the elbows-only variant the
// analysis uses), det A and cond(B). The count of a class is binomial, so an area estimate
// p·|box| has standard error |box|·sqrt(p(1 - p)/N).
struct MonteCarlo {
  double box = 0;
  long n = 0;
  long reach = 0, plus = 0, minus = 0, clear = 0;
  long minus_above = 0, minus_below = 0;  // det A < 0, split at y = split_y
  double area(long count) const { return box * static_cast<double>(count) / static_cast<double>(n); }
  double sigma(long count) const {
    const double p = static_cast<double>(count) / static_cast<double>(n);
    return box * std::sqrt(p * (1 - p) / static_cast<double>(n));
  }
};

MonteCarlo monte_carlo(const Geometry& g, WorkingMode mode, const AspectMap& map, double max_cond_b, long n,
                       double split_y = 0.0) {
  MonteCarlo mc;
  mc.n = n;
  const double w = map.nx * map.h, hgt = map.ny * map.h;
  mc.box = w * hgt;
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> ux(map.origin.x(), map.origin.x() + w), uy(map.origin.y(), map.origin.y() + hgt);
  for (long i = 0; i < n; ++i) {
    const Vec2 c(ux(rng), uy(rng));
    const IkmResult ik = inverse_kinematics(g, mode, c);
    if (!ik.ok()) continue;
    ++mc.reach;
    const double det = det_a(ik.pose);
    if (det > 0) ++mc.plus;
    if (det < 0) {
      ++mc.minus;
      ++(c.y() > split_y ? mc.minus_above : mc.minus_below);
    }
    if (cond_b(g, ik.pose) <= max_cond_b) ++mc.clear;
  }
  return mc;
}

double sum_area(const Workspace& ws, int assembly) {
  double a = 0;
  for (const Aspect& x : ws.aspects)
    if (x.assembly == assembly) a += x.area;
  return a;
}

// 4 standard errors (two-sided 6e-5 chance of a false failure for one comparison; the seed is
// fixed, so the test is deterministic) plus the analysis' own discretisation bound.
#define EXPECT_AREA(analysis, mc, count, bound) \
  EXPECT_NEAR(analysis, (mc).area(count), 4 * (mc).sigma(count) + (bound))

}  // namespace

TEST(Workspace, IfmaAspectsMatchMonteCarlo) {
  const Geometry g = ifma_geometry();
  const Result<Workspace, WorkspaceFailure> r = analyze_workspace(g, WorkingMode{});
  ASSERT_TRUE(r.ok()) << r.error.message;
  const Workspace& ws = r.value;
  // Three aspects: the large outer one (+1), the oval the bundled example crosses into (-1, above
  // y = -0.2) and a thin crescent at the bottom (-1, below y = -0.2).
  ASSERT_EQ(ws.aspects.size(), 3u);
  EXPECT_EQ(ws.aspects[0].assembly, +1);
  EXPECT_EQ(ws.aspects[1].assembly, -1);
  EXPECT_EQ(ws.aspects[2].assembly, -1);
  EXPECT_GT(ws.aspects[1].box_min.y(), -0.2);
  EXPECT_LT(ws.aspects[2].box_max.y(), -0.2);
  EXPECT_EQ(ws.largest, 0);

  const MonteCarlo mc = monte_carlo(g, WorkingMode{}, ws.map, ws.options.max_cond_b, 1000000, -0.2);
  const double eb = ws.area_error_bound;
  EXPECT_LT(eb, 1e-3);  // m²: 0.4 % of the reachable area at the default 1 mm grid
  EXPECT_AREA(ws.reachable_area, mc, mc.reach, eb);
  EXPECT_AREA(ws.reachable_area_clear, mc, mc.clear, ws.area_clear_error_bound);
  EXPECT_AREA(ws.aspects[0].area, mc, mc.plus, eb);
  EXPECT_AREA(ws.aspects[1].area, mc, mc.minus_above, eb);
  EXPECT_AREA(ws.aspects[2].area, mc, mc.minus_below, eb);

  // Every aspect is reached from the largest (the whole det A > 0 class) through crossable
  // locus, so the gain is 100·M/P with M, P the det A < 0 and > 0 areas. Monte Carlo gives the
  // ratio independently; its relative error is at most the sum of the relative errors of M and P
  // (4 σ each), and the analysis' own ratio moves by at most 100·eb·(P + M)/P².
  ASSERT_EQ(ws.crossing_group.size(), 3u);
  const double am = mc.area(mc.minus), ap = mc.area(mc.plus);
  const double tol = 100 * (am / ap) * (4 * mc.sigma(mc.minus) / am + 4 * mc.sigma(mc.plus) / ap) +
                     100 * eb * (ap + am) / (ap * ap);
  EXPECT_NEAR(ws.gain_percent, 100 * am / ap, tol);
  EXPECT_NEAR(ws.gain_percent, 31.8, 0.5);  // the README's figure
}

TEST(Workspace, ReachableAreaMatchesTheClosedForm) {
  // For the IFMA robot the reachable set is the lens disc(A, l1 + l2) ∩ disc(E, l4 + l3) minus
  // the two holes |C - A| < |l1 - l2| and |C - E| < |l4 - l3|, each wholly inside the lens.
  const Geometry g = ifma_geometry();
  const Workspace ws = analyze_workspace(g, WorkingMode{}).value;
  const double r1 = g.l1 + g.l2, r2 = g.l4 + g.l3, d = g.a, h1 = std::abs(g.l1 - g.l2), h2 = std::abs(g.l4 - g.l3);
  ASSERT_LT(d + h1, r2);
  ASSERT_LT(d + h2, r1);
  const double lens = r1 * r1 * std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1)) +
                      r2 * r2 * std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2)) -
                      0.5 * std::sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
  const double exact = lens - std::acos(-1.0) * (h1 * h1 + h2 * h2);  // 0.2803555 m²
  EXPECT_NEAR(ws.reachable_area, exact, ws.area_error_bound);
  // The bound is a worst case (all boundary samples wrong one way). The sample errors along a
  // smooth boundary change sign at random, so their sum grows like √(boundary cells ≈ 1e4) times
  // one sample area (h/refine)² = 1.6e-8 m², i.e. ~1.6e-6 m²; 1 % of the bound is 4× that.
  EXPECT_NEAR(ws.reachable_area, exact, 0.01 * ws.area_error_bound);
}

TEST(Workspace, SecondRobotMatchesMonteCarlo) {
  const Geometry g{0.10, 0.12, 0.15, 0.14, 0.12};  // data/fivebar_small.yaml
  WorkspaceOptions o;
  o.resolution = 5e-4;
  const Result<Workspace, WorkspaceFailure> r = analyze_workspace(g, WorkingMode{}, o);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const Workspace& ws = r.value;
  ASSERT_FALSE(ws.aspects.empty());
  const MonteCarlo mc = monte_carlo(g, WorkingMode{}, ws.map, ws.options.max_cond_b, 400000);
  EXPECT_AREA(ws.reachable_area, mc, mc.reach, ws.area_error_bound);
  EXPECT_AREA(sum_area(ws, +1), mc, mc.plus, ws.area_error_bound);
  EXPECT_AREA(sum_area(ws, -1), mc, mc.minus, ws.area_error_bound);
  EXPECT_GE(ws.gain_percent, 0.0);
}

TEST(Workspace, MirroredWorkingModeHasTheSameAreas) {
  // Flipping both legs' signs mirrors the mechanism in y: same aspects, opposite assembly signs.
  const Geometry g = ifma_geometry();
  const Workspace a = analyze_workspace(g, WorkingMode{+1, -1}).value;
  const Workspace b = analyze_workspace(g, WorkingMode{-1, +1}).value;
  ASSERT_EQ(a.aspects.size(), b.aspects.size());
  for (size_t i = 0; i < a.aspects.size(); ++i) {
    EXPECT_NEAR(a.aspects[i].area, b.aspects[i].area, a.area_error_bound + b.area_error_bound);
    EXPECT_EQ(a.aspects[i].assembly, -b.aspects[i].assembly);
    EXPECT_NEAR(a.aspects[i].centroid.y(), -b.aspects[i].centroid.y(), 1e-3);
  }
}

TEST(Workspace, LocusPointsAreType2AndSeparateOppositeAspects) {
  const Geometry g = ifma_geometry();
  const Workspace ws = analyze_workspace(g, WorkingMode{}).value;
  ASSERT_FALSE(ws.type2.empty());
  long checked = 0, crossable = 0;
  for (size_t c = 0; c < ws.type2.size(); ++c) {
    const auto& pts = ws.type2[c].points;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const IkmResult ik = inverse_kinematics(g, WorkingMode{}, pts[i]);
      const bool ok = ik.ok() && cond_b(g, ik.pose) <= ws.options.max_cond_b;
      EXPECT_EQ(ws.type2_crossable[c][i] != 0, ok);  // crossable is exactly the planner's clearance
      if (!ok) continue;
      ++crossable;
      // The model's singularity test: det A vanishes (relative to |C - B||C - D|), cond(A) is
      // huge, and the classification says Type 2 only.
      EXPECT_LT(std::abs(det_a(ik.pose)) / (g.l2 * g.l3), 1e-9);
      EXPECT_GT(cond(matrix_a(ik.pose)), 1e8);
      EXPECT_EQ(classify(g, ik.pose, 1e8, ws.options.max_cond_b), Singularity::type2);
      // 3 mm either side along the normal: opposite assembly modes, both in an aspect.
      const Vec2 t = (pts[i + 1] - pts[i]).normalized(), n = perp(t);
      const IkmResult l = inverse_kinematics(g, WorkingMode{}, pts[i] + 3e-3 * n);
      const IkmResult r = inverse_kinematics(g, WorkingMode{}, pts[i] - 3e-3 * n);
      if (l.ok() && r.ok() && (i % 10) == 0) {
        ++checked;
        EXPECT_EQ(assembly_sign(l.pose), -assembly_sign(r.pose)) << pts[i].transpose();
        const int la = ws.map.at(pts[i] + 3e-3 * n), lb = ws.map.at(pts[i] - 3e-3 * n);
        ASSERT_GE(la, 0);
        ASSERT_GE(lb, 0);
        EXPECT_EQ(ws.aspects[static_cast<size_t>(la)].assembly, assembly_sign(l.pose));
        EXPECT_EQ(ws.aspects[static_cast<size_t>(lb)].assembly, assembly_sign(r.pose));
      }
    }
  }
  EXPECT_GT(crossable, 500);
  EXPECT_GT(checked, 50);
  // The bundled example's crossing point is on crossable locus between aspects 0 and 1.
  const NearestLocusPoint np = nearest_locus_point(g, WorkingMode{}, Vec2(0.0553109645, 0.2));
  EXPECT_EQ(ws.map.at(Vec2(0.1, 0.3)), 0);
  EXPECT_EQ(ws.map.at(Vec2(0.0, 0.1)), 1);
  EXPECT_LT(np.distance, 1e-9);
  bool linked = false;
  for (const AspectLink& l : ws.links) linked |= l.a == 0 && l.b == 1 && l.crossable_length > 0.5;
  EXPECT_TRUE(linked);
}

TEST(Workspace, Type1ArcsAreOnTheReachBoundary) {
  const Geometry g = ifma_geometry();
  const Workspace ws = analyze_workspace(g, WorkingMode{}).value;
  ASSERT_EQ(ws.type1.size(), 4u);  // two outer arcs and the two holes around A and E
  for (const Type1Arc& arc : ws.type1) {
    const Vec2 pivot = arc.leg == 1 ? joint_a(g) : joint_e(g);
    const double lp = arc.leg == 1 ? g.l1 : g.l4, ld = arc.leg == 1 ? g.l2 : g.l3;
    const double radius = arc.extended ? lp + ld : std::abs(lp - ld);
    for (const Vec2& p : arc.points) {
      EXPECT_NEAR((p - pivot).norm(), radius, 1e-12);
      // A point 1 µm inside is reachable with the leg nearly aligned: cond(B) is large.
      const Vec2 inward = (arc.extended ? -1.0 : 1.0) * (p - pivot).normalized();
      const IkmResult ik = inverse_kinematics(g, WorkingMode{}, p + 1e-6 * inward);
      if (ik.ok()) {
        EXPECT_GT(cond_b(g, ik.pose), 100.0);
      }
      // 1 µm outside is not reachable.
      EXPECT_FALSE(inverse_kinematics(g, WorkingMode{}, p - 1e-6 * inward).ok());
    }
  }
}

TEST(Workspace, MapLabelsFollowTheAssemblySign) {
  const Geometry g = ifma_geometry();
  const Workspace ws = analyze_workspace(g, WorkingMode{}).value;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> ui(0, ws.map.nx - 1), uj(0, ws.map.ny - 1);
  for (int k = 0; k < 20000; ++k) {
    const int i = ui(rng), j = uj(rng);
    const Vec2 c = ws.map.origin + ws.map.h * Vec2(i + 0.5, j + 0.5);
    const IkmResult ik = inverse_kinematics(g, WorkingMode{}, c);
    const int l = ws.map.at(i, j);
    if (!ik.ok()) {
      EXPECT_EQ(l, -1);
      continue;
    }
    if (l >= 0) {
      EXPECT_EQ(ws.aspects[static_cast<size_t>(l)].assembly, assembly_sign(ik.pose));
    }
  }
}

TEST(Workspace, RejectsBadOptions) {
  const Geometry g = ifma_geometry();
  WorkspaceOptions o;
  o.resolution = 0;
  EXPECT_EQ(analyze_workspace(g, WorkingMode{}, o).error.kind, WorkspaceFailure::bad_input);
  o.resolution = std::nan("");
  EXPECT_EQ(analyze_workspace(g, WorkingMode{}, o).error.field, "WorkspaceOptions::resolution");
  o.resolution = 1e-6;  // below the range
  EXPECT_NE(analyze_workspace(g, WorkingMode{}, o).error.message.find("1e-06 m must be in [1e-5, 0.1]"), std::string::npos);
  EXPECT_EQ(validate(o).error.field, "WorkspaceOptions::resolution");  // the same rule, before any grid
  o.resolution = 1e-5;  // in range, but 6e9 cells
  EXPECT_NE(analyze_workspace(g, WorkingMode{}, o).error.message.find("limit"), std::string::npos);
  o = WorkspaceOptions{};
  o.refine = 0;
  EXPECT_EQ(analyze_workspace(g, WorkingMode{}, o).error.field, "WorkspaceOptions::refine");
}

TEST(Workspace, ProgressCountsBothPassesAndChangesNothing) {
  WorkspaceOptions o;
  o.resolution = 4e-3;
  const Workspace plain = analyze_workspace(ifma_geometry(), WorkingMode{}, o).value;
  std::vector<WorkspaceProgress> seen;
  const Result<Workspace, WorkspaceFailure> w = analyze_workspace(
      ifma_geometry(), WorkingMode{}, o, {[&](const WorkspaceProgress& p) { seen.push_back(p); }, 0.0});
  ASSERT_TRUE(w.ok());
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.back().total, 2L * w.value.map.ny);
  EXPECT_EQ(seen.back().done, seen.back().total);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].done, seen[i - 1].done);
  EXPECT_EQ(w.value.map.label, plain.map.label);
  EXPECT_EQ(w.value.reachable_area, plain.reachable_area);
  EXPECT_EQ(w.value.gain_percent, plain.gain_percent);
}
