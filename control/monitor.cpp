#include <fivebar/control/monitor.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace fivebar {

CrossingMonitor::CrossingMonitor(const Geometry& g, const MonitorOptions& o) : g_(g), opt_(o) {}

void CrossingMonitor::reset(int assembly) {
  assembly_ = assembly >= 0 ? 1 : -1;
  in_ = false;
  cooldown_ = false;
  t_near_ = -1;
  seen_ = 0;
  dyn_seen_ = 0;
  ata_.setZero(), atb_.setZero();
  checking_ = false;
}

void CrossingMonitor::margins(const Vec2& q, double& extended, double& folded, double& gradient) const {
  double s1, c1, s2, c2;
  ::sincos(q.x(), &s1, &c1);  // glibc: both at once
  ::sincos(q.y(), &s2, &c2);
  // B = A + l1 (cos q1, sin q1), D = E + l4 (cos q2, sin q2), A = (-a/2, 0), E = (a/2, 0).
  const double rx = g_.a + g_.l4 * c2 - g_.l1 * c1, ry = g_.l4 * s2 - g_.l1 * s1;
  const double n = std::sqrt(rx * rx + ry * ry);
  extended = g_.l2 + g_.l3 - n;
  folded = n - std::abs(g_.l2 - g_.l3);
  // |∂|BD|/∂q1| + |∂|BD|/∂q2| = (|l1 r·(-s1, c1)| + |l4 r·(-s2, c2)|) / |BD|, the same for both
  // margins: one count on each encoder moves m by at most this times the resolution.
  gradient = n > 0 ? (std::abs(g_.l1 * (c1 * ry - s1 * rx)) + std::abs(g_.l4 * (c2 * ry - s2 * rx))) / n : g_.l1 + g_.l4;
}

// The bound on the error of a measured margin: half a count on each encoder, plus the floor.
double CrossingMonitor::noise(double gradient) const { return opt_.min_sigma + 0.5 * gradient * opt_.encoder_resolution; }

// The least-squares parabola m = c0 + c1 u + c2 u², u = (t - t_min) / w, through the kept readings
// around the smallest that lie within `level` of it; its vertex and the vertex's noise bound
// noise_bound · √(xᵀ (XᵀX)⁻¹ x · N / N_d), x = (1, u_v, u_v²): each reading is off by at most
// noise_bound, but a quantised reading repeats while the joints stay within a count, and so does
// much of its error: only the N_d readings that differ from the one before count as new.
bool CrossingMonitor::fit_vertex(double level, double noise_bound, double& vertex, double& sigma, int& count) const {
  const double top = min_m_ + level;
  long first = min_index_, last = min_index_;
  while (first > 0 && seen_ - (first - 1) < kHistory && hist_m_[(first - 1) % kHistory] <= top) --first;
  while (last < seen_ && hist_m_[(last + 1) % kHistory] <= top) ++last;
  count = static_cast<int>(last - first + 1);
  if (count < 5) return false;
  const double t0 = hist_t_[min_index_ % kHistory];
  const double w = std::max(t0 - hist_t_[first % kHistory], hist_t_[last % kHistory] - t0);
  if (!(w > 0)) return false;
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, y0 = 0, y1 = 0, y2 = 0;
  int distinct = 1;
  for (long j = first; j <= last; ++j) {
    const double u = (hist_t_[j % kHistory] - t0) / w, u2 = u * u, m = hist_m_[j % kHistory] - min_m_;
    s0 += 1, s1 += u, s2 += u2, s3 += u2 * u, s4 += u2 * u2;
    y0 += m, y1 += u * m, y2 += u2 * m;
    distinct += j > first && hist_m_[j % kHistory] != hist_m_[(j - 1) % kHistory];
  }
  // (XᵀX)⁻¹ by cofactors of the symmetric [[s0 s1 s2] [s1 s2 s3] [s2 s3 s4]].
  const double a00 = s2 * s4 - s3 * s3, a01 = s2 * s3 - s1 * s4, a02 = s1 * s3 - s2 * s2;
  const double a11 = s0 * s4 - s2 * s2, a12 = s1 * s2 - s0 * s3, a22 = s0 * s2 - s1 * s1;
  const double det = s0 * a00 + s1 * a01 + s2 * a02;
  if (!(det > 0)) return false;
  const double c0 = (a00 * y0 + a01 * y1 + a02 * y2) / det, c1 = (a01 * y0 + a11 * y1 + a12 * y2) / det,
               c2 = (a02 * y0 + a12 * y1 + a22 * y2) / det;
  if (!(c2 > 0)) return false;  // not convex: no vertex
  const double uv = -c1 / (2 * c2);
  if (uv < (hist_t_[first % kHistory] - t0) / w || uv > (hist_t_[last % kHistory] - t0) / w) return false;
  vertex = min_m_ + c0 + uv * (c1 + c2 * uv);
  const double x2 = uv * uv;
  const double q = (a00 + 2 * a01 * uv + (2 * a02 + a11) * x2 + 2 * a12 * x2 * uv + a22 * x2 * x2) / det;
  sigma = noise_bound * std::sqrt(std::max(q, 0.0) * count / distinct);
  return true;
}

// The vertex: the least-squares parabola through the readings near the smallest when there are
// enough of them (quantised encoders), else the parabola through (−h, before), (0, min),
// (+h, after) when it is convex enough for the noise, else the smallest reading.
Passage CrossingMonitor::decide(double t) {
  Passage p = cur_;
  p.t_decided = t;
  p.margin_min = min_m_;
  const double s = noise(gradient_at_min_);
  p.t_min = 0.5 * (cur_.t_min + t_min_last_);  // the middle of a run of equal smallest readings
  double v = min_m_, sv = s;
  int n = 1;
  if (fit_vertex(opt_.fit_sigmas * s, s, v, sv, n)) {
    sv = std::max(sv, opt_.min_sigma);
  } else {
    v = min_m_, sv = s, n = 1;
    if (have_before_ && have_after_) {
      const double curv = after_min_ - 2 * min_m_ + before_min_;  // second difference
      if (curv > 4 * s) v = min_m_ - (after_min_ - before_min_) * (after_min_ - before_min_) / (8 * curv), n = 3;
    }
  }
  p.margin_vertex = v;
  p.sigma = sv;
  p.fit_samples = n;
  const double lo = opt_.model_error + opt_.reach_sigmas * sv, hi = opt_.model_error + opt_.clear_sigmas * sv;
  const double mid = 0.5 * (lo + hi);
  p.outcome = v < lo ? PassageOutcome::crossed : v > hi ? PassageOutcome::turned_back : PassageOutcome::ambiguous;
  // How far beyond the undecided range [lo, hi] the vertex lies, in units of its width.
  p.confidence = std::clamp((std::abs(v - mid) - 0.5 * (hi - lo)) / (hi - lo), 0.0, 1.0);
  p.assembly_before = assembly_;
  if (p.outcome == PassageOutcome::crossed) assembly_ = -assembly_;
  p.assembly_after = assembly_;
  p.first_outcome = p.outcome, p.t_first_decision = t;
  return p;
}

MonitorStatus CrossingMonitor::update(const Vec2& q, double t) { return step(q, t, nullptr); }
MonitorStatus CrossingMonitor::update(const Vec2& q, double t, const Vec2& tau) { return step(q, t, &tau); }

// τ = Z q̈ + Fv q̇ + Fs tanh(q̇/ε) + m3 Jᵀ (J q̈ + J̇ q̇) (eq. 22-24), linear in p = (m3, zz1, zz2,
// fv1, fv2, fs1, fs2); J = A⁻¹B on branch s of the DKM, only where cond(A) ≤ 50. Only the first
// column depends on the branch: with platform_only the others are left as they are.
bool CrossingMonitor::regressor(const DkmResult& d, const Vec2& q, const Vec2& qd, const Vec2& qdd, int s,
                                Eigen::Matrix<double, 2, 7>& y, bool platform_only) const {
  if (!d.ok()) return false;
  Pose p;
  p.q = q, p.b = d.b, p.d = d.d, p.c = d.c[0];
  if (assembly_sign(p) != s) p.c = d.c[1];
  if (assembly_sign(p) != s) return false;
  const Mat2 a = matrix_a(p);
  const Vec2 b = matrix_b(g_, p);
  Mat2 j, jd;
  if (!matrix_j(a, b, 50.0, j)) return false;
  const Vec2 v = j * qd;
  if (!matrix_j_dot(a, matrix_a_dot(g_, p, v, qd), matrix_b_dot(g_, p, v, qd), j, 50.0, jd)) return false;
  y.col(0) = j.transpose() * (j * qdd + jd * qd);
  if (platform_only) return true;
  y.rightCols<6>().setZero();
  y(0, 1) = qdd.x(), y(1, 2) = qdd.y();
  y(0, 3) = qd.x(), y(1, 4) = qd.y();
  const double e = std::max(opt_.coulomb_smoothing, 1e-9);
  y(0, 5) = std::tanh(qd.x() / e), y(1, 6) = std::tanh(qd.y() / e);
  return true;
}

// The end of a dynamic check's window: its ratio, and the passage re-issued when the check
// revises it (or, with require_confirmation, does not confirm it).
void CrossingMonitor::end_check(double t, MonitorStatus& st) {
  checking_ = false;
  const double r = residual_[0] / std::max(residual_[1], 1e-300);
  const bool counted = check_count_ >= 8;
  if (counted) checked_.residual_ratio = r, st.check_ratio = r;
  // Re-issued when the other branch fits better: the decision was wrong; or, with
  // require_confirmation, when a crossing is not confirmed: the tracked branch does not fit
  // verify_ratio times better, or fewer than 8 readings were usable. (A new passage ends the
  // window when it starts, a reading before it can be decided; the guard is for safety.)
  const bool wrong = counted && r > opt_.verify_ratio;
  const bool unconfirmed = !wrong && opt_.require_confirmation && checked_.outcome == PassageOutcome::crossed &&
                           !(counted && r * opt_.verify_ratio < 1);
  if ((wrong || unconfirmed) && !st.decided) {
    checked_.revised = true;
    checked_.first_outcome = checked_.outcome, checked_.t_first_decision = checked_.t_decided;
    checked_.t_decided = t;
    if (wrong) {
      checked_.outcome = checked_.outcome == PassageOutcome::crossed ? PassageOutcome::turned_back : PassageOutcome::crossed;
      checked_.confidence = std::clamp(std::log10(r / opt_.verify_ratio), 0.0, 1.0);
      assembly_ = -assembly_;
      checked_.assembly_after = assembly_;
    } else {  // the tracked mode stays the kinematic decision's
      checked_.outcome = PassageOutcome::ambiguous, checked_.confidence = 0;
    }
    st.decided = checked_;
  }
}

MonitorStatus CrossingMonitor::finish(double t) {
  MonitorStatus st;
  if (checking_) end_check(t, st);
  st.assembly = assembly_;
  st.in_passage = in_;
  return st;
}

// One reading of the dynamic check (MonitorOptions::verify): the centre of the last three readings,
// q̇ and q̈ by central differences, τ the mean of the two torques around it.
void CrossingMonitor::dynamics_step(const Vec2& q, double t, const Vec2& tau, MonitorStatus& st) {
  const long k = dyn_seen_++;
  const Vec2 q1 = q_prev_[0], q0 = q_prev_[1], tau_c = 0.5 * (tau_prev_ + tau);
  const double h = t - t_prev_, tc = t_prev_;
  q_prev_[1] = q_prev_[0], q_prev_[0] = q, tau_prev_ = tau, t_prev_ = t;
  if (checking_ && (in_ || tc > checked_.t_decided + opt_.verify_end)) end_check(t, st);  // over, or a new passage ends it
  if (k < 2 || !(h > 0) || k % std::max(opt_.verify_every, 1) != 0) return;
  const Vec2 qd = (q - q0) / (2 * h), qdd = (q - 2 * q1 + q0) / (h * h);
  const double m = hist_m_[(seen_ - 2) % kHistory];  // the centre reading's margin (k ≥ 2: seen_ ≥ 2)
  Eigen::Matrix<double, 2, 7> y, yo;
  if (checking_) {
    if (tc < checked_.t_decided + opt_.verify_start) return;
    const DkmResult d = direct_kinematics(g_, q1);  // one DKM for both branches
    if (!regressor(d, q1, qd, qdd, assembly_, y)) return;
    yo = y;
    if (!regressor(d, q1, qd, qdd, -assembly_, yo, true)) return;
    // Sums of |Y p - τ| (not of squares): a reading at a control step's torque jump is off on both
    // branches alike, and squared it would decide the sum alone (README "Crossing monitor").
    residual_[0] += (y * p_hat_ - tau_c).norm(), residual_[1] += (yo * p_hat_ - tau_c).norm();
    ++check_count_;
  } else if (!in_ && !cooldown_ && m > opt_.band && m < opt_.id_top &&
             regressor(direct_kinematics(g_, q1), q1, qd, qdd, assembly_, y)) {
    ata_ += y.transpose() * y, atb_ += y.transpose() * tau_c;
  }
}

MonitorStatus CrossingMonitor::step(const Vec2& q, double t, const Vec2* tau) {
  MonitorStatus st;
  double ext = 0, fold = 0, grad = 0;
  margins(q, ext, fold, grad);
  const bool folded = fold < ext;
  const double m = folded ? fold : ext;
  hist_m_[seen_ % kHistory] = m, hist_t_[seen_ % kHistory] = t;
  const double s = noise(grad);
  const double rise = 3 * s;  // a rise beyond both readings' error confirms the smallest margin
  if (cooldown_) {  // after a decision: a new passage once the margin leaves the band, or turns back down
    cool_max_ = std::max(cool_max_, m);
    if (m > opt_.band) cooldown_ = false;
    else if (m < cool_max_ - rise) cooldown_ = false, in_ = false;
  }
  if (!cooldown_ && !in_ && m < opt_.band) {
    in_ = true;
    cur_ = Passage{};
    cur_.t_enter = t;
    cur_.folded = folded;
    min_m_ = m, cur_.t_min = t_min_last_ = t, gradient_at_min_ = grad, min_index_ = seen_;
    have_before_ = seen_ > 0, before_min_ = prev_m_;
    entered_at_start_ = seen_ == 0, m_enter_ = m;
    have_after_ = false;
    t_near_ = -1;
  } else if (in_) {
    if (m < min_m_) {
      before_min_ = prev_m_, have_before_ = true;
      min_m_ = m, cur_.t_min = t_min_last_ = t, gradient_at_min_ = grad, min_index_ = seen_;
      have_after_ = false;
    } else if (m == min_m_) {
      t_min_last_ = t;
    } else if (!have_after_) {
      after_min_ = m, have_after_ = true;
    }
    // Resting on the set: within reach of 0 for longer than rest_time.
    if (m < opt_.model_error + opt_.reach_sigmas * s) {
      if (t_near_ < 0) t_near_ = t;
    } else {
      t_near_ = -1;
    }
    const bool resting = t_near_ >= 0 && t - t_near_ > opt_.rest_time;
    if (resting || (have_after_ && m > min_m_ + rise) || m > opt_.band) {
      in_ = false;
      cooldown_ = m <= opt_.band, cool_max_ = m;
      // Not a passage: leaving the set from the start, or never within half the band. (Still a
      // reading of the dynamic check below: skipping it would stretch its next difference.)
      const bool passage = !((entered_at_start_ && min_m_ > m_enter_ - rise) || min_m_ > 0.5 * opt_.band);
      if (passage) {
        Passage p = decide(t);
        if (resting) {  // which way it leaves, the joints cannot tell
          if (p.outcome == PassageOutcome::crossed) assembly_ = -assembly_;  // undo
          p.outcome = p.first_outcome = PassageOutcome::ambiguous, p.confidence = 0, p.assembly_after = assembly_;
        }
        st.decided = p;
        // Checked even with few identification readings: the ridge keeps what they do not excite
        // at the model's values (start_check).
        if (tau && opt_.verify && p.outcome != PassageOutcome::ambiguous) start_check(p);
      }
    }
  }
  prev_m_ = m, ++seen_;
  if (tau && opt_.verify) dynamics_step(q, t, *tau, st);
  st.assembly = assembly_;
  st.in_passage = in_;
  return st;
}

// The parameters from the identification's normal equations, ridge 1e-3 of each diagonal term
// toward the model's value (a parameter the motion did not excite stays the model's; with no
// reading at all, p is the model's).
void CrossingMonitor::start_check(const Passage& p) {
  const DynamicParams& d = opt_.dynamics;
  Eigen::Matrix<double, 7, 1> p0;
  p0 << d.m3, d.zz1, d.zz2, d.fv1, d.fv2, d.fs1, d.fs2;
  Eigen::Matrix<double, 7, 7> a = ata_;
  Eigen::Matrix<double, 7, 1> b = atb_;
  for (int c = 0; c < 7; ++c) {
    const double w = 1e-3 * ata_(c, c) + 1e-12;
    a(c, c) += w, b(c) += w * p0(c);
  }
  p_hat_ = a.ldlt().solve(b);
  checking_ = true, checked_ = p, residual_[0] = residual_[1] = 0, check_count_ = 0;
}

void CrossingAlarm::set_plan(const double* times, int count) {
  count_ = std::clamp(count, 0, kMaxPlanned);
  std::copy(times, times + count_, planned_);
  mismatch_since_ = time_ = -1;
}

bool CrossingAlarm::update(const MonitorStatus& s, double t, int planned) {
  if (raised()) return true;
  if (s.decided) {
    const Passage& p = *s.decided;
    bool planned_cross = false;
    for (int i = 0; i < count_; ++i) planned_cross |= planned_[i] >= p.t_enter - slack_ && planned_[i] <= p.t_decided + slack_;
    if (p.outcome == PassageOutcome::ambiguous || (p.outcome == PassageOutcome::crossed) != planned_cross) time_ = t;
  }
  if (!s.in_passage && planned != 0 && s.assembly != planned) {
    if (mismatch_since_ < 0) mismatch_since_ = t;
    if (t - mismatch_since_ > slack_ && !raised()) time_ = t;
  } else {
    mismatch_since_ = -1;
  }
  return raised();
}

}  // namespace fivebar
