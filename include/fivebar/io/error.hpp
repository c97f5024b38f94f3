// Why a reader refuses a file (Result<T, IoFailure>, model/result.hpp). The message reads
// "<path>:<line>: <key>: <reason>" (":<line>" and the key left out where none applies); the field
// is the key or column at fault, when there is one.
#pragma once

#include <optional>
#include <string_view>

namespace fivebar::io {

enum class IoFailure {
  ok,
  cannot_open,   // missing, unreadable, a directory, or no data file found
  syntax_error,  // not the file's syntax (YAML syntax, CSV header, extension)
  invalid,       // well-formed but a value, key or column is wrong
};
inline const char* to_string(IoFailure f) {
  switch (f) {
    case IoFailure::ok: return "ok";
    case IoFailure::cannot_open: return "cannot_open";
    case IoFailure::syntax_error: return "syntax_error";
    case IoFailure::invalid: return "invalid";
  }
  return "?";
}
inline std::optional<IoFailure> parse_io_failure(std::string_view s) {
  for (IoFailure f : {IoFailure::ok, IoFailure::cannot_open, IoFailure::syntax_error, IoFailure::invalid})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

}  // namespace fivebar::io
