// Five-bar kinematics: IKM, DKM, loop-closure matrices A, B (A v = B qd), K = B⁻¹A, J = A⁻¹B and
// their time derivatives, singularity measures. Fixed-size Eigen types, no heap allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <fivebar/model/robot.hpp>

namespace fivebar {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

inline double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }
inline Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }  // +90° rotation

inline Vec2 joint_a(const Geometry& g) { return Vec2(-0.5 * g.a, 0.0); }
inline Vec2 joint_e(const Geometry& g) { return Vec2(0.5 * g.a, 0.0); }

// The point of circle(center, r1) ∩ circle(other, r2) on side `side` (+1 left) of center->other.
bool circle_point(const Vec2& center, const Vec2& other, double r1, double r2, int side, Vec2& out);

// A closed configuration: end-effector C, joint angles q, elbow points B and D.
struct Pose {
  Vec2 c = Vec2::Zero();
  Vec2 q = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  Vec2 d = Vec2::Zero();
};

enum class Reach {
  ok,
  too_far,    // |C - pivot| > proximal + distal
  too_close,  // |C - pivot| < |proximal - distal|
};
inline const char* to_string(Reach r) { return r == Reach::ok ? "ok" : r == Reach::too_far ? "too_far" : "too_close"; }

// Inverse kinematics. On failure `leg` (1 or 2) names the first leg that cannot reach and
// `violation` says by how much (m, > 0). On success `margin` is the smallest distance (m) by which
// either leg is inside its reachable annulus.
struct IkmResult {
  Reach status = Reach::ok;
  int leg = 0;
  double violation = 0.0;
  double margin = 0.0;
  Pose pose;
  bool ok() const { return status == Reach::ok; }
};
IkmResult inverse_kinematics(const Geometry& g, WorkingMode mode, const Vec2& c);
// The same without the joint angles (pose.q left zero): elbows only, no trigonometry.
IkmResult inverse_kinematics_elbows(const Geometry& g, WorkingMode mode, const Vec2& c);

// Direct kinematics: both assembly modes. c[0] has assembly sign +1, c[1] sign -1
// (sign of (C - B) × (C - D)); at a Type 2 singularity the two coincide.
struct DkmResult {
  Reach status = Reach::ok;  // too_far: |BD| > l2 + l3; too_close: |BD| < |l2 - l3|
  double violation = 0.0;
  Vec2 c[2];
  Vec2 b = Vec2::Zero();
  Vec2 d = Vec2::Zero();
  bool ok() const { return status == Reach::ok; }
};
DkmResult direct_kinematics(const Geometry& g, const Vec2& q);
// The DKM solution nearest `hint` (the paper's choice from the desired pose, Sec. III-A).
bool direct_kinematics_nearest(const Geometry& g, const Vec2& q, const Vec2& hint, Pose& out);

// Loop closure |C - B|² = l2², |C - D|² = l3² differentiated: A v = diag(b) qd.
// Rows of A: (C - B)ᵀ, (C - D)ᵀ. b_1 = (B - A) × (C - B), b_2 = (D - E) × (C - D).
Mat2 matrix_a(const Pose& p);
Vec2 matrix_b(const Geometry& g, const Pose& p);  // diagonal of B
inline double det_a(const Pose& p) { return cross(p.c - p.b, p.c - p.d); }
// Assembly mode: sign of (C - B) × (C - D); 0 exactly on the Type 2 locus.
inline int assembly_sign(const Pose& p) {
  const double s = det_a(p);
  return (s > 0) - (s < 0);
}

// K = B⁻¹A (qd = K v). Regular through Type 2 singularities; singular only at Type 1.
Mat2 matrix_k(const Mat2& a, const Vec2& b);
// Time derivatives along a motion with task velocity v and joint velocity qd.
Mat2 matrix_a_dot(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& qd);
Vec2 matrix_b_dot(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& qd);
Mat2 matrix_k_dot(const Vec2& b, const Mat2& a_dot, const Vec2& b_dot, const Mat2& k);

// J = A⁻¹B, only where A is invertible: returns false (and leaves j untouched) when
// cond(A) > max_cond. J̇ = A⁻¹(Ḃ - Ȧ J).
bool matrix_j(const Mat2& a, const Vec2& b, double max_cond, Mat2& j);
bool matrix_j_dot(const Mat2& a, const Mat2& a_dot, const Vec2& b_dot, const Mat2& j, double max_cond,
                  Mat2& j_dot);

// 2-norm condition number (σmax/σmin); +inf for a singular matrix.
double cond(const Mat2& m);
// cond(m) > threshold (≥ 1), without a square root or a division.
bool cond_exceeds(const Mat2& m, double threshold);
// Type 1 measure: 1 / min_i |sin(angle between proximal and distal link i)|. The literal condition
// number of the diagonal B would only compare the legs; this one grows without bound at Type 1.
double cond_b(const Geometry& g, const Pose& p);
// Unit null direction t_s of A (eq. 5): the right singular vector of the smallest singular value.
Vec2 null_direction(const Mat2& a);

enum class Singularity { none, type1, type2, type3 };
inline const char* to_string(Singularity s) {
  switch (s) {
    case Singularity::none: return "none";
    case Singularity::type1: return "type1";
    case Singularity::type2: return "type2";
    case Singularity::type3: return "type3";
  }
  return "?";
}
// Classification with thresholds on cond(B) and cond(A).
Singularity classify(const Geometry& g, const Pose& p, double max_cond_a, double max_cond_b);

// Task-space motion mapped to the joints without J: qd = K v, qdd = B⁻¹(A a + Ȧ v - Ḃ qd).
struct JointMotion {
  Vec2 qd = Vec2::Zero();
  Vec2 qdd = Vec2::Zero();
};
JointMotion joint_motion(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& acc);
// The same with A = matrix_a(p) and B = matrix_b(g, p) already at hand.
JointMotion joint_motion(const Geometry& g, const Pose& p, const Mat2& a, const Vec2& b, const Vec2& v,
                         const Vec2& acc);

}  // namespace fivebar
