#include <fivebar/io/path.hpp>

#include <cctype>
#include <filesystem>

#include <sys/stat.h>

namespace fivebar::io {

std::string recorded_path(const std::string& file, const std::string& recorded_in) {
  namespace fs = std::filesystem;
  if (file.empty() || file == "-") return file;  // none, or standard input
  const fs::path f(file);
  std::error_code ec;
  const fs::path abs = fs::absolute(f, ec).lexically_normal();
  if (ec) return file;
  if (f.is_absolute() || recorded_in == "-" || recorded_in.empty()) return abs.string();
  const fs::path dir = fs::absolute(fs::path(recorded_in), ec).parent_path();
  if (ec) return abs.string();
  const fs::path rel = abs.lexically_relative(dir.lexically_normal());
  return rel.empty() ? abs.string() : rel.string();
}

std::string resolve_recorded_path(const std::string& recorded, const std::string& recorded_in) {
  namespace fs = std::filesystem;
  const fs::path r(recorded);
  if (r.is_absolute() || recorded_in.empty() || recorded_in == "-") return recorded;
  return (fs::path(recorded_in).parent_path() / r).lexically_normal().string();
}

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return !a.empty() && !b.empty() && ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 &&
         sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace fivebar::io
