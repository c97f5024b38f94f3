// Why a reader refuses a file (Result<T, IoFailure>, model/result.hpp). The message reads
// "<path>:<line>: <key>: <reason>" (":<line>" and the key left out where none applies); the field
// is the key or column at fault, when there is one.
#pragma once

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

}  // namespace fivebar::io
