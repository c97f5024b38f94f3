// Loads the solver module on first use (problems/solvers.hpp; README "Installed files").
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstring>

#include "problems/solvers.hpp"

namespace fivebar::problems {
namespace {

struct Loaded {
  const SolverModule* module = nullptr;
  std::string error;  // why not, naming the file
};

// The directory of the running program (/proc/self/exe), "" if unknown.
std::string program_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string path(buf, static_cast<size_t>(n));
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash);
}

Loaded load() {
  // Beside the program (installed tools, and the build tree, whose programs are one directory
  // deep like bin/), else where the package was configured to be installed (other consumers).
  std::vector<std::string> candidates;
  if (const std::string dir = program_dir(); !dir.empty())
    candidates.push_back(dir + "/" FIVEBAR_SOLVER_MODULE_RELATIVE);
  candidates.push_back(FIVEBAR_SOLVER_MODULE_INSTALLED);
  // The Debian package's (cmake/fivebar_package.cmake), which installs under /usr whatever the prefix.
  if (std::string(FIVEBAR_SOLVER_MODULE_PACKAGED) != FIVEBAR_SOLVER_MODULE_INSTALLED)
    candidates.push_back(FIVEBAR_SOLVER_MODULE_PACKAGED);
  std::string tried;
  for (const std::string& path : candidates) {
    if (access(path.c_str(), F_OK) != 0) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) return {nullptr, "cannot load the solver module " + path + ": " + dlerror()};
    void* sym = dlsym(handle, "fivebar_solver_module");
    if (sym == nullptr) return {nullptr, "the solver module " + path + " has no entry point fivebar_solver_module"};
    const SolverModule* (*entry)() = nullptr;
    std::memcpy(&entry, &sym, sizeof entry);  // object to function pointer, as POSIX dlsym intends
    const SolverModule* m = entry();
    if (m == nullptr || solver_module_identity(FIVEBAR_VERSION) != m->identity)
      return {nullptr, "the solver module " + path + " is '" + (m ? m->identity : "?") + "', this program needs '" +
                           solver_module_identity(FIVEBAR_VERSION) + "' (reinstall fivebar-plan)"};
    return {m, ""};
  }
  return {nullptr, "the solver module is missing: no file " + tried + " (reinstall fivebar-plan)"};
}

const Loaded& loaded() {
  static const Loaded l = load();  // once per process, thread-safe
  return l;
}

SolveReport missing() {
  SolveReport rep;
  rep.unavailable = true;
  rep.status = "Solver_Module_Missing";
  rep.message = loaded().error;
  return rep;
}

}  // namespace

SolveReport solve(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& options) {
  const SolverModule* m = loaded().module;
  if (m == nullptr) return missing();
  return options.solver == Solver::ipopt ? m->ipopt(problem, x0, options) : m->nlopt(problem, x0, options);
}

SolveReport solve_box(BlackBox& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                      const BoxSolverOptions& options) {
  const SolverModule* m = loaded().module;
  if (m == nullptr) return missing();
  return m->bobyqa(f, x0, lower, upper, options);
}

}  // namespace fivebar::problems
