#include <fivebar/io/problem_file.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fivebar/io/path.hpp>
#include <fivebar/io/yaml_out.hpp>
#include "io/file_error.hpp"
#include "io/text.hpp"
#include "io/yaml_read.hpp"

namespace fivebar::io {

const ProblemValue* ProblemRecord::option(const std::string& key) const {
  for (const auto& [k, v] : options)
    if (k == key) return &v;
  return nullptr;
}

std::string ProblemRecord::where(const std::string& key) const {
  const ProblemValue* v = option(key);
  return (v && v->from_defaults ? std::string("defaults") : "problem '" + id + "'") + "." + key;  // ids are valid here
}

namespace {

const YamlReader::Keys kOptionKeys = {"t_cross", "duration", "criterion", "vanish", "degree", "rest_acceleration",
                                      "snap", "locus_tolerance", "rate", "optimize", "solver", "torque_limit",
                                      "free_ts", "max_iter", "joint_velocity_limit", "joint_acceleration_limit",
                                      "task_speed_limit"};
const YamlReader::Keys kRecordKeys = {"id", "start", "singular", "via", "via_time", "end", "t_cross", "duration", "criterion", "vanish",
                                      "degree", "rest_acceleration", "snap", "locus_tolerance", "rate", "optimize",
                                      "solver", "torque_limit", "free_ts", "max_iter", "joint_velocity_limit",
                                      "joint_acceleration_limit", "task_speed_limit"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Ids name DIR/<id>.csv: no path characters, no leading dot (hidden files, "..") and nothing that
// could be taken for a summary file (summary*.csv) on any file system.
constexpr size_t kMaxIdLength = 200;
bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > kMaxIdLength || id[0] == '.' || lower(id).compare(0, 7, "summary") == 0) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}
const char* kIdRule = "id must be letters, digits, '_', '-' or '.', not start with '.' or 'summary' (it names the output file)";

// How messages name a problem: its id, shortened when long (the length rule comes first, so an id
// of 100 kB is never echoed in full).
std::string problem_name(const std::string& id) { return "problem " + show(id); }
std::string id_reason(const std::string& id) {
  if (id.size() > kMaxIdLength)
    return "id of " + std::to_string(id.size()) + " characters: at most " + std::to_string(kMaxIdLength) +
           " (it names the output file)";
  return kIdRule;
}

ProblemValueType type_of(const std::string& key) {
  for (const ProblemKey& k : kProblemKeys)
    if (key == k.key) return k.type;
  return ProblemValueType::name;
}

// The value of `key` from its text: type-checked. Returns an empty string on success, else the reason.
std::string typed(const std::string& key, const std::string& text, ProblemValue& v) {
  v.type = type_of(key);
  if (v.type == ProblemValueType::name) v.text = text;
  double x = 0;
  const Parse parsed = parse_number(text, x);
  const bool is_number = parsed == Parse::ok && std::isfinite(x);
  if (parsed == Parse::out_of_range && (v.type == ProblemValueType::number || v.type == ProblemValueType::integer))
    return std::string(kOutOfRange) + ", got " + show(text);
  switch (v.type) {
    case ProblemValueType::number:
      if (!is_number) return "expected a number, got " + show(text);
      v.number = x;
      return "";
    case ProblemValueType::integer:
      // Written whole, as the CLI's integer options (README "Bad input"): 2.0 and 2e0 are not counts.
      if (!is_number || x != std::floor(x) || text.find_first_of(".eE") != std::string::npos)
        return "expected a whole number, got " + show(text);
      if (std::abs(x) > 1e9) return "expected a whole number of magnitude at most 1e9, got " + show(text);
      v.number = x;
      return "";
    case ProblemValueType::boolean:
      if (text == "true") v.number = 1;
      else if (text == "false") v.number = 0;
      else return "expected true or false, got " + show(text);
      return "";
    case ProblemValueType::name:
      if (text.empty()) return "expected a value";
      return "";
  }
  return "unknown option";
}

// Defaults overridden by a problem's own options, in kProblemKeys order.
std::vector<std::pair<std::string, ProblemValue>> merged(const std::map<std::string, ProblemValue>& defaults,
                                                         const std::map<std::string, ProblemValue>& own) {
  std::vector<std::pair<std::string, ProblemValue>> out;
  for (const ProblemKey& k : kProblemKeys) {
    if (auto it = own.find(k.key); it != own.end()) out.emplace_back(k.key, it->second);
    else if (auto d = defaults.find(k.key); d != defaults.end()) out.emplace_back(k.key, d->second);
  }
  return out;
}

class ProblemYaml : public YamlReader {
 public:
  explicit ProblemYaml(std::string path) : YamlReader(std::move(path)) {}

  std::vector<ProblemRecord> load(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull()) fail_at(YAML::Mark::null_mark(), "", "file is empty");
    unique_keys(root);
    check_map(root, "", {"format", "defaults", "problems"});
    if (const YAML::Node f = root["format"]; f.IsDefined() && string(f, "format") != "fivebar-problems")
      fail(f, "format", "expected 'fivebar-problems', got " + describe(f));
    std::map<std::string, ProblemValue> defaults;
    if (const YAML::Node d = root["defaults"]; d.IsDefined() && !d.IsNull()) {
      check_map(d, "defaults", kOptionKeys);
      for (const auto& kv : d) {
        defaults[kv.first.Scalar()] = option(kv.second, "defaults." + kv.first.Scalar(), kv.first.Scalar());
        defaults[kv.first.Scalar()].from_defaults = true;
      }
    }
    const YAML::Node list = require(root, "", "problems");
    if (!list.IsSequence() || list.size() == 0) fail(list, "problems", "expected a non-empty list of problems, got " + describe(list));
    std::vector<ProblemRecord> out;
    std::map<std::string, int> seen;
    size_t i = 0;
    for (auto it = list.begin(); it != list.end(); ++it, ++i) {  // iterators: list[i] is O(i) in yaml-cpp
      const YAML::Node n = *it;
      ProblemRecord p;
      p.line = n.Mark().line + 1;
      const std::string at = "problems[" + std::to_string(i) + "]";
      check_map(n, at, kRecordKeys);
      p.id = string(require(n, at, "id"), at + ".id");
      const std::string pre = problem_name(p.id);
      if (!valid_id(p.id)) fail(n["id"], pre, id_reason(p.id));
      if (auto [it2, fresh] = seen.emplace(lower(p.id), p.line); !fresh)
        fail(n["id"], pre, "duplicate id, ignoring case (first defined on line " + std::to_string(it2->second) + ")");
      p.start = pair(require(n, pre, "start"), pre + ".start");
      p.end = pair(require(n, pre, "end"), pre + ".end");
      const YAML::Node s = n["singular"];  // none: where the segment start -> end meets the locus
      if (!s.IsDefined()) p.singular_segment = true;
      else if (s.IsScalar() && s.Scalar() == "auto") p.singular_auto = true;
      else if (s.IsSequence() && s.size() > 0 && s[0].IsSequence()) chain(n, pre, p);
      else p.singular = pair(s, pre + ".singular");
      if (!p.chain)  // the chain's keys need its list of crossing points
        for (const char* k : {"via", "via_time"})
          if (const YAML::Node v = n[k]; v.IsDefined())
            fail(v, pre + "." + k, "needs singular as a list of crossing points [[x1, y1], [x2, y2], ...] (a chain of crossings, docs/chains.md)");
      if (const YAML::Node t = n["t_cross"]; !p.chain && t.IsDefined() && t.IsSequence())
        fail(t, pre + ".t_cross", "a list of crossing times needs singular as a list of crossing points (a chain); one crossing takes one time (s)");
      std::map<std::string, ProblemValue> own;
      for (const auto& kv : n) {
        const std::string k = kv.first.Scalar();
        if (k != "id" && k != "start" && k != "end" && k != "singular" && k != "via" && k != "via_time" && !(k == "t_cross" && p.chain))
          own[k] = option(kv.second, pre + "." + k, k);
      }
      p.options = merged(defaults, own);
      if (p.chain)  // a default t_cross (one time) does not apply to a chain: README "Problem files"
        p.options.erase(std::remove_if(p.options.begin(), p.options.end(), [](const auto& kv) { return kv.first == "t_cross"; }),
                        p.options.end());
      out.push_back(std::move(p));
    }
    return out;
  }

 private:
  Vec2 pair(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected [x, y] in metres, got " + describe(n));
    return Vec2(number(n[0], key + "[0]"), number(n[1], key + "[1]"));
  }
  // A chain of crossings (README "Problem files"): the points, n - 1 vias, the optional time lists.
  void chain(const YAML::Node& n, const std::string& pre, ProblemRecord& p) const {
    const YAML::Node s = n["singular"];
    p.chain = true;
    for (size_t k = 0; k < s.size(); ++k) p.chain_singular.push_back(pair(s[k], pre + ".singular[" + std::to_string(k) + "]"));
    p.singular = p.chain_singular.front();
    const size_t want = p.chain_singular.size() - 1;
    auto count = [&](const YAML::Node& at, const std::string& key, size_t got, size_t need, const std::string& what) {
      if (got != need)
        fail(at, pre + "." + key, std::to_string(p.chain_singular.size()) + " crossing point(s) need exactly " +
                                     std::to_string(need) + " " + what + "; got " + std::to_string(got));
    };
    const YAML::Node v = n["via"];
    if (v.IsDefined() && !v.IsSequence()) fail(v, pre + ".via", "expected a list of stops [[x, y], ...] in metres, got " + describe(v));
    if (v.IsDefined())
      for (size_t k = 0; k < v.size(); ++k) p.via.push_back(pair(v[k], pre + ".via[" + std::to_string(k) + "]"));
    count(v.IsDefined() ? v : s, "via", p.via.size(), want, "via(s), one between each two crossings");
    auto times = [&](const char* key, std::vector<double>& out, size_t need, const std::string& what) {
      const YAML::Node t = n[key];
      if (!t.IsDefined()) return;
      if (!t.IsSequence())
        fail(t, pre + "." + key, "a chain takes a list of times [t1, ...] (s from the start), got " + describe(t));
      for (size_t k = 0; k < t.size(); ++k) out.push_back(number(t[k], pre + "." + key + "[" + std::to_string(k) + "]"));
      count(t, key, out.size(), need, what);
    };
    times("via_time", p.via_time, want, "via time(s), one per via");
    times("t_cross", p.chain_t_cross, p.chain_singular.size(), "crossing time(s), one per crossing");
  }
  ProblemValue option(const YAML::Node& v, const std::string& where, const std::string& name) const {
    if (!v.IsScalar()) fail(v, where, "expected a value, got " + describe(v));
    ProblemValue pv;
    pv.line = v.Mark().line + 1;
    // As in robot files: a quoted value ('2', "true") is not a number, nor a whole number or a
    // boolean (issue 33); names (id, criterion, ...) may be quoted.
    if (const ProblemValueType t = type_of(name); t != ProblemValueType::name && !numeric_scalar(v) &&
                                                  !(t == ProblemValueType::boolean && v.Tag() == "tag:yaml.org,2002:bool"))
      fail(v, where, std::string("expected ") + (t == ProblemValueType::boolean ? "true or false" : t == ProblemValueType::integer ? "a whole number" : "a number") +
                         ", got " + describe(v) + " (a quoted value is not a " + (t == ProblemValueType::boolean ? "boolean" : "number") + ")");
    const std::string err = typed(name, v.Scalar(), pv);
    if (!err.empty()) fail(v, where, err);
    return pv;
  }
};

// The plain form (README "Problem files": what --generate and write_problems_yaml() write, and
// most hand-written files): top-level `format`, `defaults`, `problems` keys, one `key: value` per
// line, values plain scalars or `[x, y]`, whole-line and trailing comments. Read line by line
// without building yaml-cpp's document (issue 15: 10^4 problems in 0.37 s with yaml-cpp). It
// accepts only texts on which it decides what the yaml-cpp reader decides; anything else, and any
// input the reader would refuse, gives nullopt, and the yaml-cpp reader then reads the file (and
// words the error). tests/test_problem_file.cpp compares the two on generated and mutated files.
class PlainProblems {
 public:
  std::optional<std::vector<ProblemRecord>> read(std::string_view text) {
    for (unsigned char c : text)  // tabs, CR, control bytes, non-ASCII: yaml-cpp's rules differ in detail
      if ((c < 0x20 && c != '\n') || c >= 0x7f) return std::nullopt;
    if (yaml_entries(text) > kMaxYamlEntries) return std::nullopt;  // the yaml-cpp reader refuses it
    size_t pos = 0;
    int number = 0;
    while (pos < text.size()) {
      size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      std::string_view line = text.substr(pos, eol - pos);
      pos = eol + 1, ++number;
      if (!this->line(line, number)) return std::nullopt;
    }
    if (!finish_item() || !seen_problems_ || out_.empty()) return std::nullopt;
    for (size_t i = 0; i < out_.size(); ++i) out_[i].options = merged(defaults_, own_[i]);  // defaults may come last
    return std::move(out_);
  }

 private:
  enum class Section { top, defaults, problems } section_ = Section::top;
  struct Entry {
    std::string_view key, value;
    int line;
  };
  int defaults_indent_ = -1, item_indent_ = -1;
  bool seen_format_ = false, seen_defaults_ = false, seen_problems_ = false, in_item_ = false;
  int item_line_ = 0;
  std::vector<Entry> item_;
  std::map<std::string, ProblemValue> defaults_;
  std::map<std::string, int> ids_;
  std::vector<ProblemRecord> out_;
  std::vector<std::map<std::string, ProblemValue>> own_;  // each record's own options

  static bool in(const YamlReader::Keys& keys, std::string_view k) {
    for (const char* key : keys)
      if (k == key) return true;
    return false;
  }
  // A plain scalar the two readers see alike: no spaces, quotes, flow or comment characters, no
  // ':', not YAML's null, not starting with an indicator (a '-' only before a digit or '.').
  static bool plain(std::string_view v) {
    if (v.empty() || v == "~" || v == "null" || v == "Null" || v == "NULL") return false;
    if (std::string_view("?:,[]{}#&*!|>'\"%@`").find(v[0]) != std::string_view::npos) return false;
    if (v[0] == '-' && (v.size() == 1 || !(std::isdigit(static_cast<unsigned char>(v[1])) || v[1] == '.'))) return false;
    return v.find_first_of(" ,[]{}#'\":") == std::string_view::npos;
  }
  // `key: value` or `key:`; the key of letters, digits and '_'.
  static bool key_value(std::string_view body, std::string_view& key, std::string_view& value) {
    size_t i = 0;
    while (i < body.size() && (std::isalnum(static_cast<unsigned char>(body[i])) || body[i] == '_')) ++i;
    if (i == 0 || i >= body.size() || body[i] != ':') return false;
    key = body.substr(0, i), value = body.substr(i + 1);
    if (value.empty()) return true;
    if (value[0] != ' ') return false;
    value.remove_prefix(value.find_first_not_of(' '));
    return true;
  }
  // As YamlReader::number on a plain scalar; false where it would refuse.
  static bool number(std::string_view v, double& x) {
    if (!plain(v) || is_yaml_special(std::string(v))) return false;
    if (v.size() > 1 && v[0] == '+' && v[1] != '-' && v[1] != '+') v.remove_prefix(1);
    const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    return ec == std::errc() && ptr == v.data() + v.size() && std::isfinite(x);
  }
  // `[x, y]` of two numbers.
  static bool pair(std::string_view v, Vec2& out) {
    if (v.size() < 5 || v.front() != '[' || v.back() != ']') return false;
    v = v.substr(1, v.size() - 2);
    const size_t comma = v.find(',');
    if (comma == std::string_view::npos) return false;
    auto trim = [](std::string_view t) {
      const size_t a = t.find_first_not_of(' '), b = t.find_last_not_of(' ');
      return a == std::string_view::npos ? std::string_view() : t.substr(a, b - a + 1);
    };
    double x = 0, y = 0;
    if (!number(trim(v.substr(0, comma)), x) || !number(trim(v.substr(comma + 1)), y)) return false;
    out = Vec2(x, y);
    return true;
  }
  static bool option(std::string_view key, std::string_view value, int line, ProblemValue& pv) {
    if (!plain(value)) return false;
    pv.line = line;
    return typed(std::string(key), std::string(value), pv).empty();
  }

  bool line(std::string_view l, int number) {
    const size_t first = l.find_first_not_of(' ');
    if (first == std::string_view::npos || l[first] == '#') return true;  // blank or comment
    if (const size_t hash = l.find(" #"); hash != std::string_view::npos) l = l.substr(0, hash);
    l = l.substr(0, l.find_last_not_of(' ') + 1);
    const int indent = static_cast<int>(first);
    std::string_view body = l.substr(first), key, value;
    if (body.compare(0, 2, "- ") == 0 || body == "-") {
      if (section_ != Section::problems || body == "-" || (item_indent_ >= 0 && indent != item_indent_)) return false;
      item_indent_ = indent;
      if (!finish_item()) return false;
      body.remove_prefix(2);
      if (body.empty() || body[0] == ' ' || !key_value(body, key, value) || value.empty()) return false;
      in_item_ = true, item_line_ = number;
      item_.push_back({key, value, number});
      return true;
    }
    if (!key_value(body, key, value)) return false;
    if (indent == 0) {  // a top-level key ends the section before it
      if (!finish_item()) return false;
      in_item_ = false;
      if (key == "format") {
        if (seen_format_ || value != "fivebar-problems") return false;
        seen_format_ = true, section_ = Section::top;
      } else if (key == "defaults") {
        if (seen_defaults_ || !value.empty()) return false;
        seen_defaults_ = true, section_ = Section::defaults;
      } else if (key == "problems") {
        if (seen_problems_ || !value.empty()) return false;
        seen_problems_ = true, section_ = Section::problems;
      } else {
        return false;
      }
      return true;
    }
    if (value.empty()) return false;
    if (section_ == Section::defaults) {
      if (defaults_indent_ >= 0 && indent != defaults_indent_) return false;
      defaults_indent_ = indent;
      const std::string k(key);
      if (!in(kOptionKeys, key) || defaults_.count(k)) return false;
      ProblemValue& pv = defaults_[k];
      if (!option(key, value, number, pv)) return false;
      pv.from_defaults = true;
      return true;
    }
    if (section_ != Section::problems || !in_item_ || indent != item_indent_ + 2) return false;
    item_.push_back({key, value, number});
    return true;
  }

  // The record of the item read so far, checked as ProblemYaml::load() checks it.
  bool finish_item() {
    if (item_.empty()) return true;
    ProblemRecord p;
    p.line = item_line_;
    std::map<std::string, ProblemValue> own;
    bool id = false, start = false, end = false;
    p.singular_segment = true;
    for (size_t i = 0; i < item_.size(); ++i) {
      const Entry& e = item_[i];
      for (size_t j = 0; j < i; ++j)
        if (item_[j].key == e.key) return false;
      if (!in(kRecordKeys, e.key) || e.key == "via" || e.key == "via_time") return false;
      if (e.key == "id") {
        if (!plain(e.value)) return false;
        p.id = std::string(e.value), id = true;
      } else if (e.key == "start") {
        if (!pair(e.value, p.start)) return false;
        start = true;
      } else if (e.key == "end") {
        if (!pair(e.value, p.end)) return false;
        end = true;
      } else if (e.key == "singular") {
        p.singular_segment = false;
        if (e.value == "auto") p.singular_auto = true;
        else if (!pair(e.value, p.singular)) return false;
      } else if (!option(e.key, e.value, e.line, own[std::string(e.key)])) {
        return false;
      }
    }
    if (!id || !start || !end || !valid_id(p.id) || !ids_.emplace(lower(p.id), p.line).second) return false;
    out_.push_back(std::move(p));
    own_.push_back(std::move(own));
    item_.clear();
    return true;
  }
};

// CSV problem records from `all`, line by line.
std::vector<ProblemRecord> parse_csv(std::string_view all, const std::string& path) {
  auto fail = [&](int line, const std::string& why, IoFailure kind = IoFailure::invalid) -> void {
    throw FileError(kind, "", path + ":" + std::to_string(line) + ": " + why);
  };
  std::vector<std::string> names;
  std::vector<ProblemRecord> out;
  out.reserve(static_cast<size_t>(std::count(all.begin(), all.end(), '\n')));
  std::unordered_map<std::string, int> seen;
  seen.reserve(out.capacity());
  int line = 0;
  const char* required[] = {"id", "start_x", "start_y", "singular_x", "singular_y", "end_x", "end_y"};
  std::map<std::string, size_t> col;
  // Looked up once, after the header: the required columns in `required` order, then the options given.
  size_t c_id = 0, c_sx = 0, c_sy = 0, c_gx = 0, c_gy = 0, c_ex = 0, c_ey = 0;
  std::vector<std::pair<const char*, size_t>> option_cols;
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);  // a UTF-8 byte order mark
  for (size_t pos = 0; pos < all.size();) {
    size_t nl = all.find('\n', pos);
    if (nl == std::string_view::npos) nl = all.size();
    std::string_view text = all.substr(pos, nl - pos);
    pos = nl + 1;
    ++line;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (blank(text)) continue;
    const size_t nf = field_count(text);  // before splitting: a line of 10^8 commas is not split
    if (names.empty() && nf > kMaxCsvFields)
      fail(line, "header has " + std::to_string(nf) + " fields, more than " + std::to_string(kMaxCsvFields), IoFailure::syntax_error);
    if (!names.empty() && nf != names.size())
      fail(line, "row has " + std::to_string(nf) + " fields, expected " + std::to_string(names.size()));
    const std::vector<std::string_view> f = split(text);
    if (names.empty()) {
      for (size_t i = 0; i < f.size(); ++i) {
        const std::string n(trim(f[i]));
        bool known = false;
        for (const char* r : required) known |= n == r;
        for (const char* o : kOptionKeys) known |= n == o;
        if (n == "via" || n == "via_time")  // README "Problem files": lists have no columns
          fail(line, "column " + show(n) + ": a chain of crossings (several crossing points with vias) is written in a YAML problem file only", IoFailure::syntax_error);
        if (!known) fail(line, "unknown column " + show(n), IoFailure::syntax_error);
        if (!col.emplace(n, i).second) fail(line, "duplicate column " + show(n), IoFailure::syntax_error);
        names.push_back(n);
      }
      for (const char* r : required)
        if (!col.count(r)) fail(line, std::string("missing column '") + r + "'", IoFailure::syntax_error);
      c_id = col["id"], c_sx = col["start_x"], c_sy = col["start_y"], c_gx = col["singular_x"];
      c_gy = col["singular_y"], c_ex = col["end_x"], c_ey = col["end_y"];
      for (const char* o : kOptionKeys)
        if (const auto it = col.find(o); it != col.end()) option_cols.emplace_back(o, it->second);
      continue;
    }
    ProblemRecord p;
    p.line = line;
    p.id = std::string(trim(f[c_id]));
    const std::string pre = problem_name(p.id);
    if (!valid_id(p.id)) fail(line, pre + ": " + id_reason(p.id));
    if (auto [it, fresh] = seen.emplace(lower(p.id), line); !fresh)
      fail(line, pre + ": duplicate id, ignoring case (first defined on line " + std::to_string(it->second) + ")");
    auto num = [&](const char* c, size_t index) {
      double x = 0;
      const std::string_view v = trim(f[index]);
      const Parse parsed = parse_number(v, x);
      if (parsed == Parse::out_of_range) fail(line, pre + ": " + c + ": " + kOutOfRange + ", got " + show(v));
      if (parsed != Parse::ok || !std::isfinite(x))
        fail(line, pre + ": " + c + ": expected a finite number, got " + show(v));
      return x;
    };
    p.start = Vec2(num("start_x", c_sx), num("start_y", c_sy));
    p.end = Vec2(num("end_x", c_ex), num("end_y", c_ey));
    if (trim(f[c_gx]) == "auto" && trim(f[c_gy]) == "auto") p.singular_auto = true;
    else if (trim(f[c_gx]) == "segment" && trim(f[c_gy]) == "segment") p.singular_segment = true;
    else p.singular = Vec2(num("singular_x", c_gx), num("singular_y", c_gy));
    std::map<std::string, ProblemValue> own;
    for (const auto& [o, index] : option_cols) {
      const std::string v(trim(f[index]));
      if (v.empty()) continue;  // file default
      ProblemValue pv;
      pv.line = line;
      const std::string err = typed(o, v, pv);
      if (!err.empty()) fail(line, pre + ": " + o + ": " + err);
      own[o] = pv;
    }
    p.options = merged({}, own);
    out.push_back(std::move(p));
  }
  if (names.empty()) throw FileError(IoFailure::syntax_error, "", path + ": file is empty (expected a header line)");
  if (out.empty()) throw FileError(IoFailure::invalid, "", path + ": no problems after the header");
  return out;
}

// An option value as the writers print it.
std::string text_of(const ProblemValue& v) {
  switch (v.type) {
    case ProblemValueType::number: return g17(v.number);
    case ProblemValueType::integer: return std::to_string(static_cast<long>(v.number));
    case ProblemValueType::boolean: return v.number != 0 ? "true" : "false";
    case ProblemValueType::name: return v.text;
  }
  return v.text;
}

const char* const kYamlWhat = "a YAML problem file";
const std::string kYamlHint = " (about 100 000 problems; a CSV problem file may be " +
                              size_text(static_cast<double>(kMaxTextFileBytes)) + ")";

[[noreturn]] void too_large(const std::string& path, double bytes) {
  throw FileError(IoFailure::invalid, "",
                  path + ": is " + size_text(bytes) + ", more than the " + size_text(kMaxYamlProblemFileBytes) + " " +
                      kYamlWhat + " may be" + kYamlHint);
}

std::vector<ProblemRecord> parse_yaml_cpp(const std::string& text, const std::string& path);

std::vector<ProblemRecord> parse_yaml(const std::string& text, const std::string& path) {
  if (text.size() > kMaxYamlProblemFileBytes) too_large(path, static_cast<double>(text.size()));
  if (std::optional<std::vector<ProblemRecord>> plain = PlainProblems().read(text)) return std::move(*plain);
  return parse_yaml_cpp(text, path);
}

std::vector<ProblemRecord> parse_yaml_cpp(const std::string& text, const std::string& path) {
  ProblemYaml reader(path);
  const YAML::Node doc = load_one_document(path, text);
  try {
    return reader.load(doc);
  } catch (const YAML::Exception& e) {
    reader.fail_at(e.mark, "", e.msg);
  }
}

}  // namespace

Result<std::vector<ProblemRecord>, IoFailure> read_problem_file(const std::string& path) {
  return catching<std::vector<ProblemRecord>>([&] {
    const std::string ext = extension_of(path);
    if (ext != ".csv" && ext != ".yaml" && ext != ".yml")
      throw FileError(IoFailure::syntax_error, "", path + ": unknown extension '" + ext + "': expected .yaml, .yml or .csv");
    if (ext == ".csv") return parse_csv(read_text_file(path, "a CSV problem file", kMaxTextFileBytes), path);
    return parse_yaml(read_text_file(path, kYamlWhat, kMaxYamlProblemFileBytes, kYamlHint), path);
  });
}

Result<std::vector<ProblemRecord>, IoFailure> parse_problem_file(const std::string& text, bool csv,
                                                                 const std::string& name) {
  return catching<std::vector<ProblemRecord>>([&] {
    check_text(name, text);
    if (csv) {
      if (text.size() > kMaxTextFileBytes)
        throw FileError(IoFailure::invalid, "", name + ": is " + size_text(static_cast<double>(text.size())) +
                                                   ", more than the " + size_text(kMaxTextFileBytes) +
                                                   " a CSV problem file may be");
      return parse_csv(text, name);
    }
    return parse_yaml(text, name);
  });
}

std::optional<std::vector<ProblemRecord>> detail::parse_plain_problems(std::string_view text) {
  return PlainProblems().read(text);
}

Result<std::vector<ProblemRecord>, IoFailure> detail::parse_problem_yaml_reference(const std::string& text,
                                                                                  const std::string& name) {
  return catching<std::vector<ProblemRecord>>([&] {
    check_text(name, text);
    return parse_yaml_cpp(text, name);
  });
}

void write_problems_yaml(std::ostream& os, const std::vector<ProblemRecord>& problems, const std::string& comment) {
  YamlOut y;
  if (!comment.empty()) y.comment(comment);
  y.begin_map();
  y.key("format").value("fivebar-problems");
  y.key("problems").begin_seq();
  for (const ProblemRecord& p : problems) {
    y.begin_map();
    y.key("id").value(p.id);
    y.vec("start", p.start);
    auto list = [&](const char* key, const std::vector<Vec2>& pts) {
      y.key(key).begin_seq(YamlOut::Style::flow);
      for (const Vec2& q : pts) y.begin_seq(YamlOut::Style::flow).number(q.x()).number(q.y()).end_seq();
      y.end_seq();
    };
    auto times = [&](const char* key, const std::vector<double>& ts) {
      if (ts.empty()) return;
      y.key(key).begin_seq(YamlOut::Style::flow);
      for (double t : ts) y.number(t);
      y.end_seq();
    };
    if (p.chain) {
      list("singular", p.chain_singular);
      list("via", p.via);
      times("via_time", p.via_time);
      times("t_cross", p.chain_t_cross);
    } else if (p.singular_auto) y.key("singular").value("auto");
    else if (!p.singular_segment) y.vec("singular", p.singular);
    y.vec("end", p.end);
    for (const auto& [k, v] : p.options) {
      y.key(k);
      switch (v.type) {
        case ProblemValueType::number: y.number(v.number); break;
        case ProblemValueType::integer: y.value(static_cast<long>(v.number)); break;
        case ProblemValueType::boolean: y.value(v.number != 0); break;
        case ProblemValueType::name: y.value(v.text); break;
      }
    }
    y.end_map();
  }
  y.end_seq().end_map();
  os << y.str() << '\n';
}

Result<void, IoFailure> write_problems_csv(std::ostream& os, const std::vector<ProblemRecord>& problems) {
  for (const ProblemRecord& p : problems)  // README "Problem files": a chain's lists have no columns
    if (p.chain)
      return Result<void, IoFailure>::failure(IoFailure::invalid, "problems",
                                              problem_name(p.id) + ": a chain of crossings (" +
                                                  std::to_string(p.chain_singular.size()) +
                                                  " crossing points, vias) cannot be written as CSV; write a YAML problem file");
  std::vector<std::string> keys;
  for (const ProblemKey& k : kProblemKeys)
    for (const ProblemRecord& p : problems)
      if (p.option(k.key)) {
        keys.emplace_back(k.key);
        break;
      }
  os << "id,start_x,start_y,singular_x,singular_y,end_x,end_y";
  for (const std::string& k : keys) os << ',' << k;
  os << '\n';
  for (const ProblemRecord& p : problems) {
    os << p.id << ',' << g17(p.start.x()) << ',' << g17(p.start.y()) << ','
       << (p.singular_auto ? "auto" : p.singular_segment ? "segment" : g17(p.singular.x())) << ','
       << (p.singular_auto ? "auto" : p.singular_segment ? "segment" : g17(p.singular.y()))
       << ',' << g17(p.end.x()) << ',' << g17(p.end.y());
    for (const std::string& k : keys) {
      os << ',';
      if (const ProblemValue* v = p.option(k)) os << text_of(*v);
    }
    os << '\n';
  }
  return Result<void, IoFailure>::success();
}

}  // namespace fivebar::io
