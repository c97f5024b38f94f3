#include <fivebar/pipeline/problems.hpp>
#include <fivebar/planner/segment.hpp>

#include <cstdio>
#include <cstring>
#include <utility>

namespace fivebar::pipeline {
namespace {

// Library field -> problem-file key. Fields with no key of their own keep their library name.
constexpr std::pair<const char*, const char*> kKeys[] = {
    {"PlanRequest::start", "start"},
    {"PlanRequest::singular", "singular"},
    {"PlanRequest::end", "end"},
    {"PlanRequest::t_cross", "t_cross"},
    {"PlanRequest::duration", "duration"},
    {"PlanRequest::criterion", "criterion"},
    {"PlanRequest::vanish", "vanish"},
    {"PlanRequest::degree", "degree"},
    {"PlanRequest::rest_acceleration", "rest_acceleration"},
    {"PlanOptions::snap", "snap"},
    {"PlanOptions::locus_tolerance", "locus_tolerance"},
    {"OptimizeOptions::objective", "optimize"},
    {"OptimizeOptions::solver", "solver"},
    {"OptimizeOptions::torque_limit", "torque_limit"},
    {"OptimizeOptions::free_ts", "free_ts"},
    {"OptimizeOptions::max_iter", "max_iter"},
    {"OptimizeOptions::degree", "degree"},
    {"OptimizeOptions::singular_auto", "singular"},
    {"Job::rate", "rate"},
};

using Loaded = Result<std::vector<BatchProblem>, io::IoFailure>;

}  // namespace

std::string problem_key_of(const std::string& field) {
  for (const auto& [f, k] : kKeys)
    if (field == f) return k;
  return field;
}

std::string with_problem_keys(std::string m) {
  for (const auto& [f, k] : kKeys)
    for (size_t pos; (pos = m.find(f)) != std::string::npos;) m.replace(pos, std::strlen(f), k);
  return m;
}

Robot BatchProblem::robot_for(const Robot& robot) const {
  Robot r = robot;
  if (!std::isnan(joint_velocity_limit)) r.limits.joint_velocity = {joint_velocity_limit, joint_velocity_limit};
  if (!std::isnan(joint_acceleration_limit)) r.limits.joint_acceleration = {joint_acceleration_limit, joint_acceleration_limit};
  if (!std::isnan(task_speed_limit)) r.limits.task_speed = task_speed_limit;
  return r;
}

namespace {

// The problem's values, each checked by the layer that owns its rule; the first refusal, or none.
Error<Failure> convert(const io::ProblemRecord& rec, BatchProblem& p) {
  auto refuse = [&](const std::string& key, const std::string& reason) {
    const io::ProblemValue* v = rec.option(key);
    return Error<Failure>{Failure::bad_input, key,
                          (v && v->from_defaults ? "defaults." : "") + key + ": " + with_problem_keys(reason)};
  };
  problems::OptimizeOptions& oo = p.optimize_options;
  for (const auto& [key, v] : rec.options) {
    const double x = v.number;
    if (key == "t_cross") p.request.t_cross = x;
    else if (key == "duration") p.request.duration = x;
    else if (key == "vanish") p.request.vanish = static_cast<int>(x);
    else if (key == "degree") p.request.degree = static_cast<int>(x);
    else if (key == "rest_acceleration") p.request.rest_acceleration = x != 0;
    else if (key == "snap") p.plan_options.snap = x != 0;
    else if (key == "locus_tolerance") p.plan_options.locus_tolerance = x;
    else if (key == "rate") p.rate = x;
    else if (key == "torque_limit") oo.torque_limit = x;
    else if (key == "free_ts") oo.free_ts = x != 0;
    else if (key == "max_iter") oo.max_iter = static_cast<int>(x);
    else if (key == "joint_velocity_limit" || key == "joint_acceleration_limit" || key == "task_speed_limit") {
      const Range& r = key == "task_speed_limit" ? ranges::task_speed
                       : key == "joint_velocity_limit" ? ranges::joint_velocity : ranges::joint_acceleration;
      if (const std::string why = outside(r, x); !why.empty()) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%g ", x);
        return refuse(key, buf + why + " (a limit is a positive finite number)");
      }
      (key == "task_speed_limit" ? p.task_speed_limit : key == "joint_velocity_limit" ? p.joint_velocity_limit : p.joint_acceleration_limit) = x;
    }
    else if (key == "criterion") {
      const std::optional<Criterion> c = parse_criterion(v.text);
      if (!c) return refuse(key, "expected wp-zero or reciprocal, got '" + v.text + "'");
      p.request.criterion = *c;
    } else if (key == "optimize") {
      const std::optional<problems::Objective> o = problems::parse_objective(v.text);
      if (!o) return refuse(key, "expected torque, peak or time, got '" + v.text + "'");
      oo.objective = *o;
      p.optimize = true;
    } else if (key == "solver") {
      const std::optional<problems::Solver> s = problems::parse_solver(v.text);
      if (!s) return refuse(key, "expected ipopt or nlopt, got '" + v.text + "'");
      oo.solver = *s;
    }
  }
  // A problem's own options that do not apply are refused, as on the command line (README "Bad
  // input"); `defaults` may hold options for some of the problems only.
  auto own = [&](const char* key) {
    const io::ProblemValue* v = rec.option(key);
    return v != nullptr && !v->from_defaults;
  };
  if (!p.optimize)
    for (const char* key : {"solver", "torque_limit", "max_iter", "free_ts"})
      if (own(key)) return refuse(key, "does not apply without optimize");
  if (p.singular_auto)
    for (const char* key : {"snap", "locus_tolerance"})
      if (own(key)) return refuse(key, "does not apply to singular: auto (the point stays on the locus)");
  if (rec.option("degree") && p.request.degree == 0) return refuse("degree", "0 is not a degree; leave degree out for the default");
  oo.degree = p.request.degree;
  oo.singular_auto = p.singular_auto;
  if (rec.option("rate") && !(p.rate > 0)) {  // 0 would mean "the robot's rate" to the job
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g Hz must be in (0, 1 MHz]", p.rate);
    return refuse("rate", buf);
  }
  Job job;
  job.rate = p.rate;
  if (Result<void, Failure> e = validate(job); !e.ok()) return refuse(problem_key_of(e.error.field), e.error.message);
  if (Result<void, PlanFailure> e = validate(p.request, p.plan_options); !e.ok())
    return refuse(problem_key_of(e.error.field), e.error.message);
  if (Result<void, problems::OptimizeFailure> e = validate(oo); !e.ok())
    return refuse(problem_key_of(e.error.field), e.error.message);
  return {};
}

}  // namespace

namespace {
Result<std::vector<BatchProblem>, io::IoFailure> problems_of(const Result<std::vector<io::ProblemRecord>, io::IoFailure>& recs);
}  // namespace

Result<std::vector<BatchProblem>, io::IoFailure> load_problems(const std::string& path) {
  return problems_of(io::read_problem_file(path));
}

Result<std::vector<BatchProblem>, io::IoFailure> parse_problems(const std::string& text, const std::string& name) {
  const size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  return problems_of(io::parse_problem_file(text, text.compare(start, 3, "id,") == 0, name));
}

namespace {
Result<std::vector<BatchProblem>, io::IoFailure> problems_of(const Result<std::vector<io::ProblemRecord>, io::IoFailure>& recs) {
  if (!recs.ok()) return Loaded::failure(recs.error);
  std::vector<BatchProblem> out;
  out.reserve(recs.value.size());
  for (const io::ProblemRecord& rec : recs.value) {
    BatchProblem p;
    p.id = rec.id;
    p.line = rec.line;
    p.request.start = rec.start;
    p.request.end = rec.end;
    p.singular_auto = rec.singular_auto;
    p.singular_segment = rec.singular_segment;
    if (!rec.singular_auto) p.request.singular = rec.singular;
    p.refusal = convert(rec, p);
    out.push_back(std::move(p));
  }
  return Loaded::success(std::move(out));
}
}  // namespace

void resolve_segment_points(const Robot& robot, std::vector<BatchProblem>& problems) {
  for (BatchProblem& p : problems) {
    if (!p.singular_segment || !p.refusal.ok()) continue;
    const Result<Vec2, PlanFailure> s = segment_crossing_point(robot, p.request.start, p.request.end);
    if (s.ok()) p.request.singular = s.value;
    else p.refusal = Error<Failure>{Failure::bad_input, "singular", "singular: " + s.error.message};
  }
}

std::vector<io::ProblemRecord> records_of(const std::vector<BatchProblem>& problems) {
  std::vector<io::ProblemRecord> out;
  out.reserve(problems.size());
  for (const BatchProblem& p : problems) {
    io::ProblemRecord r;
    r.id = p.id;
    r.start = p.request.start;
    r.end = p.request.end;
    r.singular_auto = p.singular_auto;
    r.singular = p.request.singular;
    io::ProblemValue v;
    v.type = io::ProblemValueType::number;
    v.number = p.request.t_cross;
    r.options.emplace_back("t_cross", v);
    v.number = p.request.duration;
    r.options.emplace_back("duration", v);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace fivebar::pipeline
