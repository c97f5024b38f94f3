// GCC 12 reports a false "may be used uninitialized" inside Eigen's Householder application.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "planner/crossing_polynomial.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <cstdio>
#include <string>

namespace fivebar {

void CrossingPolynomial::evaluate(double t, Vec2& x, Vec2& v, Vec2& a) const {
  const double w = (t - ts) / tscale;
  const int n = degree();
  double p0x = 0, p1x = 0, p2x = 0, p0y = 0, p1y = 0, p2y = 0;
  for (int k = n; k >= 0; --k) {  // Horner for the value and two derivatives in w
    p2x = p2x * w + 2 * p1x;
    p1x = p1x * w + p0x;
    p0x = p0x * w + cx[k];
    p2y = p2y * w + 2 * p1y;
    p1y = p1y * w + p0y;
    p0y = p0y * w + cy[k];
  }
  const double it = 1.0 / tscale;
  x = Vec2(p0x, p0y);
  v = Vec2(p1x, p1y) * it;
  a = Vec2(p2x, p2y) * (it * it);
}

Vec2 CrossingPolynomial::derivative(double t, int order) const {
  const double w = (t - ts) / tscale;
  Vec2 out = Vec2::Zero();
  for (int k = degree(); k >= order; --k) {
    double f = 1;
    for (int j = 0; j < order; ++j) f *= (k - j);
    out = out * w + f * Vec2(cx[k], cy[k]);
  }
  return out / std::pow(tscale, order);
}

namespace {
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}
int boundary_per_axis(const CrossingConditions& c) { return c.rest_acceleration ? 6 : 4; }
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

Result<CrossingPolynomial> solve_crossing(const CrossingConditions& c, int degree) {
  using R = Result<CrossingPolynomial>;
  if (degree < 1 || degree > kMaxDegree)
    return R::failure(Status::bad_input, "--degree",
                      "degree " + std::to_string(degree) + " is outside 1.." + std::to_string(kMaxDegree));
  const CrossingSystem s = crossing_system(c, degree);
  const int n = static_cast<int>(s.e.cols()), m = static_cast<int>(s.e.rows());
  if (m > n)
    return R::failure(Status::ill_posed, "--degree",
                      "degree " + std::to_string(degree) + " has " + std::to_string(n) + " coefficients for " +
                          std::to_string(m) + " conditions");
  // Conditions at ts fix single coefficients (x(ts) = c0, ẍ(ts) ∝ c2, ...): set those exactly and
  // eliminate them, so they hold to the last bit.
  DynVector coeffs = DynVector::Zero(n);
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, 2 * (kMaxDegree + 1), 1> fixed = decltype(fixed)::Zero(n);
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, 2 * (kMaxDegree + 1), 1> single_row = decltype(single_row)::Zero(m);
  for (int i = 0; i < m; ++i) {
    int nz = 0, at = -1;
    for (int j = 0; j < n; ++j)
      if (s.e(i, j) != 0.0) ++nz, at = j;
    if (nz == 1 && !fixed[at]) {
      fixed[at] = 1;
      single_row[i] = 1;
      coeffs[at] = s.r[i] / s.e(i, at);
    }
  }
  const int nf = fixed.sum(), mr = m - single_row.sum(), nr = n - nf;
  // Reduced system over the remaining coefficients, columns scaled to unit norm.
  DynMatrix e(mr, nr);
  DynVector r(mr);
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, 2 * (kMaxDegree + 1), 1> cols(nr);
  for (int j = 0, k = 0; j < n; ++j)
    if (!fixed[j]) cols[k++] = j;
  for (int i = 0, row = 0; i < m; ++i) {
    if (single_row[i]) continue;
    r[row] = s.r[i] - s.e.row(i).dot(coeffs);
    for (int k = 0; k < nr; ++k) e(row, k) = s.e(i, cols[k]);
    ++row;
  }
  DynVector colscale(nr);
  for (int k = 0; k < nr; ++k) {
    const double nrm = e.col(k).norm();
    colscale[k] = nrm > 0 ? 1.0 / nrm : 1.0;
    e.col(k) *= colscale[k];
  }
  // Eᵀ P = Q [R; 0]: particular solution from R, null space from the trailing columns of Q.
  const DynMatrix et = e.transpose();
  Eigen::ColPivHouseholderQR<DynMatrix> qr(et);
  qr.setThreshold(1e-13);
  if (qr.rank() < mr)
    return R::failure(Status::ill_posed, "--t-cross",
                      "the " + std::to_string(m) + " crossing conditions are dependent at degree " +
                          std::to_string(degree) + " with t_s/t_f = " + std::to_string(c.ts / c.tf) + " (rank " +
                          std::to_string(qr.rank() + m - mr) + "); raise --degree or move t_s towards t_f/2");
  DynMatrix qfull = DynMatrix::Identity(nr, nr);
  qfull.applyOnTheLeft(qr.householderQ());
  const DynMatrix rtop = qr.matrixR().topLeftCorner(mr, mr);
  const DynVector pr = qr.colsPermutation().transpose() * r;
  const DynVector y1 = rtop.transpose().template triangularView<Eigen::Lower>().solve(pr);
  DynVector u = qfull.leftCols(mr) * y1;  // scaled reduced coefficients
  if (nr > mr) {
    // Minimum ∫‖ẍ‖² over the null space: Q in the reduced, scaled coordinates.
    DynMatrix qr_cost(nr, nr);
    DynVector lin(nr);
    const DynVector qc = s.q * coeffs;  // cross term with the fixed coefficients
    for (int a = 0; a < nr; ++a) {
      lin[a] = qc[cols[a]] * colscale[a];
      for (int b = 0; b < nr; ++b) qr_cost(a, b) = s.q(cols[a], cols[b]) * colscale[a] * colscale[b];
    }
    const DynMatrix nsp = qfull.rightCols(nr - mr);
    const DynMatrix h = nsp.transpose() * qr_cost * nsp;
    Eigen::LLT<DynMatrix> llt(h);
    const double dmax = h.diagonal().maxCoeff();
    if (llt.info() != Eigen::Success ||
        !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 1e-7 * std::sqrt(dmax)))
      return R::failure(Status::ill_posed, "--degree",
                        "minimum acceleration does not fix the free coefficients uniquely at degree " +
                            std::to_string(degree));
    const DynVector z = llt.solve(-(nsp.transpose() * (qr_cost * u + lin)));
    u += nsp * z;
  }
  for (int k = 0; k < nr; ++k) coeffs[cols[k]] = u[k] * colscale[k];
  // The monomial basis loses digits when ts nears 0 or tf (coefficients grow like 1/σ^k): check
  // every condition against the size of its terms and refuse an inaccurate answer.
  for (int i = 0; i < m; ++i) {
    double terms = std::abs(s.r[i]);
    for (int j = 0; j < n; ++j) terms = std::max(terms, std::abs(s.e(i, j) * coeffs[j]));
    const double resid = std::abs(s.e.row(i).dot(coeffs) - s.r[i]);
    if (!(resid <= 1e-9 * std::max(terms, 1e-3)))
      return R::failure(Status::ill_posed, "--t-cross",
                        "the crossing conditions cannot be met accurately at t_s/t_f = " +
                            std::to_string(c.ts / c.tf) + " with degree " + std::to_string(degree) + " and " +
                            std::to_string(c.vanish) + " vanishing derivatives (relative residual " +
                            sci(resid / std::max(terms, 1e-3)) + "); move t_s towards t_f/2 or lower --vanish");
  }
  CrossingPolynomial p;
  p.ts = c.ts;
  p.tf = c.tf;
  p.tscale = s.tscale;
  p.cx = coeffs.head(degree + 1);
  p.cy = coeffs.tail(degree + 1);
  return R::success(p);
}

}  // namespace fivebar
