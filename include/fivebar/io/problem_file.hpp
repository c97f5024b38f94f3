// Problem files for batch runs (README "Problem files"): YAML with file-wide defaults and a list of
// problems, or CSV for the simple case. This is the format only: keys, types, ids and lines. What
// the values mean, and their ranges, is the planner's and the optimiser's (validate()); the batch
// layer (pipeline/problems.hpp) turns each record into a problem and maps a refusal back to the
// file, the line and the key.
#pragma once

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fivebar/io/error.hpp>
#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/result.hpp>

namespace fivebar::io {

// The option keys a problem (or `defaults`) may set, and what each holds.
enum class ProblemValueType { number, integer, boolean, name };
struct ProblemKey {
  const char* key;
  ProblemValueType type;
};
inline constexpr ProblemKey kProblemKeys[] = {
    {"t_cross", ProblemValueType::number},      {"duration", ProblemValueType::number},
    {"criterion", ProblemValueType::name},      {"vanish", ProblemValueType::integer},
    {"degree", ProblemValueType::integer},      {"rest_acceleration", ProblemValueType::boolean},
    {"snap", ProblemValueType::boolean},        {"locus_tolerance", ProblemValueType::number},
    {"rate", ProblemValueType::number},         {"optimize", ProblemValueType::name},
    {"solver", ProblemValueType::name},         {"torque_limit", ProblemValueType::number},
    {"free_ts", ProblemValueType::boolean},     {"max_iter", ProblemValueType::integer},
    // README "Limits": one value for both joints, over the robot's own limits.
    {"joint_velocity_limit", ProblemValueType::number}, {"joint_acceleration_limit", ProblemValueType::number},
    {"task_speed_limit", ProblemValueType::number}};

// One option value as written, type-checked.
struct ProblemValue {
  ProblemValueType type = ProblemValueType::number;
  double number = 0.0;         // number; integer (an exact integer); boolean (0 or 1)
  std::string text;            // the name, for ProblemValueType::name (empty otherwise)
  int line = 0;                // where it was written
  bool from_defaults = false;  // written in the file's `defaults`
};

struct ProblemRecord {
  std::string id;  // [A-Za-z0-9_.-]+, unique ignoring case, not starting with '.' or "summary": names the output file
  int line = 0;    // line of the problem in its file
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();  // m
  bool singular_auto = false;                     // "singular: auto" (chosen by the optimiser)
  bool singular_segment = false;                  // no singular (YAML) or "segment" (CSV): where start -> end meets the locus
  Vec2 singular = Vec2::Zero();                   // m, when not auto
  // A chain of crossings (README "Problem files", docs/chains.md): `singular` given as a list of
  // points [[x1, y1], ...] in path order, with `via` (one fewer), and optionally `via_time` (one
  // per via) and `t_cross` (a list, one per crossing), times in s from the start. `singular`
  // above is then chain_singular[0]; a scalar `t_cross` of the defaults does not apply.
  bool chain = false;
  std::vector<Vec2> chain_singular, via;
  std::vector<double> via_time, chain_t_cross;
  // The options in effect, in kProblemKeys order: the file's defaults, overridden by the problem's.
  std::vector<std::pair<std::string, ProblemValue>> options;
  const ProblemValue* option(const std::string& key) const;
  // How messages name the value of `key`: "defaults.vanish" or "problem 'p1'.vanish".
  std::string where(const std::string& key) const;
};

// yaml-cpp holds a YAML file as nodes, ~70 bytes a byte: a YAML problem file may be 16 MiB (about
// 100 000 problems, ~1 GB while it loads); CSV problem files are read as text, at most 1 GiB.
inline constexpr size_t kMaxYamlProblemFileBytes = 16u << 20;

// .yaml/.yml or .csv by extension, in any case. Strict: unknown keys or columns, wrong types, duplicate
// ids are refused; the message reads "<path>:<line>: <where>: <reason>".
Result<std::vector<ProblemRecord>, IoFailure> read_problem_file(const std::string& path);
// The same from text (CSV or YAML), `name` standing for the path in messages.
Result<std::vector<ProblemRecord>, IoFailure> parse_problem_file(const std::string& text, bool csv,
                                                                 const std::string& name = "<text>");
namespace detail {
// The two YAML readers behind parse_problem_file(), for tests: the plain-form fast path (README
// "Problem files"; nullopt where it leaves the text to yaml-cpp, which includes every text the
// yaml-cpp reader refuses) and the yaml-cpp reader alone, its oracle.
std::optional<std::vector<ProblemRecord>> parse_plain_problems(std::string_view text);
Result<std::vector<ProblemRecord>, IoFailure> parse_problem_yaml_reference(const std::string& text,
                                                                           const std::string& name = "<text>");
}  // namespace detail

// A YAML problem file that read_problem_file reads back exactly (17 significant digits): id, start,
// singular (or auto), end, then the options of each record.
void write_problems_yaml(std::ostream& os, const std::vector<ProblemRecord>& problems, const std::string& comment);
// The CSV form: id, the poses, then one column per option key any record sets. A chain has no
// columns (its lists are YAML only): refused (invalid, naming the problem), nothing written.
Result<void, IoFailure> write_problems_csv(std::ostream& os, const std::vector<ProblemRecord>& problems);

}  // namespace fivebar::io
