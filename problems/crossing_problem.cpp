#include "problems/crossing_problem.hpp"
#include "problems/second_order.hpp"

#include <fivebar/planner/format.hpp>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>

#include <fivebar/model/kinematics.hpp>
#include "problems/point_model.hpp"

namespace fivebar::problems {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
using Hyper = SecondOrder<6>;  // second order in (x, v, ẍ)


// The planner's conditions for a plan (the same construction as planner/plan.cpp).
CrossingConditions conditions_of(const Plan& p) {
  CrossingConditions cc;
  cc.start = p.request.start;
  cc.singular = p.request.singular;
  cc.end = p.request.end;
  cc.ts = p.trajectory.poly.ts;
  cc.tf = p.trajectory.poly.tf;
  cc.criterion = p.request.criterion;
  cc.vanish = p.request.vanish;
  cc.rest_acceleration = p.request.rest_acceleration;
  cc.null_direction = p.trajectory.crossing.null_direction;
  return cc;
}

// The outputs of a point in CrossingProblem::Output order.
template <class S>
void outputs_of(const PointOutputs<S>& o, const S* out[]) {
  const S* all[] = {&o.tau[0], &o.tau[1], &o.sin2[0], &o.sin2[1], &o.det,       &o.qd[0],
                    &o.qd[1],  &o.qdd[0], &o.qdd[1], &o.range_cos[0], &o.range_cos[1], &o.speed2};
  for (size_t r = 0; r < sizeof(all) / sizeof(all[0]); ++r) out[r] = all[r];
}

bool is_limit(ConstraintKind k) {
  return k == ConstraintKind::joint_velocity || k == ConstraintKind::joint_acceleration ||
         k == ConstraintKind::joint_range || k == ConstraintKind::task_speed;
}

// Half width of joint j's range (rad); the row is cos(q - m) ≥ cos(half width).
double half_width(const Limits& l, int j) { return 0.5 * (l.joint_max[j] - l.joint_min[j]); }

}  // namespace

bool locus_point(const Geometry& g, WorkingMode mode, LocusBranch br, double q1, Vec2& c, Vec2& dc, Vec2& ddc) {
  Pose p;
  if (!locus_pose(g, mode, br, q1, p)) return false;
  const double rho = br.folded ? std::abs(g.l2 - g.l3) : g.l2 + g.l3;
  const double k = ((br.folded && g.l3 > g.l2) ? -1.0 : 1.0) * g.l2 / rho;  // C = B + k (D - B)
  const Vec2 db(-g.l1 * std::sin(q1), g.l1 * std::cos(q1)), ddb = -(p.b - joint_a(g));
  // |D - E| = l4 and |D - B| = rho, differentiated once and twice.
  Mat2 m;
  m.row(0) = (p.d - joint_e(g)).transpose();
  m.row(1) = (p.d - p.b).transpose();
  const double det = m.determinant();
  if (!(std::abs(det) > 1e-12)) return false;
  const Mat2 mi = m.inverse();
  const Vec2 dd = mi * Vec2(0.0, (p.d - p.b).dot(db));
  const Vec2 ddd = mi * Vec2(-dd.squaredNorm(), (p.d - p.b).dot(ddb) - (dd - db).squaredNorm());
  c = p.c;
  dc = db + k * (dd - db);
  ddc = ddb + k * (ddd - ddb);
  return true;
}


CrossingProblem::CrossingProblem(const Robot& robot, const Plan& start, const ProblemSettings& settings)
    : robot_(robot), settings_(settings), start_(start) {
  robot_.working_mode = start.trajectory.mode;
  robot_.limits = settings_.limits;  // point_outputs' range middles (docs/limits.md)
  const int degree = start.trajectory.poly.degree();
  nc_ = degree + 1;
  const int nn = 2 * nc_;
  const CrossingSystem s = crossing_system(conditions_of(start), degree);
  tf0_ = start.trajectory.poly.tf;
  ts0_ = start.trajectory.poly.ts;
  tscale0_ = start.trajectory.poly.tscale;
  cp_.resize(nn);
  cp_ << start.trajectory.poly.cx, start.trajectory.poly.cy;
  // Conditions at t_s that fix a single coefficient (x(ts) = c0, ẍ(ts) ∝ c2, ...) are met exactly
  // by c_p; N has zero rows there so they stay exact. The rest: N = trailing columns of the QR of Eᵀ.
  const int m = static_cast<int>(s.e.rows());
  std::vector<char> fixed(nn, 0), single(m, 0);
  for (int i = 0; i < m; ++i) {
    int nz = 0, at = -1;
    for (int j = 0; j < nn; ++j)
      if (s.e(i, j) != 0.0) ++nz, at = j;
    if (nz == 1 && !fixed[at]) fixed[at] = 1, single[i] = 1;
  }
  std::vector<int> cols, rows;
  for (int j = 0; j < nn; ++j)
    if (!fixed[j]) cols.push_back(j);
  for (int i = 0; i < m; ++i)
    if (!single[i]) rows.push_back(i);
  const int nr = static_cast<int>(cols.size()), mr = static_cast<int>(rows.size());
  Eigen::MatrixXd et(nr, mr);
  for (int a = 0; a < nr; ++a)
    for (int b = 0; b < mr; ++b) et(a, b) = s.e(rows[b], cols[a]);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(et);
  qr.setThreshold(1e-13);
  const int rank = static_cast<int>(qr.rank());
  k_ = nr - rank;
  if (k_ <= 0) throw std::invalid_argument("CrossingProblem: the degree leaves no free coefficient");
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(nr, nr);
  nullsp_ = Eigen::MatrixXd::Zero(nn, k_);
  for (int a = 0; a < nr; ++a) nullsp_.row(cols[a]) = q.block(a, rank, 1, k_);
  // Scale the basis so that Nᵀ Q N = I (Q: ∫‖d²x/dw²‖² dw of crossing_system): a unit step in z is a
  // unit change of the acceleration energy in every direction, which keeps the solvers' steps and
  // the L-BFGS model well scaled (the raw coefficient directions differ by orders of magnitude).
  const Eigen::MatrixXd qn = nullsp_.transpose() * Eigen::MatrixXd(s.q) * nullsp_;
  energy0_ = cp_.dot(Eigen::MatrixXd(s.q) * cp_);
  Eigen::LLT<Eigen::MatrixXd> llt(qn);
  if (llt.info() == Eigen::Success)
    nullsp_ = llt.matrixL().solve(nullsp_.transpose()).transpose();  // N L⁻ᵀ: (N L⁻ᵀ)ᵀ Q (N L⁻ᵀ) = L⁻¹ L Lᵀ L⁻ᵀ = I

  n_ = k_;
  xs0_ = start.request.singular;
  unit_ = Eigen::MatrixXd::Zero(nn, 2);
  if (settings_.locus_variable) {
    iq_ = n_++;
    // Linear in the crossing point: particular solutions for a unit move of x_s (rest elsewhere).
    for (int axis = 0; axis < 2; ++axis) {
      CrossingConditions cu = conditions_of(start);
      cu.start = cu.end = Vec2::Zero();
      cu.singular = Vec2::Zero();
      cu.singular[axis] = 1.0;
      const Result<CrossingPolynomial, PlanFailure> u = solve_crossing(cu, degree);
      if (!u.ok()) throw std::invalid_argument("CrossingProblem: " + u.error.message);
      unit_.col(axis) << u.value.cx, u.value.cy;
    }
  }
  if (settings_.objective == Objective::time) itf_ = n_++;
  if (settings_.objective == Objective::peak) ip_ = n_++;

  // Grid: uniform in t over [0, tf0], as w = (t - ts) / T.
  const int ni = std::max(settings_.grid_intervals, 10);
  const int np = ni + 1;
  w_.resize(np);
  weight_.resize(np);
  base_.resize(np, 6);
  grad_.assign(np, Eigen::MatrixXd(6, k_));
  gu_.assign(np, Eigen::Matrix<double, 6, 2>::Zero());
  sign_.assign(np, 0);
  for (int i = 0; i < np; ++i) {
    const double t = tf0_ * i / ni;
    const double w = (t - ts0_) / tscale0_;
    w_[i] = w;
    weight_[i] = (i == 0 || i == ni ? 0.5 : 1.0) / ni;
    if (t < ts0_ - 0.25 * tf0_ / ni) sign_[i] = start.trajectory.crossing.start_assembly;
    if (t > ts0_ + 0.25 * tf0_ / ni) sign_[i] = start.trajectory.crossing.end_assembly;
    Eigen::RowVectorXd phi[3] = {Eigen::RowVectorXd::Zero(nc_), Eigen::RowVectorXd::Zero(nc_),
                                 Eigen::RowVectorXd::Zero(nc_)};
    for (int kk = 0; kk < nc_; ++kk) {
      phi[0][kk] = std::pow(w, kk);
      if (kk >= 1) phi[1][kk] = kk * std::pow(w, kk - 1);
      if (kk >= 2) phi[2][kk] = kk * (kk - 1) * std::pow(w, kk - 2);
    }
    for (int d = 0; d < 3; ++d)
      for (int axis = 0; axis < 2; ++axis) {
        base_(i, 2 * d + axis) = phi[d].dot(cp_.segment(axis * nc_, nc_));
        grad_[i].row(2 * d + axis) = phi[d] * nullsp_.middleRows(axis * nc_, nc_);
        gu_[i].row(2 * d + axis) = phi[d] * unit_.middleRows(axis * nc_, nc_);
      }
  }
  // Constraint rows.
  const double lim = settings_.torque_limit;
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (settings_.objective == Objective::peak) {
        cons_.push_back({ConstraintKind::peak_upper, i, j, 0.0, kInf});  // p - τ ≥ 0
        cons_.push_back({ConstraintKind::peak_lower, i, j, 0.0, kInf});  // p + τ ≥ 0
      } else {
        cons_.push_back({ConstraintKind::torque, i, j, -lim, lim});
      }
    }
    for (int j = 0; j < 2; ++j) cons_.push_back({ConstraintKind::clearance, i, j, settings_.min_sin2, kInf});
    if (sign_[i] != 0) cons_.push_back({ConstraintKind::crossing, i, 0, 0.0, kInf});
    // Motion limits (docs/limits.md), only the finite ones; bounds set by set_limits().
    const Limits& ml = settings_.limits;
    for (int j = 0; j < 2; ++j)
      if (std::isfinite(ml.joint_velocity[j])) cons_.push_back({ConstraintKind::joint_velocity, i, j, 0.0, 0.0});
    for (int j = 0; j < 2; ++j)
      if (std::isfinite(ml.joint_acceleration[j])) cons_.push_back({ConstraintKind::joint_acceleration, i, j, 0.0, 0.0});
    for (int j = 0; j < 2; ++j)
      if (ml.has_range(j)) cons_.push_back({ConstraintKind::joint_range, i, j, 0.0, kInf});
    if (std::isfinite(ml.task_speed)) cons_.push_back({ConstraintKind::task_speed, i, 0, -kInf, 0.0});
  }
  set_limits(settings_.limits);
  used_ = {kTau0, kTau1, kSin0, kSin1, kDet};
  {
    std::vector<char> seen(kOutputs, 0);
    for (const ConstraintInfo& c : cons_)
      if (is_limit(c.kind)) {
        const int o = output_of(c);
        if (!seen[static_cast<size_t>(o)]) seen[static_cast<size_t>(o)] = 1, used_.push_back(o);
      }
  }
  xcache_.resize(n_);
  df_.resize(n_);
  g_.resize(num_rows());
  jac_.resize(num_rows(), n_);
  for (int r = 0; r < num_rows(); ++r) active_.push_back(r);
  full_.assign(np, 1);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n_);
  update_models(x0.data());  // z = 0: the closed form (t_f does not change the path)
}

bool CrossingProblem::update_models(const double* x) {
  bool changed = false;
  for (size_t i = 0; i < w_.size(); ++i) {
    Eigen::Matrix<double, 6, 1> s, gq, gqq;
    if (!point_s(static_cast<int>(i), x, s, gq, gqq)) return false;
    const IkmResult ik = inverse_kinematics_elbows(robot_.geometry, robot_.working_mode, Vec2(s[0], s[1]));
    const char full = ik.ok() && cond(matrix_a(ik.pose)) <= robot_.control.cond_threshold;  // as sample_at
    changed |= full != full_[i];
    full_[i] = full;
  }
  if (changed) cached_ = false;
  return changed;
}

bool CrossingProblem::point_s(int i, const double* x, Eigen::Matrix<double, 6, 1>& s, Eigen::Matrix<double, 6, 1>& gq,
                              Eigen::Matrix<double, 6, 1>& gqq) const {
  const Eigen::Map<const Eigen::VectorXd> z(x, k_);
  s = base_.row(i).transpose() + grad_[static_cast<size_t>(i)] * z;
  gq.setZero();
  gqq.setZero();
  if (iq_ < 0) return true;
  Vec2 c, dc, ddc;
  if (!locus_point(robot_.geometry, robot_.working_mode, settings_.branch, x[iq_], c, dc, ddc)) return false;
  const Eigen::Matrix<double, 6, 2>& gu = gu_[static_cast<size_t>(i)];
  s += gu * (c - xs0_);
  gq = gu * dc;
  gqq = gu * ddc;
  return true;
}

Vec2 CrossingProblem::singular_point(const double* x) const {
  Vec2 c = xs0_, dc, ddc;
  if (iq_ >= 0) locus_point(robot_.geometry, robot_.working_mode, settings_.branch, x[iq_], c, dc, ddc);
  return c;
}

void CrossingProblem::bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  lower = Eigen::VectorXd::Constant(n_, -kInf);
  upper = Eigen::VectorXd::Constant(n_, kInf);
  if (itf_ >= 0) lower[itf_] = settings_.tf_min, upper[itf_] = settings_.tf_max;
  if (ip_ >= 0) lower[ip_] = 0.0, upper[ip_] = settings_.torque_limit;
  if (iq_ >= 0) lower[iq_] = settings_.q1_min, upper[iq_] = settings_.q1_max;
}

Eigen::VectorXd CrossingProblem::initial_point() {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
  if (itf_ >= 0) x[itf_] = std::min(std::max(tf0_, settings_.tf_min), settings_.tf_max);
  if (iq_ >= 0) x[iq_] = settings_.q1;
  if (ip_ >= 0) {
    // p starts at the closed form's grid peak, so the start is feasible in the epigraph rows.
    double peak = 0.0;
    Eigen::VectorXd probe = x;
    probe[ip_] = 0.0;
    if (evaluate(probe.data(), false))
      for (size_t r = 0; r < cons_.size(); ++r)
        if (cons_[r].kind == ConstraintKind::peak_upper) peak = std::max(peak, -g_[static_cast<long>(r)]);
    // Start strictly inside the epigraph (an interior point for Ipopt).
    peak *= 1.01;
    x[ip_] = std::min(peak, settings_.torque_limit);
  }
  double f0 = 0.0;
  if (objective(x.data(), f0) && f0 > 0) objective_scale_ = f0;
  return x;
}

void CrossingProblem::set_torque_limit(double limit) {
  settings_.torque_limit = limit;
  for (ConstraintInfo& c : cons_)
    if (c.kind == ConstraintKind::torque) c.lower = -limit, c.upper = limit;
  cached_ = false;
}

int CrossingProblem::output_of(const ConstraintInfo& c) {
  switch (c.kind) {
    case ConstraintKind::torque:
    case ConstraintKind::peak_upper:
    case ConstraintKind::peak_lower: return kTau0 + c.joint;
    case ConstraintKind::clearance: return kSin0 + c.joint;
    case ConstraintKind::crossing: return kDet;
    case ConstraintKind::joint_velocity: return kQd0 + c.joint;
    case ConstraintKind::joint_acceleration: return kQdd0 + c.joint;
    case ConstraintKind::joint_range: return kRange0 + c.joint;
    case ConstraintKind::task_speed: return kSpeed2;
  }
  return kTau0;
}

void CrossingProblem::set_limits(const Limits& l) {
  settings_.limits = l;
  robot_.limits = l;
  for (ConstraintInfo& c : cons_) {
    const int j = c.joint;
    switch (c.kind) {
      case ConstraintKind::joint_velocity: c.lower = -l.joint_velocity[j], c.upper = l.joint_velocity[j]; break;
      case ConstraintKind::joint_acceleration: c.lower = -l.joint_acceleration[j], c.upper = l.joint_acceleration[j]; break;
      case ConstraintKind::joint_range: c.lower = std::cos(half_width(l, j)); break;
      case ConstraintKind::task_speed: c.upper = l.task_speed * l.task_speed; break;
      default: break;
    }
  }
  cached_ = false;
}

void CrossingProblem::set_min_sin2(double s) {
  settings_.min_sin2 = s;
  for (ConstraintInfo& c : cons_)
    if (c.kind == ConstraintKind::clearance) c.lower = s;
  cached_ = false;
}

double CrossingProblem::duration(const double* x) const { return itf_ >= 0 ? x[itf_] : tf0_; }

CrossingPolynomial CrossingProblem::polynomial(const double* x) const {
  const Eigen::Map<const Eigen::VectorXd> z(x, k_);
  Eigen::VectorXd c = cp_ + nullsp_ * z;
  if (iq_ >= 0) c += unit_ * (singular_point(x) - xs0_);
  const double scale = duration(x) / tf0_;
  CrossingPolynomial p;
  p.tf = tf0_ * scale;
  p.ts = ts0_ * scale;
  p.tscale = tscale0_ * scale;
  p.cx = c.head(nc_);
  p.cy = c.tail(nc_);
  return p;
}

bool CrossingProblem::evaluate(const double* x, bool derivatives) {
  const Eigen::Map<const Eigen::VectorXd> xv(x, n_);
  if (cached_ && xv == xcache_ && (cache_derivs_ || !derivatives)) return cache_ok_;
  xcache_ = xv;
  cached_ = true;
  cache_derivs_ = derivatives;
  cache_ok_ = false;
  const Eigen::Map<const Eigen::VectorXd> z(x, k_);
  const double tf = duration(x);
  const double big_t = tscale0_ * tf / tf0_;
  const double it1 = 1.0 / big_t, it2 = it1 * it1;
  const int np = static_cast<int>(w_.size());
  const Geometry& geo = robot_.geometry;
  // Per-point outputs (Output order) and their gradients in x (the rows of used_ only).
  Eigen::Matrix<double, kOutputs, Eigen::Dynamic> grads = Eigen::Matrix<double, kOutputs, Eigen::Dynamic>::Zero(kOutputs, n_);
  Eigen::Matrix<double, kOutputs, 1> vals;
  f_ = 0.0;
  df_.setZero();
  size_t row = 0;
  for (int i = 0; i < np; ++i) {
    Eigen::Matrix<double, 6, 1> s, gq, gqq;  // w-derivatives
    if (!point_s(i, x, s, gq, gqq)) return false;
    const Vec2 pos(s[0], s[1]), vel = Vec2(s[2], s[3]) * it1, acc = Vec2(s[4], s[5]) * it2;
    // The frozen model, falling back to the reduced one should an iterate bring a "full" point
    // near the locus (never at a converged point: update_models() then re-solves).
    bool full = full_[i] != 0;
    if (full) {
      const IkmResult ik = inverse_kinematics_elbows(geo, robot_.working_mode, pos);
      full = ik.ok() && !cond_exceeds(matrix_a(ik.pose), 100.0 * robot_.control.cond_threshold);
    }
    if (!derivatives) {
      const double px[2] = {pos[0], pos[1]}, pv[2] = {vel[0], vel[1]}, pa[2] = {acc[0], acc[1]};
      PointOutputs<double> o;
      point_outputs(robot_, px, pv, pa, full, o);
      const double* outs[kOutputs];
      outputs_of(o, outs);
      for (int r = 0; r < kOutputs; ++r) vals[r] = *outs[r];
    } else {
      Jet jx[2], jv[2], ja[2];
      for (int d = 0; d < 2; ++d) {
        jx[d] = Jet(pos[d], 6, d);
        jv[d] = Jet(vel[d], 6, 2 + d);
        ja[d] = Jet(acc[d], 6, 4 + d);
      }
      PointOutputs<Jet> o;
      point_outputs(robot_, jx, jv, ja, full, o);
      const Jet* outs[kOutputs];
      outputs_of(o, outs);
      for (int r = 0; r < kOutputs; ++r) vals[r] = outs[r]->value();
      for (const int r : used_) {
        const Eigen::Matrix<double, 6, 1>& dd = outs[r]->derivatives();
        // Chain rule to z: position rows as they are, velocity rows / T, acceleration rows / T².
        grads.row(r).head(k_) = dd[0] * grad_[i].row(0) + dd[1] * grad_[i].row(1) +
                                it1 * (dd[2] * grad_[i].row(2) + dd[3] * grad_[i].row(3)) +
                                it2 * (dd[4] * grad_[i].row(4) + dd[5] * grad_[i].row(5));
        if (iq_ >= 0)
          grads(r, iq_) = dd[0] * gq[0] + dd[1] * gq[1] + it1 * (dd[2] * gq[2] + dd[3] * gq[3]) +
                          it2 * (dd[4] * gq[4] + dd[5] * gq[5]);
        if (itf_ >= 0)  // v ∝ 1 / tf, ẍ ∝ 1 / tf²
          grads(r, itf_) = -(dd[2] * vel[0] + dd[3] * vel[1] + 2.0 * (dd[4] * acc[0] + dd[5] * acc[1])) / tf;
      }
      if (!grads.allFinite()) return false;
    }
    if (!vals.allFinite()) return false;
    if (settings_.objective == Objective::torque) {
      const double wt = weight_[i] * tf;
      f_ += wt * (vals[0] * vals[0] + vals[1] * vals[1]);
      if (derivatives) df_ += 2.0 * wt * (vals[0] * grads.row(0) + vals[1] * grads.row(1)).transpose();
    }
    // Rows of this point, in the constructor's order.
    auto put = [&](double value, double sign, int r) {
      g_[row] = value;
      if (derivatives) jac_.row(row) = sign * grads.row(r);
      ++row;
    };
    for (int j = 0; j < 2; ++j) {
      if (settings_.objective == Objective::peak) {
        put(x[ip_] - vals[j], -1.0, j);  // p - τ ≥ 0
        if (derivatives) jac_(row - 1, ip_) = 1.0;
        put(x[ip_] + vals[j], 1.0, j);   // p + τ ≥ 0
        if (derivatives) jac_(row - 1, ip_) = 1.0;
      } else {
        put(vals[j], 1.0, j);
      }
    }
    for (int j = 0; j < 2; ++j) put(vals[2 + j], 1.0, 2 + j);
    if (sign_[i] != 0) put(sign_[i] * vals[4], sign_[i], 4);
    // The motion-limit rows of this point (constructor order): each bounds one output.
    while (row < cons_.size() && cons_[row].point == i && is_limit(cons_[row].kind)) {
      const int r = output_of(cons_[row]);
      put(vals[r], 1.0, r);
    }
  }
  if (settings_.objective == Objective::peak) {
    f_ = x[ip_];
    df_[ip_] = 1.0;
  } else if (settings_.objective == Objective::time) {
    f_ = tf;
    df_[itf_] = 1.0;
  }
  cache_ok_ = std::isfinite(f_);
  return cache_ok_;
}

bool CrossingProblem::objective(const double* x, double& f) {
  if (!evaluate(x, false)) return false;
  f = f_;
  return true;
}

bool CrossingProblem::gradient(const double* x, double* g) {
  if (!evaluate(x)) return false;
  Eigen::Map<Eigen::VectorXd>(g, n_) = df_;
  return true;
}

bool CrossingProblem::constraints(const double* x, double* g) {
  if (!evaluate(x, false)) return false;
  for (size_t r = 0; r < active_.size(); ++r) g[r] = g_[active_[r]];
  return true;
}

bool CrossingProblem::jacobian(const double* x, double* jac) {
  if (!evaluate(x)) return false;
  for (size_t r = 0; r < active_.size(); ++r)
    Eigen::Map<Eigen::RowVectorXd>(jac + r * static_cast<size_t>(n_), n_) = jac_.row(active_[r]);
  return true;
}

bool CrossingProblem::hessian(const double* x, double obj_factor, const double* lambda, double* lower) {
  const Eigen::Map<const Eigen::VectorXd> z(x, k_);
  const double tf = duration(x);
  const double big_t = tscale0_ * tf / tf0_;
  const double it1 = 1.0 / big_t, it2 = it1 * it1;
  const int np = static_cast<int>(w_.size());
  // Multiplier of each point output (Output order) in the Lagrangian.
  Eigen::Matrix<double, Eigen::Dynamic, kOutputs> mu = Eigen::Matrix<double, Eigen::Dynamic, kOutputs>::Zero(np, kOutputs);
  for (size_t a = 0; a < active_.size(); ++a) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(active_[a])];
    switch (c.kind) {
      case ConstraintKind::torque: mu(c.point, c.joint) += lambda[a]; break;
      case ConstraintKind::peak_upper: mu(c.point, c.joint) -= lambda[a]; break;  // p - τ
      case ConstraintKind::peak_lower: mu(c.point, c.joint) += lambda[a]; break;  // p + τ
      case ConstraintKind::clearance: mu(c.point, 2 + c.joint) += lambda[a]; break;
      case ConstraintKind::crossing: mu(c.point, 4) += sign_[c.point] * lambda[a]; break;
      case ConstraintKind::joint_velocity:
      case ConstraintKind::joint_acceleration:
      case ConstraintKind::joint_range:
      case ConstraintKind::task_speed: mu(c.point, output_of(c)) += lambda[a]; break;
    }
  }
  const bool torque_obj = settings_.objective == Objective::torque;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < np; ++i) {
    const double wt = torque_obj ? obj_factor * weight_[i] * tf : 0.0;
    if (mu.row(i).isZero() && wt == 0.0) continue;
    Eigen::Matrix<double, 6, 1> s, gq, gqq;
    if (!point_s(i, x, s, gq, gqq)) return false;
    const Vec2 pos(s[0], s[1]), vel = Vec2(s[2], s[3]) * it1, acc = Vec2(s[4], s[5]) * it2;
    bool full = full_[i] != 0;  // as evaluate()
    if (full) {
      const IkmResult ik = inverse_kinematics_elbows(robot_.geometry, robot_.working_mode, pos);
      full = ik.ok() && !cond_exceeds(matrix_a(ik.pose), 100.0 * robot_.control.cond_threshold);
    }
    const double sv[6] = {pos[0], pos[1], vel[0], vel[1], acc[0], acc[1]};
    Hyper in[6];
    for (int d = 0; d < 6; ++d) in[d] = Hyper::input(sv[d], d);
    const Hyper jx[2] = {in[0], in[1]}, jv[2] = {in[2], in[3]}, ja[2] = {in[4], in[5]};
    PointOutputs<Hyper> o;
    point_outputs(robot_, jx, jv, ja, full, o);
    const Hyper* outs[kOutputs];
    outputs_of(o, outs);
    // φ(s) = Σ μ_r o_r + wt ‖τ‖²: gradient and Hessian in s.
    Eigen::Matrix<double, 6, 1> gphi = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 6> hphi = Eigen::Matrix<double, 6, 6>::Zero();
    for (const int r : used_) {
      if (r >= 2 && mu(i, r) == 0.0) continue;
      Eigen::Matrix<double, 6, 1> g;
      Eigen::Matrix<double, 6, 6> hr;
      for (int d = 0; d < 6; ++d) {
        g[d] = outs[r]->g[d];
        for (int e = 0; e < 6; ++e) hr(d, e) = outs[r]->hessian(d, e);
      }
      double m = mu(i, r);
      if (r < 2 && wt != 0.0) {
        const double tau = outs[r]->v;
        m += 2.0 * wt * tau;
        hphi += 2.0 * wt * g * g.transpose();
      }
      gphi += m * g;
      hphi += m * hr;
    }
    // s(y): positions G0 z, velocities G1 z / T, accelerations G2 z / T² (T ∝ t_f).
    Eigen::MatrixXd js = Eigen::MatrixXd::Zero(6, n_);
    js.block(0, 0, 2, k_) = grad_[i].topRows(2);
    js.block(2, 0, 2, k_) = it1 * grad_[i].middleRows(2, 2);
    js.block(4, 0, 2, k_) = it2 * grad_[i].bottomRows(2);
    if (iq_ >= 0) {
      js.block(0, iq_, 2, 1) = gq.head(2);
      js.block(2, iq_, 2, 1) = it1 * gq.segment(2, 2);
      js.block(4, iq_, 2, 1) = it2 * gq.tail(2);
      // curvature of the locus: d²s/dq1²
      h(iq_, iq_) += gphi[0] * gqq[0] + gphi[1] * gqq[1] + it1 * (gphi[2] * gqq[2] + gphi[3] * gqq[3]) +
                     it2 * (gphi[4] * gqq[4] + gphi[5] * gqq[5]);
    }
    if (itf_ >= 0) {
      js(2, itf_) = -vel[0] / tf, js(3, itf_) = -vel[1] / tf;
      js(4, itf_) = -2.0 * acc[0] / tf, js(5, itf_) = -2.0 * acc[1] / tf;
    }
    h += js.transpose() * hphi * js;
    if (itf_ >= 0) {  // curvature of s in t_f: v ∝ 1/t_f, a ∝ 1/t_f²
      const double cv = gphi[2] * vel[0] + gphi[3] * vel[1], ca = gphi[4] * acc[0] + gphi[5] * acc[1];
      h(itf_, itf_) += (2.0 * cv + 6.0 * ca) / (tf * tf);
      for (int j = 0; j < n_; ++j) {  // mixed t_f / (z, q1) terms: v and ẍ rows are linear in those
        if (j == itf_) continue;
        const double cross_term = -(gphi[2] * js(2, j) + gphi[3] * js(3, j)) / tf -
                                  2.0 * (gphi[4] * js(4, j) + gphi[5] * js(5, j)) / tf;
        h(itf_, j) += cross_term;
        h(j, itf_) += cross_term;
      }
    }
  }
  if (!h.allFinite()) return false;
  for (int a = 0, k = 0; a < n_; ++a)
    for (int b = 0; b <= a; ++b) lower[k++] = h(a, b);
  return true;
}

double CrossingProblem::scale_of(const ConstraintInfo& c) const {
  switch (c.kind) {
    case ConstraintKind::torque:
    case ConstraintKind::peak_upper:
    case ConstraintKind::peak_lower: return settings_.torque_limit;
    case ConstraintKind::clearance: return settings_.min_sin2;
    case ConstraintKind::crossing: return 0.05;
    case ConstraintKind::joint_velocity:
    case ConstraintKind::joint_acceleration:
    case ConstraintKind::task_speed: return c.upper;  // v, a, s²
    case ConstraintKind::joint_range: {
      // cos(q - m) - cos(h) ≈ sin(h) (h - |q - m|): a slack of h·sin(h) is the whole half width h.
      const double h = half_width(settings_.limits, c.joint);
      return std::max(h * std::sin(h), 1.0 - std::cos(h));
    }
  }
  return 1.0;
}

double CrossingProblem::slack(int r) const {
  const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
  const double s = std::min(g_[r] - c.lower, c.upper - g_[r]);
  return s / scale_of(c);
}

void CrossingProblem::screen(const double* x, double fraction) {
  active_.clear();
  if (!evaluate(x, false)) {
    for (int r = 0; r < num_rows(); ++r) active_.push_back(r);
    return;
  }
  // Value relative to the limit of the rows that scale with t_f (torque, q̇, q̈, ẋ), and each kind's peak.
  auto ratio = [&](int r) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
    switch (c.kind) {
      case ConstraintKind::torque:
      case ConstraintKind::joint_velocity:
      case ConstraintKind::joint_acceleration: return std::abs(g_[r]) / c.upper;
      case ConstraintKind::task_speed: return std::sqrt(std::max(g_[r], 0.0) / c.upper);
      default: return -1.0;
    }
  };
  constexpr size_t kKinds = static_cast<size_t>(ConstraintKind::task_speed) + 1;  // the last kind
  double peak[kKinds] = {};
  for (int r = 0; r < num_rows(); ++r) {
    const size_t k = static_cast<size_t>(cons_[static_cast<size_t>(r)].kind);
    peak[k] = std::max(peak[k], ratio(r));
  }
  for (int r = 0; r < num_rows(); ++r) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
    bool keep = slack(r) < fraction;
    const double q = ratio(r);
    if (settings_.objective == Objective::time && q >= 0)
      keep = keep || q >= (1.0 - fraction) * peak[static_cast<size_t>(c.kind)];
    if (keep) active_.push_back(r);
  }
  cached_ = false;
}

bool CrossingProblem::activate(const double* x, double fraction) {
  if (!evaluate(x, false)) return false;
  std::vector<char> in(cons_.size(), 0);
  for (int r : active_) in[static_cast<size_t>(r)] = 1;
  bool grew = false;
  for (int r = 0; r < num_rows(); ++r)
    if (!in[static_cast<size_t>(r)] && slack(r) < fraction) in[static_cast<size_t>(r)] = 1, grew = true;
  if (grew) {
    active_.clear();
    for (int r = 0; r < num_rows(); ++r)
      if (in[static_cast<size_t>(r)]) active_.push_back(r);
    cached_ = false;
  }
  return grew;
}

double CrossingProblem::max_violation(const double* x, int& row) {
  row = -1;
  if (!evaluate(x, false)) return kInf;
  double worst = 0.0, worst_rel = 0.0;
  for (int r = 0; r < num_rows(); ++r) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
    const double v = std::max({c.lower - g_[r], g_[r] - c.upper, 0.0});
    // Compare rows of different units relative to their scale (N·m, sin², sin).
    double scale = 1.0;
    if (c.kind == ConstraintKind::torque) scale = settings_.torque_limit;
    if (c.kind == ConstraintKind::clearance) scale = settings_.min_sin2;
    if (is_limit(c.kind)) scale = scale_of(c);
    if (v > 0 && v / scale > worst_rel) worst_rel = v / scale, worst = v, row = r;
  }
  return worst;
}

bool CrossingProblem::breaks_motion_limit(const double* x) {
  if (!evaluate(x, false)) return true;
  for (int r = 0; r < num_rows(); ++r) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
    if (is_limit(c.kind) && (g_[r] < c.lower || g_[r] > c.upper)) return true;
  }
  return false;
}

double CrossingProblem::working_set_violation(const double* x) {
  if (!evaluate(x, false)) return kInf;
  double worst = 0.0;
  for (int r : active_) {
    const ConstraintInfo& c = cons_[static_cast<size_t>(r)];
    worst = std::max({worst, c.lower - g_[r], g_[r] - c.upper});
  }
  return worst;
}

double CrossingProblem::time_of(const double* x, int row) const {
  const int i = cons_[static_cast<size_t>(row)].point;
  return duration(x) * i / (static_cast<double>(w_.size()) - 1.0);
}

std::string CrossingProblem::describe(const double* x, int row) {
  if (row < 0 || !evaluate(x, false)) return "no constraint is violated";
  const ConstraintInfo& c = cons_[static_cast<size_t>(row)];
  const double g = g_[row], t = time_of(x, row);
  const std::string at = fmt("at t = %.4f s", t);
  switch (c.kind) {
    case ConstraintKind::torque:
      return "torque limit of joint " + std::to_string(c.joint + 1) + " " + at + ": tau" +
             std::to_string(c.joint + 1) + " = " + fmt("%.4g N·m", g) + " outside ±" + fmt("%.4g N·m", c.upper);
    case ConstraintKind::peak_upper:
    case ConstraintKind::peak_lower:
      return "peak bound of joint " + std::to_string(c.joint + 1) + " " + at;
    case ConstraintKind::clearance:
      return "Type 1 clearance of leg " + std::to_string(c.joint + 1) + " " + at + ": cond(B) = " +
             fmt("%.4g", g > 0 ? 1.0 / std::sqrt(g) : kInf) + " > max_cond_b " + fmt("%.4g", 1.0 / std::sqrt(c.lower));
    case ConstraintKind::crossing:
      return "single Type 2 crossing " + at + ": the path is in the wrong assembly mode (det A / (l2 l3) = " +
             fmt("%.3g", -g) + " times the required sign)";
    case ConstraintKind::joint_velocity:
      return "joint " + std::to_string(c.joint + 1) + " velocity limit " + at + ": q̇" + std::to_string(c.joint + 1) +
             " = " + fmt("%.4g rad/s", g) + " outside ±" + fmt("%.4g rad/s", c.upper);
    case ConstraintKind::joint_acceleration:
      return "joint " + std::to_string(c.joint + 1) + " acceleration limit " + at + ": q̈" +
             std::to_string(c.joint + 1) + " = " + fmt("%.4g rad/s²", g) + " outside ±" + fmt("%.4g rad/s²", c.upper);
    case ConstraintKind::task_speed:
      return "task speed limit " + at + ": |ẋ| = " + fmt("%.4g m/s", std::sqrt(std::max(g, 0.0))) + " above " +
             fmt("%.4g m/s", std::sqrt(c.upper));
    case ConstraintKind::joint_range: {
      const Limits& l = settings_.limits;
      std::string q = "q" + std::to_string(c.joint + 1);
      Eigen::Matrix<double, 6, 1> s, gq, gqq;
      if (point_s(c.point, x, s, gq, gqq)) {
        const IkmResult ik = inverse_kinematics(robot_.geometry, robot_.working_mode, Vec2(s[0], s[1]));
        if (ik.ok()) q += fmt(" = %.4g rad", ik.pose.q[c.joint]);
      }
      return "joint " + std::to_string(c.joint + 1) + " range " + at + ": " + q + " outside [" +
             fmt("%.4g, ", l.joint_min[c.joint]) + fmt("%.4g] rad", l.joint_max[c.joint]) +
             fmt(" (cos(q - middle) = %.6g", g) + fmt(" < %.6g)", c.lower);
    }
  }
  return "?";
}

}  // namespace fivebar::problems
