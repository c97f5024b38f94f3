#include "io/yaml_read.hpp"

#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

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
  std::string quoted = "'" + text + "'";
  if (n.IsSequence()) return "a sequence " + quoted;
  if (n.IsMap()) return "a map " + quoted;
  if (n.Tag() == "!") return "a quoted string " + quoted;
  return quoted;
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

void YamlReader::check_map(const YAML::Node& n, const std::string& key, const Keys& allowed) const {
  if (!n.IsMap()) fail(n, key, "expected a map with keys " + join(allowed) + ", got " + describe(n));
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const YAML::Node& k = kv.first;
    if (!k.IsScalar()) fail(k, key, "expected a plain key, got " + describe(k));
    const std::string& s = k.Scalar();
    bool known = false;
    for (const char* a : allowed) known = known || s == a;
    if (!known) fail(k, dotted(key, s), "unknown key '" + s + "' (allowed: " + join(allowed) + ")");
    if (!seen.insert(s).second) fail(k, dotted(key, s), "duplicate key '" + s + "'");
  }
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& prefix, const char* k) const {
  const YAML::Node n = map[k];
  if (!n.IsDefined()) fail(map, dotted(prefix, k), std::string("missing required key '") + k + "'");
  return n;
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Tag() == "!") fail(n, key, "expected a number, got " + describe(n));
  std::string s = n.Scalar();
  if (is_yaml_special(s)) fail(n, key, "must be finite, got " + describe(n));
  // from_chars takes no leading '+'; strip one, but not from "+-1".
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.erase(0, 1);
  double x = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, x);
  if (ec == std::errc::result_out_of_range) fail(n, key, "must be finite, got " + describe(n));
  if (ec != std::errc() || ptr != end || s.empty()) fail(n, key, "expected a number, got " + describe(n));
  if (!std::isfinite(x)) fail(n, key, "must be finite, got " + describe(n));
  return x;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a string, got " + describe(n));
  if (n.Scalar().empty()) fail(n, key, "must not be empty");
  return n.Scalar();
}

YAML::Node YamlReader::load_single_document(const char* what) const {
  const YAML::Mark none = YAML::Mark::null_mark();
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec))
    fail_at(none, "", std::string("is a directory, not ") + what, IoFailure::cannot_open);
  std::ifstream in(path_);
  if (!in) fail_at(none, "", std::string("cannot open file: ") + std::strerror(errno), IoFailure::cannot_open);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(in);
  } catch (const YAML::Exception& e) {
    const std::string col = e.mark.is_null() ? "" : " (column " + std::to_string(e.mark.column + 1) + ")";
    fail_at(e.mark, "", "YAML syntax error: " + e.msg + col, IoFailure::syntax_error);
  }
  if (docs.size() > 1)
    fail_at(docs[1].Mark(), "", "expected one YAML document, found " + std::to_string(docs.size()), IoFailure::syntax_error);
  return docs.empty() ? YAML::Node() : docs[0];
}

}  // namespace fivebar::io
