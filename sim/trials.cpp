#include <fivebar/sim/trials.hpp>

#include <fivebar/model/random.hpp>

#include <atomic>
#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <algorithm>

namespace fivebar {

std::optional<PlantProfile> parse_plant_profile(std::string_view s) {
  if (s == "ideal") return PlantProfile::ideal;
  if (s == "realistic") return PlantProfile::realistic;
  return std::nullopt;
}

SimOptions with_profile(SimOptions o, PlantProfile p) {
  if (p == PlantProfile::realistic) {
    const RealisticProfile r;
    o.plant_friction = r.friction;
    o.encoder_resolution = r.encoder_resolution;
    o.delay = r.delay;
    o.velocity_noise = r.velocity_noise;
  }
  return o;
}

Result<PlantSpec, SimError> parse_plant_spec(const std::string& full) {
  using R = Result<PlantSpec, SimError>;
  PlantSpec s;
  s.text = full;
  std::string text = full;
  const std::string realistic = "realistic";
  if (text.compare(0, realistic.size(), realistic) == 0) {
    s.profile = PlantProfile::realistic;
    text = text.size() == realistic.size() ? "nominal" : text[realistic.size()] == '+' ? text.substr(realistic.size() + 1) : text;
    if (text == "realistic" || text.compare(0, realistic.size(), realistic) == 0)
      return R::failure(SimError::bad_option, "PlantSpec", "'" + full + "' is not realistic, realistic+sampled or realistic+scaled:NAME=F,...");
  }
  if (text == "nominal") return R::success(s);
  if (text == "sampled") {
    s.kind = PlantSpec::Kind::sampled;
    return R::success(s);
  }
  const std::string scaled = "scaled:", box = "box:";
  const bool is_box = text.compare(0, box.size(), box) == 0;
  if (!is_box && text.compare(0, scaled.size(), scaled) != 0)
    return R::failure(SimError::bad_option, "PlantSpec",
                      "'" + full + "' is not one of nominal, sampled, scaled:NAME=F,..., box:NAME=E,... (each may follow 'realistic+')");
  s.kind = is_box ? PlantSpec::Kind::box : PlantSpec::Kind::scaled;
  const std::string& prefix = is_box ? box : scaled;
  std::string rest = text.substr(prefix.size());
  if (rest.empty())
    return R::failure(SimError::bad_option, "PlantSpec", "'" + text + "' lists no " + (is_box ? "error" : "factor") + " after '" + prefix + "'");
  size_t pos = 0;
  std::vector<std::string> seen;
  while (pos <= rest.size()) {
    const size_t comma = rest.find(',', pos);
    const std::string item = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      return R::failure(SimError::bad_option, "PlantSpec", "'" + item + "' in '" + text + "' is not NAME=" + (is_box ? "ERROR" : "FACTOR"));
    const std::string name = item.substr(0, eq), val = item.substr(eq + 1);
    double f = 0;  // decimal, as every number of the tools (README "Bad input")
    const auto parsed = std::from_chars(val.data(), val.data() + val.size(), f, std::chars_format::general);
    const bool number = !val.empty() && parsed.ec == std::errc() && parsed.ptr == val.data() + val.size() && std::isfinite(f);
    if (!is_box && (!number || f <= 0))
      return R::failure(SimError::bad_option, "PlantSpec", "factor '" + val + "' for " + name + " must be a finite number > 0");
    if (is_box && (!number || f < 0 || f > 0.5))
      return R::failure(SimError::bad_option, "PlantSpec",
                        "error '" + val + "' for " + name + " must be a relative error in [0, 0.5] (0.10 is 10 %)");
    for (const std::string& n : seen)
      if (n == name || (n.size() == 2 && name.compare(0, 2, n) == 0) || (name.size() == 2 && n.compare(0, 2, name) == 0))
        return R::failure(SimError::bad_option, "PlantSpec", "'" + name + "' in '" + text + "' is given twice (with '" + n + "')");
    static const char* const names[7] = {"m3", "zz1", "zz2", "fs1", "fs2", "fv1", "fv2"};
    DynamicParams& d = is_box ? s.errors : s.factors;
    double* vals[7] = {&d.m3, &d.zz1, &d.zz2, &d.fs1, &d.fs2, &d.fv1, &d.fv2};
    bool known = false;
    for (int i = 0; i < 7; ++i)
      if (name == names[i] || (name.size() == 2 && i > 0 && name.compare(0, 2, names[i], 2) == 0)) {
        *vals[i] = f, known = true;
        if (is_box && f > 0) s.group[static_cast<size_t>(i)] = s.groups;
      }
    if (!known)
      return R::failure(SimError::bad_option, "PlantSpec",
                        "unknown parameter '" + name + "' (m3, zz1, zz2, fs1, fs2, fv1, fv2, zz, fs, fv)");
    seen.push_back(name);
    if (is_box && f > 0) ++s.groups;
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return R::success(s);
}

Robot make_plant(const Robot& nominal, const PlantSpec& spec, std::uint64_t seed, long trial) {
  Robot r = nominal;
  DynamicParams& d = r.dynamics;
  DynamicParams f = spec.factors;
  if (spec.kind == PlantSpec::Kind::box) {  // a corner, or a point inside the box
    double u[7] = {0, 0, 0, 0, 0, 0, 0};
    if (trial < spec.corners()) {
      for (int g = 0; g < spec.groups; ++g) u[g] = (trial >> g) & 1 ? 1.0 : -1.0;
    } else {
      // Its own stream, apart from the one trial_options() draws the sensor noise's seed from.
      Rng g = Rng::stream(Rng::stream(seed, 0x626f78ull).next(), static_cast<std::uint64_t>(trial));
      for (int k = 0; k < spec.groups; ++k) u[k] = g.uniform(-1.0, 1.0);
    }
    const DynamicParams& e = spec.errors;
    const double err[7] = {e.m3, e.zz1, e.zz2, e.fs1, e.fs2, e.fv1, e.fv2};
    double* fac[7] = {&f.m3, &f.zz1, &f.zz2, &f.fs1, &f.fs2, &f.fv1, &f.fv2};
    for (int i = 0; i < 7; ++i) {
      const int grp = spec.group[static_cast<size_t>(i)];
      *fac[i] = grp < 0 ? 1.0 : 1.0 + err[i] * u[grp];
    }
  }
  if (spec.kind == PlantSpec::Kind::scaled || spec.kind == PlantSpec::Kind::box) {
    d.m3 *= f.m3, d.zz1 *= f.zz1, d.zz2 *= f.zz2, d.fs1 *= f.fs1, d.fs2 *= f.fs2, d.fv1 *= f.fv1, d.fv2 *= f.fv2;
    r.friction.fs_static1 *= f.fs1, r.friction.fs_static2 *= f.fs2;
  } else if (spec.kind == PlantSpec::Kind::sampled) {
    Rng g = Rng::stream(seed, static_cast<std::uint64_t>(trial));
    const DynamicParams& u = nominal.uncertainty;
    double* vals[7] = {&d.m3, &d.zz1, &d.zz2, &d.fs1, &d.fs2, &d.fv1, &d.fv2};
    const double sig[7] = {u.m3, u.zz1, u.zz2, u.fs1, u.fs2, u.fv1, u.fv2};
    for (int i = 0; i < 7; ++i) *vals[i] += sig[i] * g.normal3();
    Geometry& ge = r.geometry;
    const Geometry& p = nominal.precision;
    ge.a += p.a * g.normal3(), ge.l1 += p.l1 * g.normal3(), ge.l2 += p.l2 * g.normal3();
    ge.l3 += p.l3 * g.normal3(), ge.l4 += p.l4 * g.normal3();
    // Drawn after the rest, so that the plants of a seed keep every earlier parameter.
    FrictionParams& fr = r.friction;
    const FrictionParams& fu = nominal.friction_uncertainty;
    fr.fs_static1 = std::max(fr.fs_static1 + fu.fs_static1 * g.normal3(), d.fs1);
    fr.fs_static2 = std::max(fr.fs_static2 + fu.fs_static2 * g.normal3(), d.fs2);
    fr.stribeck_velocity = std::max(0.0, fr.stribeck_velocity + fu.stribeck_velocity * g.normal3());
  }
  return r;
}

SimOptions trial_options(const SimOptions& options, std::uint64_t seed, long trial) {
  SimOptions o = options;
  o.noise_seed = Rng::stream(seed, static_cast<std::uint64_t>(trial)).next();  // trial i's sensor noise
  return o;
}

Interval wilson_interval(long k, long n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Result<void, SimError> validate_trials(long trials, int jobs) {
  using R = Result<void, SimError>;
  if (trials < 1 || trials > kMaxTrials)
    return R::failure(SimError::bad_option, "trials", std::to_string(trials) + " must be in 1..10^6");
  if (jobs < 1) return R::failure(SimError::bad_option, "jobs", std::to_string(jobs) + " must be >= 1");
  return R::success();
}

Result<TrialsSummary, SimError> run_trials(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref,
                                           const SimOptions& options, long trials, std::uint64_t seed, int jobs,
                                           const ProgressCallback<TrialsProgress>& progress) {
  using R = Result<TrialsSummary, SimError>;
  if (Result<void, SimError> v = validate(options); !v.ok()) return R::failure(v.error);
  if (Result<void, SimError> v = validate_trials(trials, jobs); !v.ok()) return R::failure(v.error);
  if (Result<void, SimError> v = validate_length(ref, options, false); !v.ok()) return R::failure(v.error);
  const auto start = std::chrono::steady_clock::now();
  TrialsSummary s;
  s.trials = trials;
  s.reports.resize(static_cast<size_t>(trials));
  s.plant_dynamics.resize(static_cast<size_t>(trials));
  s.plant_geometry.resize(static_cast<size_t>(trials));
  std::atomic<long> next{0}, done{0}, passed{0};  // the last two only with progress
  ProgressClock clock;
  auto worker = [&](bool caller) {
    for (long i; (i = next.fetch_add(1)) < trials;) {
      const Robot plant = make_plant(model, spec, seed, i);
      s.plant_dynamics[static_cast<size_t>(i)] = plant.dynamics;
      s.plant_geometry[static_cast<size_t>(i)] = plant.geometry;
      SimReport& r = s.reports[static_cast<size_t>(i)];
      r = simulate(model, plant, ref, trial_options(options, seed, i)).value;  // validated above
      if (progress) {
        passed.fetch_add(r.validated ? 1 : 0, std::memory_order_relaxed);
        const long d = done.fetch_add(1, std::memory_order_relaxed) + 1;
        if (double now = 0; caller && clock.due(progress.period, now))
          progress.call(TrialsProgress{d, trials, passed.load(std::memory_order_relaxed), now});
      }
    }
  };
  const int nthreads = static_cast<int>(std::max(1L, std::min<long>(jobs, trials)));
  std::vector<std::thread> pool;
  for (int j = 1; j < nthreads; ++j) pool.emplace_back(worker, false);
  worker(true);
  for (auto& t : pool) t.join();
  for (const SimReport& r : s.reports) {
    s.successes += r.validated;
    ++s.failures[static_cast<size_t>(r.failure)];
    for (int p = 0; p < kVerdictParts; ++p) s.passed[static_cast<size_t>(p)] += r.part[p];
    TrialsSummary::MonitorCounts& m = s.monitor;
    for (const SimReport::MonitorRecord& pr : r.passages) {
      ++m.passages;
      if (pr.passage.outcome == PassageOutcome::ambiguous) ++m.ambiguous;
      else if (pr.correct()) ++m.correct;
      else ++m.wrong;
      m.max_latency = std::max(m.max_latency, pr.passage.t_decided - pr.plant_closest);
    }
    m.alarms += r.alarm;
    // A failed crossing the monitor could see: the run went on (a diverged law or a plant that
    // left the workspace stops the run, and the host sees that without a monitor).
    const bool failed = !r.crossed && r.stop_time < 0;
    m.failed_trials += failed;
    m.missed_failures += failed && !r.alarm;
    m.crossed_trials += r.crossed;
    m.false_alarms += r.crossed && r.alarm;
    if (const EnergyAudit& e = r.energy; e.available) {
      ++s.energy.audited;
      s.energy.with_jumps += e.jumps > 0;
      const double work = std::abs(e.actuator_work) + std::abs(e.friction_work) + std::abs(e.other_work);
      const double residual = std::max(e.max_residual, std::abs(e.residual()));
      if (work > 0) s.energy.max_relative_residual = std::max(s.energy.max_relative_residual, residual / work);
      s.energy.unresolved_steps += e.unresolved_steps;
    }
  }
  for (int p = 0; p < kVerdictParts; ++p) s.part_ci[static_cast<size_t>(p)] = wilson_interval(s.passed[static_cast<size_t>(p)], trials);
  TrialsSummary::MonitorCounts& m = s.monitor;
  m.wrong_ci = wilson_interval(m.wrong, m.passages), m.ambiguous_ci = wilson_interval(m.ambiguous, m.passages);
  m.missed_ci = wilson_interval(m.missed_failures, m.failed_trials);
  m.false_alarm_ci = wilson_interval(m.false_alarms, m.crossed_trials);
  s.rate = trials > 0 ? static_cast<double>(s.successes) / trials : 0.0;
  s.ci = wilson_interval(s.successes, trials);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress.call(TrialsProgress{trials, trials, s.successes, s.seconds});
  return R::success(std::move(s));
}

}  // namespace fivebar
