// An independent formulation of the true plant with exact (stick-slip) joint friction (issue 28),
// written from the equations for the tests and studies. It shares no code with sim/plant.cpp: no
// K = B⁻¹A, no IKM along the motion, no located switches. From the library it takes only the
// robot's parameters (Robot, plant_friction()), the engine interface (PlantEngine) and, at reset(),
// the inverse kinematics that places the plant at rest in the truth's working mode.
//
// Formulation (NOTES "A plant model that stays regular through Type 2 singularities", "Joint
// friction at the dead centre"):
// - Full coordinates p = (q1, q2, x, y), constant mass matrix M = diag(zz1, zz2, m3, m3): the
//   kinetic energy of the product's model (model/dynamics.hpp: ½ m3|v|² + ½ q̇ᵀ Z q̇; the distal
//   links carry no inertia there, so none here), hence no Coriolis or centrifugal term at all.
// - Loop closure as two holonomic constraints φ1 = |C − B(q1)|² − l2², φ2 = |C − D(q2)|² − l3²,
//   B(q1) = A + l1 (cos q1, sin q1), D(q2) = E + l4 (cos q2, sin q2). Their gradient rows (halved)
//   g1 = (−b1, 0, (C − B)ᵀ), g2 = (0, −b2, (C − D)ᵀ), b1 = (B − A) × (C − B), b2 = (D − E) × (C − D),
//   keep full row rank at a Type 2 singularity (b1, b2 ≠ 0 away from Type 1): the formulation is
//   regular through the crossing and A (the x-part) is never inverted.
// - Joint friction: viscous fv q̇ (implicit) plus Coulomb with stiction, a set-valued law: level
//   kinetic(|q̇|) (fs, or the Stribeck curve) opposing q̇ while slipping, any torque within the
//   breakaway level while stuck (q̇ = 0).
// - Time stepping, Moreau–Jean with θ = 1 (Stewart–Trinkle / Anitescu–Potra style), step h:
//     (M + h Fv) v⁺ = M v + h τ + G_nᵀ Λ + Σ_i e_i μ_i,   G_n v⁺ = 0,   p⁺ = p + h v⁺,
//   and per joint either stuck, q̇_i⁺ = 0 with |μ_i| ≤ h·breakaway_i, or slipping, μ_i =
//   −h·kinetic_i·sign(q̇_i⁺) (kinetic at the start speed). Each of the 9 mode combinations (stuck,
//   +slip, −slip per joint) is a linear solve; the step takes a consistent one.
// - Which one, and the changes against the brief, with why: (1) with one level per joint (stick
//   bound = slip level F_i) the step is the unique minimiser of the convex
//   ½‖v⁺ − v_free‖²_{M+hFv} + Σ h F_i |q̇_i⁺| subject to G_n v⁺ = 0. With stiction the two levels
//   differ (breakaway > fs) and the law is not convex: a joint held between fs and the breakaway
//   may be consistently stuck or slipping, and at the dead centre two joints may be consistently
//   "this one stuck, that one slipping" either way round. Stiction decides, as the law's words
//   say: a joint at rest stays at rest while it can be held, then a slipping joint that can be
//   held stops; so the step takes the consistent combination that keeps the most joints stuck
//   that were stuck, then the most joints stuck, then (a tie: both were stuck, both cannot stay)
//   the one that keeps the joint stuck longest. The rigid model itself does not decide such a
//   tie (compliance would); bench/plant_agreement lists where the product decides otherwise. (A first version solved the convex problem with
//   the breakaway for stuck joints and fs for slipping ones, raising a reversing joint's level to
//   the breakaway for its whole step: a mode decision made with the wrong level whatever h,
//   which at the dead centre of generated run p28, plant 0, broke the other, stuck joint away.)
//   A slipping joint is checked against the other combinations only when it is slow enough to
//   be stopped within the step (impulse ≥ w_i |q̇_i⁺|); otherwise the last step's modes, if still
//   consistent, are kept.
//   (2) Drift of the closure is removed by a projection of the positions after each step, not by a
//   Baumgarte term in the velocity constraint: near the dead centre a velocity-level correction with
//   both joints stuck would need a platform velocity of order correction / σmin(A), i.e. a spurious
//   impulse exactly where the jam is decided. The projection is the least-change one in the metric
//   M + h Fv over the free coordinates (stuck joints fixed), over all coordinates when the free ones
//   cannot close the loop (both joints stuck at the locus); it moves positions by O(h²) and leaves
//   velocities and energies alone.
// - The scheme is first order: the O(h) errors (energy lost by the projection of v onto the
//   constraint's tangent, the stick/slip instants to within one step) are bounded in the tests by
//   halving h.
// - The tanh friction model of the controller is not a plant model here: a PlantFriction with
//   model tanh is taken as exact Coulomb with stiction at fs (the set-valued sign).
//
// Allocation-free per step: fixed-size Eigen types only.
#pragma once

#include <Eigen/Core>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/sim/engine.hpp>
#include <fivebar/sim/friction.hpp>
#include <fivebar/sim/simulate.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar::independent {

using Vec4 = Eigen::Matrix<double, 4, 1>;

// The plant's energy ledger since reset() (or set_state()), each work the sum over steps of the
// impulse times the end-of-step velocity v⁺ (the scheme's own velocity).
// J: a step whose |ΔKE − work| exceeds this is counted a jump. A step's own error is ½ Δvᵀ M Δv,
// at most h²τ²/(2 zz) ≈ 1e-6 J at the 20 N·m limit and h = 10 µs; a stop by projection at the
// dead centre removes 0.6–60 mJ at once (sim/plant.cpp before d350c14, bench/plant_agreement).
inline constexpr double kJumpLevel = 1e-4;
struct WorkLedger {
  double kinetic = 0.0;         // J, ½ vᵀ M v now
  double kinetic0 = 0.0;        // J, at the start of the ledger
  double actuator_work = 0.0;   // J, ∫ τ · q̇
  double coulomb_work = 0.0;    // J, ∫ τ_c · q̇ ≤ 0 (Coulomb / stiction part)
  double viscous_work = 0.0;    // J, −∫ fv q̇² ≤ 0
  double max_coulomb_power = 0.0;  // W, the largest friction power of any step (≤ 0 when friction never pushes)
  double peak_kinetic = 0.0;    // J, the largest KE at the ends of advance() (sensing instants)
  double max_residual = 0.0;    // J, the largest |residual()| there
  // J, the largest |ΔKE − work| of one step: the scheme's per-step error ½ Δvᵀ M Δv, O(h²); a
  // velocity jump (a stop by projection) would show here at its full size
  double max_step_residual = 0.0;
  long jumps = 0;               // steps where it exceeded kJumpLevel
  double friction_work() const { return coulomb_work + viscous_work; }
  // KE − KE0 − (actuator + friction work): the scheme's O(h) error (with exact closure, 0 for h → 0)
  double residual() const { return kinetic - kinetic0 - actuator_work - friction_work(); }
};

class IndependentPlant final : public PlantEngine {
 public:
  static constexpr double kDefaultStep = 1e-5;  // s
  // step: the largest time step (s); advance(dt) takes ceil(dt / step) equal steps.
  IndependentPlant(const Robot& truth, const PlantFriction& friction, double step = kDefaultStep);

  const char* name() const override { return "independent"; }
  bool reset(const Vec2& x) override;
  EngineSample sample() const override;
  AdvanceResult advance(const Vec2& tau, double dt) override;
  // The product's energy account (engine.hpp) from the ledger below: friction work = Coulomb +
  // viscous, other work 0, jumps and max_jump as WorkLedger::jumps, max_step_residual.
  EnergyAudit energy() const override;

  // A moving state for the tests: C at x in the truth's working mode with velocity v, the joint
  // velocities from the closure (b_i q̇_i = (C − B_i)·v). stuck[i]: joint i starts stuck (only
  // meaningful where its q̇_i = 0). False if x is out of reach or at a Type 1 pose.
  bool set_state(const Vec2& x, const Vec2& v, bool stuck1, bool stuck2);

  const Vec4& position() const { return p_; }  // (q1, q2, x, y), q unwrapped
  const Vec4& velocity() const { return u_; }
  bool stuck(int joint) const { return stuck_[joint]; }
  const WorkLedger& audit() const { return audit_; }
  double kinetic_energy() const;
  // m, the largest closure error | |C − B| − l2 |, | |C − D| − l3 | after any step since the start.
  double max_closure_error() const { return max_closure_; }
  // Diagnostics: the mode combinations (per joint 0 stuck, ±1 slipping) consistent with the law
  // for one step of length h under tau from the current state; returns how many (at most 9).
  int consistent_modes(const Vec2& tau, double h, int modes[9][2]) const;
  long steps() const { return steps_; }
  long fallbacks() const { return fallbacks_; }  // steps where no mode was consistent to 1e-9 (best taken)
  double step_size() const { return h_max_; }

 private:
  // The linkage at p_: elbows, constraint gradient rows (halved) and residuals.
  struct Frame {
    Vec2 b = Vec2::Zero(), d = Vec2::Zero(), c = Vec2::Zero();
    Eigen::Matrix<double, 2, 4> g = Eigen::Matrix<double, 2, 4>::Zero();
    Vec2 phi = Vec2::Zero();
  };
  void frame();               // f_ from p_ (the only trigonometry of a step)
  void gradients();           // f_.g, f_.phi from f_.b, f_.d, f_.c
  void project();             // p_ onto the closure (see the top of this file)
  bool finish_state();        // frame + projection + checks after p_ changed; false: Type 1 passed
  bool step(const Vec2& tau, double h);
  void step_problem(const Vec2& tau, double h, double w[4], Vec4& base, double slip[2], double stick[2]) const;
  Robot r_;
  double a_x_, e_x_;  // A, E on the x axis
  double m_[4];       // diagonal of M
  double fv_[2], fs_[2], brk_[2], vs_[2];
  double h_max_;
  Vec4 p_ = Vec4::Zero(), u_ = Vec4::Zero();
  Frame f_;
  bool stuck_[2] = {true, true};
  int mode_[2] = {0, 0};  // the last step's modes: 0 stuck, ±1 slipping
  long stuck_steps_[2] = {0, 0};  // steps each joint has been stuck for
  int sign_ = 0;          // assembly mode after the last step (0: on the locus)
  WorkLedger audit_;
  double max_closure_ = 0.0;
  long steps_ = 0, fallbacks_ = 0;
};

// --- The closed-loop comparison with the product's plant (bench/plant_agreement.cpp, the tests) ---

// One replay on one engine and what is read from it afterwards.
struct EngineRun {
  SimReport report;
  double final_angle = 0;  // rad, |angle| between the distal links at the end (0: on the Type 2 set)
  bool on_set = false;     // ended inaccurate with the distal links within kOnSetAngle of alignment
  double seconds = 0;      // wall time of the replay
  // IndependentPlant only: its ledger's balance residual (J) and largest Coulomb power (W, ≤ 0),
  // the work done by the actuators (J), the steps where no mode was consistent
  double energy_residual = 0, max_coulomb_power = 0, actuator_work = 0;
  long fallbacks = 0;
};
inline constexpr double kOnSetAngle = 0.02;  // rad: C within about 2 mm of the locus

// A crossing (trajectory, plan index) replayed on plant `truth` (sampled plant index) with the
// product's NativeEngine and with IndependentPlant, same model, law and options.
struct Agreement {
  long crossing = 0, plant = 0;
  double slow_qd = 0;  // rad/s, the plan's slower joint speed at t_s
  EngineRun native, independent;
  bool same_crossed() const { return native.report.crossed == independent.report.crossed; }
  // final errors within max(0.5 mm, 20 % of the larger)
  bool errors_agree() const {
    const double a = native.report.final_error, b = independent.report.final_error;
    return std::abs(a - b) <= std::max(0.5e-3, 0.2 * std::max(a, b));
  }
};
// o: the options both replays use (o.plant_friction the product's friction model).
Agreement compare_engines(const Robot& model, const Robot& truth, const Trajectory& trajectory, const SimOptions& o,
                          double step = IndependentPlant::kDefaultStep);
// The replay on IndependentPlant alone, with its ledger read.
EngineRun replay_independent(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref, const SimOptions& o,
                             double step = IndependentPlant::kDefaultStep);
// The replay of `ref` on `engine` with the final pose read; refusals abort (fixed, valid inputs).
EngineRun replay_on(const Robot& model, const Robot& truth, PlantEngine& engine, const ReferenceTrajectory& ref,
                    const SimOptions& o);

}  // namespace fivebar::independent
