// The tools' progress line on stderr (README "Progress"), for every long job: on a terminal one
// line redrawn in place and fitted to its width, otherwise a plain line every 10 s; nothing with
// --quiet, nor for a job done within a second.
#pragma once

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <fivebar/model/progress.hpp>

namespace fivebar::cli {

// What a line shows. total <= 0: not known (no bar, no ETA; the elapsed time instead).
struct ProgressText {
  long done = 0, total = 0;
  double seconds = 0;  // wall time of the job so far
  std::string unit;    // "trials", "problems", "rows", "iterations"
  std::vector<std::string> details;  // in order of importance, e.g. "110 ok"
};

// Columns of the terminal on stderr: TIOCGWINSZ, else $COLUMNS, else 80.
inline int terminal_width() {
  winsize w{};
  if (ioctl(2, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    const int n = std::atoi(c);
    if (n > 0) return n;
  }
  return 80;
}

inline std::string progress_number(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The parts of a line, most important first: counts, details, ETA, rate (or the elapsed time).
inline std::vector<std::string> progress_parts(const ProgressText& p) {
  std::vector<std::string> parts;
  parts.push_back(std::to_string(p.done) + (p.total > 0 ? "/" + std::to_string(p.total) : "") + " " + p.unit);
  parts.insert(parts.end(), p.details.begin(), p.details.end());
  const double rate = p.seconds > 0 ? p.done / p.seconds : 0;
  if (p.total > 0) {
    if (rate > 0 && p.done < p.total) parts.push_back(progress_number("ETA %.0f s", (p.total - p.done) / rate));
    parts.push_back(progress_number(rate < 10 ? "%.1f/s" : "%.0f/s", rate));
  } else {
    parts.push_back(progress_number("%.0f s", p.seconds));
  }
  return parts;
}

// One line: on a terminal at most width - 1 characters (it never wraps; the bar shrinks, then goes,
// then the least important parts go), "[####....] 12/200 trials  11 ok  ETA 60 s  3.1/s"; otherwise
// "tool: 12/200 trials, 11 ok, ETA 60 s, 3.1/s" whatever the width.
inline std::string progress_line(const ProgressText& p, int width, bool tty, const std::string& tool) {
  const std::vector<std::string> parts = progress_parts(p);
  if (!tty) {
    std::string s = tool + ": " + parts[0];
    for (size_t i = 1; i < parts.size(); ++i) s += ", " + parts[i];
    return s;
  }
  const size_t room = static_cast<size_t>(std::max(1, width - 1));
  std::string text = parts[0].substr(0, room);
  for (size_t i = 1; i < parts.size() && text.size() + 2 + parts[i].size() <= room; ++i) text += "  " + parts[i];
  const size_t bar = room > text.size() + 3 ? std::min<size_t>(40, room - text.size() - 3) : 0;
  if (p.total <= 0 || bar < 5) return text;
  const size_t fill = std::min(bar, static_cast<size_t>(static_cast<double>(bar) * p.done / p.total));
  return "[" + std::string(fill, '#') + std::string(bar - fill, '.') + "] " + text;
}

// Draws ProgressText on stderr as above. show() may be called often: it draws on a terminal from
// 1 s of work on, every 0.2 s, and writes a line every 10 s otherwise. finish() ends the line (on a
// terminal) or writes the last state (otherwise), only when something was drawn.
class ProgressPrinter {
 public:
  ProgressPrinter(std::string tool, bool quiet, std::FILE* out = stderr, int tty = -1, int width = 0)
      : tool_(std::move(tool)), quiet_(quiet), out_(out), tty_(tty >= 0 ? tty != 0 : isatty(fileno(out)) != 0),
        width_(width) {}
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;
  ~ProgressPrinter() { finish(); }

  bool enabled() const { return !quiet_; }
  // A library callback (model/progress.hpp) that calls show() with to_text(report); empty when quiet.
  template <class Report, class F>
  ProgressCallback<Report> callback(F to_text) {
    ProgressCallback<Report> cb;
    if (enabled()) cb.call = [this, to_text](const Report& r) { show(to_text(r)); };
    return cb;
  }
  void show(const ProgressText& p) {
    if (quiet_ || finished_) return;
    last_ = p;
    fresh_ = true;
    if (tty_ ? p.seconds < 1.0 || (drawn_ && p.seconds - drawn_at_ < 0.2) : p.seconds - drawn_at_ < 10.0) return;
    draw();
  }
  void finish() {
    if (finished_) return;
    finished_ = true;
    if (!drawn_) return;
    if (fresh_) draw();
    if (tty_) std::fputc('\n', out_);
  }

 private:
  void draw() {
    const int width = width_ > 0 ? width_ : tty_ ? terminal_width() : 80;
    const std::string line = progress_line(last_, width, tty_, tool_);
    if (tty_) {  // over the last line, padded to cover a longer one
      const size_t cover = std::min(static_cast<size_t>(std::max(1, width - 1)), width_drawn_);
      std::fprintf(out_, "\r%s%s", line.c_str(), std::string(cover > line.size() ? cover - line.size() : 0, ' ').c_str());
      width_drawn_ = line.size();
    } else {
      std::fprintf(out_, "%s\n", line.c_str());
    }
    std::fflush(out_);
    drawn_ = true, fresh_ = false;
    drawn_at_ = last_.seconds;
  }

  std::string tool_;
  bool quiet_;
  std::FILE* out_;
  bool tty_;
  int width_;  // 0: the terminal's, at each draw
  ProgressText last_;
  bool drawn_ = false, fresh_ = false, finished_ = false;  // fresh_: last_ not drawn yet
  double drawn_at_ = 0;
  size_t width_drawn_ = 0;
};

}  // namespace fivebar::cli
