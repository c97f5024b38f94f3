// io-private: small text helpers shared by the readers and writers (and the batch runner).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <fivebar/io/numbers.hpp>

namespace fivebar::io {

// Without leading and trailing spaces and tabs.
std::string_view trim(std::string_view s);
bool blank(std::string_view s);
// The text as written, shortened to 40 bytes, printable and quoted, for messages.
std::string show(std::string_view s);

// The reason for a number parse_number (or from_chars) finds out of range, overflow (1e400) or
// underflow (1e-400) alike: "out of range for a double (...)" (README "Bad input").
inline constexpr const char* kOutOfRange = "out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0)";

// Fields of a CSV line split at every comma (no quoting).
std::vector<std::string_view> split(std::string_view line);
// How many fields split() would make, without making them: readers check a row's width first, so
// a line of 10^8 commas is refused, not split into 10^8 views.
inline size_t field_count(std::string_view line) {
  size_t n = 1;
  for (const char c : line) n += c == ',';
  return n;
}
// More fields than any header of ours may have (trajectory: 17, problem file: 7 + its options).
inline constexpr size_t kMaxCsvFields = 64;

// Where `s` first holds a byte no text file has (NUL, or a control character other than tab, CR and
// LF; YAML's printable set), or npos.
size_t find_non_text(std::string_view s);
// Refuses `text`, read from `path`, if it holds such a byte: FileError (syntax_error)
// "<path>:<line>: NUL byte (column N); not a text file" (README "Bad input").
void check_text(const std::string& path, std::string_view text);

// "1.5 MiB", "12 KiB", "1.0 GiB".
std::string size_text(double bytes);

// What a reader that holds the text and its records, not a node per byte (CSV files, a trajectory
// YAML's plain sample rows), may read: ten times the 100 MB of README "Bad input".
inline constexpr size_t kMaxTextFileBytes = size_t{1} << 30;

// The whole file at `path`, read by the reader of `what` ("a robot file"), which takes at most
// `max_bytes` (README "Bad input"): a directory is refused, a regular file larger than max_bytes
// before it is read; anything else (a FIFO, a character device) is read, at most max_bytes + 1
// bytes, and refused if it held more. `hint` follows the size refusal. check_text applies, as it is
// read (/dev/zero is refused at its first byte). Throws FileError "<path>[:<line>]: <reason>".
std::string read_text_file(const std::string& path, const char* what, size_t max_bytes, const std::string& hint = "");


}  // namespace fivebar::io
