#include <fivebar/report/sim_files.hpp>

#include <fivebar/sim/mujoco.hpp>

#include <cmath>

#include <fivebar/io/yaml_out.hpp>
#include <fivebar/io/numbers.hpp>

namespace fivebar::report {
namespace {

using io::g17;
using io::YamlOut;

void emit_dynamics(YamlOut& y, const char* key, const DynamicParams& d) {
  y.key(key).begin_map(YamlOut::Style::flow);
  y.num("m3", d.m3).num("zz1", d.zz1).num("zz2", d.zz2).num("fs1", d.fs1).num("fs2", d.fs2).num("fv1", d.fv1);
  y.num("fv2", d.fv2);
  y.end_map();
}

void emit_verdict(YamlOut& y, const SimReport& r) {
  y.key("validated").value(r.validated);
  y.key("failure").value(to_string(r.failure));
  y.key("parts").begin_map(YamlOut::Style::flow);
  for (int p = 0; p < kVerdictParts; ++p) y.key(to_string(static_cast<VerdictPart>(p))).value(r.part[p]);
  y.end_map();
  y.key("crossing").begin_map();
  y.key("crossed").value(r.crossed);
  y.key("planned_crossings").value(r.planned_crossings);
  y.key("plant_crossings").value(r.plant_crossings);
  y.key("planned_final_assembly").value(r.planned_final_assembly);
  y.key("final_assembly").value(r.final_assembly);
  y.num("crossing_time", r.crossing_time);
  // m, the plant's alignment margin l2 + l3 − |BD| (or |BD| − |l2 − l3|): its smallest over the run
  // and at the end (~0: ended on the Type 2 set)
  if (std::isfinite(r.min_alignment)) y.num("min_alignment", r.min_alignment).num("final_alignment", r.final_alignment);
  y.end_map();
  y.key("final").begin_map();
  y.num("position_error", r.final_error).num("joint_error", r.final_joint_error);
  y.key("within_tolerance").value(r.within_tolerance);
  y.end_map();
  y.key("safety").begin_map();
  y.key("left_workspace").value(r.left_workspace);
  y.key("type1").value(r.type1);
  y.key("diverged").value(r.diverged);
  y.num("max_cond_b", r.max_cond_b).num("stop_time", r.stop_time);
  y.key("stop_reason").value(r.stop_reason);
  y.end_map();
  y.key("torques").begin_map();
  y.vec("peak_commanded", r.peak_commanded).vec("peak_applied", r.peak_applied);
  y.key("saturated_steps").value(r.saturated_steps);
  y.key("control_steps").value(r.control_steps);
  y.num("max_jump", r.max_torque_jump);
  y.end_map();
  if (r.peak_speed > 0) {  // README "Limits": the plant against the robot's motion limits
    y.key("limits").begin_map();
    y.vec("peak_qd", r.peak_qd).num("peak_speed", r.peak_speed).vec("min_range_margin", r.min_range_margin);
    y.key("over_velocity").value(r.over_velocity).key("over_speed").value(r.over_speed);
    y.key("out_of_range").value(r.out_of_range);
    y.end_map();
  }
  y.key("tracking").begin_map();
  y.num("rms_joint_error", r.rms_joint_error).num("max_joint_error", r.max_joint_error);
  y.num("rms_cartesian_error", r.rms_cart_error).num("max_cartesian_error", r.max_cart_error);
  y.end_map();
  y.num("time_reduced", r.time_reduced);
  y.key("dkm_failures").value(r.dkm_failures);
  y.num("duration", r.duration);
  if (r.energy.available) {  // docs/simulation.md "Energy audit": the plant's work–energy balance
    const EnergyAudit& e = r.energy;
    y.key("energy").begin_map();
    y.num("kinetic_start", e.kinetic_start).num("kinetic_end", e.kinetic_end).num("peak_kinetic", e.peak_kinetic);
    y.num("actuator_work", e.actuator_work).num("friction_work", e.friction_work);
    if (e.other_work != 0) y.num("other_work", e.other_work);
    y.num("residual", e.residual()).num("max_residual", e.max_residual);
    y.key("jumps").value(e.jumps);
    y.num("max_jump", e.max_jump);
    y.key("unresolved_steps").value(e.unresolved_steps);
    y.end_map();
  }
  // README "Crossing monitor": each passage as the encoders decided it, beside the plant's truth.
  y.key("monitor").begin_map();
  y.key("alarm").value(r.alarm);
  y.num("alarm_time", r.alarm_time);
  y.key("final_assembly").value(r.monitor_final_assembly);
  y.key("passages").begin_seq();
  for (const SimReport::MonitorRecord& m : r.passages) {
    const Passage& p = m.passage;
    y.begin_map(YamlOut::Style::flow);
    y.key("decision").value(to_string(p.outcome));
    y.num("confidence", p.confidence);
    y.key("plant").value(m.plant_before != m.plant_after ? "crossed" : "turned_back");
    y.key("correct").value(m.correct());
    y.num("enter", p.t_enter).num("closest", p.t_min).num("decided", p.t_decided).num("plant_closest", m.plant_closest);
    y.num("margin_min", p.margin_min).num("margin_vertex", p.margin_vertex).num("noise", p.sigma);
    y.key("fit_samples").value(p.fit_samples);
    if (p.revised)  // README "Crossing monitor": the dynamic check changed the first decision
      y.key("revised_from").value(to_string(p.first_outcome)).num("first_decided", p.t_first_decision);
    if (p.residual_ratio > 0) y.num("residual_ratio", p.residual_ratio);  // the check ran on this passage
    y.key("branch").value(p.folded ? "folded" : "extended");
    y.end_map();
  }
  y.end_seq();
  y.end_map();
}

}  // namespace

void write_sim_log(std::ostream& os, const std::vector<SimLogRow>& rows) {
  os << kSimLogColumns << '\n';
  std::string line;
  for (const SimLogRow& r : rows) {
    const Vec2 eq = r.q_des - r.q;
    const double v[] = {r.t,         r.x_des.x(), r.x_des.y(), r.x.x(),       r.x.y(),       r.q_des.x(),
                        r.q_des.y(), r.q.x(),     r.q.y(),     eq.x(),        eq.y(),        (r.x_des - r.x).norm(),
                        r.tau_cmd.x(), r.tau_cmd.y(), r.tau.x(), r.tau.y(),   r.cond_a};
    line.clear();
    for (double x : v) {
      line += std::isnan(x) ? "nan" : std::isinf(x) ? (x > 0 ? "inf" : "-inf") : g17(x);
      line += ',';
    }
    line += std::to_string(r.model) + ',' + std::to_string(r.assembly) + ',' + std::to_string(r.assembly_des) + '\n';
    os.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

void write_sim_report(std::ostream& os, const SimRunInfo& info, const SimReport* single, const Robot* single_plant,
                      const TrialsSummary* trials) {
  const SimOptions& o = info.options;
  YamlOut y;
  y.begin_map();
  y.key("format").value("fivebar-sim-report");
  y.key("version").value(info.version);
  y.key("trajectory").value(info.trajectory);
  y.robot("robot", info.robot_file, info.model);
  y.key("controller").begin_map();
  y.key("law").value(to_string(o.law.kind));
  y.num("cond_threshold", o.law.cond_threshold).num("torque_limit", o.law.torque_limit);
  y.key("friction_compensation").value(to_string(o.law.friction_compensation));
  y.num("ki", o.law.ki).num("integral_limit", o.law.integral_limit);
  y.key("delay").value(o.delay);
  y.end_map();
  y.key("simulation").begin_map();
  y.num("control_rate", o.control_rate).num("sensing_rate", o.sensing_rate);
  // MuJoCo steps at its own MujocoOptions::timestep (RK4, docs/mujoco.md); --substeps is the native plant's.
  y.key("integrator").value(o.engine == SimEngine::mujoco ? "mujoco-rk4" : "rk4");
  y.num("step", o.engine == SimEngine::mujoco ? MujocoOptions{}.timestep : 1.0 / (o.sensing_rate * auto_substeps(o)));
  y.key("engine").value(to_string(o.engine));
  y.key("profile").value(to_string(info.plant.profile));
  y.key("plant_friction").value(to_string(o.plant_friction));
  y.num("plant_friction_smoothing", o.plant_friction_smoothing).num("encoder_resolution", o.encoder_resolution);
  y.num("velocity_noise", o.velocity_noise).num("max_torque_jump", o.max_torque_jump);
  y.num("hold", o.hold).num("tolerance", o.tolerance).num("max_cond_b", o.max_cond_b);
  y.key("strict").value(o.strict);
  y.end_map();
  y.key("plant").begin_map();
  y.key("spec").value(info.plant.text);
  if (single_plant) {
    emit_dynamics(y, "dynamics", single_plant->dynamics);
    const Geometry& g = single_plant->geometry;
    y.key("geometry").begin_seq(YamlOut::Style::flow).number(g.a).number(g.l1).number(g.l2).number(g.l3).number(g.l4).end_seq();
  }
  const bool drawn = info.plant.kind == PlantSpec::Kind::sampled || info.plant.kind == PlantSpec::Kind::box;
  if (trials || drawn) y.key("seed").value(static_cast<unsigned long long>(info.seed));
  if (!trials && drawn) y.key("trial").value(info.trial);
  y.end_map();
  if (single) {
    y.key("verdict").begin_map();
    emit_verdict(y, *single);
    y.end_map();
  }
  if (trials) {
    const TrialsSummary& t = *trials;
    y.key("trials").begin_map();
    y.key("count").value(t.trials);
    y.key("jobs").value(info.jobs);
    y.key("validated").value(t.successes);
    y.num("success_rate", t.rate);
    y.key("wilson95").begin_seq(YamlOut::Style::flow).number(t.ci.lo).number(t.ci.hi).end_seq();
    y.key("parts").begin_map();
    for (int p = 0; p < kVerdictParts; ++p) {
      const size_t i = static_cast<size_t>(p);
      y.key(to_string(static_cast<VerdictPart>(p))).begin_map(YamlOut::Style::flow);
      y.key("passed").value(t.passed[i]);
      y.num("rate", static_cast<double>(t.passed[i]) / static_cast<double>(std::max(1L, t.trials)));
      y.key("wilson95").begin_seq(YamlOut::Style::flow).number(t.part_ci[i].lo).number(t.part_ci[i].hi).end_seq();
      y.end_map();
    }
    y.end_map();
    const TrialsSummary::MonitorCounts& m = t.monitor;
    y.key("monitor").begin_map();
    y.key("passages").value(m.passages).key("correct").value(m.correct).key("wrong").value(m.wrong);
    y.key("ambiguous").value(m.ambiguous);
    y.key("wrong_wilson95").begin_seq(YamlOut::Style::flow).number(m.wrong_ci.lo).number(m.wrong_ci.hi).end_seq();
    y.key("ambiguous_wilson95").begin_seq(YamlOut::Style::flow).number(m.ambiguous_ci.lo).number(m.ambiguous_ci.hi).end_seq();
    y.key("failed_trials").value(m.failed_trials).key("missed_failures").value(m.missed_failures);
    y.key("missed_wilson95").begin_seq(YamlOut::Style::flow).number(m.missed_ci.lo).number(m.missed_ci.hi).end_seq();
    y.key("alarms").value(m.alarms).key("crossed_trials").value(m.crossed_trials).key("false_alarms").value(m.false_alarms);
    y.key("false_alarm_wilson95").begin_seq(YamlOut::Style::flow).number(m.false_alarm_ci.lo).number(m.false_alarm_ci.hi).end_seq();
    y.num("max_latency", m.max_latency);
    y.end_map();
    if (t.energy.audited > 0) {  // docs/simulation.md "Energy audit"
      y.key("energy").begin_map();
      y.key("audited").value(t.energy.audited).key("with_jumps").value(t.energy.with_jumps);
      y.num("max_relative_residual", t.energy.max_relative_residual);
      y.key("unresolved_steps").value(t.energy.unresolved_steps);
      y.end_map();
    }
    y.key("failures").begin_map();
    for (int f = 1; f < static_cast<int>(t.failures.size()); ++f)
      y.key(to_string(static_cast<SimFailure>(f))).value(t.failures[static_cast<size_t>(f)]);
    y.end_map();
    y.key("columns").begin_seq(YamlOut::Style::flow);
    for (const char* c : {"trial", "validated", "failure", "crossed", "accurate", "safe", "effort", "final_error", "peak_cmd1", "peak_cmd2", "peak_tau1",
                          "peak_tau2", "saturated_steps", "rms_joint_error", "time_reduced", "m3", "zz1", "zz2", "fs1",
                          "fs2", "fv1", "fv2", "a", "l1", "l2", "l3", "l4"})
      y.value(c);
    y.end_seq();
    y.key("rows").begin_seq();
    for (long i = 0; i < t.trials; ++i) {
      const SimReport& r = t.reports[static_cast<size_t>(i)];
      const DynamicParams& d = t.plant_dynamics[static_cast<size_t>(i)];
      const Geometry& g = t.plant_geometry[static_cast<size_t>(i)];
      y.begin_seq(YamlOut::Style::flow).value(i).value(r.validated ? 1 : 0).value(to_string(r.failure));
      for (int p = 0; p < kVerdictParts; ++p) y.value(r.part[p] ? 1 : 0);
      y.number(r.final_error).number(r.peak_commanded.x()).number(r.peak_commanded.y());
      y.number(r.peak_applied.x()).number(r.peak_applied.y()).value(r.saturated_steps);
      y.number(r.rms_joint_error).number(r.time_reduced).number(d.m3).number(d.zz1).number(d.zz2).number(d.fs1);
      y.number(d.fs2).number(d.fv1).number(d.fv2).number(g.a).number(g.l1).number(g.l2).number(g.l3).number(g.l4);
      y.end_seq();
    }
    y.end_seq();
    y.end_map();
  }
  y.end_map();
  if (!y.good()) {
    os.setstate(std::ios::badbit);
    return;
  }
  os << y.str() << '\n';
}

}  // namespace fivebar::report
