// A FIFO fed by a thread, as `<(cat f)` feeds a tool: for the readers' non-regular-file path
// (README "Bad input").
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <string>
#include <thread>

namespace fivebar::test {

// Runs read() while a thread writes `text` into a new FIFO at `path`. The writer waits at most 10 s
// for a reader to open it and stops at EPIPE (SIGPIPE is ignored meanwhile), so a reader that
// refuses early or never opens the FIFO does not hang the test.
template <class F>
auto through_fifo(const std::string& path, const std::string& text, F read) {
  ::unlink(path.c_str());
  ::mkfifo(path.c_str(), 0600);
  void (*old)(int) = std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    int fd = -1;
    for (int i = 0; i < 1000 && fd < 0; ++i) {
      fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (fd < 0) return;
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    for (size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(fd, text.data() + at, text.size() - at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      at += static_cast<size_t>(n);
    }
    ::close(fd);
  });
  auto result = read();
  writer.join();
  std::signal(SIGPIPE, old);
  ::unlink(path.c_str());
  return result;
}

}  // namespace fivebar::test
