#include <fivebar/report/sim_files.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "io/yaml_emit.hpp"
#include <fivebar/io/trajectory_file.hpp>

namespace fivebar::io {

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

const char* controller_name(ControllerKind k) {
  return k == ControllerKind::single_model ? "single-model" : "multi-model";
}

namespace {

void emit_dynamics(YAML::Emitter& e, const char* key, const DynamicParams& d) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  key_num(e, "m3", d.m3);
  key_num(e, "zz1", d.zz1);
  key_num(e, "zz2", d.zz2);
  key_num(e, "fs1", d.fs1);
  key_num(e, "fs2", d.fs2);
  key_num(e, "fv1", d.fv1);
  key_num(e, "fv2", d.fv2);
  e << YAML::EndMap;
}

void emit_verdict(YAML::Emitter& e, const SimReport& r) {
  e << YAML::Key << "validated" << YAML::Value << r.validated;
  e << YAML::Key << "failure" << YAML::Value << to_string(r.failure);
  e << YAML::Key << "crossing" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "crossed" << YAML::Value << r.crossed;
  e << YAML::Key << "planned_crossings" << YAML::Value << r.planned_crossings;
  e << YAML::Key << "plant_crossings" << YAML::Value << r.plant_crossings;
  e << YAML::Key << "planned_final_assembly" << YAML::Value << r.planned_final_assembly;
  e << YAML::Key << "final_assembly" << YAML::Value << r.final_assembly;
  key_num(e, "crossing_time", r.crossing_time);
  e << YAML::EndMap;
  e << YAML::Key << "final" << YAML::Value << YAML::BeginMap;
  key_num(e, "position_error", r.final_error);
  key_num(e, "joint_error", r.final_joint_error);
  e << YAML::Key << "within_tolerance" << YAML::Value << r.within_tolerance;
  e << YAML::EndMap;
  e << YAML::Key << "safety" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "left_workspace" << YAML::Value << r.left_workspace;
  e << YAML::Key << "type1" << YAML::Value << r.type1;
  e << YAML::Key << "diverged" << YAML::Value << r.diverged;
  key_num(e, "max_cond_b", r.max_cond_b);
  key_num(e, "stop_time", r.stop_time);
  e << YAML::Key << "stop_reason" << YAML::Value << r.stop_reason;
  e << YAML::EndMap;
  e << YAML::Key << "torques" << YAML::Value << YAML::BeginMap;
  key_vec(e, "peak_commanded", r.peak_commanded);
  key_vec(e, "peak_applied", r.peak_applied);
  e << YAML::Key << "saturated_steps" << YAML::Value << r.saturated_steps;
  e << YAML::Key << "control_steps" << YAML::Value << r.control_steps;
  key_num(e, "max_jump", r.max_torque_jump);
  e << YAML::EndMap;
  e << YAML::Key << "tracking" << YAML::Value << YAML::BeginMap;
  key_num(e, "rms_joint_error", r.rms_joint_error);
  key_num(e, "max_joint_error", r.max_joint_error);
  key_num(e, "rms_cartesian_error", r.rms_cart_error);
  key_num(e, "max_cartesian_error", r.max_cart_error);
  e << YAML::EndMap;
  key_num(e, "time_reduced", r.time_reduced);
  e << YAML::Key << "dkm_failures" << YAML::Value << r.dkm_failures;
  key_num(e, "duration", r.duration);
}

}  // namespace

void write_sim_report(std::ostream& os, const SimRunInfo& info, const SimReport* single, const Robot* single_plant,
                      const TrialsSummary* trials) {
  const SimOptions& o = info.options;
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "fivebar-sim-report";
  e << YAML::Key << "version" << YAML::Value << info.version;
  e << YAML::Key << "trajectory" << YAML::Value << info.trajectory;
  emit_robot(e, "robot", info.robot_file, info.model);
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "law" << YAML::Value << controller_name(o.controller);
  key_num(e, "cond_threshold", o.cond_threshold);
  key_num(e, "torque_limit", o.torque_limit);
  e << YAML::Key << "delay" << YAML::Value << o.delay;
  e << YAML::EndMap;
  e << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  key_num(e, "control_rate", o.control_rate);
  key_num(e, "sensing_rate", o.sensing_rate);
  e << YAML::Key << "integrator" << YAML::Value << "rk4";
  key_num(e, "step", 1.0 / (o.sensing_rate * (o.substeps > 0 ? o.substeps : auto_substeps(o.plant_friction_smoothing))));
  key_num(e, "plant_friction_smoothing", o.plant_friction_smoothing);
  key_num(e, "encoder_resolution", o.encoder_resolution);
  key_num(e, "hold", o.hold);
  key_num(e, "tolerance", o.tolerance);
  key_num(e, "max_cond_b", o.max_cond_b);
  e << YAML::Key << "strict" << YAML::Value << o.strict;
  e << YAML::EndMap;
  e << YAML::Key << "plant" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "spec" << YAML::Value << info.plant.text;
  if (single_plant) {
    emit_dynamics(e, "dynamics", single_plant->dynamics);
    e << YAML::Key << "geometry" << YAML::Value << YAML::Flow << YAML::BeginSeq << yaml_number(single_plant->geometry.a)
      << yaml_number(single_plant->geometry.l1) << yaml_number(single_plant->geometry.l2)
      << yaml_number(single_plant->geometry.l3) << yaml_number(single_plant->geometry.l4) << YAML::EndSeq;
  }
  if (trials || info.plant.kind == PlantSpec::Kind::sampled) e << YAML::Key << "seed" << YAML::Value << info.seed;
  if (!trials && info.plant.kind == PlantSpec::Kind::sampled) e << YAML::Key << "trial" << YAML::Value << info.trial;
  e << YAML::EndMap;
  if (single) {
    e << YAML::Key << "verdict" << YAML::Value << YAML::BeginMap;
    emit_verdict(e, *single);
    e << YAML::EndMap;
  }
  if (trials) {
    const TrialsSummary& t = *trials;
    e << YAML::Key << "trials" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "count" << YAML::Value << t.trials;
    e << YAML::Key << "jobs" << YAML::Value << info.jobs;
    e << YAML::Key << "validated" << YAML::Value << t.successes;
    key_num(e, "success_rate", t.rate);
    e << YAML::Key << "wilson95" << YAML::Value << YAML::Flow << YAML::BeginSeq << yaml_number(t.ci.lo)
      << yaml_number(t.ci.hi) << YAML::EndSeq;
    e << YAML::Key << "failures" << YAML::Value << YAML::BeginMap;
    for (int f = 1; f < static_cast<int>(t.failures.size()); ++f)
      e << YAML::Key << to_string(static_cast<SimFailure>(f)) << YAML::Value << t.failures[static_cast<size_t>(f)];
    e << YAML::EndMap;
    e << YAML::Key << "columns" << YAML::Value << YAML::Flow << YAML::BeginSeq << "trial" << "validated" << "failure"
      << "final_error" << "peak_cmd1" << "peak_cmd2" << "peak_tau1" << "peak_tau2" << "saturated_steps"
      << "rms_joint_error" << "time_reduced" << "m3" << "zz1" << "zz2" << "fs1" << "fs2" << "fv1" << "fv2" << "a"
      << "l1" << "l2" << "l3" << "l4" << YAML::EndSeq;
    e << YAML::Key << "rows" << YAML::Value << YAML::BeginSeq;
    for (long i = 0; i < t.trials; ++i) {
      const SimReport& r = t.reports[static_cast<size_t>(i)];
      const DynamicParams& d = t.plant_dynamics[static_cast<size_t>(i)];
      const Geometry& g = t.plant_geometry[static_cast<size_t>(i)];
      e << YAML::Flow << YAML::BeginSeq << i << (r.validated ? 1 : 0) << to_string(r.failure)
        << yaml_number(r.final_error) << yaml_number(r.peak_commanded.x()) << yaml_number(r.peak_commanded.y())
        << yaml_number(r.peak_applied.x()) << yaml_number(r.peak_applied.y()) << r.saturated_steps
        << yaml_number(r.rms_joint_error) << yaml_number(r.time_reduced) << yaml_number(d.m3) << yaml_number(d.zz1)
        << yaml_number(d.zz2) << yaml_number(d.fs1) << yaml_number(d.fs2) << yaml_number(d.fv1)
        << yaml_number(d.fv2) << yaml_number(g.a) << yaml_number(g.l1) << yaml_number(g.l2) << yaml_number(g.l3)
        << yaml_number(g.l4) << YAML::EndSeq;
    }
    e << YAML::EndSeq;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (!e.good()) throw TrajectoryFileError("write_sim_report: YAML emitter error: " + e.GetLastError());
  os << e.c_str() << '\n';
}

}  // namespace fivebar::io
