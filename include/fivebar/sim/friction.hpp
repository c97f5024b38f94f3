// Joint friction of the simulator's plant (README "Friction and the integration step"): the
// controller's model (viscous + tanh-regularised Coulomb, eq. 19) or exact models with stiction,
// which the plant integrates as a hybrid system with located events (plant.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include <fivebar/model/robot.hpp>

namespace fivebar {

enum class FrictionModel {
  tanh,      // fv qd + fs tanh(qd / smoothing) (smoothing 0: exact sign, no stiction)
  coulomb,   // fv qd + fs sign(qd) while slipping; stuck (qd = 0) while the holding torque ≤ breakaway
  stribeck,  // as coulomb, with fs + (breakaway - fs) exp(-(qd / vs)²) while slipping
};
inline const char* to_string(FrictionModel m) {
  return m == FrictionModel::tanh ? "tanh" : m == FrictionModel::coulomb ? "coulomb" : "stribeck";
}
inline std::optional<FrictionModel> parse_friction_model(std::string_view s) {
  for (FrictionModel m : {FrictionModel::tanh, FrictionModel::coulomb, FrictionModel::stribeck})
    if (s == to_string(m)) return m;
  return std::nullopt;
}

// One joint's friction parameters, from a robot (plant_friction below).
struct JointFriction {
  double fv = 0.0;         // N·m·s, viscous
  double fs = 0.0;         // N·m, Coulomb (kinetic)
  double breakaway = 0.0;  // N·m, static level, ≥ fs
  double vs = 0.0;         // rad/s, Stribeck velocity (0: none)
  // |τ_f| while slipping at speed |qd| (the sign is the motion's), model coulomb or stribeck.
  double kinetic(double speed) const {
    if (vs > 0) {
      const double r = speed / vs;
      return fs + (breakaway - fs) * std::exp(-r * r);
    }
    return fs;
  }
};

struct PlantFriction {
  FrictionModel model = FrictionModel::tanh;
  double smoothing = ControlParams{}.coulomb_smoothing;  // rad/s, tanh only
  JointFriction joint[2];
};
// A robot's friction under `model`: fv, fs from eq. 19, breakaway max(fs_static, fs) and the
// Stribeck velocity (stribeck only) from its `friction` section.
inline PlantFriction plant_friction(const Robot& r, FrictionModel model, double smoothing) {
  PlantFriction f;
  f.model = model;
  f.smoothing = smoothing;
  const DynamicParams& d = r.dynamics;
  const FrictionParams& e = r.friction;
  f.joint[0] = {d.fv1, d.fs1, std::max(d.fs1, e.fs_static1), model == FrictionModel::stribeck ? e.stribeck_velocity : 0.0};
  f.joint[1] = {d.fv2, d.fs2, std::max(d.fs2, e.fs_static2), model == FrictionModel::stribeck ? e.stribeck_velocity : 0.0};
  return f;
}

}  // namespace fivebar
