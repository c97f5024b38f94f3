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
    {"ChainRequest::start", "start"},
    {"ChainRequest::end", "end"},
    {"ChainRequest::singular", "singular"},
    {"ChainRequest::via_time", "via_time"},
    {"ChainRequest::via", "via"},
    {"ChainRequest::t_cross", "t_cross"},
    {"ChainRequest::duration", "duration"},
    {"ChainRequest::criterion", "criterion"},
    {"ChainRequest::vanish", "vanish"},
    {"ChainRequest::degree", "degree"},
    {"ChainRequest::rest_acceleration", "rest_acceleration"},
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

std::string chain_message(const Error<Failure>& e) {
  const std::string key = problem_key_of(e.field);
  const bool indexed = key == "singular" || key == "via" || key == "via_time" || key == "t_cross";
  return (key.empty() ? "" : key + (indexed && e.index >= 0 ? "[" + std::to_string(e.index) + "]" : "") + ": ") +
         with_problem_keys(e.message);
}

Robot BatchProblem::robot_for(const Robot& robot) const {
  Robot r = robot;
  if (!std::isnan(joint_velocity_limit)) r.limits.joint_velocity = {joint_velocity_limit, joint_velocity_limit};
  if (!std::isnan(joint_acceleration_limit)) r.limits.joint_acceleration = {joint_acceleration_limit, joint_acceleration_limit};
  if (!std::isnan(task_speed_limit)) r.limits.task_speed = task_speed_limit;
  return r;
}

namespace {

// A chain problem (README "Problem files"): the chain request from the record and the options
// converted into p.request, checked by validate(ChainRequest) and the first segment's request
// (criterion, vanish, degree and the plan options); the summary's fields in p.request.
template <class Refuse>
Error<Failure> convert_chain(const io::ProblemRecord& rec, BatchProblem& p, const Refuse& refuse) {
  ChainRequest& c = p.chain_request;
  c.start = rec.start;
  c.end = rec.end;
  c.singular = rec.chain_singular;
  c.via = rec.via;
  c.via_time = rec.via_time;
  c.t_cross = rec.chain_t_cross;
  const size_t n = c.singular.size();
  c.duration = rec.option("duration") ? p.request.duration : static_cast<double>(n);  // 1 s per crossing
  c.criterion = p.request.criterion;
  c.vanish = p.request.vanish;
  c.degree = p.request.degree;
  c.rest_acceleration = p.request.rest_acceleration;
  // The summary row's fields: the first crossing point and its time (planned: each segment's middle).
  p.request.duration = c.duration;
  const double end1 = n > 1 ? (c.via_time.empty() ? c.duration / static_cast<double>(n) : c.via_time[0]) : c.duration;
  p.request.t_cross = c.t_cross.empty() ? end1 / 2 : c.t_cross[0];
  if (p.optimize) return refuse("optimize", "does not apply to a chain of crossings: optimising a chain is not in scope (docs/chains.md)");
  ChainJob job;
  job.request = c;
  job.rate = p.rate;
  if (Result<void, Failure> e = validate(job); !e.ok()) {
    const std::string key = problem_key_of(e.error.field);
    if (rec.option(key)) return refuse(key, e.error.message);  // an option: "defaults.duration: ..."
    return Error<Failure>{Failure::bad_input, key, chain_message(e.error)};
  }
  PlanRequest first = segment_requests(c).front();  // the rules of every segment alike
  if (Result<void, PlanFailure> e = validate(first, p.plan_options); !e.ok())
    return refuse(problem_key_of(e.error.field), e.error.message);
  return {};
}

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
  if (p.chain) return convert_chain(rec, p, refuse);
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
    p.chain = rec.chain;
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
    if (p.chain) {  // the chain's lists (README "Problem files"); its times are lists, not t_cross
      r.chain = true;
      r.chain_singular = p.chain_request.singular;
      r.via = p.chain_request.via;
      r.via_time = p.chain_request.via_time;
      r.chain_t_cross = p.chain_request.t_cross;
    } else {
      v.number = p.request.t_cross;
      r.options.emplace_back("t_cross", v);
    }
    v.number = p.request.duration;
    r.options.emplace_back("duration", v);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace fivebar::pipeline
