// Problem files for batch runs (README "Problem files"): YAML with file-wide defaults and a list
// of problems, or CSV for the simple case. Strict: unknown keys, duplicate ids and bad values are
// errors naming the file, the line and the problem.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fivebar/planner/plan.hpp>

namespace fivebar::io {

struct ProblemFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BatchProblem {
  std::string id;           // [A-Za-z0-9_.-]+, unique: names the output file
  PlanRequest request;
  bool singular_auto = false;  // "singular: auto" (chosen along the locus by the optimiser)
  double rate = 0.0;        // output rate (Hz); 0: the robot's control rate
  // Optimiser (README "Optimised crossings"); empty objective: the closed form.
  std::string optimize;        // torque | peak | time
  std::string solver = "ipopt";  // ipopt | nlopt
  double torque_limit = -1.0;  // N·m; < 0: the robot's
  bool free_ts = false;
  int max_iter = 300;
  int line = 0;             // line of the problem in its file
};

// .yaml/.yml or .csv by extension. Throws ProblemFileError.
std::vector<BatchProblem> load_problems(const std::string& path);

// A YAML problem file that load_problems reads back exactly (17 significant digits).
void write_problems_yaml(std::ostream& os, const std::vector<BatchProblem>& problems, const std::string& comment);
// The CSV form (id, poses, t_cross, duration).
void write_problems_csv(std::ostream& os, const std::vector<BatchProblem>& problems);

}  // namespace fivebar::io
