#include <fivebar/pipeline/batch.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <fivebar/io/atomic_file.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/io/numbers.hpp>

namespace fivebar::pipeline {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRowDir = ".fivebar-batch";  // per-problem summary rows, for --resume

// An output that cannot be written: the run stops and run_batch reports write_failed.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string num(double x) {  // 9 significant digits: enough for a summary, stable across runs
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 9);
  return std::string(buf, r.ptr);
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  return h;
}
std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// FNV-1a over everything a problem's outputs depend on: a resumed run reuses a row only if its
// problem, options and robot are unchanged.
std::string fingerprint(const Robot& r, const BatchProblem& p, const BatchOptions& o, double rate) {
  std::ostringstream s;
  const PlanRequest& q = p.request;
  const PlanOptions& po = p.plan_options;
  const problems::OptimizeOptions& oo = p.optimize_options;
  s << p.id << '|' << io::g17(q.start.x()) << ',' << io::g17(q.start.y()) << ',' << io::g17(q.singular.x()) << ','
    << io::g17(q.singular.y()) << ',' << io::g17(q.end.x()) << ',' << io::g17(q.end.y()) << '|' << io::g17(q.t_cross)
    << ',' << io::g17(q.duration) << ',' << static_cast<int>(q.criterion) << ',' << q.vanish << ',' << q.degree << ','
    << q.rest_acceleration << ',' << po.snap << ',' << io::g17(po.locus_tolerance) << ',' << io::g17(po.grid_rate) << ','
    << p.singular_auto << ',' << io::g17(rate) << ',' << (p.optimize ? to_string(oo.objective) : "") << ','
    << to_string(oo.solver) << ',' << io::g17(oo.torque_limit.value_or(-1.0)) << ',' << oo.free_ts << ','
    << oo.max_iter << '|' << o.format << ',' << o.simulate << ',' << o.trials << ',' << o.seed << '|' << r.name;
  if (p.chain) {  // every chain field (README "Problem files"): points, vias, times, duration
    const ChainRequest& c = p.chain_request;
    s << "|chain " << io::g17(c.duration);
    for (const Vec2& v : c.singular) s << ",P" << io::g17(v.x()) << ',' << io::g17(v.y());
    for (const Vec2& v : c.via) s << ",V" << io::g17(v.x()) << ',' << io::g17(v.y());
    for (double t : c.via_time) s << ",T" << io::g17(t);
    for (double t : c.t_cross) s << ",C" << io::g17(t);
  }
  if (!p.refusal.ok()) s << "|refused " << p.refusal.message;  // a refused problem's row is its message
  const Geometry& g = r.geometry;
  const DynamicParams& d = r.dynamics;
  const ControlParams& c = r.control;
  for (double x : {g.a, g.l1, g.l2, g.l3, g.l4, d.m3, d.zz1, d.zz2, d.fs1, d.fs2, d.fv1, d.fv2, c.kp, c.kd,
                   c.control_rate, c.sensing_rate, c.cond_threshold, c.torque_limit, c.max_cond_b, c.coulomb_smoothing,
                   r.uncertainty.m3, r.uncertainty.zz1, r.uncertainty.zz2, r.uncertainty.fs1, r.uncertainty.fs2,
                   r.uncertainty.fv1, r.uncertainty.fv2})
    s << ',' << io::g17(x);
  const Geometry& pr = r.precision;  // feeds the sampled plants
  for (double x : {pr.a, pr.l1, pr.l2, pr.l3, pr.l4}) s << ',' << io::g17(x);
  const Limits lm = p.robot_for(r).limits;  // README "Limits": the robot's, with the problem's over them
  for (int j = 0; j < 2; ++j)
    s << ',' << io::g17(lm.joint_velocity[j]) << ',' << io::g17(lm.joint_acceleration[j]) << ',' << io::g17(lm.joint_min[j])
      << ',' << io::g17(lm.joint_max[j]);
  s << ',' << io::g17(lm.task_speed);
  s << ',' << r.working_mode.leg1 << r.working_mode.leg2 << '|' << FIVEBAR_VERSION;
  return hex(fnv1a(s.str()));
}

// Regular files only: a run record or a row linked to /dev/zero would be read for ever.
bool read_file(const fs::path& p, std::string& text) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return !in.bad();
}

// "<size> <hash>" of some bytes: FNV-1a over 8-byte words (a file changed by a crash or by hand
// will not match; this is not a cryptographic check).
std::string content_id_of(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  size_t i = 0;
  for (; i + 8 <= text.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, text.data() + i, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  for (; i < text.size(); ++i) h = (h ^ static_cast<unsigned char>(text[i])) * 1099511628211ull;
  return std::to_string(text.size()) + " " + hex(h ^ (h >> 29));
}
// The same of a file, or "-" when it cannot be read.
std::string content_id(const fs::path& p) {
  std::string text;
  return read_file(p, text) ? content_id_of(text) : "-";
}

struct Row {
  std::string row;      // summary line without '\n'
  bool ok = false;
  std::string content = "-";  // content_id of the trajectory file written, "-" if none
};

std::string row_of(const BatchProblem& p, const PlanRequest& solved, const std::string& status,
                   const std::string& message, const std::string& peaks, const std::string& verdict,
                   const std::string& rate, const std::string& file, const std::string& objective = "",
                   const std::string& solver_status = "") {
  const PlanRequest& q = solved;
  std::string r = io::csv_field(p.id) + ',' + status + ',' + io::csv_field(message) + ',' + num(q.start.x()) + ',' +
                  num(q.start.y()) + ',';
  r += p.singular_auto && status != "ok" && status != "not_validated" ? std::string("auto,auto,")
                                                                      : num(q.singular.x()) + ',' + num(q.singular.y()) + ',';
  r += num(q.end.x()) + ',' + num(q.end.y()) + ',' + num(q.t_cross) + ',' + num(q.duration) + ',' + peaks + ',' +
       objective + ',' + io::csv_field(solver_status) + ',' + verdict + ',' + rate + ',' + file;
  return r;
}

// A problem's failure as it reads in the summary: the problem-file key at fault, then the reason.
std::string message_of(const Error<Failure>& e) {
  return with_problem_keys((e.field.empty() ? "" : problem_key_of(e.field) + ": ") + e.message);
}

// A chain problem (README "Problem files"): through the shared chain job, DIR/<id>.csv and its
// sidecar DIR/<id>.meta.yaml; the row shows the first crossing, the peaks over the whole chain.
Row solve_chain(const Robot& robot, const std::string& robot_file, const BatchProblem& p, const BatchOptions& o) {
  if (o.format == "yaml")
    return {row_of(p, p.request, "bad_input",
                   "--format yaml: a chain of crossings is written as CSV only (with its sidecar): the YAML format records one "
                   "crossing polynomial (docs/chains.md)",
                   ",", "", "", ""),
            false};
  ChainJob job;
  job.request = p.chain_request;
  job.plan_options = p.plan_options;
  job.rate = p.rate;
  const std::string file = p.id + ".csv";
  job.output = (fs::path(o.out_dir) / file).string();
  job.sidecar = io::sidecar_path(job.output);
  job.durable = false;
  job.robot_file = robot_file;
  job.version = FIVEBAR_VERSION;
  job.simulate = o.simulate;
  job.trials = o.trials;
  job.seed = o.seed;
  const Result<ChainOutcome, Failure> res = run_chain(p.robot_for(robot), job);
  if (!res.ok()) {
    const Error<Failure>& e = res.error;
    if (e.kind == Failure::write_failed) throw WriteError(e.message);
    return {row_of(p, p.request, to_string(e.kind), e.kind == Failure::internal_error ? e.message : chain_message(e), ",", "",
                   "", ""),
            false};
  }
  const ChainOutcome& r = res.value;
  Row out;
  out.content = content_id_of(r.text) + " " + content_id(job.sidecar);  // --resume checks both files
  std::string verdict, success;
  if (o.simulate) {
    success = r.trials ? num(r.trials->rate) : (r.validated ? "1" : "0");
    verdict = r.validated ? "validated" : "not_validated";
  }
  out.ok = r.validated;
  PlanRequest solved = p.request;  // the first crossing as planned (after snap)
  solved.singular = r.chain.segments.front().request.singular;
  solved.t_cross = r.chain.t0.front() + r.chain.segments.front().request.t_cross;
  solved.duration = r.chain.duration();
  out.row = row_of(p, solved, r.validated ? "ok" : "not_validated", "", num(r.peak_tau.x()) + ',' + num(r.peak_tau.y()),
                   verdict, success, file);
  return out;
}

Row solve(const Robot& robot, const std::string& robot_file, const BatchProblem& p, const BatchOptions& o) {
  Row out;
  if (p.chain && p.refusal.ok()) return solve_chain(robot, robot_file, p, o);
  if (!p.refusal.ok()) return {row_of(p, p.request, to_string(p.refusal.kind), p.refusal.message, ",", "", "", ""), false};
  if (p.singular_auto && !p.optimize)
    return {row_of(p, p.request, "bad_input", "singular: auto needs an optimize objective (torque, peak or time)", ",", "",
                   "", ""),
            false};
  Job job;
  job.request = p.request;
  job.plan_options = p.plan_options;
  if (p.optimize) job.optimize = p.optimize_options;
  job.rate = p.rate;
  const std::string file = p.id + (o.format == "yaml" ? ".yaml" : ".csv");
  job.output = (fs::path(o.out_dir) / file).string();
  job.format = o.format == "yaml" ? io::TrajectoryFormat::yaml : io::TrajectoryFormat::csv;
  job.durable = false;
  job.optimizer_timing = false;
  job.robot_file = robot_file;
  job.version = FIVEBAR_VERSION;
  job.simulate = o.simulate;
  job.trials = o.trials;
  job.seed = o.seed;
  const Result<Outcome, Failure> res = run(p.robot_for(robot), job);
  const std::string solver_status = res.value.optimization ? res.value.optimization->status : "";
  if (!res.ok()) {
    const Error<Failure>& e = res.error;
    if (e.kind == Failure::write_failed) throw WriteError(e.message);
    if (e.kind == Failure::solver_failed) {
      const problems::OptimizeSummary& sm = *res.value.optimization;
      return {row_of(p, p.request, "solver_failed", sm.message + (sm.most_violated.empty() ? "" : "; most violated: " + sm.most_violated),
                     ",", "", "", "", "", solver_status),
              false};
    }
    if (e.kind == Failure::internal_error)
      return {row_of(p, res.value.plan.request, "internal_error", e.message, ",", "", "", ""), false};
    return {row_of(p, p.request, to_string(e.kind), message_of(e), ",", "", "", ""), false};
  }
  const Outcome& r = res.value;
  out.content = content_id_of(r.text);
  std::string verdict, success;
  if (o.simulate) {
    success = r.trials ? num(r.trials->rate) : (r.validated ? "1" : "0");
    verdict = r.validated ? "validated" : "not_validated";
  }
  out.ok = r.validated;
  const std::string objective = r.optimization ? num(r.optimization->objective_final) : "";
  out.row = row_of(p, r.plan.request, r.validated ? "ok" : "not_validated", "", num(r.peak_tau.x()) + ',' + num(r.peak_tau.y()),
                   verdict, success, file, objective, solver_status);
  return out;
}


// The saved row of a problem: its fingerprint, the content id of its trajectory file ("-" if it
// has none), the content id of the row (an edited row is not reused), the summary row.
std::string row_record(const std::string& fp, const std::string& content, const std::string& row) {
  return fp + '\n' + content + '\n' + content_id_of(row) + '\n' + row + '\n';
}

// A row saved by an earlier run, if it matches `fp` and its trajectory file is byte for byte the
// one that run wrote (size and hash).
bool reusable(const fs::path& dir, const BatchProblem& p, const std::string& fp, Row& out) {
  std::string text;
  if (!read_file(dir / kRowDir / (p.id + ".row"), text) || text.empty() || text.back() != '\n') return false;
  const size_t nl1 = text.find('\n'), nl2 = nl1 == std::string::npos ? nl1 : text.find('\n', nl1 + 1);
  const size_t nl3 = nl2 == std::string::npos ? nl2 : text.find('\n', nl2 + 1);
  if (nl3 == std::string::npos || text.substr(0, nl1) != fp) return false;
  const std::string content = text.substr(nl1 + 1, nl2 - nl1 - 1);
  out.row = text.substr(nl3 + 1, text.size() - nl3 - 2);
  // The row as written, for this problem (an edited or swapped .row file is redone, not trusted).
  if (text.substr(nl2 + 1, nl3 - nl2 - 1) != content_id_of(out.row) || out.row.compare(0, p.id.size() + 1, p.id + ",") != 0)
    return false;
  // Column 2 is the status; a planned problem names its file in the last column.
  const size_t c1 = out.row.find(',');
  const std::string status = out.row.substr(c1 + 1, out.row.find(',', c1 + 1) - c1 - 1);
  out.ok = status == "ok";
  const std::string file = out.row.substr(out.row.rfind(',') + 1);
  if (file.empty()) return content == "-";
  // A chain's row is reused only with its sidecar as written, too.
  const std::string now = content_id(dir / file) + (p.chain ? " " + content_id(dir / io::sidecar_path(file)) : "");
  return content != "-" && now == content;
}

}  // namespace

std::string summary_name(int shard, int shards, bool sharded) {
  return !sharded ? "summary.csv" : "summary-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".csv";
}

namespace {

// Whether process `pid` (decimal) is dying or dead though still listed: a zombie (killed, not
// yet reaped), a process being torn down (PF_EXITING), or one with a SIGKILL pending (sent, not
// yet acted on). Such a process writes nothing more (issue 33: a resume right after a SIGKILL).
bool dying(const std::string& pid) {
  std::ifstream stat("/proc/" + pid + "/stat");
  std::string line;
  if (!stat || !std::getline(stat, line)) return true;
  const size_t paren = line.rfind(')');  // the command may hold spaces and parentheses
  if (paren == std::string::npos) return true;
  std::istringstream fields(line.substr(paren + 1));
  std::string state, ppid, pgrp, session, tty, tpgid;
  unsigned long flags = 0;
  if (!(fields >> state >> ppid >> pgrp >> session >> tty >> tpgid >> flags)) return true;
  constexpr unsigned long kPfExiting = 0x4;  // include/linux/sched.h
  if (state == "Z" || state == "X" || state == "x" || (flags & kPfExiting) != 0) return true;
  std::ifstream status("/proc/" + pid + "/status");
  for (std::string l; std::getline(status, l);)
    if (l.rfind("SigPnd:", 0) == 0 || l.rfind("ShdPnd:", 0) == 0) {
      const unsigned long long mask = std::strtoull(l.c_str() + 7, nullptr, 16);
      if ((mask & (1ull << (SIGKILL - 1))) != 0) return true;
    }
  return false;
}

// The temporaries ("<name>.tmp.<pid>", io/atomic_file.hpp) that a run killed before it could
// clean up (SIGKILL, a power cut) left in `dir`: those of a process that is gone, is no longer
// fivebar-plan, or is dying (a zombie, torn down, SIGKILL pending). A live fivebar-plan's
// (another run writing here) are left alone.
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size() ||
        name.find_first_not_of("0123456789", at + 5) != std::string::npos || !e.is_regular_file(ec))
      continue;
    const std::string pid = name.substr(at + 5);
    if (pid.size() > 9) continue;
    std::ifstream comm("/proc/" + pid + "/comm");
    std::string command;
    const bool alive = comm && std::getline(comm, command) && command == "fivebar-plan" &&
                       std::to_string(::getpid()) != pid && !dying(pid);
    if (!alive) fs::remove(e.path(), ec);
  }
}

// Writes `path` atomically or throws WriteError (inside the batch; run_batch returns it as write_failed).
void write_or_throw(const std::string& path, const std::function<void(std::ostream&)>& writer, bool durable) {
  const Result<void, io::WriteFailure> w = io::write_file_atomic(path, writer, durable);
  if (!w.ok()) throw WriteError(w.error.message);
}

BatchResult run_batch_or_throw(const Robot& robot, const std::string& robot_file, const std::vector<BatchProblem>& all,
                               const BatchOptions& o, const std::function<void(const BatchProgress&)>& progress,
                               double progress_period) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<const BatchProblem*> mine;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(o.shards)) == o.shard - 1) mine.push_back(&all[i]);
  const fs::path dir(o.out_dir);
  std::error_code ec;
  fs::create_directories(dir / kRowDir, ec);
  if (ec) {
    std::error_code lec;  // a link to nowhere, a file in the way: say which
    const fs::file_status st = fs::symlink_status(dir, lec);
    std::string why = ec.message();
    if (fs::is_symlink(st) && !fs::exists(dir, lec))
      why = "it is a symbolic link to '" + fs::read_symlink(dir, lec).string() + "', which does not exist";
    else if (fs::exists(st) && !fs::is_directory(dir, lec))
      why = "it exists and is not a directory";
    throw WriteError(o.out_dir + ": cannot create the output directory: " + why);
  }
  remove_stale_temporaries(dir);
  remove_stale_temporaries(dir / kRowDir);

  // What identifies the run (every problem's fingerprint, in order, and the shard count): the
  // merge refuses shards of different runs. A summary of an earlier run goes first, so that an
  // interrupted run never leaves one that does not describe the directory.
  const std::string name = summary_name(o.shard, o.shards, o.sharded);
  {
    std::uint64_t h = fnv1a(std::to_string(all.size()) + "/" + std::to_string(o.shards));
    for (const BatchProblem& p : all)
      h = fnv1a(fingerprint(robot, p, o, p.rate > 0 ? p.rate : robot.control.control_rate), h);
    fs::remove(dir / name, ec);
    write_or_throw((dir / kRowDir / (name + ".run")).string(), [&](std::ostream& os) {
      os << "run " << hex(h) << "\nproblems " << all.size() << "\nshards " << o.shards << "\nshard " << o.shard << '\n';
    }, false);
  }

  BatchResult res;
  res.total = static_cast<long>(mine.size());
  const long n = res.total;
  std::mutex mu;
  std::condition_variable cv;
  std::map<long, Row> finished;  // done but not yet written to the summary (a small window)
  std::atomic<long> next{0};
  std::exception_ptr error;
  const int nthreads = std::max(1, std::min<int>(o.jobs, static_cast<int>(std::max(1L, n))));
  int active = nthreads;
  auto worker = [&] {
    for (;;) {
      if (o.stop && o.stop->load()) break;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (error) break;
      }
      const long i = next.fetch_add(1);
      if (i >= n) break;
      const BatchProblem& p = *mine[static_cast<size_t>(i)];
      const double rate = p.rate > 0 ? p.rate : robot.control.control_rate;
      const std::string fp = fingerprint(robot, p, o, rate);
      Row out;
      bool reused = false;
      try {
        reused = o.resume && reusable(dir, p, fp, out);
        if (!reused) {
          try {
            out = solve(robot, robot_file, p, o);
          } catch (const WriteError&) {
            throw;
          } catch (const std::exception& e) {  // this problem's alone: it never stops the others
            out = Row{row_of(p, p.request, "internal_error", std::string("internal error: ") + e.what(), ",", "", "", ""),
                      false};
          }
          write_or_throw((dir / kRowDir / (p.id + ".row")).string(),
                         [&](std::ostream& os) { os << row_record(fp, out.content, out.row); }, false);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        break;
      }
      std::lock_guard<std::mutex> lock(mu);
      res.reused += reused;
      finished.emplace(i, std::move(out));
      cv.notify_all();
    }
    std::lock_guard<std::mutex> lock(mu);
    --active;
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < nthreads; ++j) pool.emplace_back(worker);

  // Summary rows in problem order, streamed to a temporary file; renamed only when complete.
  const fs::path summary = dir / summary_name(o.shard, o.shards, o.sharded);
  const fs::path tmp = summary.string() + ".tmp." + std::to_string(::getpid());
  std::ofstream sum(tmp, std::ios::binary | std::ios::trunc);
  sum << kSummaryColumns << '\n';
  long written = 0;
  double last_report = 0;  // first report after one period
  {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      while (!finished.empty() && finished.begin()->first == written) {
        const Row& out = finished.begin()->second;
        sum << out.row << '\n';
        (out.ok ? res.ok : res.failed) += 1;
        finished.erase(finished.begin());
        ++written;
      }
      if (active == 0) break;  // all done, stopped or failed
      if (progress && elapsed() - last_report >= progress_period) {
        last_report = elapsed();
        const BatchProgress pr{written, n, res.failed, res.reused, last_report};
        lock.unlock();
        progress(pr);
        lock.lock();
        continue;
      }
      cv.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  for (auto& t : pool)
    if (t.joinable()) t.join();
  sum.flush();
  const bool good = static_cast<bool>(sum);
  sum.close();
  res.seconds = elapsed();
  if (progress) progress(BatchProgress{written, n, res.failed, res.reused, res.seconds});
  if (error) {
    fs::remove(tmp, ec);
    std::rethrow_exception(error);
  }
  if (written < n) {
    res.interrupted = true;
    fs::remove(tmp, ec);
    return res;
  }
  if (!good) {
    fs::remove(tmp, ec);
    throw WriteError(summary.string() + ": cannot write the summary");
  }
  fs::rename(tmp, summary, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw WriteError(summary.string() + ": cannot rename the summary into place");
  }
  res.summary_path = summary.string();
  return res;
}

struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void merge_or_throw(const std::vector<std::string>& dirs, const std::string& out_path, std::ostream* stream) {
  struct Shard {
    fs::path summary, dir;
    std::string run;
    long problems = 0;
  };
  std::map<int, Shard> shards;
  int count = 0;
  for (const std::string& d : dirs) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string name = e.path().filename().string();
      int k = 0, m = 0;
      char tail = 0;  // summary-K-of-N.csv, K and N within 1..kMaxShards (a longer number is not ours)
      if (name.size() > 40 || std::sscanf(name.c_str(), "summary-%7d-of-%7d.cs%c", &k, &m, &tail) != 3 || m < 1 ||
          m > kMaxShards || k < 1 || k > m || name != summary_name(k, m, true))
        continue;
      if (count != 0 && m != count)
        throw MergeError(e.path().string() + ": a shard of " + std::to_string(m) + ", but other shards are of " +
                                 std::to_string(count));
      count = m;
      if (std::error_code fec; !fs::is_regular_file(e.path(), fec))
        throw MergeError(e.path().string() + ": not a regular file (a shard summary is one)");
      Shard sh{e.path(), fs::path(d), "", 0};
      std::string text;
      if (!read_file(fs::path(d) / kRowDir / (name + ".run"), text))
        throw MergeError(e.path().string() + ": its run record " + kRowDir + "/" + name + ".run is missing");
      std::istringstream in(text);
      std::string key;
      while (in >> key) {
        if (key == "run") in >> sh.run;
        else if (key == "problems") in >> sh.problems;
        else in >> key;
      }
      if (auto [it, fresh] = shards.emplace(k, sh); !fresh)
        throw MergeError(e.path().string() + ": shard " + std::to_string(k) + " found twice (also " +
                                 it->second.summary.string() + ")");
    }
    if (ec) throw MergeError(d + ": cannot read the directory: " + ec.message());
  }
  if (count == 0) throw MergeError("no shard summaries (summary-K-of-N.csv) found");
  std::string missing;  // the first ten, then how many
  int n_missing = 0;
  for (int k = 1; k <= count; ++k)
    if (!shards.count(k) && ++n_missing <= 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (n_missing > 10) missing += ", ... (" + std::to_string(n_missing) + " in all)";
  if (n_missing > 0)
    throw MergeError("shard(s) " + missing + " of " + std::to_string(count) + " missing (summary-K-of-" +
                             std::to_string(count) + ".csv)");
  const Shard& first = shards[1];
  const fs::path out_dir = out_path == "-" ? fs::current_path() : fs::absolute(fs::path(out_path)).parent_path();
  std::vector<std::vector<std::string>> rows(static_cast<size_t>(count));
  std::map<std::string, std::string> ids;  // lower-cased id -> where it was first seen
  for (int k = 1; k <= count; ++k) {
    const Shard& sh = shards[k];
    if (sh.run != first.run || sh.problems != first.problems)
      throw MergeError(sh.summary.string() + ": from another run than " + first.summary.string() +
                               " (different problems, options or robot)");
    std::ifstream in(sh.summary, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line != kSummaryColumns)
      throw MergeError(sh.summary.string() + ":1: not a batch summary (header differs)");
    const bool same_dir = fs::absolute(sh.dir).lexically_normal() == out_dir.lexically_normal();
    long lineno = 1;
    while (std::getline(in, line)) {
      ++lineno;
      // A row starts "id,status,": an id of this batch (never quoted) and a status it writes.
      const size_t c1 = line.find(','), c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
      const std::string at = sh.summary.string() + ":" + std::to_string(lineno), where = at + ": ";
      if (c2 == std::string::npos || c1 == 0) throw MergeError(where + "not a summary row (no id and status)");
      const std::string id = line.substr(0, c1), status = line.substr(c1 + 1, c2 - c1 - 1);
      if (!parse_failure(status) && status != "not_validated")
        throw MergeError(where + "status '" + status.substr(0, 40) + "' is not one a batch writes (a damaged shard)");
      std::string key = id;
      for (char& ch : key) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (auto [it, fresh] = ids.emplace(key, at); !fresh)
        throw MergeError(where + "id '" + id.substr(0, 40) + "' also at " + it->second + " (shards of different runs?)");
      // The file column is relative to the shard's directory; make it relative to the output's.
      const size_t comma = line.rfind(',');
      const std::string file = line.substr(comma + 1);
      if (!same_dir && !file.empty())
        line = line.substr(0, comma + 1) + fs::relative(fs::absolute(sh.dir) / file, out_dir).generic_string();
      rows[static_cast<size_t>(k - 1)].push_back(line);
    }
    const long want = (first.problems - (k - 1) + count - 1) / count;  // i ≡ k-1 (mod N), 0 ≤ i < problems
    if (static_cast<long>(rows[static_cast<size_t>(k - 1)].size()) != want)
      throw MergeError(sh.summary.string() + ": " + std::to_string(rows[static_cast<size_t>(k - 1)].size()) +
                               " rows, expected " + std::to_string(want) + " (an unfinished or damaged shard)");
  }
  // Shard k holds problems k-1, k-1+N, ...: interleave back into problem order.
  const auto writer = [&](std::ostream& os) {
    os << kSummaryColumns << '\n';
    for (size_t j = 0; j < rows[0].size(); ++j)
      for (int k = 0; k < count; ++k)
        if (j < rows[static_cast<size_t>(k)].size()) os << rows[static_cast<size_t>(k)][j] << '\n';
  };
  if (out_path == "-") {
    if (!stream) throw WriteError("output '-' needs a stream");
    if (const Result<void, io::WriteFailure> w = io::write_stream(*stream, writer); !w.ok()) throw WriteError(w.error.message);
  } else {
    write_or_throw(out_path, writer, true);
  }
}

}  // namespace

Result<BatchResult, Failure> run_batch(const Robot& robot, const std::string& robot_file,
                                       const std::vector<BatchProblem>& problems, const BatchOptions& options,
                                       const std::function<void(const BatchProgress&)>& progress,
                                       double progress_period) {
  using R = Result<BatchResult, Failure>;
  try {
    return R::success(run_batch_or_throw(robot, robot_file, problems, options, progress, progress_period));
  } catch (const WriteError& e) {
    return R::failure(Failure::write_failed, "BatchOptions::out_dir", e.what());
  } catch (const std::exception& e) {  // a defect, not the directory's fault
    return R::failure(Failure::internal_error, "", e.what());
  }
}

Result<void, Failure> merge_summaries(const std::vector<std::string>& dirs, const std::string& out_path,
                                      std::ostream* stream) {
  using R = Result<void, Failure>;
  try {
    merge_or_throw(dirs, out_path, stream);
    return R::success();
  } catch (const MergeError& e) {
    return R::failure(Failure::bad_input, "dirs", e.what());
  } catch (const WriteError& e) {
    return R::failure(Failure::write_failed, "out_path", e.what());
  } catch (const std::exception& e) {
    return R::failure(Failure::internal_error, "", e.what());
  }
}



std::vector<BatchProblem> generate_batch(const Robot& robot, long n, std::uint64_t seed, int jobs) {
  std::vector<BatchProblem> out(static_cast<size_t>(n));
  std::vector<char> found(static_cast<size_t>(n), 0);
  std::atomic<long> next{0};
  const int width = std::max(1, static_cast<int>(std::to_string(std::max(0L, n - 1)).size()));
  auto worker = [&] {
    for (long i; (i = next.fetch_add(1)) < n;) {
      BatchProblem& p = out[static_cast<size_t>(i)];
      const std::optional<PlanRequest> rq = generate_problem(robot, seed, i);
      found[static_cast<size_t>(i)] = rq.has_value();
      if (rq) p.request = *rq;
      char id[32];
      std::snprintf(id, sizeof id, "p%0*ld", width, i);
      p.id = id;
    }
  };
  std::vector<std::thread> pool;
  const long nthreads = std::max(1L, std::min<long>(jobs, n));  // never more threads than problems
  for (long j = 1; j < nthreads; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  std::vector<BatchProblem> kept;
  for (long i = 0; i < n; ++i)
    if (found[static_cast<size_t>(i)]) kept.push_back(out[static_cast<size_t>(i)]);
  return kept;
}

}  // namespace fivebar::pipeline
