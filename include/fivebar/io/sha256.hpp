// SHA-256 (FIPS 180-4) of bytes and of files: the robot file a trajectory records is named by its
// hash, so a replay can tell that the file changed since planning (README "Trajectory metadata").
#pragma once

#include <string>
#include <string_view>

#include <fivebar/io/error.hpp>
#include <fivebar/model/result.hpp>

namespace fivebar::io {

// 64 lowercase hex digits, as `sha256sum` prints them.
std::string sha256_hex(std::string_view bytes);
// The hash of a file's bytes (at most kMaxTextFileBytes); the failure names the path.
Result<std::string, IoFailure> file_sha256(const std::string& path);

}  // namespace fivebar::io
