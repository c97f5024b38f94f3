#include <fivebar/pipeline/pipeline.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/sha256.hpp>
#include <filesystem>

#include <cstdio>
#include <sstream>

#include <fivebar/io/atomic_file.hpp>
#include <fivebar/planner/format.hpp>
#include <fivebar/report/plan_file.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar::pipeline {

const char* to_string(Failure f) {
  switch (f) {
    case Failure::ok: return "ok";
    case Failure::bad_input: return "bad_input";
    case Failure::unreachable: return "unreachable";
    case Failure::off_locus: return "off_locus";
    case Failure::same_assembly_mode: return "same_assembly_mode";
    case Failure::ill_posed: return "ill_posed";
    case Failure::validation_failed: return "validation_failed";
    case Failure::solver_failed: return "solver_failed";
    case Failure::write_failed: return "write_failed";
    case Failure::internal_error: return "internal_error";
  }
  return "?";
}

std::optional<Failure> parse_failure(std::string_view s) {
  for (int f = 0; f <= static_cast<int>(Failure::internal_error); ++f)
    if (s == to_string(static_cast<Failure>(f))) return static_cast<Failure>(f);
  return std::nullopt;
}

namespace {

using R = Result<Outcome, Failure>;

Failure failure_of(PlanFailure f) {
  switch (f) {
    case PlanFailure::ok: return Failure::ok;
    case PlanFailure::bad_input: return Failure::bad_input;
    case PlanFailure::unreachable: return Failure::unreachable;
    case PlanFailure::off_locus: return Failure::off_locus;
    case PlanFailure::same_assembly_mode: return Failure::same_assembly_mode;
    case PlanFailure::ill_posed: return Failure::ill_posed;
    case PlanFailure::validation_failed: return Failure::validation_failed;
  }
  return Failure::internal_error;
}

R failed(Outcome out, Error<Failure> e) {
  R r = R::failure(std::move(e));
  r.value = std::move(out);
  return r;
}

}  // namespace

// At most kMaxSamples samples (a 3600 s trajectory at 1 MHz would be 3.6e9 rows).
static Result<void, Failure> sample_count_fits(double rate, double duration, bool robot_rate = false) {
  if (rate * duration + 1 <= kMaxSamples) return Result<void, Failure>::success();
  char buf[200];
  std::snprintf(buf, sizeof buf, "%g Hz%s over %g s is %.3g samples, more than %g (lower the rate)", rate,
                robot_rate ? " (the robot's control_rate)" : "", duration, rate * duration + 1, kMaxSamples);
  return Result<void, Failure>::failure(Failure::bad_input, "Job::rate", buf);
}

Result<void, Failure> validate(const Job& job) {
  using V = Result<void, Failure>;
  if (!(job.rate == 0.0) && !(job.rate > 0 && job.rate <= kMaxRate)) {
    return V::failure(Failure::bad_input, "Job::rate", shortest(job.rate) + " Hz must be in (0, 1 MHz]");
  }
  if (job.rate > 0 && std::isfinite(job.request.duration))
    if (Result<void, Failure> n = sample_count_fits(job.rate, job.request.duration); !n.ok()) return n;
  if (job.simulate)
    if (Result<void, SimError> t = validate_trials(job.trials, job.sim_jobs); !t.ok())
      return V::failure(rekind(t.error, Failure::bad_input));
  if (job.sim_jobs < 1) return V::failure(Failure::bad_input, "Job::sim_jobs", std::to_string(job.sim_jobs) + " must be >= 1");
  if (job.optimize && job.robust)
    return V::failure(Failure::bad_input, "Job::robust", "a robust design is its own optimisation: not with Job::optimize");
  if (job.robust)
    if (Result<void, Failure> v = validate(*job.robust); !v.ok()) return v;
  if (job.output == "-" && !job.stream) return V::failure(Failure::bad_input, "Job::stream", "output '-' needs a stream");
  return V::success();
}

Result<Outcome, Failure> run(const Robot& robot, const Job& job) {
  Outcome out;
  if (Result<void, Failure> v = validate(job); !v.ok()) return R::failure(v.error);
  // Plan, or optimise from the planner's closed form.
  if (job.optimize) {
    Result<problems::Optimized, problems::OptimizeFailure> opt =
        problems::optimize(robot, job.request, *job.optimize, job.plan_options);
    out.optimization = opt.value.summary;
    if (!opt.ok())
      return failed(std::move(out), rekind(opt.error, opt.error.kind == problems::OptimizeFailure::bad_input
                                                          ? Failure::bad_input
                                                          : Failure::solver_failed));
    out.plan = std::move(opt.value.plan);
  } else if (job.robust) {
    if (job.robust->duration_max > 0)  // the longest t_f searched must fit the output, before the search
      if (Result<void, Failure> n = sample_count_fits(job.rate > 0 ? job.rate : robot.control.control_rate,
                                                      job.robust->duration_max, job.rate == 0);
          !n.ok())
        return failed(std::move(out), std::move(n.error));
    Result<RobustResult, Failure> rr = design_robust(robot, job.request, job.plan_options, *job.robust);
    if (!rr.ok()) return failed(std::move(out), std::move(rr.error));
    out.plan = std::move(rr.value.plan);
    out.robustness = std::move(rr.value.summary);
    out.cond_threshold = rr.value.cond_threshold;
  } else {
    Result<Plan, PlanFailure> p = plan(robot, job.request, job.plan_options);
    if (!p.ok()) return failed(std::move(out), rekind(p.error, failure_of(p.error.kind)));
    out.plan = std::move(p.value);
  }
  // The robot as the plan is to be replayed: a robust design's threshold (README "Robust crossings").
  if (!job.robust) out.cond_threshold = robot.control.cond_threshold;
  Robot law_robot = robot;
  law_robot.control.cond_threshold = out.cond_threshold;
  const std::optional<double> recorded_threshold =
      out.robustness && out.robustness->improved ? std::optional<double>(out.cond_threshold) : std::nullopt;
  // Sample.
  out.rate = job.rate > 0 ? job.rate : robot.control.control_rate;  // the robot's rate, or the duration --optimize time chose, may give many
  if (Result<void, Failure> n = sample_count_fits(out.rate, out.plan.trajectory.duration(), job.rate == 0); !n.ok())
    return failed(std::move(out), std::move(n.error));
  if (!sample(law_robot, out.plan.trajectory, out.rate, out.samples))
    return failed(std::move(out), Error<Failure>{Failure::internal_error, "", "sampling failed"});
  // The peaks are the checker's, over its grid (at least 10 kHz and 1000 intervals): output rows
  // at the control rate may miss them, or hold only the ends of a short plan (issue 33).
  out.peak_tau = out.plan.check.peak_tau, out.peak_qd = out.plan.check.peak_qd;
  for (const Sample& s : out.samples) {
    out.peak_tau = out.peak_tau.cwiseMax(s.tau.cwiseAbs());
    out.peak_qd = out.peak_qd.cwiseMax(s.qd.cwiseAbs());
  }
  // Write.
  if (!job.output.empty()) {
    std::ostringstream text;
    // The robot file as the output records it: relative to the output, with its hash.
    const Result<std::string, io::IoFailure> sha = !job.robot_sha256.empty() || job.robot_file.empty()
                                                       ? Result<std::string, io::IoFailure>::success(job.robot_sha256)
                                                       : io::file_sha256(job.robot_file);
    if (!sha.ok())  // a record without the hash would replay on another robot without a word
      return failed(std::move(out), Error<Failure>{Failure::bad_input, "Job::robot_file", sha.error.message});
    const io::TrajectoryYamlMeta meta{io::recorded_path(job.robot_file, job.output), robot, job.version, sha.value, out.rate,
                                      recorded_threshold};
    if (job.format == io::TrajectoryFormat::yaml)
      report::write_plan_yaml(text, meta, out.plan, out.samples, out.optimization ? &*out.optimization : nullptr,
                              job.optimizer_timing, [&](io::YamlOut& y, io::YamlSlot slot) {
                                if (slot == io::YamlSlot::after_crossing && out.robustness) emit_robustness(y, *out.robustness);
                              });
    else
      io::write_csv(text, out.samples, job.columns);
    if (!text) return failed(std::move(out), Error<Failure>{Failure::internal_error, "", "rendering the output failed"});
    out.text = text.str();
    if (job.output == "-") {
      const Result<void, io::WriteFailure> w = io::write_stream(
          *job.stream, [&](std::ostream& os) { os.write(out.text.data(), static_cast<std::streamsize>(out.text.size())); });
      if (!w.ok())
        return failed(std::move(out), Error<Failure>{Failure::write_failed,
                                                     w.error.kind == io::WriteFailure::closed_pipe ? kClosedPipeField : "Job::output",
                                                     w.error.message});
    } else {
      // Both files are staged, then committed, the sidecar right after the CSV: a failure while
      // staging leaves neither.
      Result<io::StagedFile, io::WriteFailure> w = io::stage_file(
          job.output, [&](std::ostream& os) { os.write(out.text.data(), static_cast<std::streamsize>(out.text.size())); },
          job.durable);
      if (!w.ok())
        return failed(std::move(out), Error<Failure>{Failure::write_failed,
                                                     w.error.kind == io::WriteFailure::closed_pipe ? kClosedPipeField : "Job::output",
                                                     w.error.message});
      std::optional<io::StagedFile> side;
      if (!job.sidecar.empty()) {
        io::CsvSidecar sc{meta, std::filesystem::path(job.output).filename().string(), job.columns,
                          static_cast<long>(out.samples.size()), out.plan.request.rest_acceleration};
        sc.meta.robot_file = io::recorded_path(job.robot_file, job.sidecar);
        Result<io::StagedFile, io::WriteFailure> s = io::stage_file(
            job.sidecar, [&](std::ostream& os) { io::write_csv_sidecar(os, sc, out.plan.trajectory); }, job.durable);
        if (!s.ok()) return failed(std::move(out), Error<Failure>{Failure::write_failed, "Job::sidecar", s.error.message});
        side = std::move(s.value);
      }
      if (const Result<void, io::WriteFailure> c = w.value.commit(); !c.ok())
        return failed(std::move(out), Error<Failure>{Failure::write_failed, "Job::output", c.error.message});
      if (side)
        if (const Result<void, io::WriteFailure> c = side->commit(); !c.ok())
          return failed(std::move(out), Error<Failure>{Failure::write_failed, "Job::sidecar", c.error.message});
    }
  }
  // Simulate.
  if (job.simulate) {
    const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(out.plan.trajectory);
    const SimOptions so = sim_options(law_robot);
    if (job.trials <= 1) {
      Result<SimReport, SimError> rep = simulate(law_robot, law_robot, ref, so);
      if (!rep.ok()) return failed(std::move(out), rekind(rep.error, Failure::bad_input));
      out.replay = rep.value;
      out.validated = out.replay->validated;
    } else {
      Result<TrialsSummary, SimError> t =
          run_trials(law_robot, parse_plant_spec("sampled").value, ref, so, job.trials, job.seed, job.sim_jobs);
      if (!t.ok()) return failed(std::move(out), rekind(t.error, Failure::bad_input));
      out.trials = std::move(t.value);
      out.validated = out.trials->successes == out.trials->trials;
    }
  }
  return R::success(std::move(out));
}

Result<void, Failure> validate(const ChainJob& job) {
  using V = Result<void, Failure>;
  if (Result<void, PlanFailure> v = validate(job.request); !v.ok()) return V::failure(rekind(v.error, Failure::bad_input));
  if (!(job.rate == 0.0) && !(job.rate > 0 && job.rate <= kMaxRate))
    return V::failure(Failure::bad_input, "Job::rate", shortest(job.rate) + " Hz must be in (0, 1 MHz]");
  if (job.rate > 0)
    if (Result<void, Failure> n = sample_count_fits(job.rate, job.request.duration); !n.ok()) return n;
  if (job.simulate)
    if (Result<void, SimError> t = validate_trials(job.trials, job.sim_jobs); !t.ok())
      return V::failure(rekind(t.error, Failure::bad_input));
  if (job.output == "-" && !job.stream) return V::failure(Failure::bad_input, "Job::stream", "output '-' needs a stream");
  return V::success();
}

Result<ChainOutcome, Failure> run_chain(const Robot& robot, const ChainJob& job) {
  using CR = Result<ChainOutcome, Failure>;
  ChainOutcome out;
  auto fail = [&](Error<Failure> e) {
    CR r = CR::failure(std::move(e));
    r.value = std::move(out);
    return r;
  };
  if (Result<void, Failure> v = validate(job); !v.ok()) return CR::failure(v.error);
  // Plan (docs/chains.md "Checks"), then sample over the whole chain.
  Result<ChainPlan, PlanFailure> p = plan_chain(robot, job.request, job.plan_options);
  if (!p.ok()) return fail(rekind(p.error, failure_of(p.error.kind)));
  out.chain = std::move(p.value);
  const ChainPlan& ch = out.chain;
  out.rate = job.rate > 0 ? job.rate : robot.control.control_rate;
  if (Result<void, Failure> n = sample_count_fits(out.rate, ch.duration(), job.rate == 0); !n.ok()) return fail(std::move(n.error));
  if (!sample_chain(robot, ch, out.rate, out.samples))
    return fail(Error<Failure>{Failure::internal_error, "", "sampling failed"});
  for (size_t k = 0; k < ch.segments.size(); ++k) {
    SegmentFigures f;
    f.t0 = ch.t0[k];
    f.t1 = f.t0 + ch.segments[k].trajectory.duration();
    f.peak_tau = ch.segments[k].check.peak_tau, f.peak_qd = ch.segments[k].check.peak_qd;  // the checker's grid (issue 33)
    for (const Sample& s : out.samples)
      if (s.t >= f.t0 && s.t <= f.t1) f.peak_tau = f.peak_tau.cwiseMax(s.tau.cwiseAbs()), f.peak_qd = f.peak_qd.cwiseMax(s.qd.cwiseAbs());
    out.peak_tau = out.peak_tau.cwiseMax(f.peak_tau);
    out.peak_qd = out.peak_qd.cwiseMax(f.peak_qd);
    out.segments.push_back(f);
  }
  // Write: the CSV, and its sidecar with the crossings and vias (docs/chains.md "Output").
  if (!job.output.empty()) {
    std::ostringstream text;
    io::write_csv(text, out.samples, job.columns);
    if (!text) return fail(Error<Failure>{Failure::internal_error, "", "rendering the output failed"});
    out.text = text.str();
    auto put = [&](std::ostream& os) { os.write(out.text.data(), static_cast<std::streamsize>(out.text.size())); };
    if (job.output == "-") {
      if (const Result<void, io::WriteFailure> w = io::write_stream(*job.stream, put); !w.ok())
        return fail(Error<Failure>{Failure::write_failed,
                                   w.error.kind == io::WriteFailure::closed_pipe ? kClosedPipeField : "ChainJob::output",
                                   w.error.message});
    } else {
      Result<io::StagedFile, io::WriteFailure> w = io::stage_file(job.output, put, job.durable);
      if (!w.ok()) return fail(Error<Failure>{Failure::write_failed, "ChainJob::output", w.error.message});
      std::optional<io::StagedFile> side;
      if (!job.sidecar.empty()) {
        const Result<std::string, io::IoFailure> sha = !job.robot_sha256.empty() || job.robot_file.empty()
                                                           ? Result<std::string, io::IoFailure>::success(job.robot_sha256)
                                                           : io::file_sha256(job.robot_file);
        if (!sha.ok()) return fail(Error<Failure>{Failure::bad_input, "Job::robot_file", sha.error.message});
        io::CsvSidecar sc{io::TrajectoryYamlMeta{io::recorded_path(job.robot_file, job.sidecar), robot, job.version, sha.value, out.rate, {}},
                          std::filesystem::path(job.output).filename().string(), job.columns,
                          static_cast<long>(out.samples.size()), job.request.rest_acceleration};
        io::CsvChainRecord rec;
        for (size_t k = 0; k < ch.segments.size(); ++k) {
          Crossing c = ch.segments[k].trajectory.crossing;
          c.time += ch.t0[k];
          rec.crossings.push_back(c);
          rec.points.push_back(ch.segments[k].request.singular);
          if (k > 0) rec.via_times.push_back(ch.t0[k]), rec.vias.push_back(ch.segments[k].request.start);
        }
        Result<io::StagedFile, io::WriteFailure> s = io::stage_file(
            job.sidecar, [&](std::ostream& os) { io::write_csv_sidecar(os, sc, robot.working_mode, ch.duration(), rec); },
            job.durable);
        if (!s.ok()) return fail(Error<Failure>{Failure::write_failed, "ChainJob::sidecar", s.error.message});
        side = std::move(s.value);
      }
      if (const Result<void, io::WriteFailure> c = w.value.commit(); !c.ok())
        return fail(Error<Failure>{Failure::write_failed, "ChainJob::output", c.error.message});
      if (side)
        if (const Result<void, io::WriteFailure> c = side->commit(); !c.ok())
          return fail(Error<Failure>{Failure::write_failed, "ChainJob::sidecar", c.error.message});
    }
  }
  // Replay: the samples as fivebar-sim replays the CSV; its monitor counts the crossings.
  if (job.simulate) {
    RecordedTrajectory rec;
    rec.samples = out.samples;
    rec.has_joint_columns = rec.has_torque_columns = rec.has_friction_columns = true;
    rec.working_mode = robot.working_mode;
    const SimOptions so = sim_options(robot);
    const Result<ReferenceTrajectory, SimError> ref = make_reference(robot, rec, so.sensing_rate);
    if (!ref.ok()) return fail(Error<Failure>{Failure::internal_error, "", ref.error.message});
    if (job.trials <= 1) {
      Result<SimReport, SimError> rep = simulate(robot, robot, ref.value, so);
      if (!rep.ok()) return fail(Error<Failure>{Failure::bad_input, "ChainJob::simulate", rep.error.message});
      out.replay = rep.value;
      out.validated = out.replay->validated;
    } else {
      Result<TrialsSummary, SimError> t =
          run_trials(robot, parse_plant_spec("sampled").value, ref.value, so, job.trials, job.seed, job.sim_jobs);
      if (!t.ok()) return fail(Error<Failure>{Failure::bad_input, "ChainJob::simulate", t.error.message});
      out.trials = std::move(t.value);
      out.validated = out.trials->successes == out.trials->trials;
    }
  }
  return CR::success(std::move(out));
}

}  // namespace fivebar::pipeline
