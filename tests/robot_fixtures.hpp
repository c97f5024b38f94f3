// Robot files for the tests: loaded through the library, a refusal reported as the test's failure.
#pragma once

#include <stdexcept>
#include <string>

#include <fivebar/io/robot_file.hpp>

namespace fivebar::test {

inline Robot load_robot(const std::string& path) {
  const Result<Robot, io::IoFailure> r = io::load_robot(path);
  if (!r.ok()) throw std::runtime_error("loading " + path + ": " + r.error.message);
  return r.value;
}
inline Robot ifma() { return load_robot(FIVEBAR_BUNDLED_DATA_DIR "/fivebar_ifma.yaml"); }
inline Robot small_robot() { return load_robot(FIVEBAR_BUNDLED_DATA_DIR "/fivebar_small.yaml"); }

}  // namespace fivebar::test
