// fivebar-plan: Type 2 singularity-crossing trajectories for five-bar robots (README "Usage").
#include <CLI/CLI.hpp>
#include "fivebar_build_info.hpp"
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "apps/batch_cli.hpp"
#include "apps/cli_common.hpp"
#include "apps/optimize_cli.hpp"
#include "apps/sim_summary.hpp"
#include "apps/workspace_cli.hpp"
#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/numbers.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/sha256.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/pipeline/pipeline.hpp>
#include <fivebar/planner/chain.hpp>
#include <fivebar/planner/segment.hpp>
#include <fivebar/sim/reference.hpp>

using namespace fivebar;

namespace {

const char* kExample =
    "Example (the bundled crossing; the singular point is snapped onto the locus):\n"
    "  fivebar-plan --start 0.1,0.3 --singular 0.0553,0.2 --snap --end 0,0.1 -o traj.csv\n"
    "A chain: out of the large aspect, into the inner oval and back out (docs/chains.md):\n"
    "  fivebar-plan --start 0.1,0.3 --singular 0.0553109645,0.2 --via 0,0.1 --singular 0,-0.028738366462 --end 0,-0.1 -o cycle.csv\n"
    "Optimised (docs/optimisation.md):\n"
    "  fivebar-plan --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 --optimize torque\n"
    "Exit codes: 0 planned and validated, 1 --simulate did not validate it (the file is still\n"
    "written), 2 bad input or infeasible request (message names the input, its value and the\n"
    "reason), 3 optimiser failure or infeasible limits, 141 standard output closed by its reader\n"
    "(-o - | head: quietly, no temporary left). Columns and formats: docs/formats.md.\n";

// The planner's summary on stderr (README "Quick start").
void print_summary(const Robot& robot, const std::string& robot_path, const pipeline::Outcome& out,
                   const std::string& out_path, const char* format, const std::string& sidecar, const std::string& chosen) {
  const Plan& p = out.plan;
  const PlanRequest& r = p.request;
  const Crossing& c = p.trajectory.crossing;
  // The checker's grid: the rate, or finer for a plan shorter than kMinGridIntervals points of it.
  const double grid = std::max(p.options.grid_rate, kMinGridIntervals / p.trajectory.duration());
  std::fprintf(stderr, "fivebar-plan: crossing planned and validated on a %.0f kHz grid\n", grid / 1e3);
  std::fprintf(stderr, "  robot          %s (%s), working mode %s\n", robot.name.c_str(), robot_path.c_str(),
               to_string(p.trajectory.mode).c_str());
  std::fprintf(stderr, "  path           (%.6g, %.6g) -> (%.9g, %.9g) at t_s -> (%.6g, %.6g)\n", r.start.x(),
               r.start.y(), r.singular.x(), r.singular.y(), r.end.x(), r.end.y());
  if (!chosen.empty()) std::fprintf(stderr, "  crossing point %s\n", chosen.c_str());
  if (p.snapped_by > 0) std::fprintf(stderr, "  snapped        singular point moved %.4f mm onto the locus\n", p.snapped_by * 1e3);
  std::fprintf(stderr, "  polynomial     degree %d, %s, %d vanishing derivative(s)%s\n", r.degree,
               r.criterion == Criterion::wp_zero ? "w_p = 0 (eq. 14)" : "t_s.w_p = 0 (eq. 7-8)", r.vanish,
               r.rest_acceleration ? ", zero end accelerations" : "");
  std::fprintf(stderr, "  crossing       t = %.4f s (planned %.4f s), assembly mode %+d -> %+d\n", p.check.crossing_time,
               r.t_cross, c.start_assembly, c.end_assembly);
  std::fprintf(stderr, "  peak |tau|     %.3f N·m (joint 1), %.3f N·m (joint 2); limit %.3g N·m\n", out.peak_tau.x(),
               out.peak_tau.y(), robot.control.torque_limit);
  if (out.peak_tau.maxCoeff() > robot.control.torque_limit)
    std::fprintf(stderr, "  WARNING        the feedforward torque exceeds the robot's torque_limit %.3g N·m\n",
                 robot.control.torque_limit);
  std::fprintf(stderr, "  peak |qd|      %.3f rad/s (joint 1), %.3f rad/s (joint 2)\n", out.peak_qd.x(), out.peak_qd.y());
  if (p.check.limits_checked) {  // README "Limits": the grid's exact peaks against the robot's limits
    const Limits& lm = robot.limits;
    auto lim = [](double v) { return std::isfinite(v) ? fmt("%.4g", v) : std::string("none"); };
    std::fprintf(stderr, "  limits         |qd| %.4g, %.4g rad/s (limits %s, %s); |qdd| %.4g, %.4g rad/s² (limits %s, %s)\n",
                 p.check.peak_qd.x(), p.check.peak_qd.y(), lim(lm.joint_velocity[0]).c_str(),
                 lim(lm.joint_velocity[1]).c_str(), p.check.peak_qdd.x(), p.check.peak_qdd.y(),
                 lim(lm.joint_acceleration[0]).c_str(), lim(lm.joint_acceleration[1]).c_str());
    if (std::isfinite(lm.task_speed))
      std::fprintf(stderr, "                 |v| %.4g m/s (limit %g m/s)\n", p.check.peak_speed, lm.task_speed);
    for (int j = 0; j < 2; ++j)
      if (lm.has_range(j))
        std::fprintf(stderr, "                 q%d within [%g, %g] rad by %.4g rad\n", j + 1, lm.joint_min[j], lm.joint_max[j],
                     p.check.min_range_margin[j]);
  }
  std::fprintf(stderr, "  reduced model  %.4f s with cond(A) > %g\n", p.check.time_reduced, robot.control.cond_threshold);
  std::fprintf(stderr, "  clearance      max cond(B) %.3g (limit %g), workspace margin %.2f mm\n", p.check.max_cond_b,
               robot.control.max_cond_b, p.check.min_margin * 1e3);
  if (out_path.empty())
    std::fprintf(stderr, "  (no -o given: trajectory not written)\n");
  else if (out_path != "-")
    std::fprintf(stderr, "  wrote          %s (%zu samples at %g Hz, %s)\n", out_path.c_str(), out.samples.size(), out.rate,
                 format);
  if (!sidecar.empty()) std::fprintf(stderr, "  metadata       %s\n", sidecar.c_str());
}

// --no-sidecar over a CSV that had one: that sidecar described the CSV just replaced.
void remove_replaced_sidecar(const std::string& out_path, bool quiet) {
  const std::string old = io::sidecar_path(out_path);
  std::ifstream in(old);
  std::string first;
  if (in && std::getline(in, first) && first == "format: fivebar-trajectory-meta") {
    in.close();
    std::error_code ec;
    if (std::filesystem::remove(old, ec) && !quiet)
      std::fprintf(stderr, "fivebar-plan: removed %s, the sidecar of the CSV this run replaced\n", old.c_str());
  }
}

// A chain of crossings (docs/chains.md): what run() parsed beyond the request.
struct ChainArgs {
  const std::vector<std::string>& singular;
  const std::vector<std::string>& via;
  const std::vector<double>& t_cross;
  const std::string& out_path;
  io::CsvColumns columns;
  const std::string& sidecar;
  const std::string& robot_path;
  bool no_sidecar, csv_out;
  double rate;  // Hz, 0: the robot's control rate
  bool rate_given, quiet, simulate, duration_given;
};

// A plan_chain refusal as a flag: "--via #2", "--singular #1", "--t-cross #2", ...
cli::BadInput chain_bad_input(const Error<PlanFailure>& e) {
  const std::string f = e.field;
  std::string flag;
  bool indexed = false;
  if (f == "ChainRequest::start") flag = "--start";
  else if (f == "ChainRequest::end") flag = "--end";
  else if (f == "ChainRequest::singular") flag = "--singular", indexed = true;
  else if (f == "ChainRequest::via" || f == "ChainRequest::via_time") flag = "--via", indexed = true;
  else if (f == "ChainRequest::t_cross") flag = "--t-cross", indexed = true;
  else if (f == "ChainRequest::duration") flag = "--duration";
  else if (f.rfind("ChainRequest::", 0) == 0) flag = cli::flag_of("PlanRequest::" + f.substr(14));
  else flag = cli::flag_of(f);
  if (indexed && e.index >= 0) flag += " #" + std::to_string(e.index + 1);
  return cli::BadInput{flag, cli::with_flags(e.message)};
}

// The chain's summary on stderr: one line per segment (docs/chains.md).
void print_chain_summary(const Robot& robot, const std::string& robot_path, const ChainRequest& cr,
                         const pipeline::ChainOutcome& out, const ChainArgs& a) {
  const ChainPlan& ch = out.chain;
  const Plan& p0 = ch.segments.front();
  double grid = p0.options.grid_rate;  // the finest segment's (a short segment's is finer than the rate)
  for (const Plan& sp : ch.segments) grid = std::max(grid, kMinGridIntervals / sp.trajectory.duration());
  std::fprintf(stderr, "fivebar-plan: chain of %zu crossings planned and validated on a %.0f kHz grid%s\n", ch.segments.size(),
               grid / 1e3, grid > p0.options.grid_rate ? " (the shortest segment's)" : "");
  std::fprintf(stderr, "  robot          %s (%s), working mode %s\n", robot.name.c_str(), robot_path.c_str(),
               to_string(p0.trajectory.mode).c_str());
  std::string path = cli::pair_text(cr.start);
  for (size_t k = 0; k < ch.segments.size(); ++k) {
    const PlanRequest& r = ch.segments[k].request;
    path += " -> P" + std::to_string(k + 1) + " " + cli::pair_text(r.singular, 9) +
            (k + 1 < ch.segments.size() ? " -> via " + std::to_string(k + 1) + " " : std::string(" -> end ")) +
            cli::pair_text(r.end);
  }
  std::fprintf(stderr, "  path           %s\n", path.c_str());
  std::fprintf(stderr, "  polynomials    degree %d per segment, %s, %d vanishing derivative(s)%s; each via is a stop\n",
               p0.request.degree, cr.criterion == Criterion::wp_zero ? "w_p = 0 (eq. 14)" : "t_s.w_p = 0 (eq. 7-8)", cr.vanish,
               cr.rest_acceleration ? ", zero accelerations at every stop (C2 joins)" : ", paper ends (C1 joins)");
  std::string seq;
  for (int s : ch.assembly) seq += (seq.empty() ? "" : " -> ") + std::string(s > 0 ? "+1" : "-1");
  std::fprintf(stderr, "  assembly       %s\n", seq.c_str());
  Vec2 peak_qd = Vec2::Zero(), peak_qdd = Vec2::Zero();
  double reduced = 0, max_cb = 0, margin = std::numeric_limits<double>::infinity();
  bool limits = false;
  for (size_t k = 0; k < ch.segments.size(); ++k) {
    const Plan& p = ch.segments[k];
    const pipeline::SegmentFigures& f = out.segments[k];  // the samples of t0 <= t <= t1
    peak_qd = peak_qd.cwiseMax(f.peak_qd);
    std::fprintf(stderr, "  segment %zu      t = %.4g .. %.4g s: crossing at t = %.4f s (planned %.4f s), assembly %+d -> %+d, peak |tau| %.3f, %.3f N·m\n",
                 k + 1, f.t0, f.t1, f.t0 + p.check.crossing_time, f.t0 + p.request.t_cross, p.trajectory.crossing.start_assembly,
                 p.trajectory.crossing.end_assembly, f.peak_tau.x(), f.peak_tau.y());
    if (p.snapped_by > 0)
      std::fprintf(stderr, "                 crossing point %zu snapped %.4f mm onto the locus\n", k + 1, p.snapped_by * 1e3);
    reduced += p.check.time_reduced;
    max_cb = std::max(max_cb, p.check.max_cond_b);
    margin = std::min(margin, p.check.min_margin);
    limits |= p.check.limits_checked;
    peak_qdd = peak_qdd.cwiseMax(p.check.peak_qdd);
    if (p.check.limits_checked) peak_qd = peak_qd.cwiseMax(p.check.peak_qd);
  }
  const Vec2 peak_tau = out.peak_tau;
  std::fprintf(stderr, "  peak |tau|     %.3f N·m (joint 1), %.3f N·m (joint 2); limit %.3g N·m\n", peak_tau.x(), peak_tau.y(),
               robot.control.torque_limit);
  if (peak_tau.maxCoeff() > robot.control.torque_limit)
    std::fprintf(stderr, "  WARNING        the feedforward torque exceeds the robot's torque_limit %.3g N·m\n", robot.control.torque_limit);
  if (limits) {
    const Limits& lm = robot.limits;
    auto lim = [](double v) { return std::isfinite(v) ? fmt("%.4g", v) : std::string("none"); };
    std::fprintf(stderr, "  limits         |qd| %.4g, %.4g rad/s (limits %s, %s); |qdd| %.4g, %.4g rad/s² (limits %s, %s), on every segment's grid\n",
                 peak_qd.x(), peak_qd.y(), lim(lm.joint_velocity[0]).c_str(), lim(lm.joint_velocity[1]).c_str(), peak_qdd.x(),
                 peak_qdd.y(), lim(lm.joint_acceleration[0]).c_str(), lim(lm.joint_acceleration[1]).c_str());
  } else {
    std::fprintf(stderr, "  peak |qd|      %.3f rad/s (joint 1), %.3f rad/s (joint 2)\n", peak_qd.x(), peak_qd.y());
  }
  std::fprintf(stderr, "  reduced model  %.4f s with cond(A) > %g\n", reduced, robot.control.cond_threshold);
  std::fprintf(stderr, "  clearance      max cond(B) %.3g (limit %g), workspace margin %.2f mm\n", max_cb, robot.control.max_cond_b,
               margin * 1e3);
  if (a.out_path.empty())
    std::fprintf(stderr, "  (no -o given: trajectory not written)\n");
  else if (a.out_path != "-")
    std::fprintf(stderr, "  wrote          %s (%zu samples at %g Hz, csv)\n", a.out_path.c_str(), out.samples.size(), out.rate);
  if (!a.sidecar.empty()) std::fprintf(stderr, "  metadata       %s\n", a.sidecar.c_str());
}

// Parses the chain's flags and runs it through the pipeline's chain job (pipeline::run_chain: plan,
// sample, write CSV + sidecar staged and committed together, replay), as the batch does.
int run_chain(const Robot& robot, const PlanRequest& rq, const PlanOptions& po, const ChainArgs& a) {
  ChainRequest cr;
  cr.start = rq.start;
  cr.end = rq.end;
  for (const std::string& p : a.singular) cr.singular.push_back(cli::parse_pair("--singular", p));
  size_t timed = 0;
  for (const std::string& v : a.via) {  // X,Y[@T]
    const size_t at = v.find('@');
    cr.via.push_back(cli::parse_pair("--via", v.substr(0, at)));
    if (at == std::string::npos) continue;
    double t = 0;
    if (io::parse_number(v.substr(at + 1), t) != io::Parse::ok || !std::isfinite(t))
      throw cli::BadInput{"--via", "'" + v + "': '" + v.substr(at + 1) + "' after @ is not a time (s)"};
    cr.via_time.push_back(t);
    ++timed;
  }
  if (timed != 0 && timed != a.via.size())
    throw cli::BadInput{"--via", std::to_string(timed) + " of " + std::to_string(a.via.size()) +
                                     " --via give a time @T: give it on every --via or on none (equal segments)"};
  cr.t_cross = a.t_cross;
  // Without --duration, 1 s per crossing: each segment as long as the single crossing's default.
  cr.duration = a.duration_given ? rq.duration : static_cast<double>(cr.singular.size());
  cr.criterion = rq.criterion;
  cr.vanish = rq.vanish;
  cr.degree = rq.degree;
  cr.rest_acceleration = rq.rest_acceleration;
  const double rate = a.rate_given ? a.rate : robot.control.control_rate;
  if (a.rate_given && !(rate > 0 && rate <= pipeline::kMaxRate))
    throw cli::BadInput{"--rate", cli::number(rate) + " Hz must be in (0, 1 MHz]"};
  if (std::isfinite(cr.duration) && rate * cr.duration + 1 > pipeline::kMaxSamples)
    throw cli::BadInput{"--rate", fmt("%g Hz", rate) + fmt(" over %g s", cr.duration) + " is more samples than " +
                                      fmt("%g (lower the rate)", pipeline::kMaxSamples)};
  pipeline::ChainJob job;
  job.request = cr;
  job.plan_options = po;
  job.rate = a.rate_given ? a.rate : 0.0;
  job.output = a.out_path;
  job.stream = &std::cout;
  job.columns = a.columns;
  job.sidecar = a.sidecar;
  job.robot_file = a.robot_path;
  if (a.robot_path == "-") job.robot_sha256 = io::sha256_hex(cli::stdin_robot_text());
  job.version = FIVEBAR_VERSION;
  job.simulate = a.simulate;
  const Result<pipeline::ChainOutcome, pipeline::Failure> res = pipeline::run_chain(robot, job);
  using pipeline::Failure;
  const std::string& field = res.error.field;
  if (!res.ok() && field != "ChainJob::simulate") {
    if (res.error.kind == Failure::write_failed && field == pipeline::kClosedPipeField) throw cli::ClosedPipe{};
    if (res.error.kind == Failure::write_failed)
      return cli::report("fivebar-plan", field == "ChainJob::sidecar" ? "--sidecar" : "-o", res.error.message, cli::kBadInput);
    if (res.error.kind == Failure::internal_error)
      return cli::report("fivebar-plan", "", "internal error: " + res.error.message, cli::kInternal);
    if (field == "Job::robot_file") return cli::report("fivebar-plan", "--robot", res.error.message, cli::kBadInput);
    throw chain_bad_input(rekind(res.error, PlanFailure::bad_input));
  }
  if (a.no_sidecar && a.csv_out && a.out_path != "-") remove_replaced_sidecar(a.out_path, a.quiet);
  if (!a.quiet) print_chain_summary(robot, a.robot_path, cr, res.value, a);
  if (a.simulate) {  // replayed from the samples as fivebar-sim replays the CSV
    if (!res.ok()) return cli::report("fivebar-plan", "--simulate", res.error.message, cli::kBadInput);
    if (!a.quiet) std::fprintf(stderr, "fivebar-sim: %s\n", cli::verdict_line(*res.value.replay, sim_options(robot)).c_str());
    if (!res.value.validated) return cli::kNotValidated;
  }
  return cli::kOk;
}

int run(int argc, char** argv) {
  CLI::App app{"Plan a five-bar trajectory that crosses a Type 2 (parallel) singularity.\n"
               "Polynomials of paper eq. 25 with w_p = 0 and its derivatives at the crossing (eq. 14)."};
  app.set_version_flag("--version", FIVEBAR_VERSION_TEXT("fivebar-plan"));
  app.footer(kExample);
  std::string start_s, singular_s, end_s, robot_path, mode_s, criterion_s = "wp-zero", out_path, format;
  std::vector<std::string> singular_v, via_v;  // --singular and --via repeated: a chain (docs/chains.md)
  std::vector<double> t_cross_v;
  PlanRequest rq;
  PlanOptions po;
  double rate = 0;  // when --rate is given
  bool quiet = false, simulate_flag = false;
  // Required unless --workspace, --batch, --generate or --merge (checked after parsing).
  app.add_option("--start", start_s, "start pose X,Y (m), at rest");
  app.add_option("--singular", singular_v, "crossing point X,Y (m) on the Type 2 locus, or auto with --optimize (default: where the straight segment start -> end meets the locus); repeated, in path order, with --via between: a chain of crossings")
      ->allow_extra_args(false);
  app.add_option("--end", end_s, "end pose X,Y (m), at rest");
  app.add_option("--t-cross", t_cross_v, "crossing time t_s (s); for a chain one per --singular, from the start (default: each segment's middle)")
      ->allow_extra_args(false)
      ->default_str("0.5");
  app.add_option("--via", via_v, "a chain's stop X,Y[@T] between two --singular (m; T: s from the start, default: equal segments); repeated")
      ->allow_extra_args(false);
  app.add_option("--duration", rq.duration, "duration t_f (s); a chain: the whole chain (default 1 s per crossing)")->capture_default_str();
  app.add_option("--robot", robot_path, "robot file (default: the bundled IFMA five-bar)");
  app.add_option("--working-mode", mode_s, "override the robot's working mode: elbows-out (+-), elbows-in (-+), ++, --");
  app.add_option("--criterion", criterion_s, "wp-zero (eq. 14) or reciprocal (eq. 7-8)")->capture_default_str();
  app.add_option("--vanish", rq.vanish, "derivatives of w_p that vanish at t_s beyond w_p itself")->capture_default_str();
  app.add_option("--degree", rq.degree, "polynomial degree (default: one free coefficient per axis)");
  app.add_flag("--rest-acceleration,!--paper-ends", rq.rest_acceleration,
               "ends at rest with zero acceleration (the default, degree 10); --paper-ends: the paper's eq. 25 ends, "
               "rest in position and velocity only (degree 8; an acceleration and torque step at t = 0 and t_f)");
  app.add_option("--rate", rate, "output sample rate (Hz; default: the robot's control rate)");
  app.add_flag("--snap", po.snap, "move an off-locus singular point to the nearest locus point");
  app.add_option("--locus-tolerance", po.locus_tolerance, "largest accepted distance to the locus (m)")->capture_default_str();
  app.add_option("-o,--output", out_path, "output file (.csv or .yaml); '-' writes to stdout (CSV unless --format yaml)");
  app.add_option("--format", format, "csv or yaml (default: from the extension)");
  std::string columns_s, sidecar_path;
  bool no_sidecar = false;
  app.add_option("--columns", columns_s, "CSV columns: all (default), joints, task, or a list such as k,t,q1,q2,tau1,tau2");
  app.add_option("--sidecar", sidecar_path, "the CSV's metadata file (default: NAME.meta.yaml beside NAME.csv; none for -o -)");
  app.add_flag("--no-sidecar", no_sidecar, "write the CSV without its .meta.yaml");
  app.add_flag("--simulate", simulate_flag,
               "replay the plan in closed loop (multi-model CTC, nominal plant; fivebar-sim has the options) and "
               "exit 1 if it is not validated");
  app.add_flag("-q,--quiet", quiet, "no summary and no progress on stderr");
  cli::LimitArgs limit_args;
  cli::add_limit_options(app, limit_args);
  cli::WorkspaceArgs workspace;
  cli::add_workspace_options(app, workspace);
  cli::BatchArgs batch;
  cli::add_batch_options(app, batch);
  cli::OptimizeCli optimize_cli;
  cli::add_optimize_options(app, optimize_cli);
  bool done = false;
  if (const int code = cli::parse_command_line(app, argc, argv, "fivebar-plan", done); done) return code;
  if (workspace.enabled) return cli::run_workspace(app, workspace, robot_path, mode_s, out_path, quiet);
  if (batch.active() || app.count("--generate")) return cli::run_batch_mode(app, batch, limit_args, robot_path, mode_s, out_path, format, simulate_flag, quiet);
  for (const char* name : {"--start", "--end"})
    if (app.count(name) == 0)
      throw cli::BadInput{"", std::string(name) + " is required (or --workspace, --batch, --generate, --merge)"};
  // More than one --singular, or a --via: a chain of crossings (docs/chains.md).
  const bool chain = singular_v.size() > 1 || !via_v.empty();
  if (chain) {
    if (cli::optimize_requested(optimize_cli))
      throw cli::BadInput{"--optimize", "does not apply to a chain of crossings (" + std::to_string(singular_v.size()) +
                                            " --singular, " + std::to_string(via_v.size()) +
                                            " --via): optimising a chain is not in scope (docs/chains.md); optimise each "
                                            "crossing on its own"};
    for (const std::string& p : singular_v)
      if (p == "auto") throw cli::BadInput{"--singular", "'auto' needs --optimize, which a chain does not take; give each crossing point X,Y"};
  } else if (!singular_v.empty()) {
    singular_s = singular_v[0];
  }
  if (!chain && t_cross_v.size() > 1)
    throw cli::BadInput{"--t-cross", "is given " + std::to_string(t_cross_v.size()) +
                                         " times for one crossing (a chain takes one per --singular, with --via between)"};
  if (!t_cross_v.empty()) rq.t_cross = t_cross_v[0];
  cli::refuse_options_except(app, {"--start", "--singular", "--end", "--t-cross", "--duration", "--robot", "--working-mode",
                                   "--criterion", "--vanish", "--degree", "--rest-acceleration", "--rate", "--snap",
                                   "--locus-tolerance", "--output", "--format", "--columns", "--sidecar", "--no-sidecar", "--simulate", "--quiet", "--optimize",
                                   "--solver", "--free-ts", "--torque-limit", "--max-iter", "--ipopt-option",
                                   "--joint-velocity-limit", "--joint-acceleration-limit", "--task-speed-limit", "--via",
                                   "--errors", "--plant-profile", "--budget", "--certify-trials", "--max-evaluations",
                                   "--ts-bounds", "--duration-bounds", "--cond-threshold-bounds", "--trials", "--seed", "--jobs"},
                             "planning one crossing");

  const bool robust = cli::robust_requested(optimize_cli);
  if (!cli::optimize_requested(optimize_cli))  // the optimiser's options mean nothing to the closed form
    for (const char* name : cli::kSolverOnly)
      if (app.count(name)) throw cli::BadInput{name, "does not apply without --optimize"};
  if (robust)  // README "Robust crossings": a search by replays, not by the NLP solvers
    for (const char* name : cli::kSolverOnly)
      if (app.count(name)) throw cli::BadInput{name, "does not apply to --optimize robustness (it searches by closed-loop replays, not with the NLP solvers)"};
  if (!robust) {
    for (const char* name : cli::kRobustOnly)
      if (app.count(name)) throw cli::BadInput{name, "applies to --optimize robustness only"};
    for (const char* name : {"--trials", "--seed", "--jobs"})
      if (app.count(name))
        throw cli::BadInput{name, "does not apply to planning one crossing (it sets --optimize robustness, --batch or "
                                  "--generate; fivebar-sim replays on many plants)"};
  }
  rq.start = cli::parse_pair("--start", start_s);
  if (singular_s == "auto") {  // the optimiser chooses the crossing point along the locus
    if (!cli::optimize_requested(optimize_cli)) throw cli::BadInput{"--singular", "'auto' needs --optimize"};
    optimize_cli.singular_auto = true;
    for (const char* name : {"--snap", "--locus-tolerance"})  // the optimiser keeps the point on the locus
      if (app.count(name)) throw cli::BadInput{name, "does not apply to --singular auto (the point stays on the locus)"};
  } else if (app.count("--singular") && !chain) {
    rq.singular = cli::parse_pair("--singular", singular_s);
  }
  rq.end = cli::parse_pair("--end", end_s);
  if (app.count("--degree") && rq.degree == 0)  // 0 is the library's "default", not a degree
    throw cli::BadInput{"--degree", "0 is not a degree; leave --degree out for the default"};
  if (const std::optional<Criterion> c = parse_criterion(criterion_s)) rq.criterion = *c;
  else throw cli::BadInput{"--criterion", "'" + criterion_s + "' is not one of wp-zero, reciprocal"};
  std::optional<io::TrajectoryFormat> fmt;
  if (out_path.empty() && !format.empty()) throw cli::BadInput{"--format", "needs -o FILE"};
  if (!out_path.empty()) {
    const std::optional<io::TrajectoryFormat> by_name =
        out_path == "-" ? std::optional<io::TrajectoryFormat>(io::TrajectoryFormat::csv) : io::trajectory_format_of(out_path);
    if (!format.empty()) fmt = io::parse_trajectory_format(format);
    else fmt = by_name;
    if (fmt && by_name && *fmt != *by_name && out_path != "-")
      throw cli::BadInput{"--format", "'" + format + "' contradicts the extension of '" + out_path + "'"};
    if (!fmt && format.empty())
      throw cli::BadInput{"-o", "cannot tell the format of '" + out_path + "' (use .csv, .yaml or --format)"};
    if (!fmt) throw cli::BadInput{"--format", "'" + format + "' is not one of csv, yaml"};
  }
  const bool csv_out = !out_path.empty() && fmt == io::TrajectoryFormat::csv;
  io::CsvColumns columns = io::CsvColumns::all();
  if (app.count("--columns")) {
    if (!csv_out) throw cli::BadInput{"--columns", "applies to CSV output only (the YAML records every column)"};
    const Result<io::CsvColumns, io::IoFailure> c = io::parse_csv_columns(columns_s);
    if (!c.ok()) throw cli::BadInput{"--columns", c.error.message};
    columns = c.value;
  }
  if (app.count("--sidecar") && no_sidecar) throw cli::BadInput{"--no-sidecar", "contradicts --sidecar " + sidecar_path};
  if ((app.count("--sidecar") || no_sidecar) && !csv_out)
    throw cli::BadInput{app.count("--sidecar") ? "--sidecar" : "--no-sidecar", "applies to CSV output only (a YAML records its metadata)"};
  if (app.count("--sidecar")) {
    if (sidecar_path == "-") throw cli::BadInput{"--sidecar", "'-': the sidecar is a file; give a file name"};
    if (out_path == "-")
      throw cli::BadInput{"--sidecar", "does not apply to -o - (a CSV on standard output has no file to sit beside; write -o FILE)"};
    if (const std::string ext = io::extension_of(sidecar_path); ext != ".yaml" && ext != ".yml")
      throw cli::BadInput{"--sidecar", "'" + sidecar_path + "' must be a .yaml file"};
    if (sidecar_path == out_path || io::same_file(sidecar_path, out_path))
      throw cli::BadInput{"--sidecar", "'" + sidecar_path + "' is the output itself"};
  } else if (csv_out && !no_sidecar && out_path != "-") {
    sidecar_path = io::sidecar_path(out_path);
    constexpr size_t kNameMax = 255;  // bytes of a file name on Linux file systems
    if (const std::string name = std::filesystem::path(sidecar_path).filename().string(); name.size() > kNameMax)
      throw cli::BadInput{"--sidecar", "the metadata file's default name '" + name + "' has " + std::to_string(name.size()) +
                                           " bytes, more than the 255 of a file name; pass --sidecar FILE or --no-sidecar"};
  }

  Robot robot = cli::load_robot_for(robot_path, mode_s);
  cli::apply_limit_options(app, limit_args, robot);
  if (chain) {
    if (fmt == io::TrajectoryFormat::yaml)
      throw cli::BadInput{app.count("--format") ? "--format" : "-o",
                          "a chain of crossings is written as CSV only (with its sidecar): the YAML format records one "
                          "crossing polynomial (docs/chains.md)"};
    cli::refuse_output_over_inputs("-o", out_path, {{"--robot", robot_path}});
    cli::refuse_output_over_inputs("--sidecar", sidecar_path, {{"--robot", robot_path}});
    ChainArgs ca{singular_v, via_v, t_cross_v, out_path, columns, sidecar_path, robot_path, no_sidecar, csv_out,
                 app.count("--rate") ? rate : 0.0, app.count("--rate") > 0, quiet, simulate_flag, app.count("--duration") > 0};
    return run_chain(robot, rq, po, ca);
  }
  std::string chosen;  // the crossing point the planner chose, for the summary
  if (!app.count("--singular")) {  // where the straight segment meets the locus (README "Choosing the crossing point")
    double along = 0;
    const Result<Vec2, PlanFailure> point = segment_crossing_point(robot, rq.start, rq.end, &along);
    if (!point.ok()) throw cli::bad_input(point.error);
    rq.singular = point.value;
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%.9g, %.9g), where the straight segment meets the locus (%.1f %% along it)",
                  rq.singular.x(), rq.singular.y(), 100 * along);
    chosen = buf;
  }
  cli::refuse_output_over_inputs("-o", out_path, {{"--robot", robot_path}});
  cli::refuse_output_over_inputs("--sidecar", sidecar_path, {{"--robot", robot_path}});
  pipeline::Job job;
  job.request = rq;
  job.plan_options = po;
  job.rate = app.count("--rate") ? rate : 0.0;  // 0: the robot's control rate
  if (app.count("--rate") && !(rate > 0)) throw cli::BadInput{"--rate", cli::number(rate) + " Hz must be in (0, 1 MHz]"};
  if (robust) job.robust = cli::robust_options(app, optimize_cli, rq, batch.trials, batch.seed, batch.jobs);
  else if (cli::optimize_requested(optimize_cli)) job.optimize = cli::optimize_options(optimize_cli, rq);
  job.output = out_path;
  job.format = fmt.value_or(io::TrajectoryFormat::csv);
  job.columns = columns;
  job.sidecar = sidecar_path;
  job.stream = &std::cout;
  job.robot_file = robot_path;
  if (robot_path == "-") job.robot_sha256 = io::sha256_hex(cli::stdin_robot_text());
  job.version = FIVEBAR_VERSION;
  job.simulate = simulate_flag;
  if (const Result<void, pipeline::Failure> v = pipeline::validate(job); !v.ok()) throw cli::bad_input(v.error);

  cli::ProgressPrinter bar("fivebar-plan", quiet);
  if (job.optimize) job.optimize->progress = cli::optimize_progress(bar, job.optimize->objective);
  if (job.robust) job.robust->progress = cli::robust_progress(bar);
  const Result<pipeline::Outcome, pipeline::Failure> res = pipeline::run(robot, job);
  bar.finish();
  const pipeline::Outcome& out = res.value;
  using pipeline::Failure;
  if (job.optimize && res.error.kind != Failure::bad_input) {
    const int code = cli::print_optimization(*out.optimization, res.error.kind == Failure::solver_failed, quiet);
    if (code != cli::kOk) return code;
  }
  if (!res.ok()) {
    if (res.error.kind == Failure::write_failed && res.error.field == pipeline::kClosedPipeField) throw cli::ClosedPipe{};
    if (res.error.kind == Failure::write_failed)
      return cli::report("fivebar-plan", res.error.field == "Job::sidecar" ? "--sidecar" : "-o", res.error.message, cli::kBadInput);
    if (res.error.kind == Failure::internal_error)
      return cli::report("fivebar-plan", "", "internal error: " + res.error.message, cli::kInternal);
    const cli::BadInput b = cli::bad_input(res.error);
    return cli::report("fivebar-plan", b.input, b.message, cli::kBadInput);
  }
  if (no_sidecar && csv_out && out_path != "-") remove_replaced_sidecar(out_path, quiet);
  Robot law_robot = robot;  // with a robust design's threshold (README "Robust crossings")
  law_robot.control.cond_threshold = out.cond_threshold;
  if (out.robustness && !quiet)
    std::fprintf(stderr, "fivebar-plan: %s\n%s", out.robustness->brief().c_str(), out.robustness->full_report().c_str());
  if (!quiet) print_summary(law_robot, robot_path, out, out_path, io::to_string(job.format), job.sidecar, chosen);
  if (simulate_flag) {
    if (!quiet) std::fprintf(stderr, "fivebar-sim: %s\n", cli::verdict_line(*out.replay, sim_options(law_robot)).c_str());
    if (!out.validated) return cli::kNotValidated;
  }
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("fivebar-plan", [&] { return run(argc, argv); });
}
