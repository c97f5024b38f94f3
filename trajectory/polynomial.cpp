#include <fivebar/trajectory/polynomial.hpp>

#include <cmath>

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

}  // namespace fivebar
