// Workspace of a working mode: reachable set, Type 1 boundaries, Type 2 locus, aspects (connected
// singularity-free regions), and the area gained by crossing Type 2 singularities (the reason for
// the paper's method, Sec. I). Built on the IKM (kinematics.hpp) and the locus (singularity.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <fivebar/model/progress.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/model/singularity.hpp>

namespace fivebar {

enum class WorkspaceFailure { ok, bad_input };
inline const char* to_string(WorkspaceFailure f) { return f == WorkspaceFailure::ok ? "ok" : "bad_input"; }
inline std::optional<WorkspaceFailure> parse_workspace_failure(std::string_view s) {
  if (s == "ok") return WorkspaceFailure::ok;
  if (s == "bad_input") return WorkspaceFailure::bad_input;
  return std::nullopt;
}

struct WorkspaceOptions {
  double resolution = 1e-3;  // m, side of a grid cell (default 1 mm), in [1e-5, 0.1]
  int refine = 8;            // cells on a region boundary are resampled with refine × refine points
  double max_cond_b = ControlParams{}.max_cond_b;  // Type 1 clearance: a locus point is crossable where
                             // cond(B) ≤ this (the planner's own check), and the
                             // "clear" areas only count points with cond(B) ≤ this
  int locus_samples = 2048;  // type2_locus() samples per branch
  int type1_samples = 2048;  // samples per Type 1 circle before the arc ends are bisected
  // Components of fewer than min_cells cells (specks of a sliver thinner than a cell) join the
  // nearest larger component of the same assembly mode within merge_radius cells.
  long min_cells = 16;
  int merge_radius = 8;
};

// A connected region of the reachable set of the working mode where det A keeps one sign
// (assembly mode): an aspect. Areas in m².
struct Aspect {
  int id = 0;             // index in Workspace::aspects (sorted by decreasing area)
  int assembly = 0;       // +1 / -1: sign of (C - B) × (C - D) inside
  double area = 0.0;
  double area_clear = 0.0;  // part with cond(B) ≤ max_cond_b
  Vec2 centroid = Vec2::Zero();
  Vec2 box_min = Vec2::Zero(), box_max = Vec2::Zero();  // bounding box of its cells
  long cells = 0;         // grid cells whose centre is in it
};

// Length (m) of Type 2 locus between two aspects, split by crossability.
struct AspectLink {
  int a = 0, b = 0;  // aspect ids, a < b
  double crossable_length = 0.0;  // cond(B) ≤ max_cond_b on the locus
  double blocked_length = 0.0;    // too close to a Type 1 singularity to cross
};

// A Type 1 boundary arc: leg `leg` (1 at A, 2 at E) fully extended (|C - pivot| = proximal +
// distal) or folded (= |proximal - distal|), on the boundary of the reachable set.
struct Type1Arc {
  int leg = 1;
  bool extended = true;
  std::vector<Vec2> points;  // ordered along the circle (counter-clockwise)
  bool closed = false;
};

// The classification grid: cell (i, j) has centre origin + ((i + ½) h, (j + ½) h); label is the
// aspect id of the centre, -1 outside the reachable set (or exactly on the locus).
struct AspectMap {
  Vec2 origin = Vec2::Zero();
  double h = 0.0;
  int nx = 0, ny = 0;
  std::vector<std::int32_t> label;  // row-major, index j * nx + i
  int at(int i, int j) const { return label[static_cast<size_t>(j) * static_cast<size_t>(nx) + static_cast<size_t>(i)]; }
  // Label at a point (-1 outside the grid).
  int at(const Vec2& p) const;
};

struct Workspace {
  WorkingMode mode;
  WorkspaceOptions options;
  double reachable_area = 0.0;        // m², Σ aspect areas (+ the measure-zero locus)
  double reachable_area_clear = 0.0;  // m², part with cond(B) ≤ max_cond_b
  // Bound on the discretisation error of every area above (m²): each misclassified sample lies
  // within half a sample diagonal of a boundary, so the error is below √2 · h/refine · (total
  // boundary length). Cells that are not refined contribute no boundary (see workspace.cpp).
  // The merged and unresolved specks (see WorkspaceOptions::min_cells) are added to the bound.
  double area_error_bound = 0.0;
  int merged_specks = 0;              // grid components merged into a larger one
  double merged_area = 0.0;           // m², their cells
  int unresolved_specks = 0;          // pieces of sliver still below min_cells: in no aspect
  double unresolved_area = 0.0;       // m², their area (in reachable_area, in no aspect)
  double boundary_length = 0.0;       // m, Type 1 arcs + Type 2 curves
  // The clear areas also have the cond(B) = max_cond_b curve as a boundary; its length is
  // estimated from the grid (Cauchy-Crofton: π/4 · h · cell edges it crosses) and added.
  double area_clear_error_bound = 0.0;
  std::vector<Aspect> aspects;        // decreasing area
  std::vector<AspectLink> links;      // pairs of aspects that share some locus
  int largest = -1;                   // id of the largest aspect (0 when any)
  // Aspects reachable from the largest one by crossing the locus where it is crossable.
  std::vector<int> crossing_group;
  double crossing_area = 0.0;         // m², Σ over crossing_group
  double crossing_area_clear = 0.0;
  double gain_percent = 0.0;          // 100 (crossing_area / largest area - 1)
  double gain_percent_clear = 0.0;    // the same with the clear areas
  std::vector<LocusCurve> type2;      // type2_locus() of the mode
  std::vector<std::vector<char>> type2_crossable;  // per curve point: cond(B) ≤ max_cond_b
  double type2_length = 0.0, type2_crossable_length = 0.0;  // m
  double type2_unresolved_length = 0.0;  // m of locus whose sides could not be told apart on the grid
  std::vector<Type1Arc> type1;
  AspectMap map;
};

// Grid rows done of the two passes over the grid (classification, then boundary refinement):
// total = 2 ny.
struct WorkspaceProgress {
  long done = 0, total = 0;
  double seconds = 0;  // wall time so far
};

// The range rules of the options (kind bad_input, field "WorkspaceOptions::resolution", ...).
Result<void, WorkspaceFailure> validate(const WorkspaceOptions& options);
// The analysis of `mode` on a grid covering the reachable set. Returns bad_input for options that
// validate() refuses, or a grid above 5e7 cells. `progress`: model/progress.hpp.
Result<Workspace, WorkspaceFailure> analyze_workspace(const Geometry& g, WorkingMode mode, const WorkspaceOptions& opt = {},
                                                      const ProgressCallback<WorkspaceProgress>& progress = {});

}  // namespace fivebar
