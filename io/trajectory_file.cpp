#include <fivebar/io/trajectory_file.hpp>

#include <fivebar/io/path.hpp>

#include "io/file_error.hpp"
#include "io/robot_node.hpp"
#include "io/text.hpp"
#include "io/yaml_read.hpp"
#include "io/yaml_out_access.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

namespace fivebar::io {
namespace {

// What yaml-cpp may hold of a trajectory YAML (its samples aside when they are in the plain form).
constexpr size_t kMaxYamlBytes = 16u << 20;

// ---------------------------------------------------------------------------------------------
// Columns

enum Col {
  kK, kT, kX, kY, kXd, kYd, kXdd, kYdd,
  kQ1, kQ2, kQ1d, kQ2d, kQ1dd, kQ2dd,
  kTau1, kTau2, kTau1f, kTau2f, kCondA, kModel,
  kNumCols
};
constexpr const char* kNames[kNumCols] = {"k",    "t",    "x",    "y",    "xd",   "yd",           "xdd",
                                          "ydd",  "q1",   "q2",   "q1d",  "q2d",  "q1dd",         "q2dd",
                                          "tau1", "tau2", "tau1_friction", "tau2_friction", "cond_a", "model"};
constexpr int kFirstRequired = kT, kEndRequired = kQ1;  // [t, q1): required (k is optional)
// Optional groups, all or none of each.
struct Group {
  const char* what;
  int cols[4], n;
};
constexpr Group kGroups[] = {{"joint", {kQ1, kQ2, kQ1d, kQ2d}, 4},  // q1dd, q2dd added below
                             {"torque", {kTau1, kTau2, kCondA, kModel}, 4},
                             {"friction torque", {kTau1f, kTau2f}, 2}};
constexpr int kJointAccels[2] = {kQ1dd, kQ2dd};

// kNames joined with ',' must be kCsvColumns: the enum, the names and the public list agree.
constexpr bool names_match_csv_columns() {
  const char* p = kCsvColumns;
  for (int i = 0; i < kNumCols; ++i) {
    if (i > 0 && *p++ != ',') return false;
    for (const char* n = kNames[i]; *n != '\0'; ++n, ++p)
      if (*p != *n) return false;
  }
  return *p == '\0';
}
static_assert(names_match_csv_columns(), "kNames out of step with kCsvColumns");

// The double behind column c (nullptr for kK and kModel, integers). S is Sample or const Sample.
template <class S>
auto slot(S& s, int c) -> decltype(&s.t) {
  switch (c) {
    case kT: return &s.t;
    case kX: return &s.x.x();
    case kY: return &s.x.y();
    case kXd: return &s.xd.x();
    case kYd: return &s.xd.y();
    case kXdd: return &s.xdd.x();
    case kYdd: return &s.xdd.y();
    case kQ1: return &s.q.x();
    case kQ2: return &s.q.y();
    case kQ1d: return &s.qd.x();
    case kQ2d: return &s.qd.y();
    case kQ1dd: return &s.qdd.x();
    case kQ2dd: return &s.qdd.y();
    case kTau1: return &s.tau.x();
    case kTau2: return &s.tau.y();
    case kTau1f: return &s.tau_friction.x();
    case kTau2f: return &s.tau_friction.y();
    case kCondA: return &s.cond_a;
    default: return nullptr;
  }
}


std::string group_list(int first, int end) {
  std::string s;
  for (int c = first; c < end; ++c) s += (c > first ? "," : "") + std::string(kNames[c]);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Numbers

// ---------------------------------------------------------------------------------------------
// Errors

class Reporter {
 public:
  explicit Reporter(std::string path) : path_(std::move(path)) {}
  // "<path>:<line>: <reason>"; line <= 0 leaves ":<line>" out.
  [[noreturn]] void fail(int line, const std::string& reason, IoFailure kind = IoFailure::invalid,
                          const std::string& key = "") const {
    std::string msg = path_;
    if (line > 0) msg += ":" + std::to_string(line);
    throw FileError(kind, key, msg + ": " + reason);
  }
  // The same for the value of a column or a key (the failure's field).
  [[noreturn]] void fail_at(int line, const std::string& key, const std::string& reason) const {
    fail(line, reason, IoFailure::invalid, key);
  }
  [[noreturn]] void fail(const YAML::Node& at, const std::string& reason) const {
    fail(line_of(at), reason);
  }
  const std::string& path() const { return path_; }
  static int line_of(const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.is_null() ? 0 : m.line + 1;
  }

 private:
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// Column layout and rows, shared by both readers

struct Layout {
  int field[kNumCols];  // field index of each column, -1 when absent
  int count = 0;        // fields per row
  bool joints = false, torques = false, friction = false;
};

// `names` in file order; `line` is where they are written.
Layout make_layout(const std::vector<std::string>& names, const Reporter& r, int line) {
  Layout l;
  std::fill(std::begin(l.field), std::end(l.field), -1);
  l.count = static_cast<int>(names.size());
  for (int i = 0; i < l.count; ++i) {
    const std::string& n = names[static_cast<size_t>(i)];
    if (n.empty()) r.fail(line, "column " + std::to_string(i + 1) + " has an empty name");
    int c = 0;
    while (c < kNumCols && n != kNames[c]) ++c;
    if (c == kNumCols)
      r.fail(line, "unknown column " + show(n) + " (column " + std::to_string(i + 1) + "; known columns: " +
                       std::string(kCsvColumns) + ")");
    if (l.field[c] >= 0)
      r.fail(line, "duplicate column " + show(n) + " (columns " + std::to_string(l.field[c] + 1) + " and " +
                       std::to_string(i + 1) + ")");
    l.field[c] = i;
  }
  for (int c = kFirstRequired; c < kEndRequired; ++c)
    if (l.field[c] < 0)
      r.fail(line, "missing required column " + show(kNames[c]) + " (required: " + group_list(kFirstRequired, kEndRequired) +
                       (l.field[kQ1] >= 0 ? "; a joint-only export, fivebar-plan --columns joints, cannot be read back" : "") +
                       ")");
  auto group = [&](const Group& g) {
    std::vector<int> cols(g.cols, g.cols + g.n);
    if (g.cols[0] == kQ1) cols.insert(cols.end(), std::begin(kJointAccels), std::end(kJointAccels));
    std::string present, missing, all;
    for (int c : cols) {
      std::string& list = l.field[c] >= 0 ? present : missing;
      list += (list.empty() ? "" : ", ") + show(kNames[c]);
      all += (all.empty() ? "" : ",") + std::string(kNames[c]);
    }
    if (present.empty()) return false;
    if (!missing.empty())
      r.fail(line, std::string("incomplete ") + g.what + " columns: " + present + " present but " + missing +
                       " missing (give all of " + all + " or none)");
    return true;
  };
  l.joints = group(kGroups[0]);
  l.torques = group(kGroups[1]);
  l.friction = group(kGroups[2]);
  return l;
}

// One row from its `l.count` fields. `where` prefixes the reasons (e.g. "samples[3]: ").
void fill_row(const Layout& l, const std::vector<std::string_view>& f, const Reporter& r, int line,
              const std::string& where, Sample& s) {
  for (int c = 0; c < kNumCols; ++c) {
    const int i = l.field[c];
    if (i < 0) continue;
    const std::string_view text = trim(f[static_cast<size_t>(i)]);
    const std::string col = where + "column '" + kNames[c] + "': ";
    double v = 0.0;
    const Parse p = parse_number(text, v);
    if (p == Parse::out_of_range) r.fail_at(line, kNames[c], col + kOutOfRange + ", got " + show(text));
    if (p == Parse::bad) r.fail_at(line, kNames[c], col + "expected a number, got " + show(text));
    if (c == kModel) {
      if (v != 1.0 && v != 2.0) r.fail_at(line, kNames[c], col + "must be 1 (full model) or 2 (reduced model), got " + show(text));
      s.model = static_cast<int>(v);
    } else if (c == kK) {
      if (!(v >= 0.0 && v <= 1e15 && v == std::floor(v)))
        r.fail_at(line, kNames[c], col + "must be a whole number >= 0 (the sample index), got " + show(text));
      s.k = static_cast<long>(v);
    } else if (c == kCondA) {
      // cond(A) is +inf where A is exactly singular.
      if (std::isnan(v) || v < 0.0) r.fail_at(line, kNames[c], col + "must be a number >= 0 or inf, got " + show(text));
      s.cond_a = v;
    } else {
      if (!std::isfinite(v)) r.fail_at(line, kNames[c], col + "must be finite, got " + show(text));
      *slot(s, c) = v;
    }
  }
}

// Rows closer than this are not two samples of one motion (the replay's interpolation divides by
// the spacing): 1 ns, a thousand times finer than any output rate (≤ 1 MHz).
constexpr double kMinSampleSpacing = 1e-9;

// Time strictly increasing; k, when the file has it, too (else k is the row's index).
void check_order(const std::vector<Sample>& samples, const Layout& l, Sample& s, const Reporter& r, int line,
                 const std::string& where) {
  if (l.field[kK] < 0) s.k = static_cast<long>(samples.size());
  if (samples.empty()) return;
  if (!(s.t > samples.back().t))
    r.fail_at(line, "t", where + "column 't': time " + g17(s.t) + " is not greater than the previous sample's " +
                             g17(samples.back().t) + " (time must increase strictly)");
  if (!(s.t - samples.back().t >= kMinSampleSpacing))
    r.fail_at(line, "t", where + "column 't': time " + g17(s.t) + " is less than 1 ns after the previous sample's " +
                             g17(samples.back().t) + " (samples must be at least 1e-9 s apart)");
  if (!(s.k > samples.back().k))
    r.fail_at(line, "k", where + "column 'k': index " + std::to_string(s.k) + " is not greater than the previous sample's " +
                             std::to_string(samples.back().k) + " (the sample index must increase strictly)");
}

void check_count(const std::vector<Sample>& samples, const Reporter& r, int line) {
  if (samples.size() < 2)
    r.fail(line, "has " + std::to_string(samples.size()) + " sample" + (samples.size() == 1 ? "" : "s") +
                     ", need at least 2");
}



// ---------------------------------------------------------------------------------------------
// CSV

RecordedTrajectory read_csv(const std::string& text, const Reporter& r) {
  std::string_view all(text);
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);  // UTF-8 byte order mark
  std::vector<std::string_view> lines;
  for (size_t pos = 0; pos < all.size();) {
    size_t nl = all.find('\n', pos);
    if (nl == std::string_view::npos) nl = all.size();
    std::string_view ln = all.substr(pos, nl - pos);
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    lines.push_back(ln);
    pos = nl + 1;
    if (lines.size() > kMaxTrajectorySamples + 1 && !blank(ln))  // the header, then the samples
      r.fail(static_cast<int>(lines.size()), "more than " + std::to_string(kMaxTrajectorySamples) +
                                                 " samples, the most a trajectory file may hold (docs/input.md \"Bad input\")");
  }
  while (!lines.empty() && blank(lines.back())) lines.pop_back();  // trailing blank lines
  if (lines.empty())
    r.fail(0, std::string("file is empty: expected a header line (") + kCsvColumns + ")", IoFailure::syntax_error);

  // Header (line 1).
  if (blank(lines[0]))
    r.fail(1, std::string("missing header: the first line is empty, expected column names (") + kCsvColumns + ")",
           IoFailure::syntax_error);
  if (const size_t n = field_count(lines[0]); n > kMaxCsvFields)
    r.fail(1, "header has " + std::to_string(n) + " fields, more than " + std::to_string(kMaxCsvFields) +
                  " (the columns are " + kCsvColumns + ")",
           IoFailure::syntax_error);
  const std::vector<std::string_view> head = split(lines[0]);
  double probe = 0.0;
  if (parse_number(head[0], probe) == Parse::ok)
    r.fail(1, "missing header: the first line holds numbers, expected column names (" + std::string(kCsvColumns) + ")",
           IoFailure::syntax_error);
  std::vector<std::string> names;
  for (std::string_view h : head) names.emplace_back(trim(h));
  const Layout l = make_layout(names, r, 1);

  RecordedTrajectory out;
  out.has_joint_columns = l.joints;
  out.has_torque_columns = l.torques;
  out.has_friction_columns = l.friction;
  out.samples.reserve(lines.size() - 1);
  for (size_t i = 1; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    if (blank(lines[i])) r.fail(line, "empty line among the samples (expected " + std::to_string(l.count) + " fields)");
    if (const size_t n = field_count(lines[i]); static_cast<int>(n) != l.count)
      r.fail(line, "row has " + std::to_string(n) + " field" + (n == 1 ? "" : "s") + ", expected " +
                       std::to_string(l.count) + " (truncated or malformed line)");
    const std::vector<std::string_view> f = split(lines[i]);
    Sample s;
    fill_row(l, f, r, line, "", s);
    check_order(out.samples, l, s, r, line, "");
    out.samples.push_back(s);
  }
  check_count(out.samples, r, 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// YAML

// The `samples:` block of a trajectory YAML read without yaml-cpp: one flow sequence of plain
// numbers per line ("  - [0, 0.1, ...]"), as write_yaml writes it. yaml-cpp would hold every
// value as a node (~30 bytes of memory per byte of file, 10 s for 30 MB); this reads the rows as
// text, in bounded memory. Any line of another form leaves the block to yaml-cpp (`simple` false).
struct SampleBlock {
  bool simple = false;
  size_t begin = 0, end = 0;  // byte range of the block's rows in the text
  int header_line = 0;        // line of "samples:"
  struct Row {
    int line;
    std::vector<std::string_view> fields;
  };
  std::vector<Row> rows;
};

SampleBlock find_sample_block(const std::string& text) {
  SampleBlock b;
  size_t pos = 0;
  int lineno = 0;
  auto next_line = [&](std::string_view& ln, size_t& start) {
    if (pos >= text.size()) return false;
    start = pos;
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    ln = std::string_view(text.data() + pos, nl - pos);
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    pos = std::min(nl + 1, text.size());  // the last line may have no '\n' (found by fuzzing)
    ++lineno;
    return true;
  };
  std::string_view ln;
  size_t start = 0;
  while (next_line(ln, start)) {
    if (ln.compare(0, 8, "samples:") != 0) continue;
    const std::string_view after = trim(ln.substr(8));
    if (!after.empty()) return b;  // an inline value or a comment: yaml-cpp's
    b.header_line = lineno;
    b.begin = pos;
    break;
  }
  if (b.header_line == 0) return b;
  b.end = b.begin;
  while (next_line(ln, start)) {
    const std::string_view t = trim(ln);
    if (t.empty() || t[0] == '#') {
      b.end = pos;
      continue;
    }
    if (ln[0] != ' ' && ln[0] != '-') break;  // the next top-level key
    // "- [a, b, ...]" with plain numbers and nothing after the ']'.
    if (t.size() < 4 || t[0] != '-' || (t[1] != ' ' && t[1] != '\t')) return b;
    std::string_view seq = trim(t.substr(1));
    if (seq.size() < 2 || seq.front() != '[' || seq.back() != ']') return b;
    seq = seq.substr(1, seq.size() - 2);
    if (field_count(seq) > kMaxCsvFields) return b;  // not a row of ours: yaml-cpp's, under its cap
    SampleBlock::Row row{lineno, split(seq)};
    for (std::string_view& f : row.fields) {
      f = trim(f);
      if (f.empty() || f.find_first_of("[]{}\"'&*!|>%@`#:") != std::string_view::npos) return b;
    }
    b.rows.push_back(std::move(row));
    b.end = pos;
  }
  b.simple = !b.rows.empty();
  return b;
}

// controller: {cond_threshold: X} (README "Robust crossings"): X in the robot file's range.
double controller(const YamlReader& y, const YAML::Node& c) {
  y.check_map(c, "controller", {"cond_threshold"});
  const YAML::Node t = y.require(c, "controller", "cond_threshold");
  const double v = y.number(t, "controller.cond_threshold");
  if (const std::string why = outside(ranges::cond_threshold, v); !why.empty())
    y.fail(t, "controller.cond_threshold", why + ", got " + describe(t));
  return v;
}

class TrajectoryYaml {
 public:
  explicit TrajectoryYaml(const Reporter& r, const SampleBlock* block = nullptr) : r_(r), y_(r.path()), block_(block) {}

  RecordedTrajectory read(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull()) r_.fail(0, "file is empty");
    if (!root.IsMap()) r_.fail(root, "expected a map with keys format, version, columns, samples, ...");
    y_.unique_keys(root);
    y_.check_map(root, "", {"format", "version", "robot", "rate", "controller", "request", "polynomial", "crossing",
                            "check", "optimization", "robustness", "peaks", "columns", "samples"});
    if (const YAML::Node rate = root["rate"]; rate.IsDefined()) {
      const double hz = finite(rate, "rate");
      if (!(hz > 0)) r_.fail_at(Reporter::line_of(rate), "rate", "rate: must be > 0 Hz, got " + describe(rate));
    }
    const YAML::Node format = require(root, "", "format");
    if (!plain(format) || format.Scalar() != "fivebar-trajectory")
      r_.fail(format, "format: expected 'fivebar-trajectory', got " + describe(format));
    const YAML::Node version = require(root, "", "version");
    if (!version.IsScalar()) r_.fail(version, "version: expected a string, got " + describe(version));

    RecordedTrajectory out;
    // Columns.
    const YAML::Node columns = require(root, "", "columns");
    if (!columns.IsSequence()) r_.fail(columns, "columns: expected a sequence of column names, got " + describe(columns));
    std::vector<std::string> names;
    for (const YAML::Node& n : columns) {
      if (!n.IsScalar()) r_.fail(n, "columns: expected a column name, got " + describe(n));
      names.push_back(n.Scalar());
    }
    const Layout l = make_layout(names, r_, Reporter::line_of(columns));
    out.has_joint_columns = l.joints;
    out.has_torque_columns = l.torques;
    out.has_friction_columns = l.friction;

    // Samples: read as text when the block is in the plain form, else from yaml-cpp's nodes.
    const YAML::Node samples = require(root, "", "samples");
    if (block_) {
      if (block_->rows.size() > kMaxTrajectorySamples)
        r_.fail(block_->rows[kMaxTrajectorySamples].line,
                "samples: more than " + std::to_string(kMaxTrajectorySamples) +
                    " samples, the most a trajectory file may hold (docs/input.md \"Bad input\")");
      out.samples.reserve(block_->rows.size());
      for (size_t i = 0; i < block_->rows.size(); ++i) {
        const SampleBlock::Row& row = block_->rows[i];
        const std::string where = "samples[" + std::to_string(i) + "]: ";
        if (static_cast<int>(row.fields.size()) != l.count)
          r_.fail(row.line, where + "has " + std::to_string(row.fields.size()) + " values, expected " +
                                std::to_string(l.count) + " (one per column)");
        Sample s;
        fill_row(l, row.fields, r_, row.line, where, s);
        check_order(out.samples, l, s, r_, row.line, where);
        out.samples.push_back(s);
      }
      check_count(out.samples, r_, block_->rows.front().line);
    } else {
    if (!samples.IsSequence())
      r_.fail(samples, "samples: expected a sequence of rows, got " + describe(samples));
    std::vector<std::string> text;
    std::vector<std::string_view> fields;
    out.samples.reserve(samples.size());
    size_t i = 0;
    for (const YAML::Node& row : samples) {
      const std::string where = "samples[" + std::to_string(i++) + "]: ";
      if (!row.IsSequence())
        r_.fail(row, where + "expected a sequence of " + std::to_string(l.count) + " numbers, got " + describe(row));
      if (static_cast<int>(row.size()) != l.count)
        r_.fail(row, where + "has " + std::to_string(row.size()) + " values, expected " + std::to_string(l.count) +
                         " (one per column)");
      text.clear();
      for (const YAML::Node& v : row) {
        if (!plain(v))
          r_.fail(v, where + "column '" + names[text.size()] + "': expected a number, got " + describe(v));
        text.push_back(v.Scalar());
      }
      fields.assign(text.begin(), text.end());
      Sample s;
      fill_row(l, fields, r_, Reporter::line_of(row), where, s);
      check_order(out.samples, l, s, r_, Reporter::line_of(row), where);
      out.samples.push_back(s);
    }
    check_count(out.samples, r_, Reporter::line_of(samples));
    }

    // Optional blocks, as write_yaml and the plan's blocks write them (README "Output formats"):
    // each type-checked, the robot as a robot file is.
    if (const YAML::Node rb = optional_map(root, "robot"); rb.IsDefined()) {
      const Robot embedded = read_embedded_robot(r_.path(), rb, "robot");
      out.working_mode = embedded.working_mode;
      if (embedded.limits.any()) out.limits = embedded.limits;
      if (rb["file"].IsDefined()) out.robot_file = rb["file"].Scalar();
      if (rb["sha256"].IsDefined()) out.robot_sha256 = rb["sha256"].Scalar();
    }
    Crossing crossing;
    bool has_crossing = false;
    if (const YAML::Node rq = optional_map(root, "request"); rq.IsDefined()) {
      request(rq);
      if (rq["t_cross"].IsDefined()) crossing.time = finite(rq["t_cross"], "request.t_cross"), has_crossing = true;
    }
    if (const YAML::Node c = optional_map(root, "crossing"); c.IsDefined()) {
      y_.check_map(c, "crossing", {"time", "null_direction", "start_assembly", "end_assembly"});
      crossing.time = finite(require(c, "crossing", "time"), "crossing.time"), has_crossing = true;
      crossing.start_assembly = assembly(require(c, "crossing", "start_assembly"), "crossing.start_assembly");
      crossing.end_assembly = assembly(require(c, "crossing", "end_assembly"), "crossing.end_assembly");
      if (const YAML::Node nd = c["null_direction"]; nd.IsDefined()) crossing.null_direction = pair(nd, "crossing.null_direction");
    }
    if (has_crossing) out.crossing = crossing;
    if (const YAML::Node c = optional_map(root, "check"); c.IsDefined()) {
      y_.check_map(c, "check", {"crossings", "crossing_time", "min_margin", "max_cond_b", "time_reduced"});
      if (c["crossings"].IsDefined()) whole(c["crossings"], "check.crossings");
      for (const char* k : {"crossing_time", "min_margin", "max_cond_b", "time_reduced"})
        if (c[k].IsDefined()) number(c[k], std::string("check.") + k);
    }
    if (const YAML::Node pk = optional_map(root, "peaks"); pk.IsDefined()) {
      y_.check_map(pk, "peaks", {"tau1", "tau2", "q1d", "q2d"});
      for (const char* k : {"tau1", "tau2", "q1d", "q2d"})
        if (pk[k].IsDefined() && !(finite(pk[k], std::string("peaks.") + k) >= 0.0))
          r_.fail_at(Reporter::line_of(pk[k]), std::string("peaks.") + k,
                     std::string("peaks.") + k + ": must be >= 0 (a peak of |.|), got " + describe(pk[k]));
    }
    if (const YAML::Node c = optional_map(root, "controller"); c.IsDefined()) out.cond_threshold = controller(y_, c);
    optional_map(root, "robustness");  // a robust design's record (README "Robust crossings"), for people
    if (const YAML::Node o = optional_map(root, "optimization"); o.IsDefined()) {
      // The optimiser's summary (report layer): its sections are maps, its solver a name.
      y_.check_map(o, "optimization", {"problem", "solver", "options", "summary"});
      for (const char* k : {"problem", "options", "summary"}) optional_map(o, k, "optimization.");
      if (o["solver"].IsDefined()) y_.string(o["solver"], "optimization.solver");
    }
    if (const YAML::Node p = optional_map(root, "polynomial"); p.IsDefined()) {
      out.polynomial = polynomial(p);
      agrees_with_samples(*out.polynomial, out.samples, samples);
    }
    return out;
  }

 private:
  static bool plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

  static std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "null";
    if (n.IsScalar()) return (n.Tag() == "!" ? "a quoted string " : "") + show(n.Scalar());
    return n.IsSequence() ? "a sequence" : "a map";
  }

  YAML::Node require(const YAML::Node& map, const std::string& prefix, const char* key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined())
      r_.fail(map, (prefix.empty() ? "" : prefix + ": ") + "missing required key '" + key + "'");
    return n;
  }

  // The map under `key`, or an undefined node when the key is absent.
  YAML::Node optional_map(const YAML::Node& root, const char* key, const std::string& prefix = "") const {
    const YAML::Node n = root[key];
    if (n.IsDefined() && !n.IsMap()) r_.fail(n, prefix + key + ": expected a map, got " + describe(n));
    return n;
  }

  // Any number, written plainly (check's figures may be .inf where no crossing was found).
  double number(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (plain(n) && parse_number(n.Scalar(), v) == Parse::out_of_range)
      r_.fail_at(Reporter::line_of(n), key, key + ": " + kOutOfRange + ", got " + describe(n));
    if (!plain(n) || parse_number(n.Scalar(), v) != Parse::ok || std::isnan(v))
      r_.fail_at(Reporter::line_of(n), key, key + ": expected a number, got " + describe(n));
    return v;
  }

  long whole(const YAML::Node& n, const std::string& key) const {
    const double v = finite(n, key);
    if (v != std::floor(v) || std::abs(v) > 1e9 || n.Scalar().find_first_of(".eE") != std::string::npos)
      r_.fail_at(Reporter::line_of(n), key, key + ": expected a whole number, got " + describe(n));
    return static_cast<long>(v);
  }

  Vec2 pair(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) r_.fail(n, key + ": expected [x, y], got " + describe(n));
    return Vec2(finite(n[0], key + "[0]"), finite(n[1], key + "[1]"));
  }

  // The plan's request (report::emit_request): poses, times, the criterion and the counts.
  void request(const YAML::Node& rq) const {
    y_.check_map(rq, "request", {"start", "singular", "singular_snapped_by", "end", "t_cross", "duration", "criterion",
                                 "vanish", "degree", "rest_acceleration"});
    for (const char* k : {"start", "singular", "end"})
      if (rq[k].IsDefined()) pair(rq[k], std::string("request.") + k);
    for (const char* k : {"singular_snapped_by", "duration"})
      if (rq[k].IsDefined()) finite(rq[k], std::string("request.") + k);
    for (const char* k : {"vanish", "degree"})
      if (rq[k].IsDefined()) whole(rq[k], std::string("request.") + k);
    if (rq["criterion"].IsDefined()) y_.string(rq["criterion"], "request.criterion");
    if (const YAML::Node b = rq["rest_acceleration"]; b.IsDefined() && !(plain(b) && (b.Scalar() == "true" || b.Scalar() == "false")))
      r_.fail_at(Reporter::line_of(b), "request.rest_acceleration",
                 "request.rest_acceleration: expected true or false, got " + describe(b));
  }

  // The samples are the polynomial's (trajectory.cpp sample_at evaluates it at each t), each written
  // to 17 significant digits: read back, x and y agree to the double's rounding, ~1e-16 relative,
  // a few 1e-16 m for workspaces of at most 10 m (ranges::length) and Horner sums of a few terms.
  // 1e-9 m leaves six orders of magnitude to another writer's arithmetic and is still a billionth
  // of the workspace: a sample further off is not of this polynomial (an edited file).
  static constexpr double kPolynomialTolerance = 1e-9;  // m

  // Where samples[i] is written: its row of the plain block, or its node.
  int sample_line(const YAML::Node& samples, size_t i) const {
    if (block_) return block_->rows[i].line;
    size_t k = 0;
    for (const YAML::Node& row : samples)
      if (k++ == i) return Reporter::line_of(row);
    return Reporter::line_of(samples);
  }

  void agrees_with_samples(const CrossingPolynomial& poly, const std::vector<Sample>& samples,
                           const YAML::Node& samples_node) const {
    // Every sample: Horner of degree <= 15, a few ms per 100 000 rows.
    for (size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      const std::string where = "samples[" + std::to_string(i) + "]";
      if (s.t < -kMinSampleSpacing || s.t > poly.tf + kMinSampleSpacing)
        r_.fail_at(sample_line(samples_node, i), where,
                   where + ": t = " + g17(s.t) + " s lies outside the polynomial's [0, tf = " + g17(poly.tf) + "] s");
      Vec2 x, v, a;
      poly.evaluate(s.t, x, v, a);
      const double dx = s.x.x() - x.x(), dy = s.x.y() - x.y();
      if (!(std::abs(dx) <= kPolynomialTolerance && std::abs(dy) <= kPolynomialTolerance)) {
        const bool bad_x = !(std::abs(dx) <= kPolynomialTolerance);
        r_.fail_at(sample_line(samples_node, i), where,
                   where + ": " + (bad_x ? "x" : "y") + " = " + g17(bad_x ? s.x.x() : s.x.y()) + " m at t = " + g17(s.t) +
                       " s, but the polynomial gives " + g17(bad_x ? x.x() : x.y()) + " m (off by " +
                       g17(std::abs(bad_x ? dx : dy)) + " m, more than the 1e-09 m of 17-digit rounding)");
      }
    }
  }

  double finite(const YAML::Node& n, const std::string& key) const {
    if (!plain(n)) r_.fail_at(Reporter::line_of(n), key, key + ": expected a number, got " + describe(n));
    double v = 0.0;
    const Parse p = parse_number(n.Scalar(), v);
    if (p == Parse::out_of_range) r_.fail_at(Reporter::line_of(n), key, key + ": " + kOutOfRange + ", got " + describe(n));
    if (p == Parse::bad) r_.fail_at(Reporter::line_of(n), key, key + ": expected a number, got " + describe(n));
    if (!std::isfinite(v)) r_.fail_at(Reporter::line_of(n), key, key + ": must be finite, got " + describe(n));
    return v;
  }

  int assembly(const YAML::Node& n, const std::string& key) const {
    const double v = finite(n, key);
    if (v != -1.0 && v != 0.0 && v != 1.0) r_.fail_at(Reporter::line_of(n), key, key + ": must be -1, 0 or 1, got " + describe(n));
    return static_cast<int>(v);
  }

  Coeffs coefficients(const YAML::Node& p, const char* axis) const {
    const std::string key = std::string("polynomial.") + axis;
    const YAML::Node n = require(p, "polynomial", axis);
    if (!n.IsSequence() || n.size() == 0 || n.size() > static_cast<size_t>(kMaxDegree + 1))
      r_.fail(n, key + ": expected a sequence of 1 to " + std::to_string(kMaxDegree + 1) + " coefficients, got " +
                     (n.IsSequence() ? std::to_string(n.size()) + " values" : describe(n)));
    Coeffs c(static_cast<Eigen::Index>(n.size()));
    Eigen::Index k = 0;
    for (const YAML::Node& v : n) {
      c[k] = finite(v, key + "[" + std::to_string(k) + "]");
      ++k;
    }
    return c;
  }

  CrossingPolynomial polynomial(const YAML::Node& p) const {
    y_.check_map(p, "polynomial", {"form", "ts", "T", "tf", "x", "y"});
    if (p["form"].IsDefined()) y_.string(p["form"], "polynomial.form");
    CrossingPolynomial poly;
    poly.ts = finite(require(p, "polynomial", "ts"), "polynomial.ts");
    const YAML::Node tn = require(p, "polynomial", "T");
    poly.tscale = finite(tn, "polynomial.T");
    if (!(poly.tscale > 0.0)) r_.fail(tn, "polynomial.T: must be > 0, got " + describe(tn));
    const YAML::Node tf = require(p, "polynomial", "tf");
    poly.tf = finite(tf, "polynomial.tf");
    if (!(poly.tf > 0.0)) r_.fail(tf, "polynomial.tf: must be > 0, got " + describe(tf));
    poly.cx = coefficients(p, "x");
    poly.cy = coefficients(p, "y");
    if (poly.cx.size() != poly.cy.size())
      r_.fail(p["y"], "polynomial.y: has " + std::to_string(poly.cy.size()) + " coefficients, polynomial.x has " +
                          std::to_string(poly.cx.size()) + " (the degrees must agree)");
    return poly;
  }

  const Reporter& r_;
  YamlReader y_;  // the strict checks shared with the other YAML readers
  const SampleBlock* block_;
};

RecordedTrajectory read_yaml(const std::string& path, const std::string& text, const Reporter& r) {
  // The sample rows in the plain form are read as text; yaml-cpp sees the rest, the block's lines
  // blanked (so that every line keeps its number) and the key given an empty sequence.
  const SampleBlock block = find_sample_block(text);
  std::string header;
  if (block.simple) {
    header.reserve(text.size() - (block.end - block.begin) + 64);
    header.append(text, 0, block.begin);
    if (!header.empty() && header.back() == '\n')  // "samples:" [\r] \n  ->  "samples: []" [\r] \n
      header.insert(header.size() - (header.size() >= 2 && header[header.size() - 2] == '\r' ? 2 : 1), " []");
    else
      header += " []";
    for (size_t i = block.begin; i < block.end; ++i)
      if (text[i] == '\n') header += '\n';
    header.append(text, block.end, std::string::npos);
  }
  const std::string& doc = block.simple ? header : text;
  if (doc.size() > kMaxYamlBytes)
    r.fail(0, "is " + size_text(static_cast<double>(text.size())) +
                  ", too large for a trajectory YAML whose samples are not one flow sequence of plain numbers "
                  "per line (write it as fivebar-plan does, or as CSV)",
           IoFailure::invalid);
  const YAML::Node root = load_one_document(path, doc);
  try {
    return TrajectoryYaml(r, block.simple ? &block : nullptr).read(root);
  } catch (const YAML::Exception& e) {  // not expected; keep the path in the message anyway
    r.fail(e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

CsvColumns CsvColumns::all() {
  CsvColumns c;
  for (int i = 0; i < kNumCols; ++i) c.index[static_cast<size_t>(i)] = static_cast<signed char>(i);
  c.count = kNumCols;
  return c;
}

std::string CsvColumns::header() const {
  std::string h;
  for (int i = 0; i < count; ++i) h += (i > 0 ? "," : "") + std::string(kNames[index[static_cast<size_t>(i)]]);
  return h;
}

Result<CsvColumns, IoFailure> parse_csv_columns(std::string_view text) {
  using R = Result<CsvColumns, IoFailure>;
  if (text == "all") return R::success(CsvColumns::all());
  std::string list(text);
  if (text == "joints") list = "k,t,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction";
  if (text == "task") list = "k,t,x,y,xd,yd,xdd,ydd";
  CsvColumns c;
  bool seen[kNumCols] = {};
  for (std::string_view name : split(list)) {
    name = trim(name);
    int i = 0;
    while (i < kNumCols && name != kNames[i]) ++i;
    if (i == kNumCols)
      return R::failure(IoFailure::invalid, "columns",
                        show(name) + " is not a column (all, joints, task, or names from " + kCsvColumns + ")");
    if (seen[i]) return R::failure(IoFailure::invalid, "columns", show(name) + " is named twice");
    seen[i] = true;
    c.index[static_cast<size_t>(c.count++)] = static_cast<signed char>(i);
  }
  return R::success(c);
}

void write_csv(std::ostream& os, const std::vector<Sample>& samples, const CsvColumns& columns) {
  os << columns.header() << '\n';
  char line[kNumCols * 32 + 16];  // each value at most 24 characters (g17_to)
  for (const Sample& s : samples) {
    char* o = line;
    for (int i = 0; i < columns.count; ++i) {
      const int c = columns.index[static_cast<size_t>(i)];
      if (i > 0) *o++ = ',';
      if (c == kK || c == kModel) {
        const auto r = std::to_chars(o, line + sizeof line, c == kK ? s.k : static_cast<long>(s.model));
        o = r.ptr;
      } else {
        o = g17_to(o, *slot(s, c));
      }
    }
    *o++ = '\n';
    os.write(line, o - line);
  }
}

std::optional<TrajectoryFormat> trajectory_format_of(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".csv") return TrajectoryFormat::csv;
  if (ext == ".yaml" || ext == ".yml") return TrajectoryFormat::yaml;
  return std::nullopt;
}

void write_yaml(std::ostream& os, const TrajectoryYamlMeta& meta, const Trajectory& traj,
                const std::vector<Sample>& samples, const YamlBlocks& blocks) {
  const CrossingPolynomial& poly = traj.poly;
  YAML::Emitter e;
  YamlOut y = YamlOutAccess::wrap(e);
  y.begin_map();
  y.key("format").value("fivebar-trajectory");
  y.key("version").value(meta.version);
  y.robot("robot", meta.robot_file, meta.robot, meta.robot_sha256);
  if (meta.rate > 0) y.num("rate", meta.rate);
  if (meta.cond_threshold) y.key("controller").begin_map().num("cond_threshold", *meta.cond_threshold).end_map();
  if (blocks) blocks(y, YamlSlot::after_robot);

  y.key("polynomial").begin_map();
  y.key("form").quoted("x(t) = sum_k c_k ((t - ts)/T)^k");
  y.num("ts", poly.ts).num("T", poly.tscale).num("tf", poly.tf);
  for (const auto& [name, c] : {std::pair<const char*, const Coeffs*>{"x", &poly.cx}, {"y", &poly.cy}}) {
    y.key(name).begin_seq(YamlOut::Style::flow);
    for (Eigen::Index k = 0; k < c->size(); ++k) y.number((*c)[k]);
    y.end_seq();
  }
  y.end_map();

  y.key("crossing").begin_map();
  y.num("time", traj.crossing.time);
  y.vec("null_direction", traj.crossing.null_direction);
  y.key("start_assembly").value(traj.crossing.start_assembly);
  y.key("end_assembly").value(traj.crossing.end_assembly);
  y.end_map();
  if (blocks) blocks(y, YamlSlot::after_crossing);

  double peak[4] = {0, 0, 0, 0};
  for (const Sample& s : samples) {
    peak[0] = std::max(peak[0], std::abs(s.tau.x()));
    peak[1] = std::max(peak[1], std::abs(s.tau.y()));
    peak[2] = std::max(peak[2], std::abs(s.qd.x()));
    peak[3] = std::max(peak[3], std::abs(s.qd.y()));
  }
  y.key("peaks").begin_map();
  y.num("tau1", peak[0]).num("tau2", peak[1]).num("q1d", peak[2]).num("q2d", peak[3]);
  y.end_map();

  y.key("columns").begin_seq(YamlOut::Style::flow);
  for (const char* n : kNames) y.value(n);
  y.end_seq();

  y.key("samples").begin_seq();
  for (const Sample& s : samples) {
    y.begin_seq(YamlOut::Style::flow);
    y.value(s.k);
    for (int col = kT; col < kModel; ++col) y.number(*slot(s, col));
    y.value(s.model).end_seq();
  }
  y.end_seq();
  y.end_map();
  if (!y.good()) {
    os.setstate(std::ios::badbit);
    return;
  }
  os << e.c_str() << '\n';
}

TrajectoryFormat sniff_trajectory_format(std::string_view text) {
  const std::string_view t = text.substr(text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0);
  const bool csv = t.compare(0, 2, "t,") == 0 || t == "t" || t.compare(0, 2, "t\n") == 0 || t.compare(0, 2, "t\r") == 0 ||
                   t.compare(0, 2, "k,") == 0;
  return csv ? TrajectoryFormat::csv : TrajectoryFormat::yaml;
}

std::string sidecar_path(const std::string& csv_path) {
  const std::string ext = extension_of(csv_path);
  return csv_path.substr(0, csv_path.size() - ext.size()) + ".meta.yaml";
}

namespace {
// The sidecar of one crossing (`traj` with `chain` null) or of a chain (issue 17: `crossings`
// and `vias` instead of `crossing`; docs/chains.md).
void write_sidecar(std::ostream& os, const CsvSidecar& sc, WorkingMode mode, double duration, const Crossing* crossing,
                   const CsvChainRecord* chain) {
  const Robot& rb = sc.meta.robot;
  YAML::Emitter e;
  YamlOut y = YamlOutAccess::wrap(e);
  y.begin_map();
  y.key("format").value("fivebar-trajectory-meta");
  y.key("version").value(sc.meta.version);
  y.key("trajectory").value(sc.trajectory_name);
  y.key("columns").begin_seq(YamlOut::Style::flow);
  for (int i = 0; i < sc.columns.count; ++i) y.value(kNames[sc.columns.index[static_cast<size_t>(i)]]);
  y.end_seq();
  y.key("rows").value(sc.rows);
  y.num("rate", sc.meta.rate).num("duration", duration);
  y.key("ends").value(sc.rest_acceleration ? "rest-acceleration" : "paper");
  y.key("robot").begin_map();
  y.key("name").value(rb.name).key("file").value(sc.meta.robot_file).key("sha256").value(sc.meta.robot_sha256);
  y.end_map();
  y.key("working_mode").value(to_string(mode));
  y.limits("limits", rb.limits);  // the limits the plan was checked against (README "Limits")
  if (sc.meta.cond_threshold) y.key("controller").begin_map().num("cond_threshold", *sc.meta.cond_threshold).end_map();
  if (crossing) {
    y.key("crossing").begin_map();
    y.num("time", crossing->time);
    y.key("start_assembly").value(crossing->start_assembly).key("end_assembly").value(crossing->end_assembly);
    y.end_map();
  }
  if (chain) {
    y.key("crossings").begin_seq();
    for (size_t i = 0; i < chain->crossings.size(); ++i) {
      const Crossing& c = chain->crossings[i];
      y.begin_map(YamlOut::Style::flow).num("time", c.time);
      if (i < chain->points.size()) y.vec("point", chain->points[i]);
      y.key("start_assembly").value(c.start_assembly).key("end_assembly").value(c.end_assembly).end_map();
    }
    y.end_seq();
    y.key("vias").begin_seq();
    for (size_t i = 0; i < chain->vias.size(); ++i) {
      y.begin_map(YamlOut::Style::flow);
      if (i < chain->via_times.size()) y.num("time", chain->via_times[i]);
      y.vec("pose", chain->vias[i]).end_map();
    }
    y.end_seq();
  }
  y.key("friction").begin_map();
  y.key("model").value("tau_friction = fv * qd + fs * tanh(qd / coulomb_smoothing)");
  y.vec("fv", Vec2(rb.dynamics.fv1, rb.dynamics.fv2)).vec("fs", Vec2(rb.dynamics.fs1, rb.dynamics.fs2));
  y.num("coulomb_smoothing", rb.control.coulomb_smoothing);
  y.end_map();
  y.end_map();
  if (!y.good()) {
    os.setstate(std::ios::badbit);
    return;
  }
  os << e.c_str() << '\n';
}
}  // namespace

void write_csv_sidecar(std::ostream& os, const CsvSidecar& sc, const Trajectory& traj) {
  write_sidecar(os, sc, traj.mode, traj.duration(), &traj.crossing, nullptr);
}

void write_csv_sidecar(std::ostream& os, const CsvSidecar& sc, WorkingMode mode, double duration,
                       const CsvChainRecord& chain) {
  write_sidecar(os, sc, mode, duration, nullptr, &chain);
}

namespace {
constexpr size_t kMaxSidecarBytes = size_t{1} << 20;

void read_sidecar(const YamlReader& y, const YAML::Node& root, RecordedTrajectory& into, const std::string& csv_name) {
  if (!root.IsMap()) y.fail(root, "", "expected a map with keys format, robot, ...");
  y.unique_keys(root);
  y.check_map(root, "", {"format", "version", "trajectory", "columns", "rows", "rate", "duration", "ends", "robot",
                         "working_mode", "limits", "controller", "crossing", "crossings", "vias", "friction"});
  for (const char* k : {"crossings", "vias"})  // a chain's (docs/chains.md); what a replay needs is in the samples
    if (const YAML::Node n = root[k]; n.IsDefined() && !n.IsSequence())
      y.fail(n, k, "expected a sequence, got " + describe(n));
  const YAML::Node format = y.require(root, "", "format");
  if (!format.IsScalar() || format.Scalar() != "fivebar-trajectory-meta")
    y.fail(format, "format", "expected 'fivebar-trajectory-meta', got " + describe(format));
  if (!csv_name.empty()) {  // a sidecar left from another CSV must not name this one's robot
    if (const YAML::Node tr = root["trajectory"]; tr.IsDefined() && y.string(tr, "trajectory") != csv_name)
      y.fail(tr, "trajectory", "describes '" + tr.Scalar() + "', not '" + csv_name + "' (a sidecar left from another CSV: remove it)");
    if (const YAML::Node rows = root["rows"]; rows.IsDefined() && y.number(rows, "rows") != static_cast<double>(into.samples.size()))
      y.fail(rows, "rows", "says " + rows.Scalar() + " rows, but '" + csv_name + "' has " + std::to_string(into.samples.size()) +
                               " (a sidecar left from another CSV: remove it)");
  }
  if (const YAML::Node rb = root["robot"]; rb.IsDefined()) {
    if (!rb.IsMap()) y.fail(rb, "robot", "expected a map with keys name, file, sha256, got " + describe(rb));
    y.check_map(rb, "robot", {"name", "file", "sha256"});
    if (rb["file"].IsDefined()) into.robot_file = y.string(rb["file"], "robot.file");
    if (rb["sha256"].IsDefined()) into.robot_sha256 = y.string(rb["sha256"], "robot.sha256");
  }
  if (const YAML::Node lm = root["limits"]; lm.IsDefined()) into.limits = read_limits(y.path(), lm, "limits");
  if (const YAML::Node c = root["controller"]; c.IsDefined()) {
    if (!c.IsMap()) y.fail(c, "controller", "expected a map with key cond_threshold, got " + describe(c));
    into.cond_threshold = controller(y, c);
  }
  if (const YAML::Node m = root["working_mode"]; m.IsDefined() && !into.working_mode) {
    const std::optional<WorkingMode> wm = parse_working_mode(y.string(m, "working_mode"));
    if (!wm) y.fail(m, "working_mode", "expected +-, -+, ++ or --, got " + describe(m));
    into.working_mode = wm;
  }
}

Result<void, IoFailure> void_of(const Result<bool, IoFailure>& r) {
  if (!r.ok()) return Result<void, IoFailure>::failure(r.error);
  return Result<void, IoFailure>::success();
}
}  // namespace

Result<void, IoFailure> read_csv_sidecar(const std::string& path, RecordedTrajectory& into, const std::string& csv_name) {
  return void_of(catching<bool>([&] {
    YamlReader y(path);
    read_sidecar(y, y.load_single_document("a trajectory sidecar", kMaxSidecarBytes), into, csv_name);
    return true;
  }));
}

Result<void, IoFailure> parse_csv_sidecar(const std::string& text, const std::string& name, RecordedTrajectory& into) {
  return void_of(catching<bool>([&] {
    YamlReader y(name);
    if (text.size() > kMaxSidecarBytes) y.fail_at(YAML::Mark::null_mark(), "", "is larger than a sidecar may be (1 MiB)");
    check_text(name, text);
    read_sidecar(y, load_one_document(name, text), into, "");
    return true;
  }));
}

Result<RecordedTrajectory, IoFailure> read_trajectory(const std::string& path, TrajectoryFormat* format_read) {
  return catching<RecordedTrajectory>([&] {
    const Reporter r(path);
    std::optional<TrajectoryFormat> format = trajectory_format_of(path);
    const std::string ext = extension_of(path);
    if (!format && !ext.empty())
      r.fail(0, "unknown extension " + show(ext) + ": expected .csv, .yaml or .yml", IoFailure::syntax_error);
    // CSV and plain YAML sample rows are read as text; the rest of a YAML has its own cap (read_yaml).
    const std::string text = read_text_file(path, "a trajectory file", kMaxTextFileBytes);
    if (!format) format = sniff_trajectory_format(text);  // no extension (a pipe, <(cat t.csv))
    if (format_read) *format_read = *format;
    return *format == TrajectoryFormat::csv ? read_csv(text, r) : read_yaml(path, text, r);
  });
}

Result<RecordedTrajectory, IoFailure> parse_trajectory(const std::string& text, TrajectoryFormat format,
                                                       const std::string& name) {
  return catching<RecordedTrajectory>([&] {
    const Reporter r(name);
    check_text(name, text);
    return format == TrajectoryFormat::csv ? read_csv(text, r) : read_yaml(name, text, r);
  });
}

}  // namespace fivebar::io
