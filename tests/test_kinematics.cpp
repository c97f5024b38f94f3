#include <gtest/gtest.h>

#include <cmath>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/singularity.hpp>
#include "model_fixtures.hpp"

using namespace fivebar;
using fivebar::test::ifma_geometry;

namespace {

double rel_err(const Eigen::MatrixXd& num, const Eigen::MatrixXd& ana) {
  return (num - ana).norm() / std::max(1e-12, ana.norm());
}

// A smooth task-space motion c(t) = c0 + v0 t + ½ a0 t² and its kinematics at time t.
struct Motion {
  Vec2 c0, v0, a0;
  Vec2 c(double t) const { return c0 + v0 * t + 0.5 * a0 * t * t; }
  Vec2 v(double t) const { return v0 + a0 * t; }
};

Pose pose_at(const Geometry& g, WorkingMode m, const Vec2& c) {
  const IkmResult r = inverse_kinematics(g, m, c);
  EXPECT_TRUE(r.ok());
  return r.pose;
}

}  // namespace

TEST(Kinematics, IkmDkmRoundTripAllModes) {
  const Geometry g = ifma_geometry();
  int tested = 0;
  for (WorkingMode m : fivebar::test::kAllModes) {
    int per_mode = 0;
    for (double x = -0.40; x <= 0.40; x += 0.01)
      for (double y = -0.40; y <= 0.40; y += 0.01) {
        const IkmResult ik = inverse_kinematics(g, m, Vec2(x, y));
        if (!ik.ok() || ik.margin < 1e-6) continue;
        const Pose& p = ik.pose;
        // Loop closure of the IKM itself.
        EXPECT_NEAR((p.c - p.b).norm(), g.l2, 1e-12);
        EXPECT_NEAR((p.c - p.d).norm(), g.l3, 1e-12);
        EXPECT_NEAR((p.b - joint_a(g)).norm(), g.l1, 1e-12);
        EXPECT_GT(cross(p.c - joint_a(g), p.b - joint_a(g)) * m.leg1, 0.0);
        EXPECT_GT(cross(p.c - joint_e(g), p.d - joint_e(g)) * m.leg2, 0.0);
        if (std::abs(det_a(p)) < 1e-6) continue;  // on the Type 2 locus the two DKM roots merge
        const DkmResult dk = direct_kinematics(g, p.q);
        ASSERT_TRUE(dk.ok());
        const int k = assembly_sign(p) > 0 ? 0 : 1;  // c[0] is the +1 assembly mode
        EXPECT_LT((dk.c[k] - p.c).norm(), 1e-11) << "mode " << to_string(m) << " at " << x << "," << y;
        EXPECT_GT((dk.c[1 - k] - p.c).norm(), 1e-6);
        // The other assembly mode is a genuine solution with the opposite sign.
        Pose other{dk.c[1 - k], p.q, dk.b, dk.d};
        EXPECT_EQ(assembly_sign(other), -assembly_sign(p));
        ++per_mode;
      }
    EXPECT_GT(per_mode, 1000) << to_string(m);
    tested += per_mode;
  }
  EXPECT_GT(tested, 4000);
}

TEST(Kinematics, UnreachableSaysByHowMuch) {
  const Geometry g = ifma_geometry();
  // The paper's eq. 26 start: |C - A| = 0.4168 m > l1 + l2 = 0.4018 m (README "Where the physics and the paper disagree").
  const IkmResult r = inverse_kinematics(g, WorkingMode{}, Vec2(0.1, 0.34));
  EXPECT_EQ(r.status, Reach::too_far);
  EXPECT_EQ(r.leg, 1);
  EXPECT_NEAR(r.violation, std::hypot(0.1 + 0.1411, 0.34) - 0.4018, 1e-12);
  const IkmResult near_e = inverse_kinematics(g, WorkingMode{}, joint_e(g) + Vec2(0.0, 0.01));
  EXPECT_EQ(near_e.status, Reach::too_close);
  EXPECT_EQ(near_e.leg, 2);  // |C - E| = 0.01 m < l4 - l3 = 0.0252 m
  EXPECT_NEAR(near_e.violation, (g.l4 - g.l3) - 0.01, 1e-12);
}

TEST(Kinematics, DerivativesMatchFiniteDifferences) {
  const Geometry g = ifma_geometry();
  const WorkingMode m{};
  const Motion mo{Vec2(0.03, 0.12), Vec2(0.3, -0.2), Vec2(-1.0, 2.0)};
  const double t = 0.05, h = 1e-6;
  const Pose p = pose_at(g, m, mo.c(t));
  const Pose pp = pose_at(g, m, mo.c(t + h)), pm = pose_at(g, m, mo.c(t - h));
  const Mat2 a = matrix_a(p);
  const Vec2 b = matrix_b(g, p);
  const Mat2 k = matrix_k(a, b);
  const Vec2 qd = k * mo.v(t);
  // qd = K v against d q / dt.
  EXPECT_LT(rel_err((pp.q - pm.q) / (2 * h), qd), 1e-6);
  // A v = B qd.
  EXPECT_LT(rel_err(a * mo.v(t), b.cwiseProduct(qd)), 1e-12);
  EXPECT_LT(rel_err((matrix_a(pp) - matrix_a(pm)) / (2 * h), matrix_a_dot(g, p, mo.v(t), qd)), 1e-6);
  EXPECT_LT(rel_err((matrix_b(g, pp) - matrix_b(g, pm)) / (2 * h), matrix_b_dot(g, p, mo.v(t), qd)), 1e-6);
  const Mat2 kdot = matrix_k_dot(b, matrix_a_dot(g, p, mo.v(t), qd), matrix_b_dot(g, p, mo.v(t), qd), k);
  const Mat2 kp = matrix_k(matrix_a(pp), matrix_b(g, pp)), km = matrix_k(matrix_a(pm), matrix_b(g, pm));
  EXPECT_LT(rel_err((kp - km) / (2 * h), kdot), 1e-6);
  Mat2 j, jp, jm, jdot;
  ASSERT_TRUE(matrix_j(a, b, 1e6, j));
  ASSERT_TRUE(matrix_j(matrix_a(pp), matrix_b(g, pp), 1e6, jp));
  ASSERT_TRUE(matrix_j(matrix_a(pm), matrix_b(g, pm), 1e6, jm));
  EXPECT_LT(rel_err(j * k, Mat2::Identity()), 1e-12);
  ASSERT_TRUE(matrix_j_dot(a, matrix_a_dot(g, p, mo.v(t), qd), matrix_b_dot(g, p, mo.v(t), qd), j, 1e6, jdot));
  EXPECT_LT(rel_err((jp - jm) / (2 * h), jdot), 1e-6);
  // qdd from joint_motion against the second difference of q.
  const JointMotion jmo = joint_motion(g, p, mo.v(t), mo.a0);
  EXPECT_LT(rel_err(jmo.qd, qd), 1e-14);
  const Vec2 qdd_fd = (pose_at(g, m, mo.c(t + 1e-4)).q - 2 * p.q + pose_at(g, m, mo.c(t - 1e-4)).q) / 1e-8;
  EXPECT_LT(rel_err(qdd_fd, jmo.qdd), 1e-6);
}

TEST(Kinematics, JRefusedAtTheLocusKRegular) {
  const Geometry g = ifma_geometry();
  const NearestLocusPoint s = nearest_locus_point(g, WorkingMode{}, Vec2(0.0553, 0.2));
  ASSERT_TRUE(s.found);
  const Mat2 a = matrix_a(s.pose);
  const Vec2 b = matrix_b(g, s.pose);
  Mat2 j = Mat2::Constant(7.0);
  EXPECT_FALSE(matrix_j(a, b, 1e8, j));
  EXPECT_EQ(j, Mat2::Constant(7.0));  // untouched
  const Mat2 k = matrix_k(a, b);
  EXPECT_TRUE(k.allFinite());
  EXPECT_LT(cond_b(g, s.pose), 10.0);  // the crossing point is far from Type 1
  EXPECT_EQ(classify(g, s.pose, 30.0, 10.0), Singularity::type2);
}

TEST(Kinematics, NullDirectionOrthogonalOnLocusAndCondGrows) {
  const Geometry g = ifma_geometry();
  const WorkingMode m{};
  const auto curves = type2_locus(g, m);
  ASSERT_FALSE(curves.empty());
  int checked = 0;
  for (const auto& curve : curves)
    for (size_t i = 0; i < curve.points.size(); i += 25) {
      const NearestLocusPoint s = nearest_locus_point(g, m, curve.points[i]);
      ASSERT_TRUE(s.found);
      if (cond_b(g, s.pose) > 50) continue;  // near the Type 1 ends of the curve
      EXPECT_LT(s.distance, 1e-9);
      const Mat2 a = matrix_a(s.pose);
      const Vec2 ts = null_direction(a);
      EXPECT_NEAR(ts.norm(), 1.0, 1e-12);
      EXPECT_LT(std::abs(a.row(0).dot(ts)) / g.l2, 1e-9);
      EXPECT_LT(std::abs(a.row(1).dot(ts)) / g.l3, 1e-9);
      ++checked;
    }
  EXPECT_GT(checked, 30);
  // cond(A) grows like 1/distance along the locus normal.
  const NearestLocusPoint s = nearest_locus_point(g, m, Vec2(0.0553, 0.2));
  const Vec2 n = Vec2(0.0553, 0.25) - s.pose.c;  // roughly outward
  double prev = 0;
  for (double d = 1e-2; d >= 1e-8; d /= 10) {
    const Pose p = pose_at(g, m, s.pose.c + d * n.normalized());
    const double c = cond(matrix_a(p));
    EXPECT_GT(c, prev * 5) << d;
    prev = c;
  }
  EXPECT_GT(prev, 1e6);
}
