// Trajectory files (README "CSV columns", "YAML output"): CSV (one header line, SI units) and YAML
// (the trajectory's metadata plus the same samples), and strict reading of either.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <fivebar/io/error.hpp>
#include <fivebar/io/yaml_out.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar::io {

enum class TrajectoryFormat { csv, yaml };
inline const char* to_string(TrajectoryFormat f) { return f == TrajectoryFormat::yaml ? "yaml" : "csv"; }
inline std::optional<TrajectoryFormat> parse_trajectory_format(std::string_view s) {
  if (s == "csv") return TrajectoryFormat::csv;
  if (s == "yaml") return TrajectoryFormat::yaml;
  return std::nullopt;
}
// The format of a file name by its extension, in any case: .csv, .yaml or .yml; none otherwise.
std::optional<TrajectoryFormat> trajectory_format_of(const std::string& path);

// Exact column order of the CSV and of the YAML samples rows (SI units: s, m, m/s, m/s², rad,
// rad/s, rad/s², N·m; k the sample index, t = k / rate; cond_a dimensionless; model 1 = full
// eq. 15, 2 = reduced eq. 16). tau1, tau2 are the total feedforward torques; tau1_friction,
// tau2_friction their friction part Fv q̇ + Fs tanh(q̇ / coulomb_smoothing) (README "CSV columns").
inline constexpr const char* kCsvColumns =
    "k,t,x,y,xd,yd,xdd,ydd,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction,cond_a,model";
inline constexpr int kCsvColumnCount = 20;

// A choice of CSV columns, in the order they are written (indices into kCsvColumns).
struct CsvColumns {
  std::array<signed char, kCsvColumnCount> index{};
  int count = 0;
  static CsvColumns all();
  std::string header() const;  // the names joined with ','
};
// "all" (kCsvColumns), "joints" (k, t and the joint columns: q, q̇, q̈, tau, tau_friction),
// "task" (k, t and x, ẋ, ẍ) or a comma-separated list of column names, each at most once. Failure
// field "columns", the message names the unknown or repeated column.
Result<CsvColumns, IoFailure> parse_csv_columns(std::string_view text);

// The most samples a trajectory file may hold, the most the planner writes (pipeline::kMaxSamples):
// a reader holds them all, some 200 B each beside the text (README "Bad input").
inline constexpr size_t kMaxTrajectorySamples = 10'000'000;

// Header line, then one line per sample, '\n' line endings, no quoting. Doubles are printed as
// %.17g (locale-independent; they round-trip bit-exactly), k and model as integers. cond_a is
// "inf" where A is exactly singular.
void write_csv(std::ostream& os, const std::vector<Sample>& samples, const CsvColumns& columns = CsvColumns::all());

struct TrajectoryYamlMeta {
  std::string robot_file;  // the robot file as recorded (recorded_path: relative to the output)
  Robot robot;
  std::string version;     // version of the tool that wrote the file
  std::string robot_sha256;  // SHA-256 of the robot file's bytes ("" when it has none)
  double rate = 0;           // Hz, the sample rate (0: not recorded)
  // The multi-model law's cond(A) threshold the plan was designed for, when it is not the robot
  // file's (a robust design, README "Robust crossings"): written as controller.cond_threshold in
  // the YAML and the sidecar; fivebar-sim uses it unless --cond-threshold is given.
  std::optional<double> cond_threshold;
};

// Where write_yaml calls its `blocks` callback, for the keys that layers above io add (the plan's
// request before the polynomial, its check and the optimisation after the crossing).
enum class YamlSlot { after_robot, after_crossing };
using YamlBlocks = std::function<void(YamlOut&, YamlSlot)>;

// YAML document: format: fivebar-trajectory, version, robot, [rate], [controller], [after_robot], polynomial, crossing,
// [after_crossing], peaks (max |.| over the samples of tau1, tau2, q1d, q2d), columns (the
// kCsvColumns list) and samples (one flow sequence per sample, in column order). Doubles carry 17
// significant digits and round-trip bit-exactly. An emitter error sets os's badbit.
void write_yaml(std::ostream& os, const TrajectoryYamlMeta& meta, const Trajectory& trajectory,
                const std::vector<Sample>& samples, const YamlBlocks& blocks = {});

// The sidecar of a CSV (README "Trajectory metadata"): what its columns do not say, for a controller
// or a notebook, in <name>.meta.yaml beside <name>.csv: format fivebar-trajectory-meta, version,
// trajectory (the CSV's file name), columns, rows, rate, duration, ends (rest-acceleration or
// paper), robot {name, file, sha256}, working_mode, crossing {time, start_assembly, end_assembly},
// friction {model, fv, fs, coulomb_smoothing} (what tau*_friction hold).
std::string sidecar_path(const std::string& csv_path);
struct CsvSidecar {
  TrajectoryYamlMeta meta;      // robot (file as recorded, sha256), version, rate
  std::string trajectory_name;  // the CSV's file name
  CsvColumns columns = CsvColumns::all();
  long rows = 0;
  bool rest_acceleration = true;  // the ends (PlanRequest::rest_acceleration)
};
void write_csv_sidecar(std::ostream& os, const CsvSidecar& sidecar, const Trajectory& trajectory);
// A chain of crossings (planner/chain.hpp, docs/chains.md): the sidecar lists its crossings
// (time from the start, point, assembly signs before and after) and its vias (time, pose) in
// place of `crossing`; the planned assembly sequence is the crossings' signs in order.
struct CsvChainRecord {
  std::vector<Crossing> crossings;  // times from the chain's start
  std::vector<Vec2> points;         // the crossing points
  std::vector<double> via_times;    // s from the start
  std::vector<Vec2> vias;
};
void write_csv_sidecar(std::ostream& os, const CsvSidecar& sidecar, WorkingMode mode, double duration,
                       const CsvChainRecord& chain);
// Reads a sidecar into `into`: robot_file, robot_sha256, and working_mode when `into` has none;
// refused when it describes another CSV (its `trajectory` is not `csv_name`, or its `rows` is not
// the number of samples `into` holds), with both named. The failure names the file, the line and the key.
Result<void, IoFailure> read_csv_sidecar(const std::string& path, RecordedTrajectory& into, const std::string& csv_name = "");
// The same from text, `name` standing for the path in messages (no CSV to compare with).
Result<void, IoFailure> parse_csv_sidecar(const std::string& text, const std::string& name, RecordedTrajectory& into);

// The format of a trajectory text without a file name (a pipe): CSV if its first line starts with
// "t," or "k," (after a byte order mark), else YAML.
TrajectoryFormat sniff_trajectory_format(std::string_view text);

// Reads a trajectory file; the format is chosen by extension (trajectory_format_of), or, for a name
// without one (a pipe: <(cat t.csv)), by content: CSV if the first line starts with "t,", else
// YAML. `format_read`, if given, receives the format read.
//
// CSV: the first line names the columns, in any order. Required: t,x,y,xd,yd,xdd,ydd. Optional: k
// (whole numbers, increasing; else the row index), and groups, all or none of each:
// q1,q2,q1d,q2d,q1dd,q2dd; tau1,tau2,cond_a,model; tau1_friction,tau2_friction. Fields may be
// padded with spaces; LF or CRLF endings; trailing blank lines are ignored. Absent columns leave
// the Sample's defaults.
// YAML: keys format (= fivebar-trajectory), version, columns and samples are required; robot,
// request, polynomial, crossing, check, optimization and peaks are optional but checked when
// present (the robot as a robot file is, in the form write_yaml records; a polynomial must give
// every sample's x and y within 1e-9 m); they give RecordedTrajectory::exact and working_mode.
// Other keys, and a key given twice at any level, are refused.
//
// Both: every value a finite number (cond_a may also be +inf), model 1 or 2, time strictly
// increasing, at least 2 samples. The message names file, line and reason.
Result<RecordedTrajectory, IoFailure> read_trajectory(const std::string& path, TrajectoryFormat* format_read = nullptr);
// The same from text, `name` standing for the path in messages.
Result<RecordedTrajectory, IoFailure> parse_trajectory(const std::string& text, TrajectoryFormat format,
                                                       const std::string& name = "<text>");

}  // namespace fivebar::io
