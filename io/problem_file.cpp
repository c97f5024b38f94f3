#include <fivebar/io/problem_file.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/text.hpp"
#include "io/yaml_emit.hpp"
#include "io/yaml_read.hpp"

namespace fivebar::io {

namespace {

[[noreturn]] void raise_problem_error(const std::string& m) { throw ProblemFileError(m); }

// Option keys that a problem may set and `defaults` may set for all.
const YamlReader::Keys kOptionKeys = {"t_cross", "duration", "criterion", "vanish", "degree", "rest_acceleration",
                                      "snap", "locus_tolerance", "rate", "optimize", "solver", "torque_limit",
                                      "free_ts", "max_iter"};
const YamlReader::Keys kProblemKeys = {"id", "start", "singular", "end", "t_cross", "duration", "criterion", "vanish",
                                       "degree", "rest_acceleration", "snap", "locus_tolerance", "rate", "optimize",
                                       "solver", "torque_limit", "free_ts", "max_iter"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Ids name DIR/<id>.csv: no path characters, no leading dot (hidden files, "..") and nothing that
// could be taken for a summary file (summary*.csv) on any file system.
bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 200 || id[0] == '.' || lower(id).compare(0, 7, "summary") == 0) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}
const char* kIdRule = "id must be letters, digits, '_', '-' or '.', not start with '.' or 'summary' (it names the output file)";

// One option (a key of kOptionKeys) from text, shared by the YAML and CSV readers. Returns an
// empty string on success, else the reason.
std::string set_option(BatchProblem& p, const std::string& key, const std::string& text, bool is_number, double x) {
  PlanRequest& r = p.request;
  auto need_number = [&]() -> std::string { return is_number ? "" : "expected a number, got '" + text + "'"; };
  auto need_int = [&](int lo, int hi, int& out) -> std::string {
    if (!is_number || x != std::floor(x)) return "expected an integer, got '" + text + "'";
    if (x < lo || x > hi) return "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + text + "'";
    out = static_cast<int>(x);
    return "";
  };
  auto need_bool = [&](bool& out) -> std::string {
    if (text == "true") out = true;
    else if (text == "false") out = false;
    else return "expected true or false, got '" + text + "'";
    return "";
  };
  if (key == "t_cross" || key == "duration" || key == "locus_tolerance" || key == "rate") {
    if (std::string e = need_number(); !e.empty()) return e;
    if (!(x > 0)) return "must be > 0, got '" + text + "'";
    (key == "t_cross" ? r.t_cross : key == "duration" ? r.duration : key == "rate" ? p.rate : r.locus_tolerance) = x;
    return "";
  }
  if (key == "criterion") {
    if (text == "wp-zero") r.criterion = Criterion::wp_zero;
    else if (text == "reciprocal") r.criterion = Criterion::reciprocal;
    else return "expected wp-zero or reciprocal, got '" + text + "'";
    return "";
  }
  if (key == "optimize") {
    if (text != "torque" && text != "peak" && text != "time") return "expected torque, peak or time, got '" + text + "'";
    p.optimize = text;
    return "";
  }
  if (key == "solver") {
    if (text != "ipopt" && text != "nlopt") return "expected ipopt or nlopt, got '" + text + "'";
    p.solver = text;
    return "";
  }
  if (key == "torque_limit") {
    if (std::string e = need_number(); !e.empty()) return e;
    if (!(x > 0)) return "must be > 0, got '" + text + "'";
    p.torque_limit = x;
    return "";
  }
  if (key == "free_ts") return need_bool(p.free_ts);
  if (key == "max_iter") return need_int(1, 100000, p.max_iter);
  if (key == "vanish") return need_int(0, 6, r.vanish);
  if (key == "degree") return need_int(0, kMaxDegree, r.degree);
  if (key == "rest_acceleration") return need_bool(r.rest_acceleration);
  if (key == "snap") return need_bool(r.snap);
  return "unknown option";
}

class ProblemYaml : public YamlReader {
 public:
  explicit ProblemYaml(std::string path) : YamlReader(std::move(path), raise_problem_error) {}

  std::vector<BatchProblem> load(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull()) fail_at(YAML::Mark::null_mark(), "", "file is empty");
    check_map(root, "", {"format", "defaults", "problems"});
    if (const YAML::Node f = root["format"]; f.IsDefined() && string(f, "format") != "fivebar-problems")
      fail(f, "format", "expected 'fivebar-problems', got " + describe(f));
    BatchProblem defaults;
    if (const YAML::Node d = root["defaults"]; d.IsDefined() && !d.IsNull()) {
      check_map(d, "defaults", kOptionKeys);
      for (const auto& kv : d) option(defaults, kv.second, "defaults." + kv.first.Scalar(), kv.first.Scalar());
    }
    const YAML::Node list = require(root, "", "problems");
    if (!list.IsSequence() || list.size() == 0) fail(list, "problems", "expected a non-empty list of problems, got " + describe(list));
    std::vector<BatchProblem> out;
    std::map<std::string, int> seen;
    size_t i = 0;
    for (auto it = list.begin(); it != list.end(); ++it, ++i) {  // iterators: list[i] is O(i) in yaml-cpp
      const YAML::Node n = *it;
      BatchProblem p = defaults;
      p.line = n.Mark().line + 1;
      const std::string at = "problems[" + std::to_string(i) + "]";
      check_map(n, at, kProblemKeys);
      p.id = string(require(n, at, "id"), at + ".id");
      const std::string pre = "problem '" + p.id + "'";
      if (!valid_id(p.id)) fail(n["id"], pre, kIdRule);
      if (auto [it, fresh] = seen.emplace(lower(p.id), p.line); !fresh)
        fail(n["id"], pre, "duplicate id, ignoring case (first defined on line " + std::to_string(it->second) + ")");
      p.request.start = pair(require(n, pre, "start"), pre + ".start");
      p.request.end = pair(require(n, pre, "end"), pre + ".end");
      const YAML::Node s = require(n, pre, "singular");
      if (s.IsScalar() && s.Scalar() == "auto") p.singular_auto = true;
      else p.request.singular = pair(s, pre + ".singular");
      for (const auto& kv : n) {
        const std::string k = kv.first.Scalar();
        if (k != "id" && k != "start" && k != "end" && k != "singular") option(p, kv.second, pre + "." + k, k);
      }
      out.push_back(p);
    }
    return out;
  }

 private:
  Vec2 pair(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected [x, y] in metres, got " + describe(n));
    return Vec2(number(n[0], key + "[0]"), number(n[1], key + "[1]"));
  }
  void option(BatchProblem& p, const YAML::Node& v, const std::string& key, const std::string& name) const {
    if (!v.IsScalar()) fail(v, key, "expected a value, got " + describe(v));
    double x = 0;
    const bool is_num = parse_number(v.Scalar(), x) == Parse::ok && std::isfinite(x);
    const std::string err = set_option(p, name, v.Scalar(), is_num, x);
    if (!err.empty()) fail(v, key, err);
  }
};

std::vector<BatchProblem> load_csv(const std::string& path) {
  auto fail = [&](int line, const std::string& why) -> void { throw ProblemFileError(path + ":" + std::to_string(line) + ": " + why); };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ProblemFileError(path + ": is a directory, not a problem file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProblemFileError(path + ": cannot open file: " + std::strerror(errno));
  std::string text;
  std::vector<std::string> names;
  std::vector<BatchProblem> out;
  std::map<std::string, int> seen;
  int line = 0;
  const char* required[] = {"id", "start_x", "start_y", "singular_x", "singular_y", "end_x", "end_y"};
  std::map<std::string, size_t> col;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (blank(text)) continue;
    const std::vector<std::string_view> f = split(text);
    if (names.empty()) {
      for (size_t i = 0; i < f.size(); ++i) {
        const std::string n(trim(f[i]));
        bool known = false;
        for (const char* r : required) known |= n == r;
        for (const char* o : kOptionKeys) known |= n == o;
        if (!known) fail(line, "unknown column " + show(n));
        if (!col.emplace(n, i).second) fail(line, "duplicate column " + show(n));
        names.push_back(n);
      }
      for (const char* r : required)
        if (!col.count(r)) fail(line, std::string("missing column '") + r + "'");
      continue;
    }
    if (f.size() != names.size())
      fail(line, "row has " + std::to_string(f.size()) + " fields, expected " + std::to_string(names.size()));
    BatchProblem p;
    p.line = line;
    p.id = std::string(trim(f[col["id"]]));
    const std::string pre = "problem '" + p.id + "': ";
    if (!valid_id(p.id)) fail(line, pre + kIdRule);
    if (auto [it, fresh] = seen.emplace(lower(p.id), line); !fresh)
      fail(line, pre + "duplicate id, ignoring case (first defined on line " + std::to_string(it->second) + ")");
    auto num = [&](const char* c) {
      double x = 0;
      const std::string_view v = trim(f[col[c]]);
      if (parse_number(v, x) != Parse::ok || !std::isfinite(x)) fail(line, pre + c + ": expected a finite number, got " + show(v));
      return x;
    };
    p.request.start = Vec2(num("start_x"), num("start_y"));
    p.request.end = Vec2(num("end_x"), num("end_y"));
    if (trim(f[col["singular_x"]]) == "auto" && trim(f[col["singular_y"]]) == "auto") p.singular_auto = true;
    else p.request.singular = Vec2(num("singular_x"), num("singular_y"));
    for (const char* o : kOptionKeys) {
      const auto it = col.find(o);
      if (it == col.end()) continue;
      const std::string v(trim(f[it->second]));
      if (v.empty()) continue;  // file default
      double x = 0;
      const bool is_num = parse_number(v, x) == Parse::ok && std::isfinite(x);
      const std::string err = set_option(p, o, v, is_num, x);
      if (!err.empty()) fail(line, pre + o + ": " + err);
    }
    out.push_back(p);
  }
  if (names.empty()) throw ProblemFileError(path + ": file is empty (expected a header line)");
  if (out.empty()) throw ProblemFileError(path + ": no problems after the header");
  return out;
}

}  // namespace

std::vector<BatchProblem> load_problems(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv") return load_csv(path);
  if (ext != ".yaml" && ext != ".yml")
    throw ProblemFileError(path + ": unknown extension '" + ext + "': expected .yaml, .yml or .csv");
  ProblemYaml reader(path);
  const YAML::Node doc = reader.load_single_document("a problem file");
  try {
    return reader.load(doc);
  } catch (const YAML::Exception& e) {
    reader.fail_at(e.mark, "", e.msg);
  }
}

void write_problems_yaml(std::ostream& os, const std::vector<BatchProblem>& problems, const std::string& comment) {
  YAML::Emitter e;
  if (!comment.empty()) e << YAML::Comment(comment);
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "fivebar-problems";
  e << YAML::Key << "problems" << YAML::Value << YAML::BeginSeq;
  for (const BatchProblem& p : problems) {
    const PlanRequest& r = p.request;
    e << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << p.id;
    key_vec(e, "start", r.start);
    if (p.singular_auto) e << YAML::Key << "singular" << YAML::Value << "auto";
    else key_vec(e, "singular", r.singular);
    key_vec(e, "end", r.end);
    key_num(e, "t_cross", r.t_cross);
    key_num(e, "duration", r.duration);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  os << e.c_str() << '\n';
}

void write_problems_csv(std::ostream& os, const std::vector<BatchProblem>& problems) {
  os << "id,start_x,start_y,singular_x,singular_y,end_x,end_y,t_cross,duration\n";
  for (const BatchProblem& p : problems) {
    const PlanRequest& r = p.request;
    os << p.id << ',' << g17(r.start.x()) << ',' << g17(r.start.y()) << ','
       << (p.singular_auto ? "auto" : g17(r.singular.x())) << ',' << (p.singular_auto ? "auto" : g17(r.singular.y()))
       << ',' << g17(r.end.x()) << ',' << g17(r.end.y()) << ',' << g17(r.t_cross) << ',' << g17(r.duration) << '\n';
  }
}

}  // namespace fivebar::io
