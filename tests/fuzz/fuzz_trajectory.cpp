// libFuzzer harness: the trajectory reader, CSV and YAML (the first byte's bit 0 chooses), and the
// CSV's sidecar reader (bit 2 set: README "Trajectory metadata"). Any input gets
// a trajectory or a refusal; an accepted one has ≥ 2 samples, finite values, time increasing by at
// least 1 ns, and a recorded polynomial of matching degrees.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <fivebar/io/trajectory_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto format = data[0] & 1 ? fivebar::io::TrajectoryFormat::yaml : fivebar::io::TrajectoryFormat::csv;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 4) {  // the sidecar: fills robot_file, robot_sha256, working_mode, or refuses with a reason
    fivebar::RecordedTrajectory into;
    const fivebar::Result<void, fivebar::io::IoFailure> s = fivebar::io::parse_csv_sidecar(text, "fuzz", into);
    if (!s.ok() && s.error.message.empty()) std::abort();
    return 0;
  }
  const fivebar::Result<fivebar::RecordedTrajectory, fivebar::io::IoFailure> r =
      fivebar::io::parse_trajectory(text, format, "fuzz");
  if (!r.ok()) {
    if (r.error.message.empty()) std::abort();
    return 0;
  }
  const auto& s = r.value.samples;
  if (s.size() < 2) std::abort();
  for (size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i].t) || !s[i].x.allFinite() || !s[i].xd.allFinite() || !s[i].xdd.allFinite()) std::abort();
    if (i > 0 && !(s[i].t - s[i - 1].t >= 1e-9)) std::abort();
  }
  if (r.value.polynomial && r.value.polynomial->cx.size() != r.value.polynomial->cy.size()) std::abort();
  return 0;
}
