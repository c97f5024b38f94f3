#include <fivebar/report/optimization_yaml.hpp>

#include <yaml-cpp/yaml.h>

#include "io/yaml_emit.hpp"

namespace fivebar::io {

std::string optimization_yaml(const problems::OptimizeSummary& s, bool with_timing) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "optimization" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "problem" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "objective" << YAML::Value << s.objective;
  e << YAML::Key << "objective_unit" << YAML::Value << s.objective_unit;
  e << YAML::Key << "degree" << YAML::Value << s.degree;
  e << YAML::Key << "free_coefficients" << YAML::Value << s.free_coefficients;
  e << YAML::Key << "variables" << YAML::Value << s.variables;
  e << YAML::Key << "constraints" << YAML::Value << s.constraints;
  e << YAML::Key << "grid_intervals" << YAML::Value << s.grid_intervals;
  e << YAML::Key << "torque_limit" << YAML::Value << yaml_number(s.torque_limit);
  e << YAML::EndMap;
  e << YAML::Key << "solver" << YAML::Value << s.solver;
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : s.options) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "summary" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "status" << YAML::Value << s.status;
  e << YAML::Key << "message" << YAML::Value << s.message;
  e << YAML::Key << "iterations" << YAML::Value << s.iterations;
  e << YAML::Key << "evaluations" << YAML::Value << s.evaluations;
  e << YAML::Key << "solves" << YAML::Value << s.solves;
  if (with_timing) e << YAML::Key << "time" << YAML::Value << yaml_number(s.time_s);
  e << YAML::Key << "objective_initial" << YAML::Value << yaml_number(s.objective_initial);
  e << YAML::Key << "objective_final" << YAML::Value << yaml_number(s.objective_final);
  e << YAML::Key << "objective_closed_form" << YAML::Value << yaml_number(s.objective_closed_form);
  e << YAML::Key << "closed_form_degree" << YAML::Value << s.closed_form_degree;
  e << YAML::Key << "grid_torque_limit" << YAML::Value << yaml_number(s.grid_torque_limit);
  e << YAML::Key << "peak_tau" << YAML::Value << yaml_number(s.peak_tau);
  e << YAML::Key << "torque_violation" << YAML::Value << yaml_number(s.torque_violation);
  e << YAML::Key << "max_cond_b" << YAML::Value << yaml_number(s.max_cond_b);
  e << YAML::Key << "crossings" << YAML::Value << s.crossings;
  e << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return e.c_str();
}

}  // namespace fivebar::io
