#include <fivebar/io/workspace_file.hpp>

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fivebar::io {
namespace {

// Shortest decimal that reads back to the same double (locale-independent).
std::string num(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

void key_num(YAML::Emitter& e, const char* key, double x) { e << YAML::Key << key << YAML::Value << num(x); }
void key_vec(YAML::Emitter& e, const char* key, const Vec2& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << num(v.x()) << num(v.y()) << YAML::EndSeq;
}

}  // namespace

void write_workspace_curves(std::ostream& os, const Workspace& ws) {
  os << kWorkspaceCurveColumns << '\n';
  int id = 0;
  auto row = [&](const char* kind, bool closed, size_t i, const Vec2& p, int crossable) {
    os << id << ',' << kind << ',' << (closed ? 1 : 0) << ',' << i << ',' << num(p.x()) << ',' << num(p.y()) << ','
       << crossable << '\n';
  };
  for (size_t c = 0; c < ws.type2.size(); ++c, ++id)
    for (size_t i = 0; i < ws.type2[c].points.size(); ++i)
      row("type2", ws.type2[c].closed, i, ws.type2[c].points[i], ws.type2_crossable[c][i] ? 1 : 0);
  for (const Type1Arc& a : ws.type1) {
    for (size_t i = 0; i < a.points.size(); ++i) row("type1", a.closed, i, a.points[i], 0);
    ++id;
  }
}

void write_workspace_yaml(std::ostream& os, const WorkspaceMeta& meta, const Workspace& ws) {
  const Robot& rb = meta.robot;
  const WorkspaceOptions& o = ws.options;
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "fivebar-workspace";
  e << YAML::Key << "version" << YAML::Value << meta.version;
  e << YAML::Key << "units" << YAML::Value << "SI: lengths m, areas m^2, gains %";

  e << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "file" << YAML::Value << meta.robot_file;
  e << YAML::Key << "name" << YAML::Value << rb.name;
  e << YAML::Key << "working_mode" << YAML::Value << to_string(ws.mode);
  e << YAML::Key << "geometry" << YAML::Value << YAML::Flow << YAML::BeginMap;
  key_num(e, "a", rb.geometry.a);
  key_num(e, "l1", rb.geometry.l1);
  key_num(e, "l2", rb.geometry.l2);
  key_num(e, "l3", rb.geometry.l3);
  key_num(e, "l4", rb.geometry.l4);
  e << YAML::EndMap << YAML::EndMap;

  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  key_num(e, "resolution", o.resolution);
  e << YAML::Key << "refine" << YAML::Value << o.refine;
  key_num(e, "max_cond_b", o.max_cond_b);
  e << YAML::Key << "min_cells" << YAML::Value << o.min_cells;
  e << YAML::Key << "merge_radius" << YAML::Value << o.merge_radius;
  e << YAML::Key << "locus_samples" << YAML::Value << o.locus_samples;
  e << YAML::EndMap;

  e << YAML::Key << "reachable" << YAML::Value << YAML::BeginMap;
  key_num(e, "area", ws.reachable_area);
  key_num(e, "area_clear", ws.reachable_area_clear);
  key_num(e, "area_error_bound", ws.area_error_bound);
  key_num(e, "area_clear_error_bound", ws.area_clear_error_bound);
  key_num(e, "boundary_length", ws.boundary_length);
  e << YAML::Key << "merged_specks" << YAML::Value << ws.merged_specks;
  key_num(e, "merged_area", ws.merged_area);
  e << YAML::Key << "unresolved_specks" << YAML::Value << ws.unresolved_specks;
  key_num(e, "unresolved_area", ws.unresolved_area);
  e << YAML::EndMap;

  e << YAML::Key << "largest_aspect" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "id" << YAML::Value << ws.largest;
  const bool any = ws.largest >= 0;
  key_num(e, "area", any ? ws.aspects[static_cast<size_t>(ws.largest)].area : 0.0);
  key_num(e, "area_clear", any ? ws.aspects[static_cast<size_t>(ws.largest)].area_clear : 0.0);
  e << YAML::EndMap;

  e << YAML::Key << "crossing" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rule" << YAML::Value
    << "aspects reached from the largest one across Type 2 locus with cond(B) <= max_cond_b";
  e << YAML::Key << "aspects" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int a : ws.crossing_group) e << a;
  e << YAML::EndSeq;
  key_num(e, "area", ws.crossing_area);
  key_num(e, "area_clear", ws.crossing_area_clear);
  key_num(e, "gain_percent", ws.gain_percent);
  key_num(e, "gain_percent_clear", ws.gain_percent_clear);
  e << YAML::EndMap;

  e << YAML::Key << "aspects" << YAML::Value << YAML::BeginSeq;
  for (const Aspect& a : ws.aspects) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << a.id;
    e << YAML::Key << "assembly" << YAML::Value << a.assembly;
    key_num(e, "area", a.area);
    key_num(e, "area_clear", a.area_clear);
    e << YAML::Key << "cells" << YAML::Value << a.cells;
    key_vec(e, "centroid", a.centroid);
    key_vec(e, "box_min", a.box_min);
    key_vec(e, "box_max", a.box_max);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "links" << YAML::Value << YAML::BeginSeq;
  for (const AspectLink& l : ws.links) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "aspects" << YAML::Value << YAML::Flow << YAML::BeginSeq << l.a << l.b << YAML::EndSeq;
    key_num(e, "crossable_length", l.crossable_length);
    key_num(e, "blocked_length", l.blocked_length);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  int id = 0;
  e << YAML::Key << "type2" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "curves" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (size_t c = 0; c < ws.type2.size(); ++c) e << id++;
  e << YAML::EndSeq;
  key_num(e, "length", ws.type2_length);
  key_num(e, "crossable_length", ws.type2_crossable_length);
  key_num(e, "unresolved_length", ws.type2_unresolved_length);
  e << YAML::EndMap;

  e << YAML::Key << "type1" << YAML::Value << YAML::BeginSeq;
  for (const Type1Arc& a : ws.type1) {
    const Geometry& g = rb.geometry;
    const double lp = a.leg == 1 ? g.l1 : g.l4, ld = a.leg == 1 ? g.l2 : g.l3;
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "curve" << YAML::Value << id++;
    e << YAML::Key << "leg" << YAML::Value << a.leg;
    e << YAML::Key << "kind" << YAML::Value << (a.extended ? "extended" : "folded");
    key_vec(e, "center", a.leg == 1 ? joint_a(g) : joint_e(g));
    key_num(e, "radius", a.extended ? lp + ld : std::abs(lp - ld));
    e << YAML::Key << "closed" << YAML::Value << a.closed;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (!meta.curves_file.empty()) e << YAML::Key << "curves_file" << YAML::Value << meta.curves_file;

  const AspectMap& m = ws.map;
  e << YAML::Key << "map" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "encoding" << YAML::Value
    << "row j covers y = origin[1] + (j + 0.5) resolution; each row lists label, count pairs from "
       "x = origin[0]; label -1 is outside every aspect";
  key_vec(e, "origin", m.origin);
  key_num(e, "resolution", m.h);
  e << YAML::Key << "nx" << YAML::Value << m.nx;
  e << YAML::Key << "ny" << YAML::Value << m.ny;
  e << YAML::Key << "rows" << YAML::Value << YAML::BeginSeq;
  for (int j = 0; j < m.ny; ++j) {
    e << YAML::Flow << YAML::BeginSeq;
    int i = 0;
    while (i < m.nx) {
      const int l = m.at(i, j);
      int k = i + 1;
      while (k < m.nx && m.at(k, j) == l) ++k;
      e << l << (k - i);
      i = k;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq << YAML::EndMap;
  e << YAML::EndMap;
  if (!e.good()) {  // a defect: the atomic writer reports the stream's failure
    os.setstate(std::ios::badbit);
    return;
  }
  os << e.c_str() << '\n';
}

}  // namespace fivebar::io
