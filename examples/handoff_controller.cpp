// A 250 Hz controller fed by a planned trajectory file (README "Hand-off to a controller"): tick k
// takes row k (the index, never floor(t * rate)), a joint PD around the feedforward, no allocation
// in the loop. Its own friction compensation replaces the file's friction part:
//   tau = (tau_ff - tau_friction) + Fv q̇ + Fs tanh(q̇ / eps) + Kp (q_d - q) + Kd (q̇_d - q̇),  q̇ measured
// (with no friction compensation of its own, a controller uses tau_ff as is). The "robot" is the
// library's plant, stepped between ticks. Usage: handoff_controller TRAJ.csv|TRAJ.yaml [ROBOT.yaml]
// (default: the robot recorded in the CSV's sidecar or the YAML, else the bundled one).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include <fivebar/io/path.hpp>
#include <fivebar/io/robot_file.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/sim/plant.hpp>

#include "allocation_counter.hpp"

using namespace fivebar;

static int fail(const std::string& message) { return std::fprintf(stderr, "handoff_controller: %s\n", message.c_str()), 2; }

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) return fail("usage: handoff_controller TRAJ.csv|TRAJ.yaml [ROBOT.yaml]");
  // --- before the loop: read the file, check its grid, choose the robot (allocation allowed) ---
  const std::string path = argv[1];
  io::TrajectoryFormat format{};
  Result<RecordedTrajectory, io::IoFailure> rec = io::read_trajectory(path, &format);
  if (!rec.ok()) return fail(rec.error.message);
  std::string recorded_in = path;  // where a recorded robot path is relative to
  if (format == io::TrajectoryFormat::csv) {
    recorded_in = io::sidecar_path(path);
    if (std::error_code ec; std::filesystem::is_regular_file(recorded_in, ec))
      if (const auto s = io::read_csv_sidecar(recorded_in, rec.value); !s.ok()) return fail(s.error.message);
  }
  const RecordedTrajectory& traj = rec.value;
  if (!traj.has_joint_columns || !traj.has_torque_columns || !traj.has_friction_columns)
    return fail(path + ": needs the joint, torque and friction columns (plan with --columns all, the default)");
  const Result<std::string, io::IoFailure> robot_path =
      argc == 3 ? Result<std::string, io::IoFailure>::success(argv[2])
      : !traj.robot_file.empty() ? Result<std::string, io::IoFailure>::success(io::resolve_recorded_path(traj.robot_file, recorded_in))
                                 : io::default_robot_path();
  if (!robot_path.ok()) return fail(robot_path.error.message);
  Result<Robot, io::IoFailure> loaded = io::load_robot(robot_path.value);
  if (!loaded.ok()) return fail(loaded.error.message);
  Robot robot = loaded.value;
  if (traj.working_mode) robot.working_mode = *traj.working_mode;

  // The controller's rate is fixed; every row must sit at t = k / rate with k its row index
  // (README "CSV columns"), except a last row at t_f off the grid (t_f not a multiple of 1/rate).
  const double rate = robot.control.control_rate, dt = 1.0 / rate;
  const std::vector<Sample>& rows = traj.samples;
  const long n = static_cast<long>(rows.size());
  for (long i = 0; i < n; ++i) {
    const bool last_off_grid = i == n - 1 && rows[i].t < rows[i].k / rate;
    if (rows[i].k != i || (!last_off_grid && std::abs(rows[i].t - rows[i].k / rate) > 1e-9)) {
      char why[160];
      std::snprintf(why, sizeof why, ": row %ld (k = %ld, t = %.17g s) is not at t = k / %g Hz", i, rows[i].k, rows[i].t, rate);
      return fail(path + why);
    }
  }

  // Joint PD gains: the robot file's Kp, Kd (1/s², 1/s, eq. 18) times a nominal joint inertia zz + m3·l²
  // (kg·m²). Torques saturate at the drives' limit, as on hardware.
  const DynamicParams& p = robot.dynamics;
  const Vec2 inertia(p.zz1 + p.m3 * robot.geometry.l1 * robot.geometry.l1, p.zz2 + p.m3 * robot.geometry.l4 * robot.geometry.l4);
  const Vec2 kp = robot.control.kp * inertia, kd = robot.control.kd * inertia;
  const Vec2 fv(p.fv1, p.fv2), fs(p.fs1, p.fs2);
  const double eps = robot.control.coulomb_smoothing, limit = robot.control.torque_limit;
  const Plant plant(robot, eps);  // stands in for the real robot
  const int substeps = 4;         // plant steps of 1 ms per 4 ms period
  PlantState state{rows[0].x, Vec2::Zero()};
  Vec2 q_prev = rows[0].q;
  const long ticks = n - 1 + static_cast<long>(std::lround(0.5 * rate));  // the rows, then 0.5 s holding the last

  // --- the loop: row k at tick k ---
  const long allocations_before = g_allocations.load();
  long saturated = 0;
  double max_error = 0;  // rad, joint tracking error over the ticks
  Vec2 q = q_prev;
  for (long k = 0; k <= ticks; ++k) {
    const Sample& d = rows[static_cast<size_t>(std::min(k, n - 1))];
    const IkmResult ik = inverse_kinematics(robot.geometry, robot.working_mode, state.x);  // the encoders
    if (!ik.ok()) return std::fprintf(stderr, "handoff_controller: left the workspace at tick %ld\n", k), 1;
    q = ik.pose.q;
    const Vec2 qd = (q - q_prev) / dt;  // velocity by differencing over the period
    q_prev = q;
    max_error = std::max(max_error, (d.q - q).cwiseAbs().maxCoeff());
    // After the last row: hold its joints at rest, no rigid feedforward (with --paper-ends the last
    // row still accelerates).
    const bool holding = k >= n;
    const Vec2 rigid = holding ? Vec2::Zero() : Vec2(d.tau - d.tau_friction), qd_d = holding ? Vec2::Zero() : d.qd;
    const Vec2 friction = fv.cwiseProduct(qd) + fs.cwiseProduct((qd / eps).array().tanh().matrix());
    Vec2 tau = rigid + friction + kp.cwiseProduct(d.q - q) + kd.cwiseProduct(qd_d - qd);
    saturated += tau.cwiseAbs().maxCoeff() > limit;
    tau = tau.cwiseMax(-limit).cwiseMin(limit);
    for (int j = 0; j < substeps; ++j)
      if (!plant.step(state, tau, dt / substeps)) return std::fprintf(stderr, "handoff_controller: plant left the workspace\n"), 1;
  }
  const long allocations = g_allocations.load() - allocations_before;

  const Sample& end = rows.back();
  const double joint_error = (end.q - inverse_kinematics(robot.geometry, robot.working_mode, state.x).pose.q).cwiseAbs().maxCoeff();
  const double position_error = (state.x - end.x).norm();  // small only in the planned (crossed) assembly mode
  std::printf("handoff_controller: %ld rows at %g Hz, %ld ticks, %ld saturated, joint error %.3f mrad max, %.4f mrad "
              "final, position error %.4f mm, %ld allocations in the loop\n",
              n, rate, ticks + 1, saturated, max_error * 1e3, joint_error * 1e3, position_error * 1e3, allocations);
  return allocations == 0 && position_error < 1e-3 ? 0 : 1;
}
