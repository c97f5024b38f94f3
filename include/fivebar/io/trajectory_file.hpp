// Trajectory files: CSV (one header line, SI units) and YAML (the plan's metadata plus the same
// samples), strict reading of either, and atomic writing (temporary file + rename).
#pragma once

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fivebar/model/robot.hpp>
#include <fivebar/planner/crossing_polynomial.hpp>
#include <fivebar/planner/plan.hpp>

namespace fivebar::io {

// Any problem reading or writing a trajectory file. what() reads "<path>:<line>: <reason>"
// (":<line>" left out when no line applies, e.g. an unreadable file).
struct TrajectoryFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Exact column order of the CSV and of the YAML samples rows (SI units: s, m, m/s, m/s², rad,
// rad/s, rad/s², N·m; cond_a dimensionless; model 1 = full eq. 15, 2 = reduced eq. 16).
inline constexpr const char* kCsvColumns =
    "t,x,y,xd,yd,xdd,ydd,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,cond_a,model";

// Header line kCsvColumns, then one line per sample, '\n' line endings, no quoting. Doubles are
// printed as %.17g (locale-independent; they round-trip bit-exactly), model as the integer 1 or 2.
// cond_a is "inf" where A is exactly singular.
void write_csv(std::ostream& os, const std::vector<Sample>& samples);

struct TrajectoryMeta {
  std::string robot_file;  // path the robot was loaded from
  Robot robot;
  Plan plan;
  std::string version;     // fivebar-plan version that wrote the file
};

// YAML document: format: fivebar-trajectory, version, robot, request, polynomial, crossing,
// check, peaks (max |.| over the samples of tau1, tau2, q1d, q2d), columns (the kCsvColumns
// list) and samples (one flow sequence per sample, in column order). Doubles carry 17
// significant digits and round-trip bit-exactly.
void write_yaml(std::ostream& os, const TrajectoryMeta& meta, const std::vector<Sample>& samples);
// The same with the top-level keys of the YAML mapping `extra_yaml` (e.g. the optimiser's
// "optimization" block) written after `check`; an empty string adds nothing.
void write_yaml(std::ostream& os, const TrajectoryMeta& meta, const std::vector<Sample>& samples,
                const std::string& extra_yaml);

struct LoadedTrajectory {
  std::vector<Sample> samples;
  bool has_joint_columns = false;   // q1, q2, q1d, q2d, q1dd, q2dd present
  bool has_torque_columns = false;  // tau1, tau2, cond_a, model present
  bool has_polynomial = false;      // YAML with a polynomial block
  CrossingPolynomial poly;          // when has_polynomial
  double t_cross = 0.0;             // YAML crossing.time, else request.t_cross; 0 if unknown (CSV)
  int start_assembly = 0, end_assembly = 0;  // YAML crossing block; 0 if unknown
};

// Reads a trajectory file; the format is chosen by extension (.csv, .yaml, .yml; any case).
//
// CSV: the first line names the columns, in any order. Required: t,x,y,xd,yd,xdd,ydd. Optional
// groups, all or none of each: q1,q2,q1d,q2d,q1dd,q2dd and tau1,tau2,cond_a,model. Fields may be
// padded with spaces; LF or CRLF endings; trailing blank lines are ignored. Absent columns leave
// the Sample's defaults.
// YAML: keys format (= fivebar-trajectory), version, columns and samples are required;
// polynomial, crossing and request are optional but checked when present. Other keys are ignored.
//
// Both: every value a finite number (cond_a may also be +inf), model 1 or 2, time strictly
// increasing, at least 2 samples. Throws TrajectoryFileError naming file, line and reason.
LoadedTrajectory read_trajectory(const std::string& path);

// Writes `path` via a temporary file in the same directory (path + ".tmp.<pid>"), flushed to
// disk, then rename(): on any failure no temporary is left behind and an existing file at `path`
// is untouched. An exception from `writer` is rethrown after removing the temporary. Throws
// TrajectoryFileError when the temporary cannot be created (directory missing or not writable),
// written, or renamed. durable = false skips the fsync calls (batch runs: the rename still never
// exposes a partial file to other processes; after a power loss --resume checks what it keeps).
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer, bool durable = true);

}  // namespace fivebar::io
