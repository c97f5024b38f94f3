#include <fivebar/control/monitor.hpp>

#include <algorithm>
#include <cmath>

namespace fivebar {

CrossingMonitor::CrossingMonitor(const Geometry& g, const MonitorOptions& o) : g_(g), opt_(o) {}

void CrossingMonitor::reset(int assembly) {
  assembly_ = assembly >= 0 ? 1 : -1;
  in_ = false;
  cooldown_ = false;
  t_near_ = -1;
  seen_ = 0;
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

// The parabola through (−h, before), (0, min), (+h, after): its vertex value, when it is convex
// enough for the noise; else the smallest sample.
Passage CrossingMonitor::decide(double t) {
  Passage p = cur_;
  p.t_decided = t;
  p.margin_min = min_m_;
  const double s = noise(gradient_at_min_);
  p.sigma = s;
  p.t_min = 0.5 * (cur_.t_min + t_min_last_);  // the middle of a run of equal smallest readings
  double v = min_m_;
  if (have_before_ && have_after_) {
    const double curv = after_min_ - 2 * min_m_ + before_min_;  // second difference
    if (curv > 4 * s) v = min_m_ - (after_min_ - before_min_) * (after_min_ - before_min_) / (8 * curv);
  }
  p.margin_vertex = v;
  const double lo = opt_.model_error + opt_.reach_sigmas * s, hi = opt_.model_error + opt_.clear_sigmas * s;
  const double mid = 0.5 * (lo + hi);
  p.outcome = v < lo ? PassageOutcome::crossed : v > hi ? PassageOutcome::turned_back : PassageOutcome::ambiguous;
  // How far beyond the undecided range [lo, hi] the vertex lies, in units of its width.
  p.confidence = std::clamp((std::abs(v - mid) - 0.5 * (hi - lo)) / (hi - lo), 0.0, 1.0);
  p.assembly_before = assembly_;
  if (p.outcome == PassageOutcome::crossed) assembly_ = -assembly_;
  p.assembly_after = assembly_;
  return p;
}

MonitorStatus CrossingMonitor::update(const Vec2& q, double t) {
  MonitorStatus st;
  double ext = 0, fold = 0, grad = 0;
  margins(q, ext, fold, grad);
  const bool folded = fold < ext;
  const double m = folded ? fold : ext;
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
    min_m_ = m, cur_.t_min = t_min_last_ = t, gradient_at_min_ = grad;
    have_before_ = seen_ > 0, before_min_ = prev_m_;
    entered_at_start_ = seen_ == 0, m_enter_ = m;
    have_after_ = false;
    t_near_ = -1;
  } else if (in_) {
    if (m < min_m_) {
      before_min_ = prev_m_, have_before_ = true;
      min_m_ = m, cur_.t_min = t_min_last_ = t, gradient_at_min_ = grad;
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
      // Not a passage: leaving the set from the start, or never within half the band.
      if ((entered_at_start_ && min_m_ > m_enter_ - rise) || min_m_ > 0.5 * opt_.band) {
        prev_m_ = m, ++seen_;
        st.assembly = assembly_;
        return st;
      }
      Passage p = decide(t);
      if (resting) {  // which way it leaves, the joints cannot tell
        if (p.outcome == PassageOutcome::crossed) assembly_ = -assembly_;  // undo
        p.outcome = PassageOutcome::ambiguous, p.confidence = 0, p.assembly_after = assembly_;
      }
      st.decided = p;
    }
  }
  prev_m_ = m, ++seen_;
  st.assembly = assembly_;
  st.in_passage = in_;
  return st;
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
