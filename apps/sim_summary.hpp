// One-line human verdicts of the simulator, shared by fivebar-sim and fivebar-plan --simulate.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

#include <fivebar/sim/trials.hpp>

namespace fivebar::cli {

inline std::string verdict_line(const SimReport& r, const SimOptions& o) {
  char buf[640];
  const char* word = r.validated ? "VALIDATED" : "NOT VALIDATED";
  std::string why;
  if (!r.validated) {
    why = std::string(" (") + to_string(r.failure);
    if (!r.stop_reason.empty()) why += ": " + r.stop_reason + " at t = " + std::to_string(r.stop_time) + " s";
    why += ")";
  }
  std::snprintf(buf, sizeof buf,
                "%s%s: crossings %d of %d planned, assembly %+d (planned %+d), final error %.3f mm (tol %.3g mm), "
                "peak |tau| cmd %.3g/%.3g applied %.3g/%.3g N·m, %d/%d steps saturated, rms joint error %.3g mrad, "
                "reduced model %.3f s",
                word, why.c_str(), r.plant_crossings, r.planned_crossings, r.final_assembly, r.planned_final_assembly,
                r.final_error * 1e3, o.tolerance * 1e3, r.peak_commanded.x(), r.peak_commanded.y(), r.peak_applied.x(),
                r.peak_applied.y(), r.saturated_steps, r.control_steps, r.rms_joint_error * 1e3, r.time_reduced);
  std::string line = buf;
  for (int p = 0; p < kVerdictParts; ++p)
    line += std::string(p ? ", " : "; ") + to_string(static_cast<VerdictPart>(p)) + (r.part[p] ? " yes" : " no");
  if (r.over_velocity || r.over_speed || r.out_of_range) {  // README "Limits", on the true plant
    std::snprintf(buf, sizeof buf, " (the plant%s%s%s)", r.over_velocity ? " exceeds a joint velocity limit" : "",
                  r.over_speed ? (r.over_velocity ? ", the task speed limit" : " exceeds the task speed limit") : "",
                  r.out_of_range ? (r.over_velocity || r.over_speed ? ", leaves a joint range" : " leaves a joint range") : "");
    line += buf;
  }
  // The crossing monitor (README "Crossing monitor"): its decisions, from the encoders alone.
  std::string mon;
  for (const SimReport::MonitorRecord& m : r.passages) {
    std::snprintf(buf, sizeof buf, "%s%s at %.3f s", mon.empty() ? "" : ", ", to_string(m.passage.outcome), m.passage.t_decided);
    mon += buf;
  }
  line += "; monitor: " + (mon.empty() ? std::string("no passage") : mon) + (r.alarm ? ", ALARM" : "");
  return line;
}

inline std::string trials_line(const TrialsSummary& t, int jobs) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s: %ld/%ld validated (%.1f %%, Wilson 95 %% [%.1f, %.1f] %%) in %.2f s on %d job(s)",
                t.successes == t.trials ? "VALIDATED" : "NOT VALIDATED", t.successes, t.trials, 100 * t.rate,
                100 * t.ci.lo, 100 * t.ci.hi, t.seconds, jobs);
  std::string s = buf;
  std::string f;
  for (size_t i = 1; i < t.failures.size(); ++i)
    if (t.failures[i] > 0) f += std::string(f.empty() ? "" : ", ") + to_string(static_cast<SimFailure>(i)) + " " + std::to_string(t.failures[i]);
  for (int p = 0; p < kVerdictParts; ++p) {
    const size_t i = static_cast<size_t>(p);
    std::snprintf(buf, sizeof buf, "%s %s %ld (%.1f %%, [%.1f, %.1f])", p ? "," : ";", to_string(static_cast<VerdictPart>(p)),
                  t.passed[i], 100.0 * t.passed[i] / std::max(1L, t.trials), 100 * t.part_ci[i].lo, 100 * t.part_ci[i].hi);
    s += buf;
  }
  if (!f.empty()) s += "; failures: " + f;
  const TrialsSummary::MonitorCounts& m = t.monitor;
  std::snprintf(buf, sizeof buf,
                "; monitor: %ld passages, %ld wrong, %ld ambiguous; %ld of %ld failed crossings missed, %ld false alarms",
                m.passages, m.wrong, m.ambiguous, m.missed_failures, m.failed_trials, m.false_alarms);
  s += buf;
  if (t.energy.audited > 0) {  // the plants' energy accounts (docs/simulation.md, "Energy audit")
    std::snprintf(buf, sizeof buf, "; energy: %ld of %ld runs with a jump, balance within %.1e of the work",
                  t.energy.with_jumps, t.energy.audited, t.energy.max_relative_residual);
    s += buf;
  }
  return s;
}

}  // namespace fivebar::cli
