#include "apps/workspace_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "apps/cli_common.hpp"
#include "apps/progress.hpp"
#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/workspace_file.hpp>
#include <fivebar/model/workspace.hpp>

namespace fivebar::cli {
namespace {

}  // namespace

void add_workspace_options(CLI::App& app, WorkspaceArgs& args) {
  app.add_flag("--workspace", args.enabled,
               "analyse the workspace instead of planning: aspects, Type 1/2 boundaries, gain by crossing "
               "(-o FILE.yaml, --curves FILE.csv)");
  app.add_option("--curves", args.curves, "with --workspace: write the Type 1 and Type 2 curves as CSV");
  app.add_option("--resolution", args.resolution, "with --workspace: grid cell size (m)")->capture_default_str();
  app.add_option("--refine", args.refine, "with --workspace: boundary cells resampled N x N")->capture_default_str();
}

int run_workspace(const CLI::App& app, const WorkspaceArgs& args, const std::string& robot_arg, const std::string& mode_s,
                  const std::string& out_path, bool quiet) {
  refuse_options_except(app, {"--workspace", "--curves", "--resolution", "--refine", "--robot", "--working-mode", "--output", "--quiet"},
                        "--workspace");
  if (!out_path.empty() && out_path != "-") {
    const std::string ext = io::extension_of(out_path);
    if (ext != ".yaml" && ext != ".yml")
      throw BadInput{"-o", "'" + out_path + "': the workspace analysis is written as YAML (.yaml, .yml or '-')"};
  }
  if (!args.curves.empty()) {
    if (args.curves != "-" && io::extension_of(args.curves) != ".csv")
      throw BadInput{"--curves", "'" + args.curves + "': expected a .csv file (or '-' for standard output)"};
    if (args.curves == out_path)
      throw BadInput{"--curves", "'" + args.curves + "' is also the -o " + (out_path == "-" ? "stream; give one of them a file name" : "file")};
  }
  WorkspaceOptions opt;
  opt.resolution = args.resolution;
  opt.refine = args.refine;
  if (const Result<void, WorkspaceFailure> v = validate(opt); !v.ok()) throw bad_input(v.error);

  std::string robot_path = robot_arg;
  Robot robot = load_robot_for(robot_path, mode_s);
  refuse_output_over_inputs("-o", out_path, {{"--robot", robot_path}, {"--curves", args.curves}});
  refuse_output_over_inputs("--curves", args.curves, {{"--robot", robot_path}});
  opt.max_cond_b = robot.control.max_cond_b;
  ProgressPrinter bar("fivebar-plan", quiet);
  const Result<Workspace, WorkspaceFailure> res =
      analyze_workspace(robot.geometry, robot.working_mode, opt, bar.callback<WorkspaceProgress>([](const WorkspaceProgress& p) {
        return ProgressText{p.done, p.total, p.seconds, "grid rows", {}};
      }));
  bar.finish();
  if (!res.ok()) throw bad_input(res.error);
  const Workspace& ws = res.value;

  const io::WorkspaceMeta meta{robot_path, robot, FIVEBAR_VERSION, args.curves};
  auto write_yaml = [&](std::ostream& os) { io::write_workspace_yaml(os, meta, ws); };
  // Both files are staged, then committed: a failure in either leaves both old files as they were.
  io::StagedFile curves, yaml;
  if (!args.curves.empty() && args.curves != "-") {
    Result<io::StagedFile, io::WriteFailure> w =
        io::stage_file(args.curves, [&](std::ostream& os) { io::write_workspace_curves(os, ws); });
    if (!w.ok()) throw BadInput{"--curves", w.error.message};
    curves = std::move(w.value);
  }
  if (!out_path.empty() && out_path != "-") {
    Result<io::StagedFile, io::WriteFailure> w = io::stage_file(out_path, write_yaml);
    if (!w.ok()) throw BadInput{"-o", w.error.message};
    yaml = std::move(w.value);
  }
  if (out_path == "-") {
    if (const Result<void, io::WriteFailure> w = io::write_stream(std::cout, write_yaml); !w.ok())
      throw_stream_failure("-o", w.error);
  }
  if (args.curves == "-")
    if (const Result<void, io::WriteFailure> w =
            io::write_stream(std::cout, [&](std::ostream& os) { io::write_workspace_curves(os, ws); });
        !w.ok())
      throw_stream_failure("--curves", w.error);
  if (const Result<void, io::WriteFailure> c = curves.commit(); !c.ok()) throw BadInput{"--curves", c.error.message};
  if (const Result<void, io::WriteFailure> c = yaml.commit(); !c.ok()) throw BadInput{"-o", c.error.message};

  if (!quiet) {
    const double mcb = opt.max_cond_b;
    std::fprintf(stderr, "fivebar-plan: workspace of %s (%s), working mode %s\n", robot.name.c_str(), robot_path.c_str(),
                 to_string(ws.mode).c_str());
    std::fprintf(stderr, "  grid           %.3g mm cells (%d x %d), boundary cells resampled %d x %d\n", opt.resolution * 1e3,
                 ws.map.nx, ws.map.ny, opt.refine, opt.refine);
    std::fprintf(stderr, "  reachable      %.6f m² (%.6f m² with cond(B) <= %g)\n", ws.reachable_area,
                 ws.reachable_area_clear, mcb);
    std::fprintf(stderr, "  aspects        %zu:", ws.aspects.size());
    for (const Aspect& a : ws.aspects) std::fprintf(stderr, " #%d (%+d) %.6f m²", a.id, a.assembly, a.area);
    std::fprintf(stderr, "\n");
    if (ws.largest >= 0) {
      const Aspect& big = ws.aspects[static_cast<size_t>(ws.largest)];
      std::fprintf(stderr, "  largest        #%d, assembly mode %+d: %.6f m²\n", big.id, big.assembly, big.area);
      std::fprintf(stderr, "  with crossing  aspects");
      for (int a : ws.crossing_group) std::fprintf(stderr, " #%d", a);
      std::fprintf(stderr, ": %.6f m², gain %+.2f %% (%+.2f %% counting only cond(B) <= %g)\n", ws.crossing_area,
                   ws.gain_percent, ws.gain_percent_clear, mcb);
    }
    std::fprintf(stderr, "  Type 2 locus   %zu curve(s), %.4f m, of which %.4f m crossable (cond(B) <= %g)\n", ws.type2.size(),
                 ws.type2_length, ws.type2_crossable_length, mcb);
    std::fprintf(stderr, "  Type 1         %zu arc(s) bound the reachable set\n", ws.type1.size());
    std::fprintf(stderr, "  error bound    %.2g m² on every area (%.2g m² on the cond(B) ones)\n", ws.area_error_bound,
                 ws.area_clear_error_bound);
    if (ws.unresolved_specks > 0)
      std::fprintf(stderr, "  unresolved     %d sliver piece(s) thinner than the grid, %.2g m², in no aspect\n",
                   ws.unresolved_specks, ws.unresolved_area);
    if (!out_path.empty() && out_path != "-") std::fprintf(stderr, "  wrote          %s\n", out_path.c_str());
    if (!args.curves.empty()) std::fprintf(stderr, "  wrote          %s\n", args.curves.c_str());
    if (out_path.empty() && args.curves.empty()) std::fprintf(stderr, "  (no -o or --curves given: nothing written)\n");
  }
  return kOk;
}

}  // namespace fivebar::cli
