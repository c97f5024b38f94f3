// fivebar-plan --workspace: the workspace analysis of model/workspace.hpp as a CLI mode
// (README "Workspace analysis"). Kept apart from the planner's options in fivebar-plan.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace fivebar::cli {

struct WorkspaceArgs {
  bool enabled = false;   // --workspace
  std::string curves;     // --curves FILE.csv
  double resolution = 1e-3;
  int refine = 8;
};

// Adds --workspace, --curves, --resolution and --refine to `app`.
void add_workspace_options(CLI::App& app, WorkspaceArgs& args);

// Runs the analysis after app.parse(). The shared options (--robot, --working-mode, -o, -q) come
// from the caller; any other option given is refused as not applying to --workspace. Returns the
// exit code; throws BadInput (and the io errors) like the planner's run().
int run_workspace(const CLI::App& app, const WorkspaceArgs& args, const std::string& robot_path,
                  const std::string& mode, const std::string& out_path, bool quiet);

}  // namespace fivebar::cli
