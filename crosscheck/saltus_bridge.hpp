#pragma once
/// The saltus side of the cross-check: a saltus::Model as TreeParams (ChainParams for the
/// four-body chain), saltus's controller as a TorqueFn and given link torques as a TreeTorqueFn
/// for the Simbody model.

#include <memory>
#include <stdexcept>

#include "saltus/control/controller.hpp"
#include "saltus/core/model.hpp"
#include "simbody_model.hpp"

namespace saltus::crosscheck {

/// Any saltus tree: parents, and every joint point on the parent resolved (`at`, or the
/// parent's s when unset).
inline TreeParams tree_params(const Model& m) {
  TreeParams p;
  p.bodies.resize(m.bodies.size());
  for (int i = 0; i < m.size(); ++i) {
    const auto& b = m.bodies[i];
    BodyParams& q = p.bodies[i];
    q.parent = b.parent;
    q.mass = b.mass;
    q.inertia = b.inertia;
    if (i > 0) q.at = m.joint_on_parent(i);
    q.r = b.r;
    q.s = b.s;
  }
  p.gravity = m.gravity;
  return p;
}

/// The four-body chain (throws std::invalid_argument for any other model).
inline ChainParams chain_params(const Model& m) {
  if (m.size() != 4 || !m.is_chain())
    throw std::invalid_argument("chain_params: the model is not a four-body chain");
  return tree_params(m);
}

/// Given link torques N (3 x N, body frames), the same at every state.
inline TreeTorqueFn constant_torques(const Eigen::Matrix3Xd& N) {
  return [N](const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::Matrix3Xd& out) { out = N; };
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
