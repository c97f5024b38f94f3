#include <fivebar/model/kinematics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fivebar {
namespace {

// The intersection point for centre distance `dist` > 0 along d (law of cosines, then the
// perpendicular offset).
inline Vec2 place(const Vec2& center, const Vec2& d, double dist, double r1, double r2, int side) {
  const double inv = 1.0 / dist;
  const double along = 0.5 * (r1 * r1 - r2 * r2 + dist * dist) * inv;
  const double h = std::sqrt(std::max(0.0, r1 * r1 - along * along));
  const Vec2 u = d * inv;
  return center + along * u + (side * h) * perp(u);
}

// Elbow point of a leg from pivot P to C: |E - P| = lp, |C - E| = ld, on side `side` of P->C
// (+1 left). Returns false with status when unreachable.
bool elbow(const Vec2& pivot, const Vec2& c, double lp, double ld, int side, Vec2& out, Reach& status,
           double& violation, double& margin) {
  const Vec2 d = c - pivot;
  const double dist = d.norm();
  const double outer = lp + ld, inner = std::abs(lp - ld);
  if (dist > outer) {
    status = Reach::too_far;
    violation = dist - outer;
    return false;
  }
  if (dist < inner || dist == 0.0) {
    status = Reach::too_close;
    violation = inner - dist;
    return false;
  }
  margin = std::min(outer - dist, dist - inner);
  out = place(pivot, d, dist, lp, ld, side);
  return true;
}

}  // namespace

bool circle_point(const Vec2& center, const Vec2& other, double r1, double r2, int side, Vec2& out) {
  const Vec2 d = other - center;
  const double dist = d.norm();
  if (dist == 0.0 || dist > r1 + r2 || dist < std::abs(r1 - r2)) return false;
  out = place(center, d, dist, r1, r2, side);
  return true;
}

IkmResult inverse_kinematics(const Geometry& g, WorkingMode mode, const Vec2& c) {
  IkmResult res = inverse_kinematics_elbows(g, mode, c);
  if (res.ok()) {
    const Vec2 ab = res.pose.b - joint_a(g), ed = res.pose.d - joint_e(g);
    res.pose.q = Vec2(std::atan2(ab.y(), ab.x()), std::atan2(ed.y(), ed.x()));
  }
  return res;
}

IkmResult inverse_kinematics_elbows(const Geometry& g, WorkingMode mode, const Vec2& c) {
  IkmResult res;
  res.pose.c = c;
  const Vec2 pa = joint_a(g), pe = joint_e(g);
  double m1 = 0, m2 = 0;
  if (!elbow(pa, c, g.l1, g.l2, mode.leg1, res.pose.b, res.status, res.violation, m1)) {
    res.leg = 1;
    return res;
  }
  if (!elbow(pe, c, g.l4, g.l3, mode.leg2, res.pose.d, res.status, res.violation, m2)) {
    res.leg = 2;
    return res;
  }
  res.margin = std::min(m1, m2);
  return res;
}

DkmResult direct_kinematics(const Geometry& g, const Vec2& q) {
  DkmResult res;
  res.b = joint_a(g) + g.l1 * Vec2(std::cos(q.x()), std::sin(q.x()));
  res.d = joint_e(g) + g.l4 * Vec2(std::cos(q.y()), std::sin(q.y()));
  const Vec2 r = res.d - res.b;
  const double dist = r.norm();
  if (dist > g.l2 + g.l3) {
    res.status = Reach::too_far;
    res.violation = dist - (g.l2 + g.l3);
    return res;
  }
  if (dist < std::abs(g.l2 - g.l3) || dist == 0.0) {
    res.status = Reach::too_close;
    res.violation = std::abs(g.l2 - g.l3) - dist;
    return res;
  }
  // (C - B) × (C - D) for C on side s of B->D equals s h |BD|: the side is the assembly sign.
  res.c[0] = place(res.b, r, dist, g.l2, g.l3, +1);
  res.c[1] = place(res.b, r, dist, g.l2, g.l3, -1);
  return res;
}

bool direct_kinematics_nearest(const Geometry& g, const Vec2& q, const Vec2& hint, Pose& out) {
  const DkmResult r = direct_kinematics(g, q);
  if (!r.ok()) return false;
  const int k = (r.c[0] - hint).squaredNorm() <= (r.c[1] - hint).squaredNorm() ? 0 : 1;
  out.c = r.c[k];
  out.q = q;
  out.b = r.b;
  out.d = r.d;
  return true;
}

Mat2 matrix_a(const Pose& p) {
  Mat2 a;
  a.row(0) = (p.c - p.b).transpose();
  a.row(1) = (p.c - p.d).transpose();
  return a;
}

Vec2 matrix_b(const Geometry& g, const Pose& p) {
  return Vec2(cross(p.b - joint_a(g), p.c - p.b), cross(p.d - joint_e(g), p.c - p.d));
}

Mat2 matrix_k(const Mat2& a, const Vec2& b) {
  Mat2 k;
  k.row(0) = a.row(0) / b.x();
  k.row(1) = a.row(1) / b.y();
  return k;
}

Mat2 matrix_a_dot(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& qd) {
  // Elbow velocities Ḃ = qd1 perp(B - A), Ḋ = qd2 perp(D - E); rows of Ȧ: (v - Ḃ)ᵀ, (v - Ḋ)ᵀ.
  Mat2 ad;
  ad.row(0) = (v - qd.x() * perp(p.b - joint_a(g))).transpose();
  ad.row(1) = (v - qd.y() * perp(p.d - joint_e(g))).transpose();
  return ad;
}

Vec2 matrix_b_dot(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& qd) {
  const Vec2 ab = p.b - joint_a(g), ed = p.d - joint_e(g);
  const Vec2 bdot = qd.x() * perp(ab), ddot = qd.y() * perp(ed);
  return Vec2(cross(bdot, p.c - p.b) + cross(ab, v - bdot), cross(ddot, p.c - p.d) + cross(ed, v - ddot));
}

Mat2 matrix_k_dot(const Vec2& b, const Mat2& a_dot, const Vec2& b_dot, const Mat2& k) {
  // d/dt(B⁻¹A) = B⁻¹(Ȧ - Ḃ K)
  Mat2 kd;
  kd.row(0) = (a_dot.row(0) - b_dot.x() * k.row(0)) / b.x();
  kd.row(1) = (a_dot.row(1) - b_dot.y() * k.row(1)) / b.y();
  return kd;
}

double cond(const Mat2& m) {
  // σ1² + σ2² = ‖m‖_F², σ1 σ2 = |det m|  =>  cond = σ1² / |det|.
  const double f2 = m.squaredNorm();
  const double det = std::abs(m.determinant());
  if (det == 0.0) return std::numeric_limits<double>::infinity();
  const double disc = std::sqrt(std::max(0.0, f2 * f2 - 4.0 * det * det));
  const double s1sq = 0.5 * (f2 + disc);
  return s1sq / det;
}

bool cond_exceeds(const Mat2& m, double threshold) {
  // cond = c with c + 1/c = ‖m‖_F² / |det m|, increasing in c ≥ 1.
  return m.squaredNorm() > std::abs(m.determinant()) * (threshold + 1.0 / threshold);
}

bool matrix_j(const Mat2& a, const Vec2& b, double max_cond, Mat2& j) {
  if (!(cond(a) <= max_cond)) return false;
  const Mat2 ainv = a.inverse();  // 2x2 closed form, well conditioned here
  j = ainv * b.asDiagonal();
  return true;
}

bool matrix_j_dot(const Mat2& a, const Mat2& a_dot, const Vec2& b_dot, const Mat2& j, double max_cond,
                  Mat2& j_dot) {
  if (!(cond(a) <= max_cond)) return false;
  j_dot = a.inverse() * (Mat2(b_dot.asDiagonal()) - a_dot * j);
  return true;
}

double cond_b(const Geometry& g, const Pose& p) {
  const Vec2 bd = matrix_b(g, p);
  const double s1 = std::abs(bd.x()) / (g.l1 * g.l2), s2 = std::abs(bd.y()) / (g.l4 * g.l3);
  const double s = std::min(s1, s2);
  return s > 0 ? 1.0 / s : std::numeric_limits<double>::infinity();
}

Vec2 null_direction(const Mat2& a) {
  // Eigenvector of AᵀA for its smallest eigenvalue, in closed form.
  const Mat2 ata = a.transpose() * a;
  const double p = ata(0, 0), r = ata(1, 1), s = ata(0, 1);
  const double mean = 0.5 * (p + r);
  const double lmin = mean - std::hypot(0.5 * (p - r), s);
  // (ata - lmin I) n = 0: take the larger of the two candidate vectors for accuracy.
  const Vec2 n1(s, lmin - p), n2(lmin - r, s);
  Vec2 n = n1.squaredNorm() >= n2.squaredNorm() ? n1 : n2;
  const double len = n.norm();
  if (len == 0.0) return Vec2(1.0, 0.0);  // A ∝ identity: every direction is equally (un)constrained
  n /= len;
  return n;
}

Singularity classify(const Geometry& g, const Pose& p, double max_cond_a, double max_cond_b) {
  const bool t1 = !(cond_b(g, p) <= max_cond_b);
  const bool t2 = !(cond(matrix_a(p)) <= max_cond_a);
  if (t1 && t2) return Singularity::type3;
  if (t1) return Singularity::type1;
  if (t2) return Singularity::type2;
  return Singularity::none;
}

JointMotion joint_motion(const Geometry& g, const Pose& p, const Vec2& v, const Vec2& acc) {
  return joint_motion(g, p, matrix_a(p), matrix_b(g, p), v, acc);
}

JointMotion joint_motion(const Geometry& g, const Pose& p, const Mat2& a, const Vec2& b, const Vec2& v,
                         const Vec2& acc) {
  JointMotion jm;
  jm.qd = Vec2(a.row(0).dot(v) / b.x(), a.row(1).dot(v) / b.y());
  const Mat2 ad = matrix_a_dot(g, p, v, jm.qd);
  const Vec2 bd = matrix_b_dot(g, p, v, jm.qd);
  // A a + Ȧ v = Ḃ qd + B qdd  (time derivative of A v = B qd)
  const Vec2 rhs = a * acc + ad * v - bd.cwiseProduct(jm.qd);
  jm.qdd = rhs.cwiseQuotient(b);
  return jm;
}

}  // namespace fivebar
