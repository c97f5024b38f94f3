#include <fivebar/model/singularity.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace fivebar {
namespace {

constexpr double kPi = 3.14159265358979323846;

double distance_at(const Geometry& g, WorkingMode mode, LocusBranch br, double q1, const Vec2& p, Pose& pose) {
  if (!locus_pose(g, mode, br, q1, pose)) return std::numeric_limits<double>::infinity();
  return (pose.c - p).norm();
}

// Minimum of the distance over q1 in [lo, hi]: a scan (valid q1 may be a narrow sub-interval),
// then golden section around the best sample.
double refine(const Geometry& g, WorkingMode mode, LocusBranch br, double lo, double hi, const Vec2& p,
              Pose& best) {
  constexpr int n = 16;
  constexpr double r = 0.6180339887498949;
  Pose tmp;
  double fbest = std::numeric_limits<double>::infinity(), qbest = lo;
  for (int i = 0; i <= n; ++i) {
    const double q = lo + (hi - lo) * i / n;
    const double f = distance_at(g, mode, br, q, p, tmp);
    if (f < fbest) { fbest = f; qbest = q; }
  }
  if (!(fbest < std::numeric_limits<double>::infinity())) return fbest;
  const double w = (hi - lo) / n;
  lo = qbest - w;
  hi = qbest + w;
  double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
  double f1 = distance_at(g, mode, br, x1, p, tmp), f2 = distance_at(g, mode, br, x2, p, tmp);
  for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
    if (f1 <= f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - r * (hi - lo); f1 = distance_at(g, mode, br, x1, p, tmp);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + r * (hi - lo); f2 = distance_at(g, mode, br, x2, p, tmp);
    }
  }
  const double q = 0.5 * (lo + hi);
  double f = distance_at(g, mode, br, q, p, tmp);
  if (f <= fbest) {
    best = tmp;
    return f;
  }
  return distance_at(g, mode, br, qbest, p, best);
}

const LocusBranch kBranches[4] = {{false, +1}, {false, -1}, {true, +1}, {true, -1}};

}  // namespace

bool locus_pose(const Geometry& g, WorkingMode mode, LocusBranch br, double q1, Pose& out) {
  const double rho = br.folded ? std::abs(g.l2 - g.l3) : g.l2 + g.l3;
  if (rho <= 0.0) return false;
  const Vec2 pa = joint_a(g), pe = joint_e(g);
  const Vec2 b = pa + g.l1 * Vec2(std::cos(q1), std::sin(q1));
  Vec2 d;
  if (!circle_point(pe, b, g.l4, rho, br.side, d)) return false;
  // B, C, D aligned: extended C = B + l2 u; folded C = B ± l2 u (u = (D - B)/|BD|).
  const double kappa = (br.folded && g.l3 > g.l2) ? -1.0 : 1.0;
  const Vec2 c = b + (kappa * g.l2 / rho) * (d - b);
  // Must be the working mode's own branch of the IKM.
  const double s1 = cross(c - pa, b - pa), s2 = cross(c - pe, d - pe);
  if (!(s1 * mode.leg1 > 0 && s2 * mode.leg2 > 0)) return false;
  out.c = c;
  out.b = b;
  out.d = d;
  const Vec2 ed = d - pe;
  out.q = Vec2(q1, std::atan2(ed.y(), ed.x()));
  return true;
}

std::vector<LocusCurve> type2_locus(const Geometry& g, WorkingMode mode, int samples) {
  // Per branch: uniform samples in q1, subdivided where consecutive points are far apart (C moves
  // fast in q1 near the ends of a branch), ends located by bisection. Then arcs meeting end to end
  // (where the two elbow branches coincide) are joined.
  const double scale = std::max({g.l1, g.l4, g.l2 + g.l3});
  const double max_gap = 2e-3 * scale;  // m between consecutive points
  const double join_tol = 1e-5 * scale;
  const double step = 2.0 * kPi / samples;
  std::vector<LocusCurve> arcs;
  for (const LocusBranch& br : kBranches) {
    auto valid_at = [&](double q1, Vec2& c) {
      Pose p;
      const bool ok = locus_pose(g, mode, br, q1, p);
      c = p.c;
      return ok;
    };
    // Bisect between a valid and an invalid q1 to the last valid point.
    auto edge = [&](double good, double bad, double& q_edge) {
      Vec2 c, keep;
      valid_at(good, keep);
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (good + bad);
        if (valid_at(mid, c)) { good = mid; keep = c; } else { bad = mid; }
      }
      q_edge = good;
      return keep;
    };
    // Points strictly after (q0, c0) up to and including (q1, c1), subdivided to max_gap.
    std::function<void(double, const Vec2&, double, const Vec2&, int, std::vector<Vec2>&)> fill =
        [&](double q0, const Vec2& c0, double q1, const Vec2& c1, int depth, std::vector<Vec2>& out) {
          Vec2 cm;
          const double qm = 0.5 * (q0 + q1);
          if ((c1 - c0).norm() > max_gap && depth < 20 && valid_at(qm, cm)) {
            fill(q0, c0, qm, cm, depth + 1, out);
            fill(qm, cm, q1, c1, depth + 1, out);
          } else {
            out.push_back(c1);
          }
        };
    std::vector<char> valid(samples);
    std::vector<Vec2> pts(samples);
    int nvalid = 0;
    for (int i = 0; i < samples; ++i) {
      valid[i] = valid_at(-kPi + i * step, pts[i]);
      nvalid += valid[i];
    }
    if (nvalid == 0) continue;
    auto q_of = [&](long k) { return -kPi + k * step; };  // k may run past samples (wraps in angle)
    if (nvalid == samples) {
      LocusCurve cur{{pts[0]}, true};
      for (int i = 1; i <= samples; ++i) fill(q_of(i - 1), pts[i - 1], q_of(i), pts[i % samples], 0, cur.points);
      cur.points.pop_back();  // the wrap-around repeats the first point
      arcs.push_back(std::move(cur));
      continue;
    }
    int start = 0;  // an invalid sample followed by a valid one
    while (valid[start] || !valid[(start + 1) % samples]) ++start;
    for (long k = start + 1; k <= start + samples; ++k) {
      const int i = static_cast<int>(k % samples), prev = static_cast<int>((k - 1) % samples);
      if (!valid[i]) {
        if (valid[prev]) {
          double qe = 0;
          const Vec2 e = edge(q_of(k - 1), q_of(k), qe);
          fill(q_of(k - 1), pts[prev], qe, e, 0, arcs.back().points);
        }
        continue;
      }
      if (!valid[prev]) {
        double qe = 0;
        const Vec2 e = edge(q_of(k), q_of(k - 1), qe);
        arcs.push_back({{e}, false});
        fill(qe, e, q_of(k), pts[i], 0, arcs.back().points);
      } else {
        fill(q_of(k - 1), pts[prev], q_of(k), pts[i], 0, arcs.back().points);
      }
    }
  }
  // Join open arcs end to end.
  auto close = [&](const Vec2& u, const Vec2& v) { return (u - v).norm() < join_tol; };
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < arcs.size() && !merged; ++i) {
      for (size_t j = i + 1; j < arcs.size() && !merged; ++j) {
        if (arcs[i].closed || arcs[j].closed) continue;
        auto& a = arcs[i].points;
        auto& b = arcs[j].points;
        if (close(a.back(), b.front())) {
        } else if (close(a.back(), b.back())) {
          std::reverse(b.begin(), b.end());
        } else if (close(a.front(), b.front())) {
          std::reverse(a.begin(), a.end());
        } else if (close(a.front(), b.back())) {
          std::reverse(a.begin(), a.end());
          std::reverse(b.begin(), b.end());
        } else {
          continue;
        }
        a.insert(a.end(), b.begin() + 1, b.end());
        arcs.erase(arcs.begin() + static_cast<long>(j));
        merged = true;
      }
    }
  }
  for (auto& a : arcs)
    if (!a.closed && a.points.size() > 2 && close(a.points.front(), a.points.back())) {
      a.points.pop_back();
      a.closed = true;
    }
  return arcs;
}

NearestLocusPoint nearest_locus_point(const Geometry& g, WorkingMode mode, const Vec2& p, double local_radius) {
  NearestLocusPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](LocusBranch br, double lo, double hi) {
    Pose pose;
    const double d = refine(g, mode, br, lo, hi, p, pose);
    if (d < best.distance) {
      best.distance = d;
      best.pose = pose;
      best.found = true;
    }
  };
  // Local: the locus point nearest p has nearly p's own q1 (any leg-1 elbow through p's IKM).
  const IkmResult ik = inverse_kinematics(g, mode, p);
  if (ik.ok()) {
    const double half = 4.0 * local_radius / std::max(1e-9, g.l1);
    for (const LocusBranch& br : kBranches) consider(br, ik.pose.q.x() - half, ik.pose.q.x() + half);
    if (best.found && best.distance <= local_radius) return best;
  }
  // Global: scan of every branch, refined around the best sample of each. Fine enough for the
  // narrow q1 intervals of the folded branch (0.13 % of the turn on the IFMA robot); runs only for
  // points off the locus (errors and --snap).
  constexpr int n = 16384;
  const double step = 2.0 * kPi / n;
  for (const LocusBranch& br : kBranches) {
    double dmin = std::numeric_limits<double>::infinity();
    int imin = -1;
    Pose tmp;
    for (int i = 0; i < n; ++i) {
      const double d = distance_at(g, mode, br, -kPi + i * step, p, tmp);
      if (d < dmin) { dmin = d; imin = i; }
    }
    if (imin >= 0) consider(br, -kPi + (imin - 1) * step, -kPi + (imin + 1) * step);
  }
  return best;
}

}  // namespace fivebar
