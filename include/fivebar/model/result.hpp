// A value or an error (Ruckig-style result instead of exceptions on the hot path).
#pragma once

#include <string>
#include <utility>

namespace fivebar {

enum class Status {
  ok,
  bad_input,          // malformed or non-finite numbers, inconsistent options
  unreachable,        // a pose outside the working mode's workspace
  off_locus,          // the singular point is not on the Type 2 locus
  same_assembly_mode, // start and end do not lie on opposite sides of the locus
  ill_posed,          // the polynomial conditions have no unique solution
  validation_failed,  // the solved trajectory breaks a check on the dense grid
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::bad_input: return "bad_input";
    case Status::unreachable: return "unreachable";
    case Status::off_locus: return "off_locus";
    case Status::same_assembly_mode: return "same_assembly_mode";
    case Status::ill_posed: return "ill_posed";
    case Status::validation_failed: return "validation_failed";
  }
  return "?";
}

struct Error {
  Status status = Status::ok;
  std::string input;    // which input is at fault (e.g. "--start"), empty if none
  std::string message;  // names the value and the reason
};

template <class T>
struct Result {
  T value{};
  Error error;
  bool ok() const { return error.status == Status::ok; }
  static Result success(T v) { return Result{std::move(v), Error{}}; }
  static Result failure(Status s, std::string input, std::string message) {
    return Result{T{}, Error{s, std::move(input), std::move(message)}};
  }
};

}  // namespace fivebar
