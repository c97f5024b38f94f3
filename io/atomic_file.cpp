#include <fivebar/io/atomic_file.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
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

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISLNK(m)) return "a symbolic link";
  return "not a regular file";
}

}  // namespace

Result<void, WriteFailure> write_stream(std::ostream& os, const std::function<void(std::ostream&)>& writer,
                                        const std::string& name) {
  using R = Result<void, WriteFailure>;
  errno = 0;
  writer(os);
  os.flush();
  if (!os) {
    const int err = errno;
    os.clear();
    if (err == EPIPE) return R::failure(WriteFailure::closed_pipe, "path", name + ": the reader closed the pipe");
    return R::failure(WriteFailure::write_failed, "path",
                      name + ": writing failed: " + (err != 0 ? std::strerror(err) : "the stream reported an error"));
  }
  return R::success();
}

namespace {
// The temporaries in flight, for remove_temporaries_now(): a slot is claimed (0 -> 1), filled,
// published (1 -> 2) and freed (-> 0) with lock-free atomics, so a signal handler may read it.
// Constant-initialised (every member has an initialiser): the 256 KiB stay untouched zero pages
// until used, instead of being written at start-up.
struct TemporarySlot {
  std::atomic<int> state{0};
  char path[4096] = {};
};
constexpr int kTemporarySlots = 64;
TemporarySlot g_temporaries[kTemporarySlots];
static_assert(std::atomic<int>::is_always_lock_free);

int claim_slot(const std::string& tmp) {
  if (tmp.size() >= sizeof g_temporaries[0].path) return -1;
  for (int i = 0; i < kTemporarySlots; ++i) {
    int free = 0;
    if (g_temporaries[i].state.compare_exchange_strong(free, 1)) {
      std::memcpy(g_temporaries[i].path, tmp.c_str(), tmp.size() + 1);
      g_temporaries[i].state.store(2);
      return i;
    }
  }
  return -1;
}
}  // namespace

void remove_temporaries_now() noexcept {
  for (TemporarySlot& t : g_temporaries)
    if (t.state.load() == 2) ::unlink(t.path);
}

StagedFile::StagedFile(StagedFile&& o) noexcept { *this = std::move(o); }
StagedFile& StagedFile::operator=(StagedFile&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_), tmp_ = std::move(o.tmp_), durable_ = o.durable_, slot_ = o.slot_;
    o.tmp_.clear();
    o.slot_ = -1;
  }
  return *this;
}
StagedFile::~StagedFile() { discard(); }
void StagedFile::release() {
  if (slot_ >= 0) g_temporaries[slot_].state.store(0);
  slot_ = -1;
}
void StagedFile::discard() {
  if (!tmp_.empty()) std::remove(tmp_.c_str());
  tmp_.clear();
  release();
}

Result<void, WriteFailure> StagedFile::commit() {
  using R = Result<void, WriteFailure>;
  if (tmp_.empty()) return R::success();  // written into a device, or already committed
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    const std::string tmp = tmp_;
    discard();
    return R::failure(WriteFailure::rename_failed, "path",
                      path_ + ": cannot replace with temporary file '" + tmp + "': " + std::strerror(err));
  }
  tmp_.clear();
  release();
  // Make the rename itself durable; failing here leaves a complete file, so it is not an error.
  if (durable_) {
    const std::string dir = std::filesystem::path(path_).parent_path().string();
    sync_path(dir.empty() ? std::string(".") : dir);
  }
  return R::success();
}

Result<void, WriteFailure> check_output(const std::string& given) {
  using R = Result<void, WriteFailure>;
  if (given.empty()) return R::failure(WriteFailure::cannot_create, "path", "an empty path is not a file name");
  struct stat st {};
  std::string path = given;
  if (::lstat(given.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::canonical(given, ec);
    if (ec)
      return R::failure(WriteFailure::not_a_file, "path",
                        given + ": is a symbolic link to nothing (" + ec.message() + "); refusing to replace it");
    path = target.string();
  }
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode))
    return R::failure(WriteFailure::not_a_file, "path",
                      given + ": is " + kind_of(st.st_mode) + ", not a regular file; refusing to replace it");
  return R::success();
}

Result<StagedFile, WriteFailure> stage_file(const std::string& given, const std::function<void(std::ostream&)>& writer,
                                            bool durable) {
  using R = Result<StagedFile, WriteFailure>;
  if (const Result<void, WriteFailure> c = check_output(given); !c.ok()) return R::failure(c.error);
  // What is there already: a regular file is replaced (a link to one, through the link); a FIFO or
  // a character device is written into (nothing to replace: /dev/null, a pipe).
  std::string path = given;
  struct stat st {};
  if (::lstat(given.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) path = std::filesystem::canonical(given).string();
  if (::stat(path.c_str(), &st) == 0 && (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode))) {
    std::ofstream dev(path, std::ios::binary);
    if (!dev) {
      const int err = errno;
      return R::failure(WriteFailure::cannot_create, "path", given + ": cannot open for writing: " + std::strerror(err));
    }
    if (const Result<void, WriteFailure> w = write_stream(dev, writer, given); !w.ok()) return R::failure(w.error);
    return R::success(StagedFile{});
  }
  StagedFile f;
  f.path_ = path;
  f.durable_ = durable;
  std::string tmp = path + ".tmp." + std::to_string(::getpid());
  // A name near the file system's 255-byte limit has no room for the suffix: a shorter one, by hash.
  if (const std::filesystem::path p(path); p.filename().string().size() + (tmp.size() - path.size()) > 255) {
    char h[24];
    std::snprintf(h, sizeof h, "%016zx", std::hash<std::string>{}(path));
    tmp = (p.parent_path() / ("." + std::string(h) + ".tmp." + std::to_string(::getpid()))).string();
  }
  std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
  if (!os) {
    const int err = errno;
    return R::failure(WriteFailure::cannot_create, "path",
                      path + ": cannot create temporary file '" + tmp + "': " + std::strerror(err) +
                          " (is the directory there and writable?)");
  }
  f.tmp_ = tmp;  // from here on, `f` removes the temporary unless committed
  f.slot_ = claim_slot(tmp);
  writer(os);    // an exception leaves through f's destructor
  errno = 0;
  os.flush();
  const bool written = static_cast<bool>(os);
  os.close();
  if (!written || os.fail()) {
    const int err = errno;
    return R::failure(WriteFailure::write_failed, "path",
                      path + ": writing temporary file '" + tmp + "' failed: " +
                          (err != 0 ? std::strerror(err) : "the stream reported an error"));
  }
  if (durable && !sync_path(tmp)) {
    const int err = errno;
    return R::failure(WriteFailure::sync_failed, "path",
                      path + ": flushing temporary file '" + tmp + "' to disk failed: " + std::strerror(err));
  }
  return R::success(std::move(f));
}

Result<void, WriteFailure> write_file_atomic(const std::string& given, const std::function<void(std::ostream&)>& writer,
                                             bool durable) {
  Result<StagedFile, WriteFailure> staged = stage_file(given, writer, durable);
  if (!staged.ok()) return Result<void, WriteFailure>::failure(staged.error);
  return staged.value.commit();
}

}  // namespace fivebar::io
