#pragma once
/// The saltus side of the cross-check: a saltus::Model as ChainParams, and saltus's controller
/// as a TorqueFn for the Simbody model.

#include <memory>

#include "saltus/control/controller.hpp"
#include "saltus/core/model.hpp"
#include "simbody_model.hpp"

namespace saltus::crosscheck {

inline ChainParams chain_params(const Model& m) {
  ChainParams p;
  for (int i = 0; i < 4; ++i) {
    p.mass[i] = m.bodies[i].mass;
    p.inertia[i] = m.bodies[i].inertia;
    p.r[i] = m.bodies[i].r;
    p.s[i] = m.bodies[i].s;
  }
  p.gravity = m.gravity;
  return p;
}

/// saltus::controller_torques on saltus's kinematics of the converted state, the command's plan
/// built once.
inline TorqueFn controller_fn(const Model& model, const Muscles& muscles,
                              const ControllerCommand& cmd) {
  auto data = std::make_shared<Data>();
  auto out = std::make_shared<ControllerOutput>();
  auto plan = std::make_shared<const ControllerPlan>(muscles, cmd);
  return [model, plan, data, out](const Vec15& U, const Vec15& W, Torques& N) {
    forward_kinematics(model, *data, U, W);
    controller_torques(model, *data, *plan, U, W, *out);
    N = out->N;
  };
}

}  // namespace saltus::crosscheck
