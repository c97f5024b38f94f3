// Robust crossings (README "Robust crossings", docs/robust.md): a crossing designed for its
// probability of success on the robots the identification allows, not for the nominal model.
//
// design_robust(robot, request, plan_options, options) searches t_s / t_f, optionally t_f and the
// crossing point along the Type 2 locus, the polynomial's free coefficients and the multi-model
// law's cond(A) threshold. Every candidate is planned and path-checked, then replayed in closed
// loop on the same in-sample plants (common random numbers: the plants and the sensor noise of
// trial i are the same for every candidate). The search maximises a graded score that is
// continuous across the verdict's boundaries; the chosen design and the closed form are then
// certified on a fresh, independent sample, and only the certified figures are the result.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fivebar/io/yaml_out.hpp>
#include <fivebar/model/progress.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/pipeline/failure.hpp>
#include <fivebar/sim/trials.hpp>

namespace fivebar::pipeline {

// Where the search is: evaluations so far, the best in-sample score and the closed form's (graded,
// 0..1, see RobustSummary::score_best), the stage (1: space-filling scan, 2: BOBYQA) and the time.
struct RobustProgress {
  int evaluations = 0, stage = 1;
  double best = 0.0, closed_form = 0.0;
  double seconds = 0.0;
};

// Ceres-style options; every field has a documented default.
struct RobustOptions {
  long trials = 200;                  // in-sample plants per candidate, 20..10^5
  PlantSpec plants = [] { PlantSpec s; s.kind = PlantSpec::Kind::sampled; s.text = "sampled"; return s; }();
  PlantProfile profile = PlantProfile::ideal;  // the replay's plant and sensing (sim/trials.hpp)
  // s of wall time for the whole design, (0, 86400]: the search stops early enough for the
  // certification, whose time is estimated from the closed form's in-sample replay, but keeps at
  // least 20 % of the budget (on a slow machine the whole takes longer; the summary says so).
  double budget = 60.0;
  // Candidates replayed (the two closed forms included), 2..10^6. The scan is a fixed count; with
  // a budget that does not bind (stop is not "budget"), the result is the same on every machine
  // and for any `jobs`.
  int max_evaluations = 150;
  std::uint64_t seed = 1;             // of the in-sample plants
  long certify_trials = 1000;         // fresh plants for the certification, 1000..10^6
  std::optional<std::uint64_t> certify_seed;  // none: derived from seed (never equal to it)
  int jobs = 1;                       // threads for the trials (results do not depend on it)
  int degree = 0;                     // 0: the planner's default + 2 (3 free coefficients per axis)
  double sigma_min = 0.15, sigma_max = 0.85;  // bounds of t_s / t_f, 0 < min < max < 1
  // Bounds of t_f (s). Both 0: t_f is the request's duration, not searched.
  double duration_min = 0.0, duration_max = 0.0;
  bool singular_auto = false;         // also search the crossing point along the locus (wp-zero only)
  // Bounds of the cond(A) threshold (searched on a log scale). Both 0: the robot's threshold / 3
  // .. × 3, within the robot file's range.
  double cond_min = 0.0, cond_max = 0.0;
  bool free_coefficients = true;      // also search the free coefficients (degree > the default)
  ProgressCallback<RobustProgress> progress;
};
// The range rules of the options (kind bad_input, field "RobustOptions::trials", ...), and against
// the request (t_s / t_f bounds that hold the request's own ratio are not required).
Result<void, Failure> validate(const RobustOptions& options);

// One design replayed on one sample: how many trials passed each verdict part and validated, with
// Wilson 95 % intervals; the graded score (in-sample only; 0 otherwise).
struct DesignRates {
  long trials = 0, validated = 0;
  long crossed_safe = 0;                     // crossed ∧ safe: the search's first criterion
  std::array<long, kVerdictParts> passed{};  // crossed, accurate, safe, effort
  std::array<Interval, kVerdictParts> ci{};
  Interval validated_ci;
  double score = 0.0;
  double peak_torque = 0.0;  // N·m, the largest applied |τ| over the trials
};

// A point of the design space.
struct RobustDesign {
  double t_cross = 0.0, duration = 0.0;  // s
  Vec2 singular = Vec2::Zero();          // m, the crossing point
  double cond_threshold = 0.0;
  int degree = 0;
  std::vector<double> z;                 // free coefficients (problems/design.hpp), empty: the closed form
};

struct RobustSummary {
  // What was searched, on what.
  std::string plants, profile;         // PlantSpec text, "ideal" / "realistic"
  long trials = 0, certify_trials = 0, corners = 0;  // corners: of a box, counted in both samples
  std::uint64_t seed = 0, certify_seed = 0;
  int variables = 0;
  // The search.
  int evaluations = 0, infeasible = 0;  // candidates replayed; refused by the planner or checker
  double seconds = 0.0, certify_seconds = 0.0;  // wall times of the search and of the certification
  double budget = 0.0;                            // s, RobustOptions::budget
  bool converged = false;               // BOBYQA stopped on its tolerance, not the budget or the count
  // "converged" (step below 1e-3), "plateau" (the score stopped changing: every in-sample trial
  // validates near the point), "budget", "evaluations", or why BOBYQA could not run.
  std::string stop;
  // In-sample (never the result): the closed form and the best candidate. The graded score, mean
  // over the trials of s/2 with s = 2 validated, 1 + exp(-(e - tol)/tol) crossed and safe with final
  // error e above the tolerance, exp(-m/5 mm) not crossed but safe with smallest alignment margin m,
  // 0 unsafe: continuous where a trial turns from one verdict into the next.
  DesignRates in_sample_closed_form, in_sample_best;
  DesignRates in_sample_candidate;  // the candidate's, when there is one (certified)
  // Certified on the fresh sample (the same plants for both). A candidate is one that dominated the
  // closed form in-sample: no fewer plants crossed and safe, no fewer validated, more of one.
  DesignRates certified_closed_form, certified_candidate;
  bool certified = false;        // a candidate was certified (certified_candidate measured)
  // The paired comparison on the certification plants (exact one-sided sign test, McNemar): plants
  // the candidate brings home that the closed form does not (gained) and the reverse (lost), on the
  // deciding measure (crossed ∧ safe, or validated where those tie), and its p-value.
  long gained = 0, lost = 0;
  double p_value = 1.0;
  // The output is the candidate (a certified gain): no fewer plants crossed and safe and no fewer
  // validated than the closed form on the certification plants, more of one, at p < 0.05.
  bool improved = false;
  std::string message;           // the outcome in words
  RobustDesign closed_form, candidate, chosen;  // chosen: candidate if improved, else closed_form
  std::string brief() const;         // one line
  std::string full_report() const;   // several lines
};

struct RobustResult {
  Plan plan;              // the output: the robust design's plan, or the closed form's
  double cond_threshold;  // the threshold it is to be replayed with
  RobustSummary summary;
};

// Refused (bad_input) for bad options or a request the planner refuses; when no candidate but the
// closed form is feasible the result is the closed form, with a summary that says so.
Result<RobustResult, Failure> design_robust(const Robot& robot, const PlanRequest& request,
                                            const PlanOptions& plan_options, const RobustOptions& options);

// P(X >= gained) for X ~ Binomial(discordant, 1/2): the one-sided exact sign test (McNemar) of
// the certification's paired comparison; exact for any size (computed in logarithms).
double sign_test(long gained, long discordant);

// The trajectory YAML's `robustness` block (README "YAML output").
void emit_robustness(io::YamlOut& y, const RobustSummary& summary);

}  // namespace fivebar::pipeline
