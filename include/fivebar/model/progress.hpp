// Progress of a long job (run_trials, optimize, analyze_workspace; README "Progress"): a callback
// the job calls from the calling thread at most every `period` seconds of wall time and once at
// the end. No I/O in the library: the tools print it. A job's results never depend on it.
#pragma once

#include <chrono>
#include <functional>

namespace fivebar {

template <class Report>
struct ProgressCallback {
  std::function<void(const Report&)> call;  // empty: no progress (and no cost)
  double period = 0.2;                      // s between calls
  explicit operator bool() const { return static_cast<bool>(call); }
};

// Wall time since construction and whether a call is due (one clock read).
class ProgressClock {
 public:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  // True (and restarts the period) when `period` has passed since the last true.
  bool due(double period, double& now) {
    now = seconds();
    if (now - last_ < period) return false;
    last_ = now;
    return true;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_ = 0;
};

}  // namespace fivebar
