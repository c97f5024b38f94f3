// An independent plant engine: MuJoCo (issue 13, docs/mujoco.md). The five-bar as MuJoCo sees it:
// two open chains from A and E closed by an equality `connect` at C, the identified model of
// eq. 19 (m3 at C, zz1, zz2 on the proximal bodies, fv as joint damping, fs as frictionloss), no
// gravity (the robot is planar horizontal, README "Simulation"). It knows nothing of A, B, K or J:
// the elbows and C it reports are MuJoCo's own body and site positions.
//
// The MJCF generator is always built; the engine only with FIVEBAR_WITH_MUJOCO (then the sim
// target defines FIVEBAR_HAVE_MUJOCO). Without it make_mujoco_engine() refuses with a message.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/sim/engine.hpp>
#include <fivebar/sim/error.hpp>

struct mjModel_;  // MuJoCo's, declared here so that this header needs none of MuJoCo's
struct mjData_;

namespace fivebar {

// Coulomb friction in MuJoCo: frictionloss (a constraint: the exact sign with stiction, not the
// tanh of the native plant) or none (fs ignored).
enum class MujocoFriction { frictionloss, none };
const char* to_string(MujocoFriction f);
std::optional<MujocoFriction> parse_mujoco_friction(std::string_view s);

// The defaults are issue 13's measured facts: the default constraint softness opens the closure by
// 68 mm, so solref's time constant is its minimum (2 × timestep) and solimp 0.9999; RK4 at 1e-4 s,
// the Newton solver at tolerance 1e-12; links lighter than ~1e-5 kg soften the closure.
struct MujocoOptions {
  double timestep = 1e-4;            // s, MuJoCo's step; advance(dt) takes ceil(dt / timestep) equal steps
  std::string integrator = "RK4";    // MJCF option/integrator: RK4, Euler or implicit
  std::string solver = "Newton";     // MJCF option/solver: Newton, CG or PGS
  double tolerance = 1e-12;          // solver tolerance
  int iterations = 100;              // solver iterations, 1..10000
  double solref_factor = 2.0;        // the constraints' time constant = this × timestep (≥ 2: MuJoCo's minimum)
  double solimp = 0.9999;            // the constraints' impedance d0 = d_width, in (0, 1)
  MujocoFriction friction = MujocoFriction::frictionloss;
  double link_mass = 1e-5;           // kg given to each "massless" link (1e-8 .. 1e-2; see docs/mujoco.md)
  std::optional<Vec2> closed_pose;   // m: the pose the model is written in; none: closed_pose_for(truth)
  double max_closure = 1e-3;         // m: advance() fails once |C1 - C2| (the open connect) exceeds this
};
// The range rules (kind bad_option, field "MujocoOptions::timestep", ...).
Result<void, SimError> validate(const MujocoOptions& options);

// A closed pose to write the model in when none is given: on the y axis, the reachable point of
// the truth's working mode with the largest IKM margin (far from Type 1 and the workspace border).
// False when the axis has no reachable point.
bool closed_pose_for(const Robot& truth, Vec2& out);

// The MJCF of `truth` written closed at end-effector position x_closed (in truth.working_mode):
// the second connect anchor MuJoCo computes from this pose is then the distal link's tip exactly.
// Empty when x_closed is out of reach (make_mujoco_engine checks and says why).
std::string mujoco_model_xml(const Robot& truth, const Vec2& x_closed, const MujocoOptions& options = {});

// MuJoCo as a PlantEngine, built by make_mujoco_engine(). Everything is allocated at construction
// (mjModel, mjData); advance() allocates nothing beyond MuJoCo's own mjData arena.
// The open chains, in the MJCF's names: A -(j1, q1)- prox1 -(jb)- dist2 -(C1: platform, m3) and
// E -(j2, q2)- prox4 -(jd)- dist3 -(C2); `connect` holds C2 on C1.
class MujocoEngine;
Result<std::unique_ptr<PlantEngine>, SimError> make_mujoco_engine(const Robot& truth, const MujocoOptions& options = {});

#ifdef FIVEBAR_HAVE_MUJOCO
class MujocoEngine final : public PlantEngine {
 public:
  ~MujocoEngine() override;
  MujocoEngine(const MujocoEngine&) = delete;
  MujocoEngine& operator=(const MujocoEngine&) = delete;

  const char* name() const override { return "mujoco"; }
  bool reset(const Vec2& x) override;
  // q from the actuated joints, b, d from the distal bodies' origins, c = C1 (the platform's site).
  EngineSample sample() const override;
  AdvanceResult advance(const Vec2& tau, double dt) override;

  // |C1 - C2| (m): how far the connect is open at the current state.
  double closure_error() const;
  // MuJoCo's kinetic energy ½ q̇ᵀ M q̇ (J), its own mass matrix (the tiny links included).
  double kinetic_energy();
  // Joint velocities of the actuated joints (rad/s), from MuJoCo's qvel.
  Vec2 actuated_velocity() const;
  int steps_per(double dt) const;
  const std::string& xml() const { return xml_; }

 private:
  friend Result<std::unique_ptr<PlantEngine>, SimError> make_mujoco_engine(const Robot&, const MujocoOptions&);
  MujocoEngine() = default;
  void update_positions();  // mj_kinematics: body and site positions of the current qpos
  Pose read_pose() const;

  Robot truth_;
  MujocoOptions options_;
  std::string xml_;
  ::mjModel_* m_ = nullptr;
  ::mjData_* d_ = nullptr;
  int qadr_[4] = {0, 0, 0, 0};  // qpos addresses of j1, jb, j2, jd
  int vadr_[4] = {0, 0, 0, 0};  // qvel addresses
  int body_b_ = 0, body_d_ = 0, site_c1_ = 0, site_c2_ = 0;
  int sign_ = 0;
};
#endif

}  // namespace fivebar
