#include <fivebar/io/atomic_file.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fivebar::io {
namespace {

// fsync of a path opened read-only (works for files and, on Linux, directories).
bool sync_path(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

Result<void, WriteFailure> write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer,
                                             bool durable) {
  using R = Result<void, WriteFailure>;
  if (path.empty()) return R::failure(WriteFailure::cannot_create, "path", "write_file_atomic: empty path");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
  if (!os) {
    const int err = errno;
    return R::failure(WriteFailure::cannot_create, "path",
                      path + ": cannot create temporary file '" + tmp + "': " + std::strerror(err) +
                          " (is the directory there and writable?)");
  }
  auto discard = [&] {
    if (os.is_open()) os.close();
    std::remove(tmp.c_str());
  };
  try {
    writer(os);
  } catch (...) {
    discard();
    throw;
  }
  errno = 0;
  os.flush();
  const bool written = static_cast<bool>(os);
  os.close();
  if (!written || os.fail()) {
    const int err = errno;
    discard();
    return R::failure(WriteFailure::write_failed, "path",
                      path + ": writing temporary file '" + tmp + "' failed: " +
                          (err != 0 ? std::strerror(err) : "the stream reported an error"));
  }
  if (durable && !sync_path(tmp)) {
    const int err = errno;
    discard();
    return R::failure(WriteFailure::sync_failed, "path",
                      path + ": flushing temporary file '" + tmp + "' to disk failed: " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    discard();
    return R::failure(WriteFailure::rename_failed, "path",
                      path + ": cannot replace with temporary file '" + tmp + "': " + std::strerror(err));
  }
  // Make the rename itself durable; failing here leaves a complete file, so it is not an error.
  if (durable) {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    sync_path(dir.empty() ? std::string(".") : dir);
  }
  return R::success();
}

}  // namespace fivebar::io
