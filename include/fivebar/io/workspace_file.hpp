// Workspace analysis files (fivebar-plan --workspace): the numbers and the aspect map as YAML,
// the Type 1 / Type 2 curves as CSV. Formats in README.md "Workspace output".
#pragma once

#include <ostream>
#include <string>

#include <fivebar/model/robot.hpp>
#include <fivebar/model/workspace.hpp>

namespace fivebar::io {

// Columns of the curves CSV, one row per curve point:
//   curve      integer id of the curve, unique in the file (the YAML's type1[].curve, type2.curves)
//   kind       type1 (a leg fully extended or folded: the reach boundary) or type2 (det A = 0)
//   closed     1 when the curve joins its last point back to its first, else 0
//   index      0, 1, ... along the curve
//   x, y       m
//   crossable  type2: 1 where cond(B) <= max_cond_b (a crossing may be planned there), else 0;
//              type1: always 0
inline constexpr const char* kWorkspaceCurveColumns = "curve,kind,closed,index,x,y,crossable";

void write_workspace_curves(std::ostream& os, const Workspace& ws);

struct WorkspaceMeta {
  std::string robot_file;
  Robot robot;
  std::string version;  // fivebar-plan version that wrote the file
  std::string curves_file;  // the CSV written alongside, empty if none
};

// YAML document: format: fivebar-workspace, version, robot, options, reachable, largest_aspect,
// crossing (aspects, area, gain), aspects, links, type2, type1, map (run-length encoded labels).
// Numbers in the shortest form that reads back to the same double. An emitter error sets os's badbit.
void write_workspace_yaml(std::ostream& os, const WorkspaceMeta& meta, const Workspace& ws);

}  // namespace fivebar::io
