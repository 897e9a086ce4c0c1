// The Simbody side of the cross-check. Compiled as C++17: Simbody 3.7's headers do not compile
// as C++20 (see simbody_model.hpp).
#include "simbody_model.hpp"

#include <Simbody.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace saltus::crosscheck {

using namespace SimTK;

namespace {
Eigen::Matrix3d to_eigen(const Mat33& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m(r, c);
  return e;
}
Eigen::Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
Mat33 mat_to_simtk(const Eigen::Matrix3d& e) {
  Mat33 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = e(r, c);
  return m;
}
Vec3 to_simtk(const Eigen::Vector3d& v) { return Vec3(v(0), v(1), v(2)); }
}  // namespace

Eigen::Matrix3d attitude(const Eigen::Vector3d& t) {
  const double cr = std::cos(t(0)), sr = std::sin(t(0));
  const double cp = std::cos(t(1)), sp = std::sin(t(1));
  const double cy = std::cos(t(2)), sy = std::sin(t(2));
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return ry * rx * rz;
}

Eigen::Vector3d angles_from_rotation(const Eigen::Matrix3d& A) {
  const double roll = std::atan2(-A(1, 2), std::hypot(A(1, 0), A(1, 1)));
  const double pitch = std::atan2(A(0, 2), A(2, 2));
  const double yaw = std::atan2(A(1, 0), A(1, 1));
  return {roll, pitch, yaw};
}

struct SimbodyTree::Impl {
  TreeParams params;
  SimbodyOptions options;
  TreeTorqueFn torque_fn;  ///< options.tree_torques, or options.torques on the chain's state
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  std::vector<MobilizedBody> bodies;
  Constraint::Ball contact;
  std::unique_ptr<Integrator> integ;
  std::unique_ptr<TimeStepper> stepper;
  mutable double liftoff_time = -1;

  int n() const { return params.size(); }
  int parent(int i) const { return params.bodies[i].parent; }

  void set_state(State& state, const Eigen::VectorXd& U, const Eigen::VectorXd& W) const {
    std::vector<Eigen::Matrix3d> A(n());
    for (int i = 0; i < n(); ++i) A[i] = attitude(U.segment<3>(3 + 3 * i));
    // The root's mobilizer frames: identity for the free joint, the pin's otherwise.
    const Transform& X_GF = bodies[0].getDefaultInboardFrame();
    const Transform& X_BM = bodies[0].getDefaultOutboardFrame();
    const Transform X_GB(Rotation(mat_to_simtk(A[0]), true), to_simtk(U.head<3>()));
    bodies[0].setQToFitTransform(state, ~X_GF * X_GB * X_BM);
    for (int i = 1; i < n(); ++i) {
      const Eigen::Matrix3d R_FM = A[parent(i)].transpose() * A[i];
      bodies[i].setQToFitRotation(state, Rotation(mat_to_simtk(R_FM), true));
    }
    system.realize(state, Stage::Position);
    const Vec3 w1 = to_simtk(Eigen::Vector3d(A[0] * W.segment<3>(3)));
    const Vec3 v_M = to_simtk(Eigen::Vector3d(W.head<3>())) + w1 % (X_GB.R() * X_BM.p());
    bodies[0].setUToFitVelocity(state, SpatialVec(~X_GF.R() * w1, ~X_GF.R() * v_M));
    for (int i = 1; i < n(); ++i) {
      // w_FM in F (= parent axes): A_p' (A_c Omega_c) - Omega_p.
      const int p = parent(i);
      const Eigen::Vector3d w_rel =
          A[p].transpose() * (A[i] * W.segment<3>(3 + 3 * i)) - W.segment<3>(3 + 3 * p);
      bodies[i].setUToFitAngularVelocity(state, to_simtk(w_rel));
    }
    system.realize(state, Stage::Velocity);
  }

  Eigen::Matrix3d rotation(const State& s, int i) const {
    return to_eigen(bodies[i].getBodyRotation(s).asMat33());
  }

  void to_saltus(const State& s, Eigen::VectorXd& U, Eigen::VectorXd& W) const {
    U.resize(3 + 3 * n());
    W.resize(3 + 3 * n());
    U.head<3>() = to_eigen(bodies[0].getBodyOriginLocation(s));
    W.head<3>() = to_eigen(bodies[0].getBodyOriginVelocity(s));
    for (int i = 0; i < n(); ++i) {
      const Eigen::Matrix3d A = rotation(s, i);
      U.segment<3>(3 + 3 * i) = angles_from_rotation(A);
      W.segment<3>(3 + 3 * i) = A.transpose() * to_eigen(bodies[i].getBodyAngularVelocity(s));
    }
  }

  void accelerations(const State& s, Eigen::VectorXd& Wdot) const {
    system.realize(s, Stage::Acceleration);
    Wdot.resize(3 + 3 * n());
    Wdot.head<3>() = to_eigen(bodies[0].getBodyOriginAcceleration(s));
    for (int i = 0; i < n(); ++i)
      Wdot.segment<3>(3 + 3 * i) =
          rotation(s, i).transpose() * to_eigen(bodies[i].getBodyAngularAcceleration(s));
  }

  Eigen::Matrix3Xd torques(const State& s) const {
    Eigen::Matrix3Xd N = Eigen::Matrix3Xd::Zero(3, n());
    if (!torque_fn) return N;
    Eigen::VectorXd U, W;
    to_saltus(s, U, W);
    torque_fn(U, W, N);
    return N;
  }

  /// realize = false inside Acceleration-stage event triggers, which run while the system is
  /// being realized (the matter subsystem's accelerations are then already available).
  Eigen::Vector3d raw_reaction_ground(const State& s, bool realize = true) const {
    if (contact.isDisabled(s)) return Eigen::Vector3d::Zero();
    if (realize) system.realize(s, Stage::Acceleration);
    return rotation(s, 0) * to_eigen(contact.getBallReactionForceOnBody2(s));
  }
  // getBallReactionForceOnBody2 has the opposite sign to Gamma_1 (SPEC section 1; checked
  // against the static squat in crosscheck_test).
  Eigen::Vector3d gamma1(const State& s) const { return -raw_reaction_ground(s); }

  /// The root pin's reaction on the root at its M frame's origin (the point a), in Ground:
  /// [moment; force].
  SpatialVec pin_reaction(const State& s) const {
    if (!options.root_pin) return SpatialVec(Vec3(0), Vec3(0));
    system.realize(s, Stage::Acceleration);
    Vector_<SpatialVec> reactions;
    matter.calcMobilizerReactionForces(s, reactions);
    return reactions[bodies[0].getMobilizedBodyIndex()];
  }
};

namespace {

/// Simbody state -> saltus (U, W) -> torque callback -> Ground-frame body torques A_i N_i.
class ControllerForce : public Force::Custom::Implementation {
 public:
  explicit ControllerForce(const SimbodyTree::Impl* impl) : impl_(impl) {}
  void calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                 Vector&) const override {
    if (!impl_->torque_fn) return;
    const Eigen::Matrix3Xd N = impl_->torques(state);
    for (int i = 0; i < impl_->n(); ++i) {
      const MobilizedBody& b = impl_->bodies[i];
      bodyForces[b.getMobilizedBodyIndex()][0] +=
          b.getBodyRotation(state) * to_simtk(Eigen::Vector3d(N.col(i)));
    }
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const SimbodyTree::Impl* impl_;
};

/// Disables the contact when Gamma_z falls through zero (lift-off).
class LiftoffHandler : public TriggeredEventHandler {
 public:
  explicit LiftoffHandler(const SimbodyTree::Impl* impl)
      : TriggeredEventHandler(Stage::Acceleration), impl_(impl) {
    getTriggerInfo().setTriggerOnRisingSignTransition(false);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
  }
  Real getValue(const State& state) const override {
    if (impl_->contact.isDisabled(state)) return 1.0;
    return -impl_->raw_reaction_ground(state, false).z();  // Gamma_z
  }
  void handleEvent(State& state, Real, bool& shouldTerminate) const override {
    impl_->contact.disable(state);
    impl_->liftoff_time = state.getTime();
    shouldTerminate = false;
  }

 private:
  const SimbodyTree::Impl* impl_;
};

}  // namespace

bool TreeParams::is_four_body_chain() const {
  if (size() != 4) return false;
  for (int i = 0; i < size(); ++i)
    if (bodies[i].parent != i - 1) return false;
  return true;
}

SimbodyTree::SimbodyTree(const TreeParams& params, SimbodyOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const int n = params.size();
  if (n < 1) throw std::invalid_argument("SimbodyTree: no bodies");
  if (params.bodies[0].parent != -1)
    throw std::invalid_argument("SimbodyTree: the root (body 1) has no parent");
  for (int i = 1; i < n; ++i)
    if (params.bodies[i].parent < 0 || params.bodies[i].parent >= i)
      throw std::invalid_argument("SimbodyTree: body " + std::to_string(i + 1) +
                                  "'s parent must be listed before it");
  if (options.torques && options.tree_torques)
    throw std::invalid_argument("SimbodyTree: give torques or tree_torques, not both");
  if (options.torques && !params.is_four_body_chain())
    throw std::invalid_argument("SimbodyTree: torques (a TorqueFn) needs a four-body chain");
  m.params = params;
  m.options = std::move(options);
  if (m.options.tree_torques) {
    m.torque_fn = m.options.tree_torques;
  } else if (m.options.torques) {
    m.torque_fn = [fn = m.options.torques](const Eigen::VectorXd& U, const Eigen::VectorXd& W,
                                           Eigen::Matrix3Xd& N) {
      const Vec15 u = U, w = W;
      Torques t = Torques::Zero();
      fn(u, w, t);
      N = t;
    };
  }
  Force::UniformGravity(m.forces, m.matter, to_simtk(params.gravity));
  auto body_of = [&](int i) {
    const Eigen::Vector3d& I = params.bodies[i].inertia;
    return Body::Rigid(MassProperties(params.bodies[i].mass, Vec3(0), Inertia(I(0), I(1), I(2))));
  };
  m.bodies.reserve(n);
  if (const auto& pin = m.options.root_pin) {
    // M at a on the root with z along the line a -> b; F where the reference pose puts M.
    const Eigen::Vector3d line = pin->b - pin->a;
    if (!(line.norm() > 0)) throw std::invalid_argument("SimbodyTree: the root pin's a = b");
    const Transform X_BM(Rotation(UnitVec3(to_simtk(line)), ZAxis), to_simtk(pin->a));
    const Transform X_GB(Rotation(mat_to_simtk(pin->rotation), true), to_simtk(pin->cog));
    m.bodies.push_back(MobilizedBody::Pin(m.matter.Ground(), X_GB * X_BM, body_of(0), X_BM));
  } else {
    m.bodies.push_back(
        MobilizedBody::Free(m.matter.Ground(), Transform(), body_of(0), Transform()));
  }
  for (int i = 1; i < n; ++i) {
    const BodyParams& b = params.bodies[i];
    m.bodies.push_back(MobilizedBody::Ball(m.bodies[b.parent], Transform(to_simtk(b.at)),
                                           body_of(i), Transform(to_simtk(b.r))));
  }
  m.contact =
      Constraint::Ball(m.matter.Ground(), Vec3(0), m.bodies[0], to_simtk(params.bodies[0].r));
  Force::Custom(m.forces, new ControllerForce(impl_.get()));
  if (m.options.liftoff_event) m.system.addEventHandler(new LiftoffHandler(impl_.get()));
  m.system.realizeTopology();
}

SimbodyTree::~SimbodyTree() = default;

void SimbodyTree::reset(const Eigen::VectorXd& U, const Eigen::VectorXd& W, bool contact,
                        double t) {
  if (U.size() != 3 + 3 * size() || W.size() != 3 + 3 * size())
    throw std::invalid_argument("SimbodyTree::reset: U and W have 3 + 3N entries");
  Impl& m = *impl_;
  if (contact && m.options.root_pin)
    throw std::invalid_argument("SimbodyTree::reset: the root pin holds the root; no contact");
  State state = m.system.getDefaultState();
  if (contact)
    m.contact.enable(state);
  else
    m.contact.disable(state);
  m.system.realize(state, Stage::Instance);
  state.setTime(t);
  m.set_state(state, U, W);
  m.liftoff_time = -1;
  m.stepper.reset();
  if (m.options.integrator == SimbodyIntegrator::cpodes)
    m.integ = std::make_unique<CPodesIntegrator>(m.system, CPodes::BDF, CPodes::Newton);
  else
    m.integ = std::make_unique<RungeKuttaMersonIntegrator>(m.system);
  m.integ->setAccuracy(m.options.accuracy);
  m.integ->setConstraintTolerance(m.options.constraint_tolerance);
  m.integ->setAllowInterpolation(m.options.allow_interpolation);
  m.stepper = std::make_unique<TimeStepper>(m.system, *m.integ);
  m.stepper->setReportAllSignificantStates(false);
  m.stepper->initialize(state);
}

void SimbodyTree::step_to(double t) { impl_->stepper->stepTo(t); }

double SimbodyTree::time() const { return impl_->integ->getTime(); }
bool SimbodyTree::in_contact() const {
  return !impl_->contact.isDisabled(impl_->integ->getState());
}
int SimbodyTree::size() const { return impl_->n(); }
void SimbodyTree::to_saltus(Eigen::VectorXd& U, Eigen::VectorXd& W) const {
  impl_->to_saltus(impl_->integ->getState(), U, W);
}
void SimbodyTree::accelerations(Eigen::VectorXd& Wdot) const {
  impl_->accelerations(impl_->integ->getState(), Wdot);
}
Eigen::Vector3d SimbodyTree::body_cog(int i) const {
  return to_eigen(impl_->bodies[i].getBodyOriginLocation(impl_->integ->getState()));
}
Eigen::Vector3d SimbodyTree::body_cog_velocity(int i) const {
  return to_eigen(impl_->bodies[i].getBodyOriginVelocity(impl_->integ->getState()));
}
Eigen::Vector3d SimbodyTree::system_cog() const {
  return to_eigen(impl_->matter.calcSystemMassCenterLocationInGround(impl_->integ->getState()));
}
Eigen::Matrix3d SimbodyTree::body_rotation(int i) const {
  return impl_->rotation(impl_->integ->getState(), i);
}
Eigen::Vector3d SimbodyTree::gamma1() const { return impl_->gamma1(impl_->integ->getState()); }
Eigen::Vector3d SimbodyTree::pin_force() const {
  return to_eigen(impl_->pin_reaction(impl_->integ->getState())[1]);
}
Eigen::Vector3d SimbodyTree::pin_moment() const {
  return to_eigen(impl_->pin_reaction(impl_->integ->getState())[0]);
}
Eigen::Vector3d SimbodyTree::raw_reaction_on_foot_ground() const {
  return impl_->raw_reaction_ground(impl_->integ->getState());
}
Eigen::Vector3d SimbodyTree::contact_position_error() const {
  const State& s = impl_->integ->getState();
  if (impl_->contact.isDisabled(s)) return Eigen::Vector3d::Zero();
  return to_eigen(impl_->contact.getPositionErrors(s));
}
double SimbodyTree::max_abs_udot() const {
  const State& s = impl_->integ->getState();
  impl_->system.realize(s, Stage::Acceleration);
  return s.getUDot().normInf();
}
Eigen::Matrix3Xd SimbodyTree::applied_link_torques() const {
  return impl_->torques(impl_->integ->getState());
}
long SimbodyTree::steps_taken() const { return impl_->integ->getNumStepsTaken(); }
double SimbodyTree::liftoff_time() const { return impl_->liftoff_time; }

namespace {
const ChainParams& checked_chain(const ChainParams& params) {
  if (!params.is_four_body_chain())
    throw std::invalid_argument("SimbodyChain: the parameters are not a four-body chain");
  return params;
}
}  // namespace

SimbodyChain::SimbodyChain(const ChainParams& params, SimbodyOptions options)
    : SimbodyTree(checked_chain(params), std::move(options)) {}
void SimbodyChain::to_saltus(Vec15& U, Vec15& W) const {
  Eigen::VectorXd u, w;
  SimbodyTree::to_saltus(u, w);
  U = u;
  W = w;
}
Torques SimbodyChain::applied_link_torques() const { return SimbodyTree::applied_link_torques(); }

}  // namespace saltus::crosscheck
