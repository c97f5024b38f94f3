#include <fivebar/io/path.hpp>

#include <cctype>
#include <filesystem>

namespace fivebar::io {

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace fivebar::io
