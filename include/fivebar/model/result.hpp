// One error vocabulary for the whole library (README "Using the library"): a function that can
// refuse its input returns Result<T, Kind>, a value or an Error with an enum kind, the field at
// fault and a message. Each layer has its own Kind enum (PlanFailure, OptimizeFailure, SimError,
// IoFailure, ...), whose first enumerator is `ok`, with to_string and parse beside it. Nothing in
// the library API throws (Ruckig-style results instead of exceptions on the hot path).
#pragma once

#include <string>
#include <utility>

namespace fivebar {

template <class Kind>
struct Error {
  Kind kind{};          // Kind::ok (the value-initialised enumerator) when there is no error
  std::string field;    // the input at fault by its library name ("PlanRequest::t_cross"), or empty;
                        // the command-line tools print their own flag for it
  std::string message;  // the value, the reason and, where there is one, the fix
  long index = -1;      // position in a sequence input (sample, row, problem), -1 if none
  bool ok() const { return kind == Kind{}; }
};

template <class T, class Kind>
struct Result {
  T value{};  // the result; on failure what was measured before it (documented where it matters)
  Error<Kind> error;
  bool ok() const { return error.ok(); }
  explicit operator bool() const { return ok(); }
  static Result success(T v) {
    Result r;
    r.value = std::move(v);
    return r;
  }
  static Result failure(Error<Kind> e) {
    Result r;
    r.error = std::move(e);
    return r;
  }
  static Result failure(Kind k, std::string field, std::string message, long index = -1) {
    return failure(Error<Kind>{k, std::move(field), std::move(message), index});
  }
};

template <class Kind>
struct Result<void, Kind> {
  Error<Kind> error;
  bool ok() const { return error.ok(); }
  explicit operator bool() const { return ok(); }
  static Result success() { return Result{}; }
  static Result failure(Error<Kind> e) { return Result{std::move(e)}; }
  static Result failure(Kind k, std::string field, std::string message, long index = -1) {
    return failure(Error<Kind>{k, std::move(field), std::move(message), index});
  }
};

// The same error under another layer's kind (a planner refusal reported by the optimiser, ...).
template <class To, class From>
Error<To> rekind(const Error<From>& e, To kind) {
  return Error<To>{kind, e.field, e.message, e.index};
}

}  // namespace fivebar
