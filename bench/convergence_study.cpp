// The convergence study behind README "Friction and the integration step": over generated
// crossings, each replayed on its own sampled plant with the multi-model law, the default RK4 step
// against a 10× finer one, per plant friction model and profile. Prints Markdown.
// Usage: convergence_study [--problems N] [--only tanh|coulomb|stribeck|realistic]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

int main(int argc, char** argv) {
  long problems = 200;
  const char* only = nullptr;
  const std::vector<int> tanh_steps = {1, 2, 4};
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--problems")) problems = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--only")) only = argv[++i];
  }
  const Robot r = bench::bundled();
  std::vector<ReferenceTrajectory> refs;
  for (const PlanRequest& rq : generate_problems(r, problems, 7)) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    if (p.ok()) refs.push_back(ReferenceTrajectory::from_trajectory(p.value.trajectory));
  }
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  std::printf("%zu crossings (generate_problems seed 7), trial i on sampled plant i (seed 1), multi-model law\n\n", refs.size());
  std::printf("| plant friction, profile | RK4 step | reference step | verdicts differ | parts differ | max |Δ final error| | median |Δ| | 90 %% | 99 %% | within 10 µm |\n|---|---|---|---|---|---|---|---|---|---|\n");
  struct Case {
    const char* name;
    PlantProfile profile;
    FrictionModel friction;
    int substeps;
  };
  std::vector<Case> cases;
  for (int s : tanh_steps) cases.push_back({"tanh 0.05 (ideal)", PlantProfile::ideal, FrictionModel::tanh, s});
  for (int s : {1, 2, 4}) {
    cases.push_back({"coulomb (ideal sensing)", PlantProfile::ideal, FrictionModel::coulomb, s});
    cases.push_back({"stribeck (ideal sensing)", PlantProfile::ideal, FrictionModel::stribeck, s});
    cases.push_back({"realistic", PlantProfile::realistic, FrictionModel::coulomb, s});
  }
  for (const Case& c : cases) {
    if (only && std::strncmp(c.name, only, std::strlen(only)) != 0) continue;
    SimOptions o = with_profile(sim_options(r), c.profile);
    o.plant_friction = c.friction;
    long verdicts = 0, parts = 0;
    std::vector<double> d;
    for (size_t i = 0; i < refs.size(); ++i) {
      const Robot plant = make_plant(r, sampled, 1, static_cast<long>(i));
      o.noise_seed = i;
      o.substeps = c.substeps;
      const SimReport a = simulate(r, plant, refs[i], o).value;
      o.substeps = 10 * c.substeps;
      const SimReport b = simulate(r, plant, refs[i], o).value;
      verdicts += a.validated != b.validated || a.failure != b.failure;
      bool pd = false;
      for (int p = 0; p < kVerdictParts; ++p) pd |= a.part[p] != b.part[p];
      parts += pd;
      d.push_back(std::abs(a.final_error - b.final_error));
    }
    std::sort(d.begin(), d.end());
    const long within = std::count_if(d.begin(), d.end(), [](double x) { return x <= 1e-5; });
    std::printf("| %s | %.3g ms | %.3g ms | %ld/%zu | %ld/%zu | %.2g m | %.2g m | %.2g m | %.2g m | %ld/%zu |\n", c.name,
                1e3 / (o.sensing_rate * c.substeps), 1e3 / (o.sensing_rate * 10 * c.substeps), verdicts, refs.size(), parts,
                refs.size(), d.back(), d[d.size() / 2], d[d.size() * 9 / 10], d[std::min(d.size() - 1, d.size() * 99 / 100)],
                within, d.size());
    std::fflush(stdout);
  }
}
