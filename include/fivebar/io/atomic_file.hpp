// Atomic file writing: a temporary file in the same directory (path + ".tmp.<pid>"), flushed to
// disk, then rename(), so that a failed write leaves no file and never replaces a good one.
#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <ostream>
#include <string>

#include <fivebar/model/result.hpp>

namespace fivebar::io {

enum class WriteFailure {
  ok,
  cannot_create,  // the temporary cannot be created (directory missing or not writable, empty path)
  write_failed,   // writing or closing the temporary failed (disk full, ...)
  sync_failed,    // flushing the temporary to disk failed
  rename_failed,  // the temporary cannot replace `path`
  not_a_file,     // `path` is a directory, a socket, a block device or a dangling link: left alone
  closed_pipe,    // the stream's reader has gone (EPIPE: `| head`); the tools stop quietly (exit 141)
};
inline const char* to_string(WriteFailure f) {
  switch (f) {
    case WriteFailure::ok: return "ok";
    case WriteFailure::cannot_create: return "cannot_create";
    case WriteFailure::write_failed: return "write_failed";
    case WriteFailure::sync_failed: return "sync_failed";
    case WriteFailure::rename_failed: return "rename_failed";
    case WriteFailure::not_a_file: return "not_a_file";
    case WriteFailure::closed_pipe: return "closed_pipe";
  }
  return "?";
}
inline std::optional<WriteFailure> parse_write_failure(std::string_view s) {
  for (WriteFailure f : {WriteFailure::ok, WriteFailure::cannot_create, WriteFailure::write_failed,
                         WriteFailure::sync_failed, WriteFailure::rename_failed, WriteFailure::not_a_file,
                         WriteFailure::closed_pipe})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

// A file written to its temporary (path + ".tmp.<pid>") but not yet in place. commit() renames it
// over its path; an uncommitted one removes its temporary when destroyed. A run with several
// outputs stages them all, then commits them all, so that a failure in any of them leaves every
// existing file as it was (README "Bad input"). Movable, not copyable.
class StagedFile {
 public:
  StagedFile() = default;
  StagedFile(StagedFile&& o) noexcept;
  StagedFile& operator=(StagedFile&& o) noexcept;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();
  Result<void, WriteFailure> commit();

 private:
  friend Result<StagedFile, WriteFailure> stage_file(const std::string&, const std::function<void(std::ostream&)>&, bool);
  void discard();
  void release();
  std::string path_, tmp_;
  bool durable_ = true;
  int slot_ = -1;  // its entry in the table remove_temporaries_now() reads
};

// Removes every temporary that is being written or staged and not yet committed or discarded.
// Async-signal-safe (unlink(2) over a fixed table): for a SIGINT/SIGTERM handler, so that an
// interrupted run leaves no *.tmp.<pid> behind (README "Bad input"). The table holds 64
// temporaries at once; a batch with more in flight cleans the rest up when it next starts.
void remove_temporaries_now() noexcept;

// Whether `path` may be written: empty, a directory, a socket, a block device or a dangling link is
// not_a_file (or cannot_create); checks nothing is writable (writing tells). For checking every
// output of a run before writing the first.
Result<void, WriteFailure> check_output(const std::string& path);

// The first half of write_file_atomic: writes the temporary (a FIFO or a character device is
// written into at once, and the StagedFile has nothing to commit).
Result<StagedFile, WriteFailure> stage_file(const std::string& path, const std::function<void(std::ostream&)>& writer,
                                            bool durable = true);

// Writes `path` through `writer`. On any failure no temporary is left behind and an existing file
// at `path` is untouched; the message names the path, the temporary and the reason. A regular file
// is replaced (through a symbolic link, the link stays); a FIFO or a character device is written
// into, not replaced; a directory, socket, block device or dangling link is refused (not_a_file). An exception
// from `writer` is rethrown after removing the temporary. durable = false skips the fsync calls
// (batch runs: the rename still never exposes a partial file to other processes; after a power
// loss --resume checks what it keeps).
Result<void, WriteFailure> write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer,
                                             bool durable = true);

// Writes a stream (standard output) through `writer` and checks that every byte got there: a full
// disk is write_failed with the reason, a closed pipe (EPIPE) closed_pipe, `name` naming the stream.
Result<void, WriteFailure> write_stream(std::ostream& os, const std::function<void(std::ostream&)>& writer,
                                        const std::string& name = "standard output");

}  // namespace fivebar::io
