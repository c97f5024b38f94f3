// GCC 12 reports a false "may be used uninitialized" inside Eigen's Householder application.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <fivebar/planner/crossing_polynomial.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace fivebar {

namespace {
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}
int boundary_per_axis(const CrossingConditions& c) { return c.rest_acceleration ? 6 : 4; }
std::string compact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

int condition_count(const CrossingConditions& c) {
  const int crit = c.vanish + 1;
  return 2 * (boundary_per_axis(c) + 1) + (c.criterion == Criterion::wp_zero ? 2 * crit : crit);
}

int default_degree(const CrossingConditions& c) { return boundary_per_axis(c) + 1 + c.vanish + 1; }

CrossingSystem crossing_system(const CrossingConditions& c, int degree) {
  const int nc = degree + 1, n = 2 * nc, m = condition_count(c);
  CrossingSystem s;
  s.tscale = std::max(c.ts, c.tf - c.ts);
  const double tsc = s.tscale;
  const double w0 = -c.ts / tsc, w1 = (c.tf - c.ts) / tsc;
  s.e.setZero(m, n);
  s.r.setZero(m);
  int row = 0;
  // Row of d^j x_axis / dw^j at w (coefficient k!/(k-j)! w^(k-j)).
  auto deriv_row = [&](int axis, int j, double w, double weight) {
    double wp = 1;  // w^(k-j)
    for (int k = j; k < nc; ++k) {
      double f = 1;
      for (int i = 0; i < j; ++i) f *= (k - i);
      s.e(row, axis * nc + k) += weight * f * wp;
      wp *= w;
    }
  };
  // Time derivatives in w units: d^j x/dw^j = T^j d^j x/dt^j.
  for (int axis = 0; axis < 2; ++axis) {
    const double given[4] = {c.start[axis], c.start_velocity[axis] * tsc, c.end[axis], c.end_velocity[axis] * tsc};
    deriv_row(axis, 0, w0, 1), s.r[row++] = given[0];
    deriv_row(axis, 1, w0, 1), s.r[row++] = given[1];
    deriv_row(axis, 0, w1, 1), s.r[row++] = given[2];
    deriv_row(axis, 1, w1, 1), s.r[row++] = given[3];
    if (c.rest_acceleration) {
      deriv_row(axis, 2, w0, 1), s.r[row++] = 0;
      deriv_row(axis, 2, w1, 1), s.r[row++] = 0;
    }
    deriv_row(axis, 0, 0.0, 1), s.r[row++] = c.singular[axis];  // x(ts) = x_s
  }
  // Crossing criterion at ts: w_p = m3 ẍ, so dⁱw_p/dtⁱ ∝ x^(i+2).
  for (int i = 0; i <= c.vanish; ++i) {
    if (c.criterion == Criterion::wp_zero) {
      for (int axis = 0; axis < 2; ++axis) deriv_row(axis, i + 2, 0.0, 1), s.r[row++] = 0;  // eq. 14
    } else {
      deriv_row(0, i + 2, 0.0, c.null_direction.x());  // eq. 7-8: t_sᵀ dⁱw_p/dtⁱ = 0
      deriv_row(1, i + 2, 0.0, c.null_direction.y());
      s.r[row++] = 0;
    }
  }
  for (int i = 0; i < m; ++i) {  // unit rows
    const double nrm = s.e.row(i).norm();
    if (nrm > 0) {
      s.e.row(i) /= nrm;
      s.r[i] /= nrm;
    }
  }
  // Q_jk = j(j-1) k(k-1) ∫ w^(j+k-4) dw per axis.
  s.q.setZero(n, n);
  for (int j = 2; j < nc; ++j)
    for (int k = 2; k < nc; ++k) {
      const int p = j + k - 3;
      const double integral = (std::pow(w1, p) - std::pow(w0, p)) / p;
      const double v = double(j * (j - 1)) * double(k * (k - 1)) * integral;
      s.q(j, k) = v;
      s.q(nc + j, nc + k) = v;
    }
  return s;
}

namespace {

using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDegree + 1, kMaxDegree + 1>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDegree + 1, 1>;
using Index = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxDegree + 1, 1>;

double ipow(double w, int k) {  // w^k, k >= 0, by multiplication (relative error <= k ulp)
  double p = 1;
  for (int i = 0; i < k; ++i) p *= w;
  return p;
}
double falling(int j, int d) {  // j! / (j - d)!
  double f = 1;
  for (int i = 0; i < d; ++i) f *= (j - i);
  return f;
}
double dpow(int j, int d, double w) { return j < d ? 0.0 : falling(j, d) * ipow(w, j - d); }  // d^d w^j / dw^d

enum class QpFail { none, dependent, not_unique };

// min ½ zᵀH z + gᵀz subject to F z = f (F has full row rank, rows ≤ columns), by the null-space
// method on unit-column-scaled variables: Fᵀ P = Q [R; 0], z = Q₁ y₁ + Q₂ y₂.
// Rows and columns are scaled by the size of the terms that make up each entry (f_abs), not by the
// entries themselves, so an entry that cancels to rounding noise stays negligible and a dependent
// system shows up as a small pivot.
QpFail solve_eqp(SmallMat f_mat, SmallMat f_abs, SmallVec f, const SmallMat& h, const SmallVec& g, SmallVec& z,
                 int& rank) {
  const int m = static_cast<int>(f_mat.rows()), n = static_cast<int>(f_mat.cols());
  for (int i = 0; i < m; ++i) {
    const double nrm = f_abs.row(i).norm();
    if (nrm > 0) f_mat.row(i) /= nrm, f_abs.row(i) /= nrm, f[i] /= nrm;
  }
  SmallVec colscale(n);
  for (int k = 0; k < n; ++k) {
    const double nrm = f_abs.col(k).norm();
    colscale[k] = nrm > 0 ? 1.0 / nrm : 1.0;
    f_mat.col(k) *= colscale[k];
  }
  const SmallMat ft = f_mat.transpose();
  Eigen::ColPivHouseholderQR<SmallMat> qr(ft);
  qr.setThreshold(1e-13);
  rank = static_cast<int>(qr.rank());
  if (rank < m) return QpFail::dependent;
  SmallMat qfull = SmallMat::Identity(n, n);
  qfull.applyOnTheLeft(qr.householderQ());
  const SmallMat rtop = qr.matrixR().topLeftCorner(m, m);
  const SmallVec pf = qr.colsPermutation().transpose() * f;
  const SmallVec y1 = rtop.transpose().template triangularView<Eigen::Lower>().solve(pf);
  SmallVec y = qfull.leftCols(m) * y1;
  if (n > m) {
    const SmallMat hs = colscale.asDiagonal() * h * colscale.asDiagonal();
    const SmallVec gs = colscale.cwiseProduct(g);
    const SmallMat nsp = qfull.rightCols(n - m);
    const SmallMat hr = nsp.transpose() * hs * nsp;
    Eigen::LLT<SmallMat> llt(hr);
    const double dmax = hr.diagonal().maxCoeff();
    if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 1e-7 * std::sqrt(dmax)))
      return QpFail::not_unique;
    y += nsp * llt.solve(-(nsp.transpose() * (hs * y + gs)));
  }
  z = colscale.cwiseProduct(y);
  return QpFail::none;
}

// One axis: x(w) = Σ c_k w^k with c_0 = xs, c_k = 0 for zero_lo ≤ k ≤ zero_hi (conditions at ts),
// d^d x/dw^d = g[e][d] at w_e (e = 0: t = 0, e = 1: t = tf; d < r), minimum ∫ ẍ² dw.
struct AxisProblem {
  int degree = 8, r = 2, zero_lo = 2, zero_hi = 4;
  double w[2] = {-1, 1};
  double xs = 0;
  double g[2][3] = {{0, 0, 0}, {0, 0, 0}};
};

// Solving the conditions as one system loses digits when ts nears 0 or tf: the end next to ts
// (w_n, |w_n| = σ ≪ 1) and the conditions at ts form a cluster, and in any fixed basis (monomial,
// Chebyshev) the scaled system has condition ~σ^-(r + zero count) (1e12 at σ = 1e-3 with the
// defaults). The cluster is solved on its own instead: in u_k = c_k σ^k its r rows are σ-free
// small integer matrices, so the r lowest free coefficients c_L follow as c_L = α + Γ c_H with
// Γ_ih ∝ σ^(h - L_i) ≤ 1, exactly and without cancellation. The far end (|w_f| = 1) and the
// minimum ∫ ẍ² then fix the remaining c_H in a well-scaled system.
QpFail solve_axis(const AxisProblem& p, SmallVec& c, int& rank) {
  const int n = p.degree, r = p.r;
  Index u(n);
  int nu = 0;
  for (int k = 1; k <= n; ++k)
    if (k < p.zero_lo || k > p.zero_hi) u[nu++] = k;
  c.setZero(n + 1);
  c[0] = p.xs;
  for (int k = p.zero_lo; k <= std::min(p.zero_hi, n); ++k) c[k] = 0.0;
  rank = 0;
  if (nu < 2 * r) return QpFail::dependent;
  const int near = std::abs(p.w[0]) <= std::abs(p.w[1]) ? 0 : 1, far = 1 - near;
  const double wn = p.w[near], wf = p.w[far], sigma = std::abs(wn), sg = wn < 0 ? -1.0 : 1.0;
  const int nh = nu - r;
  // Cluster rows scaled by σ^d, in u_k = c_k σ^k: Σ_k u_k k!/(k-d)! sg^(k-d) = σ^d (g_d - [d = 0] xs).
  SmallMat a(r, r), rhs(r, nh + 1);
  for (int d = 0; d < r; ++d) {
    for (int i = 0; i < r; ++i) a(d, i) = dpow(u[i], d, sg);
    for (int h = 0; h < nh; ++h) rhs(d, 1 + h) = dpow(u[r + h], d, sg);
    rhs(d, 0) = ipow(sigma, d) * (p.g[near][d] - (d == 0 ? p.xs : 0.0));
  }
  Eigen::FullPivLU<SmallMat> lu(a);
  if (!lu.isInvertible()) return QpFail::dependent;  // never for the criteria here (det = m(m-1) or similar)
  const SmallMat sol = lu.solve(rhs);
  SmallVec alpha(r);
  SmallMat gamma(r, nh);
  for (int i = 0; i < r; ++i) {
    const double inv = 1.0 / ipow(sigma, u[i]);
    alpha[i] = sol(i, 0) * inv;
    for (int h = 0; h < nh; ++h) gamma(i, h) = -sol(i, 1 + h) * ipow(sigma, u[r + h] - u[i]);
  }
  // Far rows over c_H with c_L substituted.
  SmallMat fm(r, nh), fabs(r, nh);
  SmallVec fv(r);
  for (int d = 0; d < r; ++d) {
    fv[d] = p.g[far][d] - (d == 0 ? p.xs : 0.0);
    for (int i = 0; i < r; ++i) fv[d] -= dpow(u[i], d, wf) * alpha[i];
    for (int h = 0; h < nh; ++h) {
      double e = dpow(u[r + h], d, wf), mag = std::abs(e);
      for (int i = 0; i < r; ++i) {
        const double t = dpow(u[i], d, wf) * gamma(i, h);
        e += t;
        mag += std::abs(t);
      }
      fm(d, h) = e;
      fabs(d, h) = mag;
    }
  }
  // ∫ ẍ² dw over the free coefficients, then over c_H: c_U = P c_H + β, P = [Γ; I], β = [α; 0].
  SmallMat q(nu, nu);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) {
      const int ki = u[i], kj = u[j];
      if (ki < 2 || kj < 2) {
        q(i, j) = 0;
        continue;
      }
      const int e = ki + kj - 3;
      q(i, j) = falling(ki, 2) * falling(kj, 2) * (ipow(p.w[1], e) - ipow(p.w[0], e)) / e;
    }
  SmallMat pm = SmallMat::Zero(nu, nh);
  pm.topRows(r) = gamma;
  pm.bottomRows(nh).setIdentity();
  SmallVec beta = SmallVec::Zero(nu);
  beta.head(r) = alpha;
  const SmallMat hh = pm.transpose() * q * pm;
  const SmallVec gh = pm.transpose() * (q * beta);
  SmallVec ch;
  int far_rank = 0;
  const QpFail fail = solve_eqp(fm, fabs, fv, hh, gh, ch, far_rank);
  rank = r + far_rank;
  if (fail != QpFail::none) return fail;
  const SmallVec cl = alpha + gamma * ch;
  for (int i = 0; i < r; ++i) c[u[i]] = cl[i];
  for (int h = 0; h < nh; ++h) c[u[r + h]] = ch[h];
  return QpFail::none;
}

}  // namespace

Result<CrossingPolynomial, PlanFailure> solve_crossing(const CrossingConditions& c, int degree) {
  using R = Result<CrossingPolynomial, PlanFailure>;
  if (degree < 1 || degree > kMaxDegree)
    return R::failure(PlanFailure::bad_input, "PlanRequest::degree",
                      "degree " + std::to_string(degree) + " is outside 1.." + std::to_string(kMaxDegree));
  const int m = condition_count(c), ncoef = 2 * (degree + 1);
  if (m > ncoef)
    return R::failure(PlanFailure::ill_posed, "PlanRequest::degree",
                      "degree " + std::to_string(degree) + " has " + std::to_string(ncoef) + " coefficients for " +
                          std::to_string(m) + " conditions");
  const double tsc = std::max(c.ts, c.tf - c.ts);
  // The axes decouple: per axis for wp-zero; for the reciprocal criterion in the frame (t_s, t_s⊥),
  // where it reads c_k·t_s = 0 (k = 2..2+N) and leaves the t_s⊥ component free. The boundary
  // conditions and ∫‖ẍ‖² are the same in any orthonormal frame.
  Vec2 e0(1, 0), e1(0, 1);
  if (c.criterion == Criterion::reciprocal) {
    const double len = c.null_direction.norm();
    if (!(len > 0) || !std::isfinite(len))
      return R::failure(PlanFailure::bad_input, "CrossingConditions::null_direction", "t_s must be a finite non-zero vector");
    e0 = c.null_direction / len;
    e1 = perp(e0);
  }
  SmallVec coef[2];
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2& e = axis == 0 ? e0 : e1;
    AxisProblem ap;
    ap.degree = degree;
    ap.r = c.rest_acceleration ? 3 : 2;
    const bool zeros = c.criterion == Criterion::wp_zero || axis == 0;
    ap.zero_lo = 2;
    ap.zero_hi = zeros ? 2 + c.vanish : 1;
    ap.w[0] = -c.ts / tsc;
    ap.w[1] = (c.tf - c.ts) / tsc;
    ap.xs = e.dot(c.singular);
    ap.g[0][0] = e.dot(c.start);
    ap.g[0][1] = e.dot(c.start_velocity) * tsc;
    ap.g[1][0] = e.dot(c.end);
    ap.g[1][1] = e.dot(c.end_velocity) * tsc;
    int rank = 0;
    const QpFail fail = solve_axis(ap, coef[axis], rank);
    if (fail == QpFail::dependent)
      return R::failure(PlanFailure::ill_posed, "PlanRequest::t_cross",
                        "the " + std::to_string(m) + " crossing conditions are dependent at degree " +
                            std::to_string(degree) + " with t_s/t_f = " + compact(c.ts / c.tf) + " (the " +
                            std::to_string(2 * ap.r) + " boundary conditions of axis " + std::to_string(axis + 1) +
                            " have rank " + std::to_string(rank) + "); raise PlanRequest::degree");
    if (fail == QpFail::not_unique)
      return R::failure(PlanFailure::ill_posed, "PlanRequest::degree",
                        "minimum acceleration does not fix the free coefficients uniquely at degree " +
                            std::to_string(degree));
  }
  DynVector coeffs(ncoef);
  for (int k = 0; k <= degree; ++k) {
    const Vec2 ck = k == 0                              ? c.singular
                    : c.criterion == Criterion::wp_zero ? Vec2(coef[0][k], coef[1][k])
                                                        : Vec2(coef[0][k] * e0 + coef[1][k] * e1);
    coeffs[k] = ck.x();
    coeffs[degree + 1 + k] = ck.y();
  }
  if (!coeffs.allFinite())
    return R::failure(PlanFailure::ill_posed, "PlanRequest::t_cross",
                      "t_s/t_f = " + sci(c.ts / c.tf) + " is so close to an end that the polynomial's coefficients overflow");
  // Every condition against the size of its own terms (componentwise): the floor is the rounding
  // of the terms themselves, ~deg·1e-16; a failure here is a solver defect, never a user error.
  const CrossingSystem s = crossing_system(c, degree);
  for (int i = 0; i < m; ++i) {
    double terms = std::abs(s.r[i]);
    for (int j = 0; j < ncoef; ++j) terms = std::max(terms, std::abs(s.e(i, j) * coeffs[j]));
    const double resid = std::abs(s.e.row(i).dot(coeffs) - s.r[i]);
    if (!(resid <= 1e-9 * terms))
      return R::failure(PlanFailure::ill_posed, "PlanRequest::t_cross",
                        "the crossing conditions cannot be met accurately at t_s/t_f = " +
                            compact(c.ts / c.tf) + " with degree " + std::to_string(degree) + " and " +
                            std::to_string(c.vanish) + " vanishing derivatives (relative residual " +
                            sci(resid / terms) + " in condition " + std::to_string(i + 1) + ")");
  }
  CrossingPolynomial p;
  p.ts = c.ts;
  p.tf = c.tf;
  p.tscale = tsc;
  p.cx = coeffs.head(degree + 1);
  p.cy = coeffs.tail(degree + 1);
  return R::success(p);
}

}  // namespace fivebar
