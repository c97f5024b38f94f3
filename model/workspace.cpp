#include <fivebar/model/workspace.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace fivebar {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Sample classes: bits 0-1 the assembly class (0 unreachable, 1 det A > 0, 2 det A < 0,
// 3 det A = 0 exactly), bit 2 set where cond(B) ≤ max_cond_b (Type 1 clearance).
constexpr std::uint8_t kOut = 0, kPlus = 1, kMinus = 2, kZero = 3, kClear = 4;
inline int sign_class(std::uint8_t c) { return c & 3; }
inline bool is_aspect_class(int s) { return s == kPlus || s == kMinus; }

std::uint8_t classify_point(const Geometry& g, WorkingMode mode, const Vec2& c, double max_cond_b) {
  const IkmResult ik = inverse_kinematics_elbows(g, mode, c);
  if (!ik.ok()) return kOut;
  const int s = assembly_sign(ik.pose);
  std::uint8_t code = s > 0 ? kPlus : s < 0 ? kMinus : kZero;
  if (cond_b(g, ik.pose) <= max_cond_b) code |= kClear;
  return code;
}

double polyline_length(const std::vector<Vec2>& p, bool closed) {
  double len = 0.0;
  for (size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  if (closed && p.size() > 2) len += (p.front() - p.back()).norm();
  return len;
}

// The arcs of circle (center, r) that lie in the closed annulus [inner, outer] around `other`.
void circle_arcs(const Vec2& center, double r, const Vec2& other, double inner, double outer, int leg, bool extended,
                 int samples, std::vector<Type1Arc>& out) {
  if (!(r > 0.0)) return;
  const double tol = 1e-12 * outer;
  auto point = [&](double th) { return Vec2(center + r * Vec2(std::cos(th), std::sin(th))); };
  auto inside = [&](double th) {
    const double d = (point(th) - other).norm();
    return d <= outer + tol && d >= inner - tol;
  };
  // Bisect between an inside and an outside angle to the last inside one.
  auto edge = [&](double good, double bad) {
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (good + bad);
      (inside(mid) ? good : bad) = mid;
    }
    return good;
  };
  const double step = 2.0 * kPi / samples;
  std::vector<char> in(static_cast<size_t>(samples));
  int nin = 0;
  for (int i = 0; i < samples; ++i) nin += (in[static_cast<size_t>(i)] = inside(-kPi + i * step));
  if (nin == 0) return;
  if (nin == samples) {
    Type1Arc arc{leg, extended, {}, true};
    for (int i = 0; i < samples; ++i) arc.points.push_back(point(-kPi + i * step));
    out.push_back(std::move(arc));
    return;
  }
  auto th_of = [&](long k) { return -kPi + static_cast<double>(k) * step; };
  auto at = [&](long k) { return in[static_cast<size_t>(k % samples)] != 0; };
  long start = 0;  // an outside sample followed by an inside one
  while (at(start) || !at(start + 1)) ++start;
  for (long k = start + 1; k <= start + samples; ++k) {
    if (!at(k)) continue;
    if (!at(k - 1)) {
      out.push_back(Type1Arc{leg, extended, {point(edge(th_of(k), th_of(k - 1)))}, false});
    }
    out.back().points.push_back(point(th_of(k)));
    if (!at(k + 1)) out.back().points.push_back(point(edge(th_of(k), th_of(k + 1))));
  }
}

}  // namespace

int AspectMap::at(const Vec2& p) const {
  if (h <= 0) return -1;
  const double fi = std::floor((p.x() - origin.x()) / h), fj = std::floor((p.y() - origin.y()) / h);
  if (!(fi >= 0 && fj >= 0 && fi < nx && fj < ny)) return -1;
  return at(static_cast<int>(fi), static_cast<int>(fj));
}

namespace {
std::string shortest(double x) {  // the shortest form that reads back to x (no I/O header in model/)
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}
}  // namespace

Result<void, WorkspaceFailure> validate(const WorkspaceOptions& opt) {
  using R = Result<void, WorkspaceFailure>;
  if (!(opt.resolution >= 1e-5) || !(opt.resolution <= 0.1))
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::resolution",
                      shortest(opt.resolution) + " m must be in [1e-5, 0.1]");
  if (opt.refine < 1 || opt.refine > 64)
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::refine", std::to_string(opt.refine) + " must be in 1..64");
  if (!(opt.max_cond_b >= 1.0))
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::max_cond_b", shortest(opt.max_cond_b) + " must be at least 1");
  if (opt.min_cells < 1 || opt.merge_radius < 0 || opt.merge_radius > 256)
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::min_cells", "min_cells must be at least 1 and merge_radius in 0..256");
  if (opt.locus_samples < 16 || opt.type1_samples < 16)
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::locus_samples", "locus and Type 1 samples must be at least 16");
  return R::success();
}

Result<Workspace, WorkspaceFailure> analyze_workspace(const Geometry& g, WorkingMode mode, const WorkspaceOptions& opt,
                                                      const ProgressCallback<WorkspaceProgress>& progress) {
  using R = Result<Workspace, WorkspaceFailure>;
  if (Result<void, WorkspaceFailure> v = validate(opt); !v.ok()) return R::failure(v.error);

  Workspace ws;
  ws.mode = mode;
  ws.options = opt;
  const double h = opt.resolution;
  const Vec2 pa = joint_a(g), pe = joint_e(g);
  const double out1 = g.l1 + g.l2, in1 = std::abs(g.l1 - g.l2);
  const double out2 = g.l4 + g.l3, in2 = std::abs(g.l4 - g.l3);

  // Grid over the bounding box of disc(A, out1) ∩ disc(E, out2), one empty cell of margin.
  const double x_lo = std::max(pa.x() - out1, pe.x() - out2), x_hi = std::min(pa.x() + out1, pe.x() + out2);
  const double y_hi = std::min(out1, out2);
  if (!(x_lo < x_hi)) return R::failure(WorkspaceFailure::bad_input, "Robot::geometry", "the two legs' reachable discs do not overlap");
  const double cells_x = std::ceil((x_hi - x_lo) / h) + 2, cells_y = std::ceil(2 * y_hi / h) + 2;
  if (cells_x * cells_y > 5e7)
    return R::failure(WorkspaceFailure::bad_input, "WorkspaceOptions::resolution",
                      shortest(h) + " m gives " + shortest(cells_x * cells_y) + " cells (limit 5e7)");
  AspectMap& map = ws.map;
  map.h = h;
  map.nx = static_cast<int>(cells_x);
  map.ny = static_cast<int>(cells_y);
  map.origin = Vec2(0.5 * (x_lo + x_hi) - 0.5 * map.nx * h, -0.5 * map.ny * h);
  const int nx = map.nx, ny = map.ny;
  const size_t n = static_cast<size_t>(nx) * static_cast<size_t>(ny);
  auto idx = [nx](int i, int j) { return static_cast<size_t>(j) * static_cast<size_t>(nx) + static_cast<size_t>(i); };
  auto centre = [&](int i, int j) { return Vec2(map.origin + h * Vec2(i + 0.5, j + 0.5)); };

  ProgressClock clock;
  auto row_done = [&](long rows) {  // one clock read per grid row, only with progress
    if (double now = 0; progress && clock.due(progress.period, now)) progress.call(WorkspaceProgress{rows, 2L * ny, now});
  };
  std::vector<std::uint8_t> cls(n);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) cls[idx(i, j)] = classify_point(g, mode, centre(i, j), opt.max_cond_b);
    row_done(j + 1);
  }

  // Connected components of equal assembly class, 4-neighbour connectivity.
  std::vector<std::int32_t> lab(n, -1);
  std::vector<int> comp_class;
  std::vector<size_t> stack;
  for (size_t s = 0; s < n; ++s) {
    const int c = sign_class(cls[s]);
    if (!is_aspect_class(c) || lab[s] >= 0) continue;
    const auto id = static_cast<std::int32_t>(comp_class.size());
    comp_class.push_back(c);
    lab[s] = id;
    stack.assign(1, s);
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(k % static_cast<size_t>(nx)), j = static_cast<int>(k / static_cast<size_t>(nx));
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int a = i + di[d], b = j + dj[d];
        if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
        const size_t m = idx(a, b);
        if (lab[m] < 0 && sign_class(cls[m]) == c) {
          lab[m] = id;
          stack.push_back(m);
        }
      }
    }
  }

  // Slivers thinner than a cell (where the locus runs into a Type 1 boundary tangentially) fall
  // apart on the grid into specks of a few cells. A component below min_cells joins the nearest
  // component of its class within merge_radius cells that has more cells than itself; the chains
  // this makes along a sliver end in the component the sliver belongs to. A small component with
  // no such neighbour stays an aspect.
  std::vector<long> ncells(comp_class.size(), 0);
  for (size_t s = 0; s < n; ++s)
    if (lab[s] >= 0) ++ncells[static_cast<size_t>(lab[s])];
  std::vector<std::int32_t> merge_into(comp_class.size());
  for (size_t c = 0; c < merge_into.size(); ++c) merge_into[c] = static_cast<std::int32_t>(c);
  {
    auto bigger = [&](size_t o, size_t c) { return ncells[o] != ncells[c] ? ncells[o] > ncells[c] : o > c; };
    std::vector<std::vector<size_t>> small_cells(comp_class.size());
    for (size_t s = 0; s < n; ++s)
      if (lab[s] >= 0 && ncells[static_cast<size_t>(lab[s])] < opt.min_cells) small_cells[static_cast<size_t>(lab[s])].push_back(s);
    const int rad = opt.merge_radius;
    for (size_t c = 0; c < comp_class.size(); ++c) {
      if (small_cells[c].empty()) continue;
      long best_d2 = std::numeric_limits<long>::max();
      for (size_t s : small_cells[c]) {
        const int i = static_cast<int>(s % static_cast<size_t>(nx)), j = static_cast<int>(s / static_cast<size_t>(nx));
        for (int b = std::max(0, j - rad); b <= std::min(ny - 1, j + rad); ++b)
          for (int a = std::max(0, i - rad); a <= std::min(nx - 1, i + rad); ++a) {
            const std::int32_t o = lab[idx(a, b)];
            if (o < 0 || comp_class[static_cast<size_t>(o)] != comp_class[c] || !bigger(static_cast<size_t>(o), c)) continue;
            const long d2 = static_cast<long>(a - i) * (a - i) + static_cast<long>(b - j) * (b - j);
            if (d2 < best_d2) { best_d2 = d2; merge_into[c] = o; }
          }
      }
    }
    // Follow the chains (each step goes to a strictly bigger component: no cycles).
    for (size_t c = 0; c < merge_into.size(); ++c) {
      std::int32_t r = static_cast<std::int32_t>(c);
      while (merge_into[static_cast<size_t>(r)] != r) r = merge_into[static_cast<size_t>(r)];
      if (r != static_cast<std::int32_t>(c)) {
        ++ws.merged_specks;
        ws.merged_area += static_cast<double>(ncells[c]) * h * h;
      }
      merge_into[c] = r;
    }
    // What is still below min_cells is a piece of sliver the grid cannot place: in no aspect.
    std::vector<long> total(comp_class.size(), 0);
    for (size_t c = 0; c < merge_into.size(); ++c) total[static_cast<size_t>(merge_into[c])] += ncells[c];
    for (size_t c = 0; c < merge_into.size(); ++c)
      if (merge_into[c] == static_cast<std::int32_t>(c) && total[c] < opt.min_cells) {
        ++ws.unresolved_specks;
        merge_into[c] = -1;
      }
    for (size_t c = 0; c < merge_into.size(); ++c)
      if (merge_into[c] >= 0 && merge_into[static_cast<size_t>(merge_into[c])] < 0) merge_into[c] = -1;
    for (auto& l : lab)
      if (l >= 0) l = merge_into[static_cast<size_t>(l)];
  }
  // Renumber the surviving components densely.
  {
    std::vector<std::int32_t> dense(comp_class.size(), -1);
    std::vector<int> kept;
    for (size_t c = 0; c < comp_class.size(); ++c)
      if (merge_into[c] == static_cast<std::int32_t>(c)) {
        dense[c] = static_cast<std::int32_t>(kept.size());
        kept.push_back(comp_class[c]);
      }
    for (auto& l : lab)
      if (l >= 0) l = dense[static_cast<size_t>(l)];
    comp_class = std::move(kept);
  }

  // Areas. A cell whose 3×3 neighbourhood holds one class only is counted whole: a boundary
  // (a curve of large curvature radius against h) through the cell would separate two centres
  // of one of its four 2×2 corner blocks, each inside that neighbourhood. Every other cell is
  // resampled with refine × refine points, each assigned to the aspect of its own class among
  // the cell and its neighbours.
  const size_t ncomp = comp_class.size();
  std::vector<Aspect> comp(ncomp);
  std::vector<Vec2> moment(ncomp, Vec2::Zero());
  for (size_t c = 0; c < ncomp; ++c) {
    comp[c].assembly = comp_class[c] == kPlus ? +1 : -1;
    comp[c].box_min = Vec2::Constant(std::numeric_limits<double>::infinity());
    comp[c].box_max = -comp[c].box_min;
  }
  const int k = opt.refine;
  const double da = h * h / (k * k);
  double unassigned = 0.0;
  auto add = [&](std::int32_t c, double area, bool clear, const Vec2& p) {
    Aspect& a = comp[static_cast<size_t>(c)];
    a.area += area;
    if (clear) a.area_clear += area;
    moment[static_cast<size_t>(c)] += area * p;
  };
  const int ni[8] = {1, -1, 0, 0, 1, 1, -1, -1}, nj[8] = {0, 0, 1, -1, 1, -1, 1, -1};  // 4-neighbours first
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const size_t s = idx(i, j);
      const Vec2 p = centre(i, j);
      if (lab[s] >= 0) {
        Aspect& a = comp[static_cast<size_t>(lab[s])];
        ++a.cells;
        a.box_min = a.box_min.cwiseMin(p);
        a.box_max = a.box_max.cwiseMax(p);
      }
      bool boundary = false;
      for (int d = 0; d < 8 && !boundary; ++d) {
        const int a = i + ni[d], b = j + nj[d];
        const std::uint8_t other = (a < 0 || b < 0 || a >= nx || b >= ny) ? kOut : cls[idx(a, b)];
        boundary = other != cls[s];
      }
      if (!boundary) {
        if (lab[s] >= 0) add(lab[s], h * h, (cls[s] & kClear) != 0, p);
        else if (is_aspect_class(sign_class(cls[s]))) unassigned += h * h;
        continue;
      }
      for (int sj = 0; sj < k; ++sj) {
        for (int si = 0; si < k; ++si) {
          const Vec2 q = p + h * Vec2((si + 0.5) / k - 0.5, (sj + 0.5) / k - 0.5);
          const std::uint8_t cq = classify_point(g, mode, q, opt.max_cond_b);
          const int sc = sign_class(cq);
          if (!is_aspect_class(sc)) continue;
          std::int32_t target = sign_class(cls[s]) == sc ? lab[s] : -1;
          for (int d = 0; d < 8 && target < 0; ++d) {
            const int a = i + ni[d], b = j + nj[d];
            if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
            if (sign_class(cls[idx(a, b)]) == sc) target = lab[idx(a, b)];
          }
          if (target >= 0) add(target, da, (cq & kClear) != 0, q);
          else unassigned += da;
        }
      }
    }
    row_done(ny + j + 1L);
  }

  // Aspects by decreasing area; the map carries the new ids.
  std::vector<size_t> order(ncomp);
  for (size_t c = 0; c < ncomp; ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](size_t l, size_t r) { return comp[l].area > comp[r].area; });
  std::vector<std::int32_t> new_id(ncomp);
  for (size_t r = 0; r < ncomp; ++r) {
    new_id[order[r]] = static_cast<std::int32_t>(r);
    Aspect a = comp[order[r]];
    a.id = static_cast<int>(r);
    a.centroid = a.area > 0 ? Vec2(moment[order[r]] / a.area) : Vec2::Zero();
    ws.aspects.push_back(a);
    ws.reachable_area += a.area;
    ws.reachable_area_clear += a.area_clear;
  }
  for (auto& l : lab)
    if (l >= 0) l = new_id[static_cast<size_t>(l)];
  map.label = std::move(lab);
  ws.unresolved_area = unassigned;
  ws.reachable_area += unassigned;
  ws.largest = ws.aspects.empty() ? -1 : 0;

  // Type 2 locus, crossable where the Type 1 clearance holds (the planner's own check).
  ws.type2 = type2_locus(g, mode, opt.locus_samples);
  for (const LocusCurve& c : ws.type2) {
    std::vector<char> ok(c.points.size());
    for (size_t i = 0; i < c.points.size(); ++i) {
      const IkmResult ik = inverse_kinematics_elbows(g, mode, c.points[i]);
      ok[i] = ik.ok() && cond_b(g, ik.pose) <= opt.max_cond_b;
    }
    ws.type2_crossable.push_back(std::move(ok));
  }
  // Which aspects each locus segment separates: the labels a few cells away on either side
  // along its normal (≥ one cell, so the cell centre lies on the same side of the curve).
  auto link = [&](int a, int b) -> AspectLink& {
    if (a > b) std::swap(a, b);
    for (AspectLink& l : ws.links)
      if (l.a == a && l.b == b) return l;
    ws.links.push_back(AspectLink{a, b, 0.0, 0.0});
    return ws.links.back();
  };
  for (size_t ci = 0; ci < ws.type2.size(); ++ci) {
    const auto& pts = ws.type2[ci].points;
    const auto& ok = ws.type2_crossable[ci];
    const size_t nseg = ws.type2[ci].closed ? pts.size() : pts.size() - 1;
    for (size_t s = 0; s < nseg && pts.size() > 1; ++s) {
      const size_t e = (s + 1) % pts.size();
      const Vec2 d = pts[e] - pts[s];
      const double len = d.norm();
      if (len == 0.0) continue;
      ws.type2_length += len;
      const Vec2 m = 0.5 * (pts[s] + pts[e]), nrm = perp(d / len);
      int side[2] = {-1, -1};
      for (int sd = 0; sd < 2; ++sd)
        for (int step = 2; step <= 8 && side[sd] < 0; ++step) side[sd] = map.at(Vec2(m + (sd ? -1 : 1) * step * 0.5 * h * nrm));
      const bool crossable = ok[s] && ok[e];
      if (crossable) ws.type2_crossable_length += len;
      if (side[0] < 0 || side[1] < 0 || side[0] == side[1] ||
          ws.aspects[static_cast<size_t>(side[0])].assembly == ws.aspects[static_cast<size_t>(side[1])].assembly) {
        ws.type2_unresolved_length += len;
        continue;
      }
      AspectLink& l = link(side[0], side[1]);
      (crossable ? l.crossable_length : l.blocked_length) += len;
    }
  }
  std::sort(ws.links.begin(), ws.links.end(),
            [](const AspectLink& l, const AspectLink& r) { return l.a != r.a ? l.a < r.a : l.b < r.b; });

  // Aspects reachable from the largest through crossable locus.
  if (ws.largest >= 0) {
    std::vector<char> in(ws.aspects.size(), 0);
    std::vector<int> todo{ws.largest};
    in[static_cast<size_t>(ws.largest)] = 1;
    while (!todo.empty()) {
      const int a = todo.back();
      todo.pop_back();
      ws.crossing_group.push_back(a);
      for (const AspectLink& l : ws.links) {
        if (!(l.crossable_length > 0) || (l.a != a && l.b != a)) continue;
        const int b = l.a == a ? l.b : l.a;
        if (!in[static_cast<size_t>(b)]) {
          in[static_cast<size_t>(b)] = 1;
          todo.push_back(b);
        }
      }
    }
    std::sort(ws.crossing_group.begin(), ws.crossing_group.end());
    for (int a : ws.crossing_group) {
      ws.crossing_area += ws.aspects[static_cast<size_t>(a)].area;
      ws.crossing_area_clear += ws.aspects[static_cast<size_t>(a)].area_clear;
    }
    const Aspect& big = ws.aspects[static_cast<size_t>(ws.largest)];
    ws.gain_percent = 100.0 * (ws.crossing_area / big.area - 1.0);
    ws.gain_percent_clear = big.area_clear > 0 ? 100.0 * (ws.crossing_area_clear / big.area_clear - 1.0) : 0.0;
  }

  // Type 1 boundaries: each leg's extended and folded circle where it bounds the reachable set.
  circle_arcs(pa, out1, pe, in2, out2, 1, true, opt.type1_samples, ws.type1);
  circle_arcs(pa, in1, pe, in2, out2, 1, false, opt.type1_samples, ws.type1);
  circle_arcs(pe, out2, pa, in1, out1, 2, true, opt.type1_samples, ws.type1);
  circle_arcs(pe, in2, pa, in1, out1, 2, false, opt.type1_samples, ws.type1);

  ws.boundary_length = ws.type2_length;
  for (const Type1Arc& a : ws.type1) ws.boundary_length += polyline_length(a.points, a.closed);
  ws.area_error_bound = std::sqrt(2.0) * (h / k) * ws.boundary_length + ws.unresolved_area + ws.merged_area;
  long clear_edges = 0;  // neighbouring reachable cells on either side of cond(B) = max_cond_b
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::uint8_t c = cls[idx(i, j)], r = cls[idx(i + 1, j)], u = cls[idx(i, j + 1)];
      if (c == kOut) continue;
      clear_edges += (r != kOut && ((c ^ r) & kClear)) + (u != kOut && ((c ^ u) & kClear));
    }
  const double clear_length = 0.25 * kPi * h * static_cast<double>(clear_edges);
  ws.area_clear_error_bound = ws.area_error_bound + std::sqrt(2.0) * (h / k) * clear_length;
  if (progress) progress.call(WorkspaceProgress{2L * ny, 2L * ny, clock.seconds()});
  return R::success(std::move(ws));
}

}  // namespace fivebar
