#include <gtest/gtest.h>

#include <fivebar/model/singularity.hpp>
#include "model_fixtures.hpp"

using namespace fivebar;
using fivebar::test::ifma_geometry;

TEST(Locus, PassesWhereNotesSayAndPaperPointIsOff) {
  const Geometry g = ifma_geometry();
  // README "Where the physics and the paper disagree": at y = 0.2 the locus of the default mode passes x ≈ 0.0553.
  const NearestLocusPoint n = nearest_locus_point(g, WorkingMode{}, Vec2(0.0553, 0.2));
  ASSERT_TRUE(n.found);
  EXPECT_LT(n.distance, 1e-5);
  EXPECT_NEAR(det_a(n.pose), 0.0, 1e-15);
  // The paper's singular point (0.05475, 0.2) is ~0.55 mm left of it: its distance (along the
  // normal of a nearly flat part of the curve) is 0.154 mm.
  const NearestLocusPoint paper = nearest_locus_point(g, WorkingMode{}, Vec2(0.05475, 0.2));
  EXPECT_NEAR(paper.distance, 1.538e-4, 1e-6);
  EXPECT_GT(std::abs(det_a(inverse_kinematics(g, WorkingMode{}, Vec2(0.05475, 0.2)).pose)), 1e-6);
}

TEST(Locus, CurvesAreSingularOrderedAndMirrored) {
  const Geometry g = ifma_geometry();
  for (WorkingMode m : fivebar::test::kAllModes) {
    const auto curves = type2_locus(g, m);
    ASSERT_FALSE(curves.empty()) << to_string(m);
    for (const auto& c : curves) {
      ASSERT_GT(c.points.size(), 10u);
      for (size_t i = 0; i < c.points.size(); ++i) {
        const IkmResult ik = inverse_kinematics(g, m, c.points[i]);
        // Curves end at Type 1 points, where the IKM loses half its digits: judge those by the
        // ordering only.
        if (ik.ok() && cond_b(g, ik.pose) < 100) {
          EXPECT_LT(std::abs(det_a(ik.pose)) / (g.l2 * g.l3), 1e-9);
        }
        if (i > 0) {
          EXPECT_LT((c.points[i] - c.points[i - 1]).norm(), 1e-3);  // ordered, no jumps
        }
      }
    }
  }
  // The mode with both signs flipped is the mirror image in y.
  const auto a = type2_locus(g, WorkingMode{+1, -1});
  const auto b = type2_locus(g, WorkingMode{-1, +1});
  ASSERT_EQ(a.size(), b.size());
  for (const auto& c : a)
    for (size_t i = 0; i < c.points.size(); i += 50) {
      const Vec2 mir(c.points[i].x(), -c.points[i].y());
      if (cond_b(g, inverse_kinematics(g, WorkingMode{-1, +1}, mir).pose) > 100) continue;
      EXPECT_LT(nearest_locus_point(g, WorkingMode{-1, +1}, mir).distance, 1e-9);
    }
}

TEST(Locus, NearestPointGlobalSearchFromFarAway) {
  const Geometry g = ifma_geometry();
  const NearestLocusPoint n = nearest_locus_point(g, WorkingMode{}, Vec2(0.0, 0.1));
  ASSERT_TRUE(n.found);
  // No locus sample is closer than the refined answer.
  for (const auto& c : type2_locus(g, WorkingMode{}))
    for (const Vec2& p : c.points) EXPECT_GE((p - Vec2(0.0, 0.1)).norm(), n.distance - 1e-12);
  EXPECT_LT(std::abs(det_a(n.pose)), 1e-15);
}
