// Crossing monitor (README "Crossing monitor"): the assembly mode tracked from the measured joints,
// each decision checked against the model's dynamics when the applied torque is given. Both assembly modes have the same joint angles, so positions cannot tell them apart; but
// the two modes meet only where the distal links align, |BD| = l2 + l3 (or |l2 - l3|, folded), a
// set that bounds the joints' domain. The alignment margin m(q) = (l2 + l3) - |BD| is ≥ 0 and
// touches 0 quadratically where the robot passes through the set; a robot that turns back keeps
// a margin. Each passage (m below `band`) ends as crossed (the parabola fitted to the readings
// around the smallest margin reaches 0 within the noise), turned back (it stays clear of 0) or
// ambiguous (in between, or the robot rests on the set, where the model cannot say which way it
// leaves). Embeddable: no I/O, no allocation in update() (the last kHistory readings and the
// identification's normal equations are members).
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Core>

#include <fivebar/model/kinematics.hpp>

namespace fivebar {

enum class PassageOutcome { crossed, turned_back, ambiguous };
inline const char* to_string(PassageOutcome o) {
  return o == PassageOutcome::crossed ? "crossed" : o == PassageOutcome::turned_back ? "turned_back" : "ambiguous";
}

struct MonitorOptions {
  double band = 0.005;                // m: a passage starts when the margin drops below this, ends above it
  // Only approaches closer than half the band are passages; one that starts at the first reading
  // after reset() and never comes closer than that (a start near the set, moving away) is none.
  double encoder_resolution = 0.0;    // rad per count of the encoders (0: ideal); sets the noise of m
  double min_sigma = 2e-7;            // m, the floor of that noise (rounding, sampling)
  // The noise bound of m: min_sigma + half a count on each encoder through |∂m/∂q1| + |∂m/∂q2|.
  // The bound on the margin's offset from the model's geometry (calibration: a plant whose lengths
  // differ aligns at another |BD|): sim_options() takes 3 RSS of the robot file's precisions.
  double model_error = 0.0;           // m
  double reach_sigmas = 3.0;          // crossed: vertex below model_error + this many noise bounds
  double clear_sigmas = 6.0;          // turned back: vertex above model_error + this many
  // The vertex is the least-squares parabola through the readings within fit_sigmas noise bounds
  // of the smallest (at least 5 of them, else the parabola through the smallest and its two
  // neighbours): quantised readings scatter by up to a noise bound each, and their smallest lies
  // low by about that much; a least-squares vertex much less (its bound: control/monitor.cpp).
  double fit_sigmas = 3.0;
  double rest_time = 0.25;            // s within reach of the set without a rise: it rests there (ambiguous)
  // The dynamic check of a decided passage (README "Crossing monitor"), with update(q, t, tau):
  // the model's parameters are identified by least squares (τ = Y(q, q̇, q̈) p, linear in m3, zz,
  // fv, fs; ridge 1e-3 toward the model's) from readings on the tracked branch with band < m <
  // id_top; from verify_start to verify_end after a decision the torque residual |Y p - τ| is
  // summed on both branches, and a decision whose other branch fits verify_ratio times better is
  // revised (MonitorStatus::decided, with Passage::revised). Every verify_every-th reading is used.
  // verify_ratio 2 was chosen on generated crossings of seed 2027, the study reports seed 2026
  // (README "Crossing monitor").
  bool verify = false;
  DynamicParams dynamics;             // the model's
  double coulomb_smoothing = 0.05;    // rad/s, the model's sign(q̇) = tanh(q̇ / this)
  double id_top = 1.0;                // m (m ≤ min(l2, l3): with links under 1 m, every reading outside the band)
  int verify_every = 24;
  double verify_start = 0.03, verify_end = 0.4;  // s after the decision
  double verify_ratio = 2.0;
  // A kinematic "crossed" always lies within the calibration error of the set, where the margin
  // cannot tell it from a graze: with this, it stands only if the check confirms it (the tracked
  // branch fits verify_ratio times better); otherwise it is re-issued ambiguous (revised, the
  // tracked mode unchanged), which raises the alarm. Fewer missed failures, more false alarms
  // (README "Crossing monitor"). Needs verify and the torque.
  bool require_confirmation = false;
};

struct Passage {
  double t_enter = 0, t_min = 0, t_decided = 0;  // s
  double margin_min = 0;      // m, smallest sampled margin
  double margin_vertex = 0;   // m, the vertex of the parabola fitted to the readings around it
  double sigma = 0;           // m, the noise bound of that vertex
  int fit_samples = 0;        // readings in the fit (3: the parabola through the smallest and its neighbours)
  bool folded = false;        // on the folded branch (|BD| = |l2 - l3|)
  PassageOutcome outcome = PassageOutcome::ambiguous;
  double confidence = 0;      // 0..1: how far the vertex is from the undecided range, in its width
  int assembly_before = 0, assembly_after = 0;
  // The dynamic check (MonitorOptions::verify): revised and first_* are set on the passage
  // re-issued when it is revised; residual_ratio is also reported (MonitorStatus::check_ratio) for
  // a checked passage that was not revised.
  bool revised = false;
  PassageOutcome first_outcome = PassageOutcome::ambiguous;  // the decision before the check
  double t_first_decision = 0;                               // s
  double residual_ratio = 0;  // Σ|τ residual| on the tracked branch over the other's (0: not checked)
};

struct MonitorStatus {
  int assembly = 0;                 // the tracked assembly mode (+1 / -1)
  bool in_passage = false;          // near the set, undecided
  std::optional<Passage> decided;   // the passage decided at this update
  // A dynamic check ended at this update: the residual ratio of the passage it checked (the one
  // decided before any `decided` above; 0: none ended), revised or not.
  double check_ratio = 0;
};

class CrossingMonitor {
 public:
  static constexpr int kHistory = 256;  // readings kept for the fit (0.256 s at 1 kHz)
  CrossingMonitor(const Geometry& geometry, const MonitorOptions& options = {});
  // Starts tracking at a known assembly mode (the plan's start).
  void reset(int assembly);
  // One sensing period: the measured joints at time t.
  MonitorStatus update(const Vec2& q, double t);
  // The same with the torque applied since the previous reading, for the dynamic check.
  MonitorStatus update(const Vec2& q, double t, const Vec2& tau);
  // Ends a dynamic check still under way, as at the end of its window (a host that stops
  // reading before verify_end after the last decision): no reading, the same kind of status.
  MonitorStatus finish(double t);
  int assembly() const { return assembly_; }
  const MonitorOptions& options() const { return opt_; }
  // The alignment margins of q: (l2 + l3) - |BD| and |BD| - |l2 - l3| (m), and |∇_q m| (m/rad).
  void margins(const Vec2& q, double& extended, double& folded, double& gradient) const;

 private:
  Passage decide(double t);
  MonitorStatus step(const Vec2& q, double t, const Vec2* tau);
  void dynamics_step(const Vec2& q, double t, const Vec2& tau, MonitorStatus& st);
  void start_check(const Passage& p);
  void end_check(double t, MonitorStatus& st);
  // The regressor Y (2×7) at the centre reading q (its DKM d) on assembly branch s; false where J
  // is not defined. platform_only: only the branch's column (m3), the rest of y as it is.
  bool regressor(const DkmResult& d, const Vec2& q, const Vec2& qd, const Vec2& qdd, int s, Eigen::Matrix<double, 2, 7>& y,
                 bool platform_only = false) const;
  double noise(double gradient) const;
  // The least-squares vertex over the kept readings within `level` of the smallest; false if fewer than 5.
  bool fit_vertex(double level, double noise_bound, double& vertex, double& sigma, int& count) const;
  Geometry g_;
  MonitorOptions opt_;
  int assembly_ = 1;
  bool in_ = false;
  Passage cur_;
  double prev_m_ = 0, min_m_ = 0, before_min_ = 0, after_min_ = 0, gradient_at_min_ = 0;
  long seen_ = 0;  // updates since reset
  double t_min_last_ = 0;  // the last reading equal to the smallest
  bool have_after_ = false, have_before_ = false;
  double t_near_ = -1;  // when the margin came within reach of 0 (resting check)
  bool cooldown_ = false;  // decided, still in the band
  double cool_max_ = 0;    // the largest margin since the decision
  bool entered_at_start_ = false;
  double m_enter_ = 0;
  double hist_m_[kHistory] = {}, hist_t_[kHistory] = {};  // ring of the last readings
  long min_index_ = 0;                                     // seen_ at the smallest reading
  // Dynamic check: the last two readings and torques, the identification's normal equations,
  // and the residuals of a check under way.
  Vec2 q_prev_[2] = {Vec2::Zero(), Vec2::Zero()}, tau_prev_ = Vec2::Zero();
  double t_prev_ = 0;
  long dyn_seen_ = 0;
  Eigen::Matrix<double, 7, 7> ata_ = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> atb_ = Eigen::Matrix<double, 7, 1>::Zero(), p_hat_ = Eigen::Matrix<double, 7, 1>::Zero();
  bool checking_ = false;
  Passage checked_;
  double residual_[2] = {0, 0};  // tracked branch, other branch
  int check_count_ = 0;
};

// The flag a host reads at its next step (README "Crossing monitor"): raised (and latched) when a
// passage ends ambiguous, or ends crossed where the plan does not cross within it (± slack) or
// turned back where it does, or when the tracked mode differs from the plan's for longer than
// `slack` outside a passage (a robot that never reached the set). The plan's crossing times are
// known to the host; at most kMaxPlanned. No allocation.
class CrossingAlarm {
 public:
  static constexpr int kMaxPlanned = 16;
  explicit CrossingAlarm(double slack = 0.05) : slack_(slack) {}
  // The plan's crossing times (s); the first kMaxPlanned are kept.
  void set_plan(const double* times, int count);
  // After each monitor update, with the plan's assembly mode at t (0: on the locus). True once raised.
  bool update(const MonitorStatus& status, double t, int planned_assembly);
  bool raised() const { return time_ >= 0; }
  double time() const { return time_; }  // s, when raised (-1: not)

 private:
  double planned_[kMaxPlanned] = {};
  int count_ = 0;
  double slack_, mismatch_since_ = -1, time_ = -1;
};

}  // namespace fivebar
