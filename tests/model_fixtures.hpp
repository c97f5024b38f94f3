// Shared fixtures for model tests: the IFMA geometry and dynamics (Table I, eq. 19).
#pragma once
#include <fivebar/model/robot.hpp>

namespace fivebar::test {
inline Geometry ifma_geometry() { return Geometry{0.2822, 0.2130, 0.1888, 0.1878, 0.2130}; }
inline DynamicParams ifma_dynamics() { return DynamicParams{0.40, 1.83e-2, 1.96e-2, 2.94, 2.95, 6.76, 6.75}; }
inline const WorkingMode kAllModes[4] = {{+1, -1}, {-1, +1}, {+1, +1}, {-1, -1}};
}  // namespace fivebar::test
