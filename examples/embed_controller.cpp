// The multi-model computed torque law (paper eq. 11, 15, 16) in a 250 Hz control loop, as a real
// controller would run it: the reference from the planned trajectory, measured joints in, torques
// out, no allocation and no I/O inside the loop (README "Using the library"). The "robot" here is
// the simulator's plant, stepped between control instants; on hardware it is the encoders and the
// drives. Links fivebar::planner, fivebar::control and fivebar::sim only: no yaml-cpp, Ipopt or NLopt.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <fivebar/control/ctc.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/plant.hpp>

#include "allocation_counter.hpp"

using namespace fivebar;

namespace {
// The IFMA prototype of the bundled data/fivebar_ifma.yaml (paper Table I and eq. 19), set in code:
// an embedded controller has its parameters compiled in or read before the loop starts.
Robot ifma() {
  Robot r;
  r.name = "IFMA five-bar";
  r.geometry = Geometry{0.2822, 0.2130, 0.1888, 0.1878, 0.2130};
  r.dynamics = DynamicParams{0.40, 1.83e-2, 1.96e-2, 2.94, 2.95, 6.76, 6.75};
  return r;  // control: the library's defaults (Kp 1150, Kd 70, 250 Hz, cond(A) threshold 30, 20 N·m)
}
}  // namespace

int main() {
  // --- before the loop: plan the crossing, build the law (allocation allowed here) ---
  const Robot robot = ifma();
  const Result<Plan, PlanFailure> planned = plan(robot, PlanRequest{});  // the bundled example
  if (!planned.ok()) return std::fprintf(stderr, "%s: %s\n", planned.error.field.c_str(), planned.error.message.c_str()), 2;
  const Trajectory& traj = planned.value.trajectory;
  const CtcLaw law(robot, ctc_options(robot, ControllerKind::multi_model));
  const Plant plant(robot, robot.control.coulomb_smoothing);  // stands in for the real robot
  const double dt = 1.0 / robot.control.control_rate;         // 4 ms
  const int substeps = 4;                                      // plant steps of 1 ms per period
  PlantState state{traj.poly.position(0.0), Vec2::Zero()};
  Vec2 q_prev = inverse_kinematics(robot.geometry, robot.working_mode, state.x).pose.q;
  const int start_sign = assembly_sign(inverse_kinematics(robot.geometry, robot.working_mode, state.x).pose);
  const long steps = static_cast<long>((traj.duration() + 0.5) / dt);  // the trajectory, then 0.5 s holding the end

  // --- the loop: one law.step() per control period ---
  const long allocations_before = g_allocations.load();
  long reduced = 0, saturated = 0;
  double worst_us = 0, total_us = 0;
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(k * dt, traj.duration());
    // Encoders (here the plant's joints) and velocity by differencing over the period.
    const IkmResult ik = inverse_kinematics(robot.geometry, robot.working_mode, state.x);
    if (!ik.ok()) return std::fprintf(stderr, "left the workspace at t = %.3f s\n", k * dt), 1;
    const Vec2 q = ik.pose.q, qd = (q - q_prev) / dt;
    q_prev = q;
    // The desired state: the planned trajectory in joint space.
    const auto tick = std::chrono::steady_clock::now();
    Sample d;
    sample_at(robot, traj, t, d);
    const CtcCommand cmd = law.step(CtcReference{d.x, d.q, k * dt < traj.duration() ? d.qd : Vec2::Zero(),
                                                 k * dt < traj.duration() ? d.qdd : Vec2::Zero()},
                                    CtcMeasurement{q, qd});
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tick).count();
    worst_us = std::max(worst_us, us), total_us += us;
    reduced += cmd.model == 2;  // τ = w_b (eq. 16) near the Type 2 singularity
    saturated += cmd.saturated;
    // The drives apply cmd.tau until the next period.
    for (int j = 0; j < substeps; ++j) plant.step(state, cmd.tau, dt / substeps);
  }
  const long allocations = g_allocations.load() - allocations_before;

  const IkmResult end = inverse_kinematics(robot.geometry, robot.working_mode, state.x);
  const double error = (state.x - traj.poly.position(traj.duration())).norm();
  std::printf("%ld control steps at %g Hz: %ld in the reduced model, %ld saturated\n", steps + 1,
              robot.control.control_rate, reduced, saturated);
  std::printf("assembly mode %+d -> %+d (planned %+d -> %+d), final error %.3f mm\n", start_sign,
              assembly_sign(end.pose), traj.crossing.start_assembly, traj.crossing.end_assembly, error * 1e3);
  std::printf("reference + law.step(): %.1f us mean, %.1f us worst; %ld allocations in the loop\n",
              total_us / (steps + 1), worst_us, allocations);
  const bool crossed = assembly_sign(end.pose) == traj.crossing.end_assembly;
  return crossed && allocations == 0 && error < 1e-3 ? 0 : 1;
}
