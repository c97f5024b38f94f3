#include "io/yaml_read.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string_view>

#include <yaml-cpp/depthguard.h>

namespace fivebar::io {

namespace {
std::string join(const YamlReader::Keys& keys) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}
}  // namespace

std::string describe(const YAML::Node& n) {
  if (n.IsNull()) return "null";
  std::string text;
  if (n.IsScalar()) {
    text = n.Scalar();
  } else {
    YAML::Emitter e;
    e << YAML::Flow << n;
    text = e.c_str();
  }
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  std::string quoted = "'" + printable(text) + "'";
  if (n.IsSequence()) return "a sequence " + quoted;
  if (n.IsMap()) return "a map " + quoted;
  if (n.Tag() == "!") return "a quoted string " + quoted;
  if (!n.Tag().empty() && n.Tag() != "?") return "a value tagged '" + printable(n.Tag()) + "' " + quoted;
  return quoted;
}

bool numeric_scalar(const YAML::Node& n) {
  if (!n.IsScalar()) return false;
  const std::string& tag = n.Tag();
  return tag.empty() || tag == "?" || tag == "tag:yaml.org,2002:int" || tag == "tag:yaml.org,2002:float";
}

bool is_yaml_special(std::string s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  for (const char* w : {".inf", ".Inf", ".INF", ".nan", ".NaN", ".NAN"})
    if (s == w) return true;
  return false;
}

void YamlReader::fail_at(const YAML::Mark& m, const std::string& key, const std::string& reason, IoFailure kind) const {
  std::string msg = path_;
  if (!m.is_null()) msg += ":" + std::to_string(m.line + 1);
  msg += ": ";
  if (!key.empty()) msg += key + ": ";
  throw FileError(kind, key, msg + reason);
}

void YamlReader::map_keys(const YAML::Node& n, const std::string& key) const {
  std::map<std::string, int> first;  // key -> its line
  for (const auto& kv : n) {
    const YAML::Node& k = kv.first;
    if (!k.IsScalar()) fail(k, key, "expected a plain key, got " + describe(k));
    const auto [it, fresh] = first.emplace(k.Scalar(), k.Mark().line + 1);
    if (!fresh)
      fail(k, dotted(key, k.Scalar()),
           "duplicate key " + show(k.Scalar()) + " (first on line " + std::to_string(it->second) + ")");
  }
}

void YamlReader::unique_keys(const YAML::Node& n, const std::string& key) const {
  std::unordered_set<size_t> walked;
  unique_keys(n, key, walked);
}

// Each collection once, known by where it starts: an alias is its anchor's node, so nested aliases
// ("billion laughs": 9 levels of 10 took 31 s) are walked in linear time.
void YamlReader::unique_keys(const YAML::Node& n, const std::string& key, std::unordered_set<size_t>& walked) const {
  if (!n.IsMap() && !n.IsSequence()) return;
  if (!walked.insert(static_cast<size_t>(n.Mark().pos)).second) return;
  if (n.IsMap()) {
    map_keys(n, key);
    for (const auto& kv : n) unique_keys(kv.second, dotted(key, kv.first.Scalar()), walked);
  } else {
    size_t i = 0;
    for (const YAML::Node& v : n) unique_keys(v, key + "[" + std::to_string(i++) + "]", walked);
  }
}

void YamlReader::check_map(const YAML::Node& n, const std::string& key, const Keys& allowed) const {
  if (!n.IsMap()) fail(n, key, "expected a map with keys " + join(allowed) + ", got " + describe(n));
  map_keys(n, key);
  for (const auto& kv : n) {
    const std::string& s = kv.first.Scalar();
    bool known = false;
    for (const char* a : allowed) known = known || s == a;
    if (!known) fail(kv.first, dotted(key, s), "unknown key " + show(s) + " (allowed: " + join(allowed) + ")");
  }
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& prefix, const char* k) const {
  const YAML::Node n = map[k];
  if (!n.IsDefined()) fail(map, dotted(prefix, k), std::string("missing required key '") + k + "'");
  return n;
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!numeric_scalar(n))
    fail(n, key, "expected a number, got " + describe(n) + (n.IsScalar() ? " (a quoted value is not a number)" : ""));
  std::string s = n.Scalar();
  if (is_yaml_special(s)) fail(n, key, "must be finite, got " + describe(n));
  // from_chars takes no leading '+'; strip one, but not from "+-1".
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.erase(0, 1);
  double x = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, x);
  if (ec == std::errc::result_out_of_range) fail(n, key, std::string(kOutOfRange) + ", got " + describe(n));
  if (ec != std::errc() || ptr != end || s.empty()) fail(n, key, "expected a number, got " + describe(n));
  if (!std::isfinite(x)) fail(n, key, "must be finite, got " + describe(n));
  return x;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a string, got " + describe(n));
  if (n.Scalar().empty()) fail(n, key, "must not be empty");
  return n.Scalar();
}

size_t yaml_entries(std::string_view text) {
  size_t entries = text.empty() ? 0 : 1;  // lines, as load_one_document counts them
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    entries += c == ',' || c == ':' || c == '[' || c == '{' || (c == '\n' && i + 1 < text.size());
  }
  return entries;
}

YAML::Node load_one_document(const std::string& path, const std::string& text) {
  auto fail = [&](int line, const std::string& message) {
    throw FileError(IoFailure::syntax_error, "", path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
  };
  // Documents by their markers: '---' at the start of a line opens one (the first may open with
  // it too), '...' closes one; content after either starts another.
  int documents = 0, second_line = 0, first_line = 0;
  bool in_document = false, open_marker = false;
  std::string first_text;
  int lineno = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string_view ln(text.data() + pos, nl - pos);
    pos = nl + 1;
    ++lineno;
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    auto marker = [&](const char* m) {
      return ln.size() >= 3 && ln.compare(0, 3, m) == 0 && (ln.size() == 3 || ln[3] == ' ' || ln[3] == '\t');
    };
    std::string_view rest = ln;
    if (marker("---")) {
      if (in_document) in_document = false;
      open_marker = true;
      rest = ln.substr(3);
    } else if (marker("...")) {
      in_document = false;
      open_marker = false;
      continue;
    } else if (!in_document && !open_marker && !ln.empty() && ln[0] == '%') {
      continue;  // a directive
    }
    size_t b = rest.find_first_not_of(" \t");
    if (b == std::string_view::npos || rest[b] == '#') continue;  // blank or a comment
    if (!in_document) {
      ++documents;
      if (documents == 1) first_line = lineno, first_text = std::string(rest.substr(b, 40));
      if (documents == 2) second_line = lineno;
      in_document = true;
      open_marker = false;
    }
  }
  if (documents > 1) fail(second_line, "expected one YAML document, found " + std::to_string(documents));
  // yaml-cpp keeps some 0.5 kB per node: bound the nodes before it sees them, counting what each
  // costs (a comma, a colon, a bracket or a line). A 16 MiB flow sequence of 8.3 million zeros took
  // 23 s and 3.9 GB; at most 4.2 million entries (290,000 one-line problems have 4.1 million) is
  // about 2 GB.
  const size_t entries = yaml_entries(text);
  if (entries > kMaxYamlEntries)
    fail(0, "holds " + std::to_string(entries) + " YAML entries (commas, colons, brackets and lines), more than the " +
                std::to_string(kMaxYamlEntries) + " yaml-cpp is given (it keeps ~0.5 kB each): use CSV for large sets");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own guard, whose message is "bad file"
    fail(e.mark.is_null() ? 0 : e.mark.line + 1,
         "YAML syntax error: collections nested too deeply (yaml-cpp's parser stops at depth " +
             std::to_string(e.depth()) + ", column " + std::to_string(e.mark.column + 1) + ")");
  } catch (const YAML::Exception& e) {
    const std::string col = e.mark.is_null() ? "" : " (column " + std::to_string(e.mark.column + 1) + ")";
    fail(e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax error: " + e.msg + col);
  }
  const bool null_word = first_text == "~" || first_text == "null" || first_text == "Null" || first_text == "NULL";
  if (documents == 1 && (!root.IsDefined() || root.IsNull()) && !null_word)
    fail(first_line, "YAML syntax error: no YAML document can start with '" + first_text + "'");
  return root;
}

YAML::Node YamlReader::load_single_document(const char* what, size_t max_bytes, const char* hint) const {
  // yaml-cpp holds the whole document as nodes, some 70 bytes for each byte of a problem file:
  // the cap refuses what would not fit, before reading it.
  return load_one_document(path_, read_text_file(path_, what, max_bytes, hint));
}

}  // namespace fivebar::io
