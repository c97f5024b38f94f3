// Simulator outputs: the time-series log (CSV) and the verdict report (YAML). README
// "Simulation log" and "Simulation report" document both.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <fivebar/sim/trials.hpp>

namespace fivebar::report {

inline constexpr const char* kSimLogColumns =
    "t,x_des,y_des,x,y,q1_des,q2_des,q1,q2,e_q1,e_q2,e_cart,tau1_cmd,tau2_cmd,tau1,tau2,cond_a,model,assembly,"
    "assembly_des";
// One header line, one row per sensing period, %.17g numbers, '\n' endings.
void write_sim_log(std::ostream& os, const std::vector<SimLogRow>& rows);

struct SimRunInfo {
  std::string version, trajectory, robot_file;
  Robot model;         // the controller's (nominal) robot
  PlantSpec plant;
  SimOptions options;
  std::uint64_t seed = 1;
  int jobs = 1;
  long trial = 0;      // the trial a single sampled replay is (--trial)
};

// format: fivebar-sim-report. `single` for one replay (with its plant), or `trials` for a Monte
// Carlo (aggregate, then one row per trial). An emitter error sets os's badbit.
void write_sim_report(std::ostream& os, const SimRunInfo& info, const SimReport* single, const Robot* single_plant,
                      const TrialsSummary* trials);

}  // namespace fivebar::report
