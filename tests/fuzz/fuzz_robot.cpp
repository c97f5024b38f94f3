// libFuzzer harness: the robot-file reader (README "Bad input"). Any input gets a robot or a
// refusal, in bounded time and memory; a robot it accepts holds values in their ranges.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <fivebar/io/robot_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fivebar::Result<fivebar::Robot, fivebar::io::IoFailure> r = fivebar::io::parse_robot(text, "fuzz.yaml");
  if (r.ok()) {
    namespace rg = fivebar::ranges;
    const fivebar::Robot& b = r.value;
    const bool sane = rg::length.contains(b.geometry.a) && rg::length.contains(b.geometry.l1) &&
                      rg::mass.contains(b.dynamics.m3) && rg::inertia.contains(b.dynamics.zz1) &&
                      rg::cond_threshold.contains(b.control.cond_threshold) &&
                      fivebar::rates_compatible(b.control.sensing_rate, b.control.control_rate) && !b.name.empty();
    if (!sane) std::abort();  // accepted a robot outside its ranges
  } else if (r.error.message.empty()) {
    std::abort();  // a refusal must say why
  }
  return 0;
}
