#include <fivebar/report/plan_file.hpp>

namespace fivebar::report {

using io::YamlOut;

void emit_request(YamlOut& y, const Plan& p) {
  const PlanRequest& rq = p.request;
  y.key("request").begin_map();
  y.vec("start", rq.start).vec("singular", rq.singular).num("singular_snapped_by", p.snapped_by).vec("end", rq.end);
  y.num("t_cross", rq.t_cross).num("duration", rq.duration);
  y.key("criterion").value(to_string(rq.criterion));
  y.key("vanish").value(rq.vanish);
  y.key("degree").value(rq.degree);
  y.key("rest_acceleration").value(rq.rest_acceleration);
  y.end_map();
}

void emit_check(YamlOut& y, const PathCheck& c) {
  y.key("check").begin_map();
  y.key("crossings").value(c.crossings);
  y.num("crossing_time", c.crossing_time).num("min_margin", c.min_margin).num("max_cond_b", c.max_cond_b);
  y.num("time_reduced", c.time_reduced);
  y.end_map();
}

void emit_optimization(YamlOut& y, const problems::OptimizeSummary& s, bool with_timing) {
  y.key("optimization").begin_map();
  y.key("problem").begin_map();
  y.key("objective").value(s.objective);
  y.key("objective_unit").value(s.objective_unit);
  y.key("degree").value(s.degree);
  y.key("free_coefficients").value(s.free_coefficients);
  y.key("variables").value(s.variables);
  y.key("constraints").value(s.constraints);
  y.key("grid_intervals").value(s.grid_intervals);
  y.num("torque_limit", s.torque_limit);
  y.end_map();
  y.key("solver").value(s.solver);
  y.key("options").begin_map();
  for (const auto& [k, v] : s.options) y.key(k).value(v);
  y.end_map();
  y.key("summary").begin_map();
  y.key("status").value(s.status);
  y.key("message").value(s.message);
  y.key("iterations").value(s.iterations);
  y.key("evaluations").value(s.evaluations);
  y.key("solves").value(s.solves);
  if (with_timing) y.num("time", s.time_s);
  y.num("objective_initial", s.objective_initial).num("objective_final", s.objective_final);
  y.num("objective_closed_form", s.objective_closed_form);
  y.key("closed_form_degree").value(s.closed_form_degree);
  y.num("grid_torque_limit", s.grid_torque_limit).num("peak_tau", s.peak_tau);
  y.num("torque_violation", s.torque_violation).num("max_cond_b", s.max_cond_b);
  y.key("crossings").value(s.crossings);
  y.end_map();
  y.end_map();
}

void write_plan_yaml(std::ostream& os, const io::TrajectoryYamlMeta& meta, const Plan& plan,
                     const std::vector<Sample>& samples, const problems::OptimizeSummary* optimization,
                     bool with_timing, const io::YamlBlocks& more) {
  io::write_yaml(os, meta, plan.trajectory, samples, [&](YamlOut& y, io::YamlSlot slot) {
    if (slot == io::YamlSlot::after_robot) {
      emit_request(y, plan);
    } else {
      emit_check(y, plan.check);
      if (optimization) emit_optimization(y, *optimization, with_timing);
    }
    if (more) more(y, slot);
  });
}

}  // namespace fivebar::report
