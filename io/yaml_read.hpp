// io-private: strict reading of YAML files shared by the loaders (robot files, problem files):
// every failure throws FileError with "<path>:<line>: <dotted.key>: <reason>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "io/file_error.hpp"
#include "io/text.hpp"

namespace fivebar::io {

// The single YAML document of `text` (read from `path`, for messages). yaml-cpp's LoadAll loops for
// ever on some malformed input (a file holding only ',' is one), so the documents are counted from
// their marker lines ('---', '...') and the first is loaded alone with YAML::Load, which cannot
// loop; content that yaml-cpp reads as nothing is a syntax error, not an empty file. Throws
// FileError (syntax_error) naming the path and the line.
YAML::Node load_one_document(const std::string& path, const std::string& text);
// The most entries (commas, colons, brackets and lines) of a text given to yaml-cpp (README "Bad input").
inline constexpr size_t kMaxYamlEntries = 4'200'000;
// What load_one_document() counts against kMaxYamlEntries: lines, commas, colons, '[' and '{'.
size_t yaml_entries(std::string_view text);

// How a node looks, for "got ..." in messages: the scalar as written, or the node in flow style.
std::string describe(const YAML::Node& n);
// Whether `n` may be read as a number: a scalar, plain or tagged !!int or !!float. A quoted value
// ('1.0', "2") or one tagged otherwise (!!str 1.0) is not a number, in every file (issue 33).
bool numeric_scalar(const YAML::Node& n);
// YAML 1.2 spellings of infinity and NaN, optionally signed.
bool is_yaml_special(std::string s);
inline std::string dotted(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

class YamlReader {
 public:
  using Keys = std::initializer_list<const char*>;
  explicit YamlReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail_at(const YAML::Mark& m, const std::string& key, const std::string& reason,
                            IoFailure kind = IoFailure::invalid) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& reason) const {
    fail_at(at.Mark(), key, reason);
  }
  // A map whose keys are all scalars, distinct and among `allowed`.
  void check_map(const YAML::Node& n, const std::string& key, const Keys& allowed) const;
  // Every map in `n` (at any depth) with scalar, distinct keys: yaml-cpp would keep one of two
  // equal keys silently. The refusal names the second and the line of the first.
  void unique_keys(const YAML::Node& n, const std::string& key = "") const;
  YAML::Node require(const YAML::Node& map, const std::string& prefix, const char* k) const;
  // A finite number written as a plain scalar (a quoted value, or one tagged !!str or any tag but
  // !!int and !!float, is not a number: numeric_scalar).
  double number(const YAML::Node& n, const std::string& key) const;
  // A non-empty scalar.
  std::string string(const YAML::Node& n, const std::string& key) const;
  // The single document of the file (read_text_file, at most max_bytes), or a failure naming the
  // file (`hint` is added to the size refusal).
  YAML::Node load_single_document(const char* what, size_t max_bytes, const char* hint = "") const;
  const std::string& path() const { return path_; }

 private:
  void map_keys(const YAML::Node& n, const std::string& key) const;
  void unique_keys(const YAML::Node& n, const std::string& key, std::unordered_set<size_t>& walked) const;
  std::string path_;
};

}  // namespace fivebar::io
