#include <fivebar/sim/simulate.hpp>

#include <fivebar/model/random.hpp>
#include <fivebar/sim/mujoco.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

namespace fivebar {
namespace {
constexpr int kMaxPerControl = kMaxSensingPerControl;  // sensing periods per control period (validate checks it)
}  // namespace

SimOptions sim_options(const Robot& robot, ControllerKind law) {
  SimOptions o;
  o.law = ctc_options(robot, law);
  o.control_rate = robot.control.control_rate;
  o.sensing_rate = robot.control.sensing_rate;
  o.plant_friction_smoothing = robot.control.coulomb_smoothing;
  o.max_cond_b = robot.control.max_cond_b;
  // The monitor's margin is off by the calibration error of the lengths: 3 RSS of the precisions
  // (each taken as one standard deviation, as the sampled plants draw them).
  const Geometry& p = robot.precision;
  o.monitor.model_error = 3 * std::sqrt(p.a * p.a + p.l1 * p.l1 + p.l2 * p.l2 + p.l3 * p.l3 + p.l4 * p.l4);
  // The monitor's dynamic check of each decision uses the model's parameters (control/monitor.hpp).
  o.monitor.verify = true;
  o.monitor.dynamics = robot.dynamics;
  o.monitor.coulomb_smoothing = robot.control.coulomb_smoothing;
  return o;
}

Result<void, SimError> validate(const SimOptions& o) {
  using R = Result<void, SimError>;
  auto bad = [](const char* field, const std::string& message) { return R::failure(SimError::bad_option, field, message); };
  char buf[160];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  // The robot's values by the robot file's own ranges (model/robot.hpp), the rest by their own.
  const CtcOptions& l = o.law;
  auto in = [&](const char* field, const Range& r, double x, const char* unit) -> std::optional<R> {
    const std::string why = outside(r, x);
    if (why.empty()) return std::nullopt;
    return bad(field, num(x) + unit + " " + why);
  };
  if (auto e = in("CtcOptions::cond_threshold", ranges::cond_threshold, l.cond_threshold, "")) return *e;
  if (!(l.torque_limit > 0)) return bad("CtcOptions::torque_limit", num(l.torque_limit) + " N·m must be > 0 (+inf: no limit)");
  if (auto e = in("CtcOptions::kp", ranges::kp, l.kp, " 1/s²")) return *e;
  if (auto e = in("CtcOptions::kd", ranges::kd, l.kd, " 1/s")) return *e;
  if (!(l.coulomb_smoothing >= 0) || !(l.coulomb_smoothing <= ranges::coulomb_smoothing.hi))
    return bad("CtcOptions::coulomb_smoothing", num(l.coulomb_smoothing) + " rad/s must be in [0, 10]");
  if (!(l.ki >= 0) || !(l.ki <= ranges::ki.hi)) return bad("CtcOptions::ki", num(l.ki) + " 1/s³ must be in [0, 1e9] (0: no integral action)");
  if (auto e = in("CtcOptions::integral_limit", ranges::integral_limit, l.integral_limit, " rad·s")) return *e;
  if (!(o.velocity_noise >= 0) || !(o.velocity_noise <= 10))
    return bad("SimOptions::velocity_noise", num(o.velocity_noise) + " rad/s must be in [0, 10]");
  if (auto e = in("SimOptions::control_rate", ranges::control_rate, o.control_rate, " Hz")) return *e;
  if (auto e = in("SimOptions::sensing_rate", ranges::sensing_rate, o.sensing_rate, " Hz")) return *e;
  if (!rates_compatible(o.sensing_rate, o.control_rate))
    return bad("SimOptions::sensing_rate", "sensing_rate / control_rate = " + num(o.sensing_rate / o.control_rate) +
                                               " must be an integer in 1.." + std::to_string(kMaxSensingPerControl));
  if (o.substeps < 0 || o.substeps > 1000)
    return bad("SimOptions::substeps", std::to_string(o.substeps) + " must be in 1..1000 (0: auto)");
  if (!(o.plant_friction_smoothing >= 0) || !(o.plant_friction_smoothing <= ranges::coulomb_smoothing.hi))
    return bad("SimOptions::plant_friction_smoothing", num(o.plant_friction_smoothing) + " rad/s must be in [0, 10] (0: exact sign)");
  // A count finer than 1e-9 rad (2^32 counts per turn is 1.5e-9 rad) only underflows q / count.
  if (!(o.encoder_resolution == 0 || (o.encoder_resolution >= 1e-9 && o.encoder_resolution < 0.1)))
    return bad("SimOptions::encoder_resolution", num(o.encoder_resolution) + " rad must be 0 (ideal) or in [1e-9, 0.1)");
  if (o.engine == SimEngine::mujoco && o.plant_friction != FrictionModel::coulomb)
    return bad("SimOptions::plant_friction", std::string(to_string(o.plant_friction)) +
                                                 " is not MuJoCo's: its Coulomb friction is frictionloss, exact with stiction at fs (use coulomb)");
  if (!(o.max_torque_jump > 0)) return bad("SimOptions::max_torque_jump", num(o.max_torque_jump) + " N·m must be > 0 (+inf: not judged)");
  const MonitorOptions& m = o.monitor;
  if (!(m.band > 0 && m.band <= 0.1)) return bad("MonitorOptions::band", num(m.band) + " m must be in (0, 0.1]");
  if (!(m.model_error >= 0 && m.model_error < m.band)) return bad("MonitorOptions::model_error", num(m.model_error) + " m must be in [0, band)");
  if (!(m.min_sigma > 0 && m.reach_sigmas > 0 && m.clear_sigmas > m.reach_sigmas && m.rest_time > 0))
    return bad("MonitorOptions::clear_sigmas", "the monitor needs min_sigma > 0, 0 < reach_sigmas < clear_sigmas and rest_time > 0");
  if (!(m.fit_sigmas > 0 && m.fit_sigmas <= 100)) return bad("MonitorOptions::fit_sigmas", num(m.fit_sigmas) + " must be in (0, 100]");
  if (m.verify) {  // the dynamic check (README "Crossing monitor")
    if (!(m.id_top > m.band && m.id_top <= 1)) return bad("MonitorOptions::id_top", num(m.id_top) + " m must be in (band, 1]");
    if (m.verify_every < 1 || m.verify_every > 1000)
      return bad("MonitorOptions::verify_every", std::to_string(m.verify_every) + " must be in 1..1000");
    if (!(m.verify_start >= 0 && m.verify_start < m.verify_end && m.verify_end <= 10))
      return bad("MonitorOptions::verify_end", "the check's window [" + num(m.verify_start) + ", " + num(m.verify_end) +
                                                   "] s after a decision must satisfy 0 <= start < end <= 10");
    if (!(m.verify_ratio > 1 && std::isfinite(m.verify_ratio)))
      return bad("MonitorOptions::verify_ratio", num(m.verify_ratio) + " must be a finite ratio > 1");
    if (!(m.coulomb_smoothing >= 0 && m.coulomb_smoothing <= 10))
      return bad("MonitorOptions::coulomb_smoothing", num(m.coulomb_smoothing) + " rad/s must be in [0, 10]");
  } else if (m.require_confirmation) {
    return bad("MonitorOptions::require_confirmation", "needs the dynamic check (MonitorOptions::verify) to confirm with");
  }
  if (!(o.hold >= 0) || !(o.hold <= 3600)) return bad("SimOptions::hold", num(o.hold) + " s must be in [0, 3600]");
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    return bad("SimOptions::tolerance", num(o.tolerance) + " m must be > 0");
  if (auto e = in("SimOptions::max_cond_b", ranges::max_cond_b, o.max_cond_b, "")) return *e;
  return R::success();
}

int auto_substeps(FrictionModel model, double smoothing, double sensing_rate) {
  // The longest RK4 step that the convergence study (README "Friction and the integration step")
  // found converged: tanh friction is stiff, fs/ε against zz, so its step scales with ε.
  const double h_max = model == FrictionModel::tanh ? (smoothing > 0 ? 0.01 * smoothing : 1e-5) : 1e-3;
  const double n = std::ceil(1.0 / (sensing_rate * h_max) - 1e-9);
  return static_cast<int>(std::clamp(n, 1.0, 64.0));
}

int auto_substeps(const SimOptions& o) {
  return o.substeps > 0 ? o.substeps : auto_substeps(o.plant_friction, o.plant_friction_smoothing, o.sensing_rate);
}

const char* to_string(SimFailure f) {
  switch (f) {
    case SimFailure::none: return "none";
    case SimFailure::workspace: return "workspace";
    case SimFailure::type1: return "type1";
    case SimFailure::diverged: return "diverged";
    case SimFailure::not_crossed: return "not_crossed";
    case SimFailure::final_error: return "final_error";
    case SimFailure::joint_range: return "joint_range";
    case SimFailure::saturated: return "saturated";
  }
  return "?";
}

std::optional<SimFailure> parse_sim_failure(std::string_view s) {
  for (int f = 0; f <= static_cast<int>(SimFailure::saturated); ++f)
    if (s == to_string(static_cast<SimFailure>(f))) return static_cast<SimFailure>(f);
  return std::nullopt;
}

namespace {

constexpr double kStopCondB = 1e3;  // the plant's K = B⁻¹A is no longer meaningful beyond this

// Tracks sign changes, ignoring exact zeros (a pose exactly on the locus).
struct SignCounter {
  int last = 0, changes = 0;
  bool push(int s) {
    if (s == 0) return false;
    const bool changed = last != 0 && s != last;
    changes += changed;
    last = s;
    return changed;
  }
};

inline double quantise(double q, double res) { return res > 0 ? res * std::round(q / res) : q; }

}  // namespace

Result<void, SimError> validate_length(const ReferenceTrajectory& ref, const SimOptions& o, bool with_log) {
  const double t0 = ref.t_begin(), periods = (ref.t_end() + o.hold - t0) * o.sensing_rate;
  if (periods <= kMaxSimPeriods && (!with_log || periods + 1 <= kMaxLogRows)) return Result<void, SimError>::success();
  char buf[240];
  std::snprintf(buf, sizeof buf, "%g s (trajectory %g s + hold %g s) at sensing_rate %g Hz is %.3g sensing periods, more than %g%s",
                ref.t_end() + o.hold - t0, ref.t_end() - t0, o.hold, o.sensing_rate, periods,
                periods > kMaxSimPeriods ? kMaxSimPeriods : kMaxLogRows, periods > kMaxSimPeriods ? "" : " rows of log");
  const bool hold = o.hold > ref.t_end() - t0;  // blame the larger part
  return Result<void, SimError>::failure(
      SimError::bad_option,
      periods > kMaxSimPeriods ? (hold ? "SimOptions::hold" : "SimOptions::sensing_rate") : "SimOptions::log", buf);
}

Result<SimReport, SimError> simulate(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref,
                                     const SimOptions& o, std::vector<SimLogRow>* log) {
  if (Result<void, SimError> v = validate(o); !v.ok()) return Result<SimReport, SimError>::failure(v.error);
  if (o.engine == SimEngine::mujoco) {
    Result<std::unique_ptr<PlantEngine>, SimError> e = make_mujoco_engine(truth);
    if (!e.ok()) return Result<SimReport, SimError>::failure(e.error);
    return simulate(model, truth, *e.value, ref, o, log);
  }
  NativeEngine engine(truth, plant_friction(truth, o.plant_friction, o.plant_friction_smoothing), auto_substeps(o));
  return simulate(model, truth, engine, ref, o, log);
}

Result<SimReport, SimError> simulate(const Robot& model, const Robot& truth, PlantEngine& engine,
                                     const ReferenceTrajectory& ref, const SimOptions& o, std::vector<SimLogRow>* log) {
  if (Result<void, SimError> v = validate(o); !v.ok()) return Result<SimReport, SimError>::failure(v.error);
  SimReport rep;
  const double hs = 1.0 / o.sensing_rate;
  const int per = std::clamp(static_cast<int>(std::lround(o.sensing_rate / o.control_rate)), 1, kMaxPerControl);
  const CtcLaw law(model, o.law);
  MonitorOptions mo = o.monitor;
  mo.encoder_resolution = o.encoder_resolution;
  CrossingMonitor monitor(model.geometry, mo);
  bool monitor_started = false, holding = false, was_in_passage = false;
  int plant_at_enter = 0;
  double plant_min = 0, plant_min_t = 0;
  Vec2 hold_q = Vec2::Zero(), hold_x = Vec2::Zero();
  // When the plan crosses (a host knows its plan): the recorded crossing, else the reference's
  // own sign changes, found before the run.
  std::vector<double> planned_times;
  if (const Crossing* c = ref.crossing()) {
    if (c->start_assembly != c->end_assembly) planned_times.push_back(c->time);
  } else {
    int last = 0;
    for (double t = ref.t_begin(); t <= ref.t_end(); t += 1.0 / o.sensing_rate) {
      Vec2 x, v, a;
      ref.evaluate(t, x, v, a);
      const int sg = assembly_sign(inverse_kinematics_elbows(model.geometry, model.working_mode, x).pose);
      if (sg != 0 && last != 0 && sg != last) planned_times.push_back(t);
      if (sg != 0) last = sg;
    }
  }
  CrossingAlarm alarm;
  alarm.set_plan(planned_times.data(), static_cast<int>(planned_times.size()));

  const double t0 = ref.t_begin();
  if (Result<void, SimError> v = validate_length(ref, o, log != nullptr); !v.ok())
    return Result<SimReport, SimError>::failure(v.error);
  const double periods = (ref.t_end() + o.hold - t0) * o.sensing_rate;
  const long n = std::lround(periods);
  {
    Vec2 x0, v, a;
    ref.evaluate(t0, x0, v, a);
    if (!engine.reset(x0)) {
      rep.left_workspace = true;
      rep.stop_time = t0;
      rep.stop_reason = "the start pose is out of the plant's reach";
    }
  }
  const Limits& lm = model.limits;
  const bool check_limits = lm.any();
  std::array<Vec2, kMaxPerControl + 1> ring;  // encoder readings of the last `per` periods
  bool ring_filled = false;
  CtcCommand cmd;
  CtcState law_state;
  Rng noise = Rng::stream(o.noise_seed, 0x766e6f697365ull);  // velocity noise, its own stream
  Vec2 tau = Vec2::Zero(), previous_cmd = Vec2::Zero();
  SignCounter plant_sign, planned_sign;
  double sum_q2 = 0, sum_x2 = 0;
  long rows = 0;
  if (log) log->reserve(static_cast<size_t>(n) + 1);

  auto stop = [&](double t, const char* why) {
    rep.stop_time = t;
    rep.stop_reason = why;
  };

  // The monitor's status at a reading into the report, beside the plant's truth, and the alarm.
  auto record = [&](const MonitorStatus& ms, int plant_now, double t, int planned) {
    // A check that ended without a revision: its ratio on the passage it checked (the last one
    // recorded; a passage decided at this same update comes after it).
    if (ms.check_ratio > 0 && !rep.passages.empty() && !(ms.decided && ms.decided->revised))
      rep.passages.back().passage.residual_ratio = ms.check_ratio;
    if (ms.decided && ms.decided->revised && !rep.passages.empty()) {  // the dynamic check revised the last decision
      rep.passages.back().passage = *ms.decided, rep.passages.back().plant_after = plant_now;
    } else if (ms.decided) {
      if (plant_at_enter == 0) plant_at_enter = plant_now, plant_min_t = t;  // decided at its first reading
      rep.passages.push_back(SimReport::MonitorRecord{*ms.decided, plant_at_enter, plant_now, plant_min_t});
      plant_at_enter = 0;
    }
    if (alarm.update(ms, t, planned) && !rep.alarm) rep.alarm = true, rep.alarm_time = alarm.time();
  };

  for (long k = 0; k <= n && rep.stop_time < 0; ++k) {
    const double t = t0 + k * hs;
    // --- true plant and encoders ---
    const EngineSample es = engine.sample();
    const Pose& pose = es.pose;
    const double cb = cond_b(truth.geometry, pose);
    rep.max_cond_b = std::max(rep.max_cond_b, cb);
    if (cb > o.max_cond_b) rep.type1 = true;
    {
      const Geometry& tg = truth.geometry;
      const double bd = (pose.d - pose.b).norm();
      rep.final_alignment = std::min(tg.l2 + tg.l3 - bd, bd - std::abs(tg.l2 - tg.l3));
      rep.min_alignment = std::min(rep.min_alignment, rep.final_alignment);
    }
    if (k == 0) plant_sign.push(assembly_sign(pose));
    if (check_limits) {  // README "Limits": the true plant against the robot's
      const Vec2 bq = matrix_b(truth.geometry, pose);
      const Mat2 aq = matrix_a(pose);
      const Vec2 qd_plant(aq.row(0).dot(es.v) / bq.x(), aq.row(1).dot(es.v) / bq.y());  // q̇ = K v
      rep.peak_qd = rep.peak_qd.cwiseMax(qd_plant.cwiseAbs());
      rep.peak_speed = std::max(rep.peak_speed, es.v.norm());
      for (int j = 0; j < 2; ++j) rep.min_range_margin[j] = std::min(rep.min_range_margin[j], lm.range_margin(j, pose.q[j]));
    }
    const Vec2 q_meas(quantise(pose.q.x(), o.encoder_resolution), quantise(pose.q.y(), o.encoder_resolution));
    if (!ring_filled) {
      ring.fill(q_meas);
      ring_filled = true;
    }
    ring[static_cast<size_t>(k % (per + 1))] = q_meas;

    // --- desired state, through the nominal model (what the controller knows) ---
    Vec2 xd, vd, ad;
    ref.evaluate(t, xd, vd, ad);
    const IkmResult ikd = inverse_kinematics(model.geometry, model.working_mode, xd);
    planned_sign.push(assembly_sign(ikd.pose));

    // --- crossing monitor: the encoders alone; the truth beside it (README "Crossing monitor") ---
    if (!monitor_started) monitor.reset(assembly_sign(ikd.pose)), monitor_started = true;
    {
      double e = 0, f = 0, g = 0;
      monitor.margins(pose.q, e, f, g);
      const MonitorStatus ms = monitor.update(q_meas, t, tau);  // tau: applied since the last reading
      if (was_in_passage && !ms.in_passage && !ms.decided) plant_at_enter = 0;  // an approach that was no passage
      was_in_passage = ms.in_passage;
      const int plant_now = assembly_sign(pose) != 0 ? assembly_sign(pose) : plant_sign.last;
      if (ms.in_passage && plant_at_enter == 0) plant_at_enter = plant_now, plant_min = 1e300;
      if (ms.in_passage && std::min(e, f) < plant_min) plant_min = std::min(e, f), plant_min_t = t;
      record(ms, plant_now, t, assembly_sign(ikd.pose));
      if (rep.alarm && o.on_alarm == AlarmReaction::hold && !holding) {
        holding = true, hold_q = q_meas;
        const DkmResult r = direct_kinematics(model.geometry, q_meas);
        hold_x = r.ok() ? r.c[monitor.assembly() > 0 ? 0 : 1] : xd;
      }
    }
    const Vec2 eq = ikd.pose.q - pose.q;
    const double ex = (xd - pose.c).norm();
    sum_q2 += eq.squaredNorm();
    sum_x2 += ex * ex;
    ++rows;
    rep.max_joint_error = std::max(rep.max_joint_error, eq.norm());
    rep.max_cart_error = std::max(rep.max_cart_error, ex);
    rep.final_error = ex;
    rep.final_joint_error = eq.norm();

    // --- control instant: oversampled velocity, CTC, saturation, zero-order hold ---
    if (k % per == 0) {
      const Vec2 q_old = ring[static_cast<size_t>((k + 1) % (per + 1))];  // reading `per` periods ago
      Vec2 qd_meas = (q_meas - q_old) / (per * hs);  // mean of the per differences
      if (o.velocity_noise > 0) qd_meas += o.velocity_noise * Vec2(noise.normal3(), noise.normal3());
      const JointMotion jm = joint_motion(model.geometry, ikd.pose, vd, ad);
      const CtcMeasurement meas{q_meas, qd_meas, o.tracked_branch ? monitor.assembly() : 0};
      const CtcReference want = holding ? CtcReference{hold_x, hold_q, Vec2::Zero(), Vec2::Zero()}  // the safe reaction
                                        : CtcReference{xd, ikd.pose.q, jm.qd, jm.qdd};
      cmd = law.step(want, meas, law_state, per * hs);
      ++rep.control_steps;
      if (!cmd.dkm_ok) ++rep.dkm_failures;
      if (cmd.model == 2) rep.time_reduced += per * hs;
      if (cmd.saturated) ++rep.saturated_steps;
      for (int i = 0; i < 2; ++i)
        rep.peak_commanded[i] = std::max(rep.peak_commanded[i], std::isnan(cmd.tau_commanded[i])
                                                                    ? std::numeric_limits<double>::infinity()
                                                                    : std::abs(cmd.tau_commanded[i]));
      if (!cmd.finite) {
        rep.diverged = true;
        stop(t, "the control law produced a non-finite torque");
      }
      const Vec2 next = o.delay ? previous_cmd : cmd.tau;
      previous_cmd = cmd.tau;
      if (rep.control_steps > 1) rep.max_torque_jump = std::max(rep.max_torque_jump, (next - tau).cwiseAbs().maxCoeff());
      tau = next;
      rep.peak_applied = rep.peak_applied.cwiseMax(tau.cwiseAbs());
    }
    if (log)
      log->push_back(SimLogRow{t, xd, pose.c, ikd.pose.q, pose.q, cmd.tau_commanded, tau, cmd.cond_a, cmd.model,
                               assembly_sign(pose), assembly_sign(ikd.pose)});
    if (rep.diverged) break;
    if (cb > kStopCondB) {
      rep.type1 = true;  // whatever max_cond_b: the plant's model ends here
      stop(t, "the plant reached a Type 1 singularity");
      break;
    }
    if (k == n) break;

    // --- integrate to the next sensing instant ---
    const AdvanceResult a = engine.advance(tau, hs);
    if (a.sign_changes > 0) {
      plant_sign.changes += a.sign_changes;
      rep.crossing_time = t + a.last_change;
    }
    if (!a.ok) {
      // The native plant fails only by leaving the workspace; another engine may fail otherwise
      // (MuJoCo: a closure opened, a non-finite state), which is not a verdict on the robot's
      // workspace but a run that could not go on.
      if (a.why && std::strstr(a.why, "workspace")) rep.left_workspace = true;
      else rep.diverged = true;
      stop(t, a.why ? a.why : "the plant engine failed");
      break;
    }
    if (const int sg = assembly_sign(engine.sample().pose)) plant_sign.last = sg;
  }

  rep.duration = (rep.stop_time >= 0 ? rep.stop_time : t0 + n * hs) - t0;
  rep.energy = engine.energy();
  // A dynamic check whose window the replay did not reach the end of ends with it.
  if (monitor_started) record(monitor.finish(t0 + rep.duration), plant_sign.last, t0 + rep.duration, planned_sign.last);
  rep.rms_joint_error = rows ? std::sqrt(sum_q2 / rows) : 0.0;
  rep.rms_cart_error = rows ? std::sqrt(sum_x2 / rows) : 0.0;
  // The plan's own record of its crossing when the reference has one (the same as counting the
  // reference's sign changes for a plan the path checker passed), else what the reference does.
  if (const Crossing* c = ref.crossing()) {
    rep.planned_crossings = c->start_assembly != c->end_assembly ? 1 : 0;
    rep.planned_final_assembly = c->end_assembly;
  } else {
    rep.planned_crossings = planned_sign.changes;
    rep.planned_final_assembly = planned_sign.last;
  }
  rep.monitor_final_assembly = monitor.assembly();
  rep.plant_crossings = plant_sign.changes;
  rep.final_assembly = plant_sign.last;
  const bool ran = rep.stop_time < 0;
  rep.crossed = ran && rep.plant_crossings == rep.planned_crossings && rep.final_assembly == rep.planned_final_assembly;
  rep.within_tolerance = ran && rep.final_error <= o.tolerance;
  for (int j = 0; j < 2; ++j) {
    rep.over_velocity = rep.over_velocity || rep.peak_qd[j] > lm.joint_velocity[j];
    rep.out_of_range = rep.out_of_range || rep.min_range_margin[j] < 0;
  }
  rep.over_speed = rep.peak_speed > lm.task_speed;
  if (rep.left_workspace) rep.failure = SimFailure::workspace;
  else if (rep.type1) rep.failure = SimFailure::type1;
  else if (rep.out_of_range) rep.failure = SimFailure::joint_range;
  else if (rep.diverged) rep.failure = SimFailure::diverged;
  else if (!rep.crossed) rep.failure = SimFailure::not_crossed;
  else if (!rep.within_tolerance) rep.failure = SimFailure::final_error;
  rep.part[static_cast<int>(VerdictPart::crossed)] = rep.crossed;
  rep.part[static_cast<int>(VerdictPart::accurate)] = rep.within_tolerance;
  rep.part[static_cast<int>(VerdictPart::safe)] = !rep.left_workspace && !rep.type1 && !rep.diverged && !rep.out_of_range;
  rep.part[static_cast<int>(VerdictPart::effort)] = ran && rep.saturated_steps == 0 &&
                                                    !(rep.max_torque_jump > o.max_torque_jump) && !rep.over_velocity &&
                                                    !rep.over_speed;
  if (rep.failure == SimFailure::none && o.strict && !rep.passed(VerdictPart::effort)) rep.failure = SimFailure::saturated;
  rep.validated = rep.failure == SimFailure::none;
  return Result<SimReport, SimError>::success(rep);
}

}  // namespace fivebar
