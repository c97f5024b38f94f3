// MuJoCo as a plant engine (docs/mujoco.md). Only built with FIVEBAR_WITH_MUJOCO.
#include <fivebar/sim/mujoco.hpp>

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace fivebar {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
using Made = Result<std::unique_ptr<PlantEngine>, SimError>;

std::string g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// The robot's values MuJoCo needs, by the robot file's ranges (model/robot.hpp).
std::optional<Made> check_robot(const Robot& r, const MujocoOptions& o) {
  const Geometry& geo = r.geometry;
  const DynamicParams& p = r.dynamics;
  const struct {
    const char* field;
    const Range& range;
    double value;
    const char* unit;
  } values[] = {{"Robot::geometry.a", ranges::length, geo.a, " m"},   {"Robot::geometry.l1", ranges::length, geo.l1, " m"},
                {"Robot::geometry.l2", ranges::length, geo.l2, " m"}, {"Robot::geometry.l3", ranges::length, geo.l3, " m"},
                {"Robot::geometry.l4", ranges::length, geo.l4, " m"}, {"Robot::dynamics.m3", ranges::mass, p.m3, " kg"},
                {"Robot::dynamics.zz1", ranges::inertia, p.zz1, " kg·m²"},
                {"Robot::dynamics.zz2", ranges::inertia, p.zz2, " kg·m²"},
                {"Robot::dynamics.fs1", ranges::friction, p.fs1, " N·m"},
                {"Robot::dynamics.fs2", ranges::friction, p.fs2, " N·m"},
                {"Robot::dynamics.fv1", ranges::friction, p.fv1, " N·m·s"},
                {"Robot::dynamics.fv2", ranges::friction, p.fv2, " N·m·s"}};
  for (const auto& v : values) {
    const std::string why = outside(v.range, v.value);
    if (!why.empty()) return Made::failure(SimError::bad_option, v.field, g(v.value) + v.unit + " " + why);
  }
  // The two distal links' masses sit at C and are taken from m3 (docs/mujoco.md).
  if (!(o.link_mass <= 0.25 * p.m3))
    return Made::failure(SimError::bad_option, "MujocoOptions::link_mass",
                         g(o.link_mass) + " kg must be at most m3 / 4 = " + g(0.25 * p.m3) +
                             " kg (the distal links' masses are taken from m3)");
  return std::nullopt;
}

}  // namespace

Made make_mujoco_engine(const Robot& truth, const MujocoOptions& o) {
  if (Result<void, SimError> v = validate(o); !v.ok()) return Made::failure(v.error);
  if (std::optional<Made> bad = check_robot(truth, o)) return std::move(*bad);
  Vec2 x;
  if (o.closed_pose) {
    x = *o.closed_pose;
  } else if (!closed_pose_for(truth, x)) {
    return Made::failure(SimError::bad_option, "MujocoOptions::closed_pose",
                         "none given and no point of the y axis is reachable in working mode " +
                             to_string(truth.working_mode) + ": give one");
  }
  const IkmResult ik = inverse_kinematics(truth.geometry, truth.working_mode, x);
  if (!ik.ok())
    return Made::failure(SimError::bad_option, "MujocoOptions::closed_pose",
                         "(" + g(x.x()) + ", " + g(x.y()) + ") m is out of reach of leg " + std::to_string(ik.leg) +
                             " (" + to_string(ik.status) + " by " + g(ik.violation) + " m)");
  if (assembly_sign(ik.pose) == 0)
    return Made::failure(SimError::bad_option, "MujocoOptions::closed_pose",
                         "(" + g(x.x()) + ", " + g(x.y()) + ") m lies on the Type 2 locus: choose a pose off it");

  std::unique_ptr<MujocoEngine> e(new MujocoEngine());
  e->truth_ = truth;
  e->options_ = o;
  e->options_.closed_pose = x;
  e->xml_ = mujoco_model_xml(truth, x, o);

  // MuJoCo 2.2 loads XML from a file: a virtual one (mjVFS is ~2 MB: on the heap, once).
  std::unique_ptr<mjVFS> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* file = "fivebar.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(e->xml_.size())) != 0)
    return Made::failure(SimError::bad_option, "engine", "mujoco: could not make the virtual model file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], e->xml_.data(), e->xml_.size());
  char error[1000] = "";
  e->m_ = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!e->m_) return Made::failure(SimError::bad_option, "engine", std::string("mujoco: the generated model was refused: ") + error);
  e->d_ = mj_makeData(e->m_);
  if (!e->d_) return Made::failure(SimError::bad_option, "engine", "mujoco: mj_makeData failed");

  const char* joints[4] = {"j1", "jb", "j2", "jd"};
  for (int i = 0; i < 4; ++i) {
    const int id = mj_name2id(e->m_, mjOBJ_JOINT, joints[i]);
    e->qadr_[i] = e->m_->jnt_qposadr[id];
    e->vadr_[i] = e->m_->jnt_dofadr[id];
  }
  e->body_b_ = mj_name2id(e->m_, mjOBJ_BODY, "dist2");
  e->body_d_ = mj_name2id(e->m_, mjOBJ_BODY, "dist3");
  e->site_c1_ = mj_name2id(e->m_, mjOBJ_SITE, "C1");
  e->site_c2_ = mj_name2id(e->m_, mjOBJ_SITE, "C2");
  if (!e->reset(x)) return Made::failure(SimError::bad_option, "engine", "mujoco: the model could not be reset");
  return Made::success(std::move(e));
}

MujocoEngine::~MujocoEngine() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

bool MujocoEngine::reset(const Vec2& x) {
  const IkmResult ik = inverse_kinematics(truth_.geometry, truth_.working_mode, x);
  if (!ik.ok()) return false;
  const Pose& p = ik.pose;
  const auto angle = [](const Vec2& v) { return std::atan2(v.y(), v.x()); };
  mj_resetData(m_, d_);  // qvel = 0, ctrl = 0, warm start cleared, time 0
  d_->qpos[qadr_[0]] = p.q.x();
  d_->qpos[qadr_[1]] = angle(p.c - p.b) - p.q.x();
  d_->qpos[qadr_[2]] = p.q.y();
  d_->qpos[qadr_[3]] = angle(p.c - p.d) - p.q.y();
  update_positions();
  sign_ = assembly_sign(read_pose());
  return true;
}

void MujocoEngine::update_positions() {
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_comVel(m_, d_);
}

Pose MujocoEngine::read_pose() const {
  Pose p;
  // q as the IKM states it, in (-π, π] (MuJoCo's qpos is unwrapped).
  p.q = Vec2(std::remainder(d_->qpos[qadr_[0]], kTwoPi), std::remainder(d_->qpos[qadr_[2]], kTwoPi));
  p.b = Vec2(d_->xpos[3 * body_b_], d_->xpos[3 * body_b_ + 1]);
  p.d = Vec2(d_->xpos[3 * body_d_], d_->xpos[3 * body_d_ + 1]);
  p.c = Vec2(d_->site_xpos[3 * site_c1_], d_->site_xpos[3 * site_c1_ + 1]);
  return p;
}

EngineSample MujocoEngine::sample() const {
  EngineSample s;
  s.pose = read_pose();
  mjtNum vel[6];  // [angular; linear] in the world frame
  mj_objectVelocity(m_, d_, mjOBJ_SITE, site_c1_, vel, 0);
  s.v = Vec2(vel[3], vel[4]);
  return s;
}

double MujocoEngine::closure_error() const {
  const mjtNum* c1 = d_->site_xpos + 3 * site_c1_;
  const mjtNum* c2 = d_->site_xpos + 3 * site_c2_;
  return std::sqrt((c1[0] - c2[0]) * (c1[0] - c2[0]) + (c1[1] - c2[1]) * (c1[1] - c2[1]) + (c1[2] - c2[2]) * (c1[2] - c2[2]));
}

double MujocoEngine::kinetic_energy() {
  mj_crb(m_, d_);  // the mass matrix at the current qpos (positions are current: update_positions)
  mjtNum mv[4];
  mj_mulM(m_, d_, mv, d_->qvel);
  double e = 0;
  for (int i = 0; i < m_->nv; ++i) e += 0.5 * d_->qvel[i] * mv[i];
  return e;
}

Vec2 MujocoEngine::actuated_velocity() const { return Vec2(d_->qvel[vadr_[0]], d_->qvel[vadr_[2]]); }

int MujocoEngine::steps_per(double dt) const {
  const double n = std::ceil(dt / options_.timestep - 1e-9);
  return n < 1 ? 1 : static_cast<int>(n);
}

AdvanceResult MujocoEngine::advance(const Vec2& tau, double dt) {
  AdvanceResult r;
  if (!(dt > 0) || !std::isfinite(tau.x()) || !std::isfinite(tau.y()))
    return r.ok = false, r.why = "mujoco: a non-finite torque or a non-positive step", r;
  const int n = steps_per(dt);
  const double h = dt / n;  // equal steps; solref stays 2 × options' timestep ≥ 2 h
  m_->opt.timestep = h;
  d_->ctrl[0] = tau.x();
  d_->ctrl[1] = tau.y();
  int warnings = 0;
  for (int w = mjWARN_BADQPOS; w <= mjWARN_BADCTRL; ++w) warnings += d_->warning[w].number;
  for (int j = 0; j < n; ++j) {
    mj_step(m_, d_);
    int now = 0;
    for (int w = mjWARN_BADQPOS; w <= mjWARN_BADCTRL; ++w) now += d_->warning[w].number;
    if (now != warnings) {
      update_positions();
      return r.ok = false, r.why = "mujoco: the state became non-finite (MuJoCo reset it)", r;
    }
    // The assembly mode at each of MuJoCo's steps (RK4 leaves the positions of its last stage:
    // recompute them at the new state).
    if (j + 1 < n) mj_kinematics(m_, d_);
    else update_positions();
    const int s = assembly_sign(read_pose());
    if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = (j + 1) * h;
    if (s != 0) sign_ = s;
  }
  if (!(closure_error() <= options_.max_closure))
    return r.ok = false, r.why = "mujoco: the loop closure at C opened by more than MujocoOptions::max_closure", r;
  return r;
}

}  // namespace fivebar
