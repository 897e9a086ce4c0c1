// saltus against an independent Simbody model of the same bodies (crosscheck/simbody_model.hpp):
// the paper's four-body chain; trees: the chain again, the arms model and a 12-body tree with
// branches and joints off the parents' s; and (at the end) the chain's foot flat on the ground,
// toe and heel sticking.
//
// Tolerance: every compared quantity (CoG of each body and of the whole body, each body's
// rotation matrix, the contact force Gamma_1; for the flat foot the total ground force and its
// moment about the toe) must agree to 1e-6 relative:
//   |a_simbody - a_saltus| <= 1e-6 * max(|a_saltus|, 1)
// i.e. relative to the norm of the value, and absolute 1e-6 for values near zero (norm < 1 in
// SI units). Both engines integrate at tight tolerances (saltus: fixed-step RK4 at dt = 1e-5, or
// CVODE via saltus::simulate at rtol 1e-12; Simbody: RungeKuttaMerson at accuracy 1e-12 and
// constraint tolerance 1e-12), so the measured differences are far below the tolerance; they are
// printed.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "../tests/core/test_util.hpp"  // make_tree, StateGen
#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/simulator.hpp"
#include "saltus_bridge.hpp"
#include "simbody_model.hpp"

namespace {

using namespace saltus;
using namespace saltus::crosscheck;

constexpr double kTol = 1e-6;  // relative (absolute below norm 1)

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1.0);
}

/// Largest differences seen per quantity.
struct MaxDiff {
  double cog = 0, com = 0, rot = 0, gamma = 0;
  void print(const char* name) const {
    std::printf(
        "[%s] max differences: body CoG %.3e, whole CoG %.3e, rotation %.3e, Gamma_1 %.3e\n", name,
        cog, com, rot, gamma);
  }
};

/// Compares saltus's state (U, W), with its Gamma_1, against Simbody's current state.
void compare(const Model& model, const SimbodyChain& chain, const Vec15& U, const Vec15& W,
             const Eigen::Vector3d& gamma_saltus, MaxDiff& md, const std::string& where) {
  Data d;
  forward_kinematics(model, d, U, W);
  for (int i = 0; i < 4; ++i) {
    const double e_cog = rel_diff(chain.body_cog(i), d.X[i]);
    const double e_rot = rel_diff(chain.body_rotation(i), d.A[i]);
    md.cog = std::max(md.cog, e_cog);
    md.rot = std::max(md.rot, e_rot);
    EXPECT_LE(e_cog, kTol) << where << " body " << i + 1 << " CoG";
    EXPECT_LE(e_rot, kTol) << where << " body " << i + 1 << " rotation";
  }
  const double e_com = rel_diff(chain.system_cog(), center_of_mass(model, d));
  md.com = std::max(md.com, e_com);
  EXPECT_LE(e_com, kTol) << where << " whole-body CoG";
  const Eigen::Vector3d g = chain.gamma1();
  const double e_g = rel_diff(g, gamma_saltus);
  md.gamma = std::max(md.gamma, e_g);
  EXPECT_LE(e_g, kTol) << where << " Gamma_1: simbody " << g.transpose() << " saltus "
                       << gamma_saltus.transpose();
}

/// saltus dynamics (passive, or under saltus's controller) integrated with classical RK4 (the toe
/// re-pinned at every stage in contact, as saltus's simulator does).
class SaltusRk4 {
 public:
  SaltusRk4(const Model& m, Contact c, const ControllerCommand* cmd = nullptr)
      : model_(m), contact_(c) {
    if (cmd) plan_.emplace(paper_muscles(), *cmd);
  }
  void step(Vec15& U, Vec15& W, double h) {
    Vec15 k1u, k1w, k2u, k2w, k3u, k3w, k4u, k4w;
    f(U, W, k1u, k1w);
    f(U + 0.5 * h * k1u, W + 0.5 * h * k1w, k2u, k2w);
    f(U + 0.5 * h * k2u, W + 0.5 * h * k2w, k3u, k3w);
    f(U + h * k3u, W + h * k3w, k4u, k4w);
    U += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    W += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
    if (contact_ == Contact::pinned) pin_toe(model_, U, W);
  }
  Eigen::Vector3d gamma(const Vec15& U, const Vec15& W) {
    eval(U, W);
    return data_.Gamma1;
  }

 private:
  void eval(const Vec15& U, const Vec15& W) {
    if (plan_)
      closed_loop_dynamics(model_, data_, *plan_, U, W, contact_, out_);
    else
      forward_dynamics(model_, data_, U, W, LinkTorques<double, 4>::Zero(), contact_);
  }
  void f(Vec15 U, Vec15 W, Vec15& dU, Vec15& dW) {
    if (contact_ == Contact::pinned) pin_toe(model_, U, W);
    eval(U, W);
    dU = configuration_rates<double, 4>(U, W);
    dW = data_.Wdot;
  }
  const Model& model_;
  Data data_;
  Contact contact_;
  std::optional<ControllerPlan> plan_;  ///< none: passive
  ControllerOutput out_;
};

/// A general 3-D state: every body rolled, pitched and yawed, spinning about all three axes.
void general_state(const Model& model, Vec15& U, Vec15& W, bool pinned) {
  U.setZero();
  W.setZero();
  const double roll[4] = {0.08, -0.05, 0.06, -0.04};
  const double pitch[4] = {0.15, -0.10, 0.20, -0.12};
  const double yaw[4] = {0.10, -0.07, 0.05, 0.12};
  const double wr[4] = {0.30, -0.20, 0.25, -0.15};
  const double wp[4] = {-0.40, 0.50, -0.30, 0.35};
  const double wy[4] = {0.20, 0.35, -0.25, 0.10};
  for (int i = 0; i < 4; ++i) {
    U.segment<3>(3 + 3 * i) << roll[i], pitch[i], yaw[i];
    W.segment<3>(3 + 3 * i) << wr[i], wp[i], wy[i];
  }
  if (pinned) {
    pin_toe(model, U, W);
  } else {
    U.head<3>() << 0.05, -0.02, 0.30;
    W.head<3>() << 0.40, -0.30, 2.50;
  }
}

// ---------------------------------------------------------------------------------------------

TEST(Crosscheck, AttitudeConventionAndInverse) {
  const double vals[] = {-1.4, -0.7, -0.1, 0.0, 0.3, 1.2};
  const double pitches[] = {-3.0, -1.5707963267948966, -1.178, 0.0, 0.9, 2.5};
  for (double r : vals)
    for (double p : pitches)
      for (double y : vals) {
        const Eigen::Vector3d th(r, p, y);
        // the cross-check's own attitude() is saltus's attitude_matrix()
        EXPECT_LE((attitude(th) - attitude_matrix(th)).norm(), 1e-15);
        const Eigen::Vector3d back = angles_from_rotation(attitude_matrix(th));
        EXPECT_LE((back - th).norm(), 1e-13) << th.transpose() << " -> " << back.transpose();
      }
}

TEST(Crosscheck, PaperInertiasRejectedBySimbody) {
  // SPEC section 1: the paper's leg and trunk moments break the triangle inequality; saltus
  // warns, Simbody refuses (hence hemami_wyman_2012_physical() everywhere below).
  EXPECT_FALSE(validate(hemami_wyman_2012()).empty());
  EXPECT_TRUE(validate(hemami_wyman_2012_physical()).empty());
  EXPECT_ANY_THROW(SimbodyChain(chain_params(hemami_wyman_2012()), {}));
  EXPECT_NO_THROW(SimbodyChain(chain_params(hemami_wyman_2012_physical()), {}));
}

TEST(Crosscheck, StateRoundTrip) {
  const Model model = hemami_wyman_2012_physical();
  SimbodyChain chain(chain_params(model), {});
  for (bool pinned : {true, false}) {
    Vec15 U, W;
    general_state(model, U, W, pinned);
    chain.reset(U, W, pinned);
    Vec15 U2, W2;
    chain.to_saltus(U2, W2);
    const double eu = (U2 - U).cwiseAbs().maxCoeff(), ew = (W2 - W).cwiseAbs().maxCoeff();
    std::printf("round trip (%s): max |dU| %.2e, max |dW| %.2e\n", pinned ? "pinned" : "free", eu,
                ew);
    EXPECT_LE(eu, 1e-12) << (U2 - U).transpose();
    EXPECT_LE(ew, 1e-12) << (W2 - W).transpose();
    // Simbody's joints put every body where saltus's chain kinematics does.
    Data d;
    forward_kinematics(model, d, U, W);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LE((chain.body_cog(i) - d.X[i]).norm(), 1e-12);
      EXPECT_LE((chain.body_cog_velocity(i) - d.V[i]).norm(), 1e-12);
      EXPECT_LE((chain.body_rotation(i) - d.A[i]).norm(), 1e-12);
    }
    if (pinned) {
      EXPECT_LE(chain.contact_position_error().norm(), 1e-14);
    }
  }
}

TEST(Crosscheck, StaticContactForceSign) {
  // The squat held by the squat controller is an exact equilibrium: Gamma_1 = weight upward.
  const Model model = hemami_wyman_2012_physical();
  Scenario sc = paper_impulse_scenario();
  sc.model = model;
  const ControllerCommand cmd = phase_command(sc, Phase::squat);
  SimbodyOptions opt;
  opt.torques = controller_fn(model, sc.control.muscles, cmd);
  SimbodyChain chain(chain_params(model), opt);
  const Vec15 U = pinned_pitch_posture<4>(model, paper_squat_pitch());
  const Vec15 W = Vec15::Zero();
  chain.reset(U, W, true);
  const Eigen::Vector3d weight_up(0, 0, model.weight());
  const Eigen::Vector3d raw = chain.raw_reaction_on_foot_ground();
  std::printf("static squat: getBallReactionForceOnBody2 (in Ground) = (%.9f, %.9f, %.9f) N\n",
              raw(0), raw(1), raw(2));
  // SPEC: Simbody's reaction on body 2 has the opposite sign to Gamma_1.
  EXPECT_LE((raw + weight_up).norm(), 1e-9 * model.weight());
  EXPECT_LE((chain.gamma1() - weight_up).norm(), 1e-9 * model.weight());
  // ... the accelerations vanish in Simbody too ...
  EXPECT_LE(chain.max_abs_udot(), 1e-9);
  // ... and the torques the custom force applies are saltus's.
  Data d;
  ControllerOutput out;
  closed_loop_dynamics(model, d, sc.control.muscles, U, W, cmd, Contact::pinned, out);
  EXPECT_LE((chain.applied_link_torques() - out.N).norm(), 1e-12 * out.N.norm());
  EXPECT_LE((d.Gamma1 - weight_up).norm(), 1e-9 * model.weight());
}

/// cmd = nullptr: passive; otherwise saltus's controller in both engines.
void run_3d(bool pinned, const char* name, const ControllerCommand* cmd = nullptr) {
  const Model model = hemami_wyman_2012_physical();
  SimbodyOptions opt;
  if (cmd) opt.torques = controller_fn(model, paper_muscles(), *cmd);
  SimbodyChain chain(chain_params(model), opt);
  Vec15 U, W;
  general_state(model, U, W, pinned);
  SaltusRk4 rk4(model, pinned ? Contact::pinned : Contact::flight, cmd);
  chain.reset(U, W, pinned);
  MaxDiff md;
  compare(model, chain, U, W, rk4.gamma(U, W), md, std::string(name) + " t=0");
  const double h = 1e-5;
  long step = 0;
  for (int k = 1; k <= 6; ++k) {
    const double t = 0.05 * k;
    const long n = std::lround(t / h);
    for (; step < n; ++step) rk4.step(U, W, h);
    chain.step_to(t);
    ASSERT_NEAR(chain.time(), t, 1e-14);
    compare(model, chain, U, W, rk4.gamma(U, W), md, std::string(name) + " t=" + std::to_string(t));
  }
  md.print(name);
  std::printf("[%s] Simbody: %ld steps; toe error %.2e m\n", name, chain.steps_taken(),
              chain.contact_position_error().norm());
}

TEST(Crosscheck, PassiveContact3D) { run_3d(true, "passive contact"); }
TEST(Crosscheck, PassiveFlight3D) { run_3d(false, "passive flight"); }

// Not in the brief's list, but the paper jump below is pure pitch: this drives saltus's controller
// about all three axes (after-squat gains, upright desired, Nc pinned), in contact and in flight.
TEST(Crosscheck, ControlledContact3D) {
  const ControllerCommand cmd = phase_command(paper_impulse_scenario(), Phase::liftoff);
  run_3d(true, "controlled contact", &cmd);
}
TEST(Crosscheck, ControlledFlight3D) {
  const ControllerCommand cmd = phase_command(paper_impulse_scenario(), Phase::liftoff);
  run_3d(false, "controlled flight", &cmd);
}

TEST(Crosscheck, PaperImpulseThroughLiftoff) {
  const Model model = hemami_wyman_2012_physical();
  Scenario sc = paper_impulse_scenario();
  sc.model = model;
  sc.integrator.rtol = 1e-12;
  sc.integrator.atol = 1e-14;
  const JumpResult first = simulate(sc);
  // The push-off ends where Gamma_z reaches zero; the paper's toe cannot lift off there.
  ASSERT_EQ(first.summary.status, Status::contact_inconsistent) << first.summary.message;
  const double t_lo = first.summary.final_time;
  sc.stop.time = t_lo;
  const JumpResult r = simulate(sc);
  ASSERT_NE(r.summary.status, Status::error) << r.summary.message;

  // Post-impulse sample: phase liftoff at t = 0.14.
  std::size_t k0 = 0;
  while (k0 < r.trajectory.size() && r.trajectory[k0].phase != Phase::liftoff) ++k0;
  ASSERT_LT(k0, r.trajectory.size());
  const Sample& s0 = r.trajectory[k0];
  ASSERT_NEAR(s0.t, sc.squat.duration, 1e-12);
  std::printf("saltus lift-off at t = %.9f s (%.3f ms after the impulse)\n", t_lo,
              1e3 * (t_lo - s0.t));

  const ControllerCommand cmd = phase_command(sc, Phase::liftoff);
  ASSERT_EQ(cmd.gain_scale, 0.5);
  ASSERT_TRUE(cmd.nc_pinned);
  ASSERT_TRUE(cmd.desired.isZero());
  SimbodyOptions opt;
  opt.torques = controller_fn(model, sc.control.muscles, cmd);
  SimbodyChain chain(chain_params(model), opt);
  chain.reset(s0.U, s0.W, true, s0.t);
  MaxDiff md;
  compare(model, chain, s0.U, s0.W, s0.gamma1, md, "t=0.14");
  double peak = s0.gamma1.norm();
  int compared = 0;
  for (std::size_t k = k0 + 1; k < r.trajectory.size(); ++k) {
    const Sample& smp = r.trajectory[k];
    if (smp.phase != Phase::liftoff) break;
    peak = std::max(peak, smp.gamma1.norm());
    // every 10 ms, and the last sample (lift-off)
    const bool last = k + 1 == r.trajectory.size() || r.trajectory[k + 1].phase != Phase::liftoff;
    const long ms = std::lround(smp.t * 1e3);
    if (!last && (ms % 10 != 0 || std::abs(smp.t - ms * 1e-3) > 1e-12)) continue;
    chain.step_to(smp.t);
    compare(model, chain, smp.U, smp.W, smp.gamma1, md, "t=" + std::to_string(smp.t));
    ++compared;
  }
  EXPECT_GE(compared, 10);
  // The last compared sample is the second run's lift-off (its root may land a few ulps of
  // time before stop.time = the first run's lift-off time).
  ASSERT_NEAR(chain.time(), t_lo, 1e-9);
  const Eigen::Vector3d g_lo = chain.gamma1();
  std::printf(
      "Simbody Gamma_1 at saltus's lift-off time: (%.3e, %.3e, %.3e) N (peak |Gamma_1| %.1f N)\n",
      g_lo(0), g_lo(1), g_lo(2), peak);
  EXPECT_LE(std::abs(g_lo.z()), kTol * peak);
  md.print("paper impulse to lift-off");
  std::printf("Simbody: %ld steps, toe error %.2e m; %d comparison times\n", chain.steps_taken(),
              chain.contact_position_error().norm(), compared);
}

// ---------------------------------------------------------------------------------------------
// Trees: any saltus model through SimbodyTree (parents and joint points `at` as in saltus), on
// the chain (physical inertias), the arms model and a 12-body tree with branches and joints off
// the parents' s, pinned and in flight: the instantaneous dW/dt and Gamma_1 in general 3-D states
// under given link torques, and a 0.25 s segment under constant link torques.

/// hemami_wyman_2012_arms() with physical moments: leg I_zz = 0.40 as in
/// hemami_wyman_2012_physical(), and the trunk's I_xx lowered by the 1.05 kg m^2 that preset
/// takes off the paper's (the arms take the same share from either).
Model arms_physical() {
  Model m = hemami_wyman_2012_arms();
  const Model paper = hemami_wyman_2012(), physical = hemami_wyman_2012_physical();
  m.bodies[1].inertia(2) = physical.bodies[1].inertia(2);
  m.bodies[3].inertia(0) -= paper.bodies[3].inertia(0) - physical.bodies[3].inertia(0);
  return m;
}

template <int N>
Model tree_model() {
  if constexpr (N == 4)
    return hemami_wyman_2012_physical();
  else if constexpr (N == 6)
    return arms_physical();
  else
    return saltus_test::make_tree<N>();
}

template <int N>
const char* tree_name() {
  if constexpr (N == 4)
    return "chain";
  else if constexpr (N == 6)
    return "arms";
  else
    return "12-body tree";
}

/// Link torques of a size that moves each model visibly in 0.25 s without tumbling it (N m).
template <int N>
double torque_scale() {
  return N == 12 ? 0.5 : 5.0;
}

template <typename T>
class CrosscheckTree : public ::testing::Test {};
using TreeSizes = ::testing::Types<std::integral_constant<int, 4>, std::integral_constant<int, 6>,
                                   std::integral_constant<int, 12>>;
TYPED_TEST_SUITE(CrosscheckTree, TreeSizes);

TYPED_TEST(CrosscheckTree, ModelsArePhysicalAndTheTreesBranch) {
  constexpr int N = TypeParam::value;
  const Model model = tree_model<N>();
  ASSERT_EQ(model.size(), N);
  EXPECT_TRUE(validate(model).empty());  // Simbody takes only physical inertias
  EXPECT_NO_THROW(SimbodyTree(tree_params(model), {}));
  if constexpr (N == 12) {
    EXPECT_FALSE(model.is_chain());
    int off_s = 0;
    for (int i = 1; i < N; ++i) off_s += model.bodies[i].at.has_value();
    EXPECT_GT(off_s, 0);
  }
  if constexpr (N == 4) {  // the chain helper refuses anything else
    EXPECT_NO_THROW(SimbodyChain(chain_params(model), {}));
    EXPECT_ANY_THROW(chain_params(tree_model<6>()));
    EXPECT_ANY_THROW(SimbodyChain(tree_params(tree_model<12>()), {}));
  }
}

TYPED_TEST(CrosscheckTree, InstantaneousAccelerationsAndContactForce) {
  constexpr int N = TypeParam::value;
  using Vec = VectorU<double, N>;
  const Model model = tree_model<N>();
  saltus_test::StateGen gen(4242u + N);
  DataTpl<double, N> d;
  for (const bool pinned : {true, false}) {
    double e_state = 0, e_kin = 0, e_wd = 0, e_g = 0, e_n = 0, wd_norm = 0, g_norm = 0;
    for (int trial = 0; trial < 5; ++trial) {
      Vec U = gen.template U<N>(), W = gen.template W<N>(2.0);
      const LinkTorques<double, N> Ni = gen.template torques<N>(torque_scale<N>());
      if (pinned) pin_toe(model, U, W);
      const Vec Wd =
          forward_dynamics(model, d, U, W, Ni, pinned ? Contact::pinned : Contact::flight);
      SimbodyOptions opt;
      opt.tree_torques = constant_torques(Ni);
      SimbodyTree tree(tree_params(model), opt);
      tree.reset(U, W, pinned);
      const std::string where = std::string(tree_name<N>()) + (pinned ? " pinned" : " flight") +
                                " trial " + std::to_string(trial);
      // the state goes through Simbody's coordinates unchanged, and its joints put every body
      // where saltus's tree kinematics does
      Eigen::VectorXd U2, W2, Wd2;
      tree.to_saltus(U2, W2);
      e_state = std::max({e_state, (U2 - U).cwiseAbs().maxCoeff(), (W2 - W).cwiseAbs().maxCoeff()});
      for (int i = 0; i < N; ++i)
        e_kin = std::max({e_kin, (tree.body_cog(i) - d.X[i]).norm(),
                          (tree.body_cog_velocity(i) - d.V[i]).norm(),
                          (tree.body_rotation(i) - d.A[i]).norm()});
      e_n = std::max(e_n, (tree.applied_link_torques() - Ni).norm());
      tree.accelerations(Wd2);
      const double ewd = rel_diff(Wd2, Wd), eg = rel_diff(tree.gamma1(), d.Gamma1);
      e_wd = std::max(e_wd, ewd);
      e_g = std::max(e_g, eg);
      wd_norm = std::max(wd_norm, Wd.norm());
      g_norm = std::max(g_norm, d.Gamma1.norm());
      EXPECT_LE(ewd, kTol) << where << ": dW/dt\nsimbody " << Wd2.transpose() << "\nsaltus  "
                           << Wd.transpose();
      EXPECT_LE(eg, kTol) << where << ": Gamma_1 simbody " << tree.gamma1().transpose()
                          << " saltus " << d.Gamma1.transpose();
      if (pinned) {
        EXPECT_LE(tree.contact_position_error().norm(), 1e-13) << where;
        EXPECT_GT(d.Gamma1.norm(), 1.0) << where;
      }
    }
    EXPECT_LE(e_state, 1e-12);
    EXPECT_LE(e_kin, 1e-12);
    EXPECT_LE(e_n, 0.0);
    std::printf(
        "[%s, %s, instantaneous] max differences: state %.2e, kinematics %.2e, dW/dt %.3e "
        "(|dW/dt| up to %.3g), Gamma_1 %.3e (|Gamma_1| up to %.3g N)\n",
        tree_name<N>(), pinned ? "pinned" : "flight", e_state, e_kin, e_wd, wd_norm, e_g, g_norm);
  }
}

/// saltus on a tree under constant link torques, classical RK4 (the toe re-pinned at every
/// stage in contact, as saltus's simulator does).
template <int N>
class SaltusTreeRk4 {
 public:
  using Vec = VectorU<double, N>;
  SaltusTreeRk4(const Model& m, Contact c, const LinkTorques<double, N>& Ni)
      : model_(m), contact_(c), Ni_(Ni) {}
  void step(Vec& U, Vec& W, double h) {
    Vec k1u, k1w, k2u, k2w, k3u, k3w, k4u, k4w;
    f(U, W, k1u, k1w);
    f(U + 0.5 * h * k1u, W + 0.5 * h * k1w, k2u, k2w);
    f(U + 0.5 * h * k2u, W + 0.5 * h * k2w, k3u, k3w);
    f(U + h * k3u, W + h * k3w, k4u, k4w);
    U += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    W += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
    if (contact_ == Contact::pinned) pin_toe(model_, U, W);
  }
  /// Fills the data (kinematics, Gamma_1) at (U, W).
  const DataTpl<double, N>& eval(const Vec& U, const Vec& W) {
    forward_dynamics(model_, data_, U, W, Ni_, contact_);
    return data_;
  }

 private:
  void f(Vec U, Vec W, Vec& dU, Vec& dW) {
    if (contact_ == Contact::pinned) pin_toe(model_, U, W);
    eval(U, W);
    dU = configuration_rates<double, N>(U, W);
    dW = data_.Wdot;
  }
  const Model& model_;
  Contact contact_;
  LinkTorques<double, N> Ni_;
  DataTpl<double, N> data_;
};

template <int N>
void run_tree_segment(bool pinned) {
  using Vec = VectorU<double, N>;
  const Model model = tree_model<N>();
  saltus_test::StateGen gen(777u + N);
  Vec U = gen.template U<N>(), W = gen.template W<N>(1.0);
  const LinkTorques<double, N> Ni = gen.template torques<N>(torque_scale<N>());
  if (pinned) {
    pin_toe(model, U, W);
  } else {
    U.template head<3>() << 0.05, -0.02, 0.30;
    W.template head<3>() << 0.40, -0.30, 2.50;
  }
  const Contact contact = pinned ? Contact::pinned : Contact::flight;
  SaltusTreeRk4<N> rk4(model, contact, Ni);
  SimbodyOptions opt;
  opt.tree_torques = constant_torques(Ni);
  SimbodyTree tree(tree_params(model), opt);
  tree.reset(U, W, pinned);
  const std::string name =
      std::string(tree_name<N>()) + (pinned ? " pinned" : " flight") + " segment";
  MaxDiff md;
  double e_w = 0, max_roll = 0, moved = 0;
  const Eigen::Vector3d cog0 = tree.system_cog();
  const Eigen::Matrix3d A0 = tree.body_rotation(N - 1);
  auto check = [&](const std::string& where) {
    const DataTpl<double, N>& d = rk4.eval(U, W);
    for (int i = 0; i < N; ++i) {
      const double e_cog = rel_diff(tree.body_cog(i), d.X[i]);
      const double e_rot = rel_diff(tree.body_rotation(i), d.A[i]);
      md.cog = std::max(md.cog, e_cog);
      md.rot = std::max(md.rot, e_rot);
      EXPECT_LE(e_cog, kTol) << where << " body " << i + 1 << " CoG";
      EXPECT_LE(e_rot, kTol) << where << " body " << i + 1 << " rotation";
    }
    const double e_com = rel_diff(tree.system_cog(), center_of_mass(model, d));
    md.com = std::max(md.com, e_com);
    EXPECT_LE(e_com, kTol) << where << " whole-body CoG";
    Eigen::VectorXd U2, W2;
    tree.to_saltus(U2, W2);
    const double ew = rel_diff(W2, W);
    e_w = std::max(e_w, ew);
    EXPECT_LE(ew, kTol) << where << " W";
    const double eg = rel_diff(tree.gamma1(), d.Gamma1);
    md.gamma = std::max(md.gamma, eg);
    EXPECT_LE(eg, kTol) << where << " Gamma_1: simbody " << tree.gamma1().transpose() << " saltus "
                        << d.Gamma1.transpose();
  };
  check(name + " t=0");
  const double h = 1e-5, t_end = 0.25;
  long step = 0;
  for (int k = 1; k <= 5; ++k) {
    const double t = t_end * k / 5;
    const long n = std::lround(t / h);
    for (; step < n; ++step) {
      rk4.step(U, W, h);
      for (int i = 0; i < N; ++i) max_roll = std::max(max_roll, std::abs(U(3 + 3 * i + kRoll)));
    }
    tree.step_to(t);
    ASSERT_NEAR(tree.time(), t, 1e-14);
    check(name + " t=" + std::to_string(t));
  }
  // the segment moves the bodies well away from the start, and away from saltus's attitude
  // singularity (roll = +-pi/2)
  moved = std::max((tree.system_cog() - cog0).norm(), (tree.body_rotation(N - 1) - A0).norm());
  EXPECT_GT(moved, 0.05);
  EXPECT_LT(max_roll, 1.4);
  md.print(name.c_str());
  std::printf(
      "[%s] W %.3e; moved %.3f (CoG m / last body's rotation), max |roll| %.3f rad; "
      "Simbody: %ld steps, toe error %.2e m\n",
      name.c_str(), e_w, moved, max_roll, tree.steps_taken(), tree.contact_position_error().norm());
}

TYPED_TEST(CrosscheckTree, SegmentPinned) { run_tree_segment<TypeParam::value>(true); }
TYPED_TEST(CrosscheckTree, SegmentFlight) { run_tree_segment<TypeParam::value>(false); }

// ---------------------------------------------------------------------------------------------
// The foot flat on the ground, toe and heel sticking (saltus::contact_dynamics), against the
// chain with the foot on a pin joint to Ground about the toe-heel line. The two points' six
// constraint rows have rank five (the foot can roll about their line), so the split of the
// force along that line between them is indeterminate (saltus takes the split that keeps both
// points furthest inside their cones): compared are the motion, the total ground force and its
// moment about the toe (which fixes the heel's force across the line), not the points' own forces.

/// The foot's named point `name` (foot frame, from its CoG).
Eigen::Vector3d foot_point(const Model& model, const std::string& name) {
  for (const auto& p : model.bodies[0].points)
    if (p.name == name) return p.position;
  throw std::invalid_argument("no foot point " + name);
}

/// The foot on the ground at its toe and heel: roll = yaw = 0 and the pitch p at which
/// Ry(p) (heel - toe) has no z (-d_x sin p + d_z cos p = 0), the heel behind the toe.
struct FlatFoot {
  explicit FlatFoot(const Model& m, const Eigen::Vector3d& toe_on_ground = Eigen::Vector3d::Zero())
      : toe(m.bodies[0].r), heel(foot_point(m, "heel")) {
    const Eigen::Vector3d d = heel - toe;
    pitch = std::atan2(-d.z(), -d.x());
    rotation = attitude_matrix(Eigen::Vector3d(0, pitch, 0));
    cog = toe_on_ground - rotation * toe;
    axis = d.normalized();
  }
  Eigen::Vector3d toe, heel;  ///< foot frame
  double pitch = 0;
  Eigen::Matrix3d rotation;  ///< the foot's A_1
  Eigen::Vector3d cog;       ///< the foot's X_1
  Eigen::Vector3d axis;      ///< toe -> heel, unit, foot frame

  Eigen::Vector3d on_ground(const Eigen::Vector3d& p) const { return cog + rotation * p; }
  /// Both points sticking where they are.
  std::array<GroundPoint, 2> points() const {
    return {{{0, toe, ContactMode::stick, on_ground(toe)},
             {0, heel, ContactMode::stick, on_ground(heel)}}};
  }
  RootPin pin() const { return {toe, heel, cog, rotation}; }
  /// A state with the foot in this pose rolling about the toe-heel line, the other bodies'
  /// angles and rates random.
  void state(saltus_test::StateGen& gen, double rate_scale, Vec15& U, Vec15& W) const {
    U = gen.U<4>();
    W = gen.W<4>(rate_scale);
    U.head<3>() = cog;
    U.segment<3>(3) << 0, pitch, 0;
    const Eigen::Vector3d omega = gen.uniform(-rate_scale, rate_scale) * axis;
    W.head<3>() = -rotation * omega.cross(toe);  // the toe at rest
    W.segment<3>(3) = omega;
  }
};

/// saltus's ground force on the flat foot: the total and its moment about the toe.
struct GroundForce {
  Eigen::Vector3d total, moment;
};
GroundForce ground_force(const FlatFoot& foot, const ContactForcesTpl<double>& forces) {
  const Eigen::Vector3d lever = foot.on_ground(foot.heel) - foot.on_ground(foot.toe);
  return {forces.force[0] + forces.force[1], lever.cross(forces.force[1])};
}

TEST(CrosscheckFlatFoot, PitchPutsToeAndHeelOnTheGround) {
  const Model model = hemami_wyman_2012_physical();
  const FlatFoot foot(model);
  std::printf("flat foot pitch %.6f rad = %.4f deg\n", foot.pitch,
              foot.pitch * 180 / std::numbers::pi);
  EXPECT_NEAR(foot.pitch, std::atan2(-0.32, 0.06), 1e-15);  // the model's documentation
  EXPECT_LE(std::abs(foot.on_ground(foot.toe).z()), 1e-15);
  EXPECT_LE(std::abs(foot.on_ground(foot.heel).z()), 1e-15);
  EXPECT_LT(foot.on_ground(foot.heel).x(), -0.3);  // 0.33 m behind the toe
  EXPECT_GT(foot.cog.z(), 0.0);
}

TEST(CrosscheckFlatFoot, InstantaneousAccelerationsAndGroundForce) {
  const Model model = hemami_wyman_2012_physical();
  saltus_test::StateGen gen(2468u);
  Data d;
  double e_state = 0, e_kin = 0, e_wd = 0, e_f = 0, e_m = 0, e_hold = 0;
  double wd_norm = 0, f_norm = 0, m_norm = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d toe_on_ground(gen.uniform(-0.1, 0.1), gen.uniform(-0.1, 0.1), 0);
    const FlatFoot foot(model, toe_on_ground);
    Vec15 U, W;
    foot.state(gen, 2.0, U, W);
    const LinkTorques<double, 4> Ni = gen.torques<4>(torque_scale<4>());
    const auto points = foot.points();
    forward_kinematics(model, d, U, W);
    ContactForcesTpl<double> forces;
    const Vec15 Wd = contact_dynamics(model, d, Ni, points, RigidGround{std::nullopt, 0.0}, forces);
    const GroundForce g = ground_force(foot, forces);
    const std::string where = "flat foot trial " + std::to_string(trial);
    // the rank-deficient solve is finite and holds both points
    ASSERT_TRUE(Wd.allFinite() && forces.force[0].allFinite() && forces.force[1].allFinite())
        << where;
    for (const GroundPoint& gp : points)
      e_hold = std::max(e_hold, (point_jacobian(model, d, gp.body, gp.position) * Wd +
                                 point_bias_acceleration(d, gp.body, gp.position))
                                    .norm());
    SimbodyOptions opt;
    opt.tree_torques = constant_torques(Ni);
    opt.root_pin = foot.pin();
    SimbodyTree tree(tree_params(model), opt);
    tree.reset(U, W, false);
    Eigen::VectorXd U2, W2, Wd2;
    tree.to_saltus(U2, W2);
    e_state = std::max({e_state, (U2 - U).cwiseAbs().maxCoeff(), (W2 - W).cwiseAbs().maxCoeff()});
    for (int i = 0; i < 4; ++i)
      e_kin = std::max({e_kin, (tree.body_cog(i) - d.X[i]).norm(),
                        (tree.body_cog_velocity(i) - d.V[i]).norm(),
                        (tree.body_rotation(i) - d.A[i]).norm()});
    tree.accelerations(Wd2);
    const double ewd = rel_diff(Wd2, Wd), ef = rel_diff(tree.pin_force(), g.total),
                 em = rel_diff(tree.pin_moment(), g.moment);
    e_wd = std::max(e_wd, ewd);
    e_f = std::max(e_f, ef);
    e_m = std::max(e_m, em);
    wd_norm = std::max(wd_norm, Wd.norm());
    f_norm = std::max(f_norm, g.total.norm());
    m_norm = std::max(m_norm, g.moment.norm());
    EXPECT_LE(ewd, kTol) << where << ": dW/dt\nsimbody " << Wd2.transpose() << "\nsaltus  "
                         << Wd.transpose();
    EXPECT_LE(ef, kTol) << where << ": ground force simbody " << tree.pin_force().transpose()
                        << " saltus " << g.total.transpose();
    EXPECT_LE(em, kTol) << where << ": moment about the toe simbody "
                        << tree.pin_moment().transpose() << " saltus " << g.moment.transpose();
    EXPECT_GT(g.moment.norm(), 1.0) << where;  // the heel carries a share
  }
  EXPECT_LE(e_state, 1e-12);
  EXPECT_LE(e_kin, 1e-12);
  EXPECT_LE(e_hold, 1e-9);
  std::printf(
      "[flat foot, instantaneous] max differences: state %.2e, kinematics %.2e, dW/dt %.3e "
      "(|dW/dt| up to %.3g), ground force %.3e (up to %.3g N), moment about the toe %.3e (up to "
      "%.3g N m); saltus's toe and heel accelerations %.2e\n",
      e_state, e_kin, e_wd, wd_norm, e_f, f_norm, e_m, m_norm, e_hold);
}

/// saltus's contact dynamics of the chain with sticking points under constant link torques,
/// classical RK4 in the free coordinates.
class SaltusContactRk4 {
 public:
  SaltusContactRk4(const Model& m, std::span<const GroundPoint> points, RigidGround ground,
                   const LinkTorques<double, 4>& Ni)
      : model_(m), points_(points.begin(), points.end()), ground_(ground), Ni_(Ni) {}
  void step(Vec15& U, Vec15& W, double h) {
    Vec15 k1u, k1w, k2u, k2w, k3u, k3w, k4u, k4w;
    f(U, W, k1u, k1w);
    f(U + 0.5 * h * k1u, W + 0.5 * h * k1w, k2u, k2w);
    f(U + 0.5 * h * k2u, W + 0.5 * h * k2w, k3u, k3w);
    f(U + h * k3u, W + h * k3w, k4u, k4w);
    U += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    W += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  /// Fills the data (kinematics, dW/dt) and the forces at (U, W).
  const Data& eval(const Vec15& U, const Vec15& W) {
    forward_kinematics(model_, data_, U, W);
    contact_dynamics(model_, data_, Ni_, points_, ground_, forces_);
    return data_;
  }
  const ContactForcesTpl<double>& forces() const { return forces_; }

 private:
  void f(const Vec15& U, const Vec15& W, Vec15& dU, Vec15& dW) {
    eval(U, W);
    dU = configuration_rates<double, 4>(U, W);
    dW = data_.Wdot;
  }
  const Model& model_;
  std::vector<GroundPoint> points_;
  RigidGround ground_;
  LinkTorques<double, 4> Ni_;
  Data data_;
  ContactForcesTpl<double> forces_;
};

TEST(CrosscheckFlatFoot, Segment) {
  const Model model = hemami_wyman_2012_physical();
  saltus_test::StateGen gen(1357u);
  const FlatFoot foot(model);
  Vec15 U, W;
  foot.state(gen, 1.0, U, W);
  const LinkTorques<double, 4> Ni = gen.torques<4>(torque_scale<4>());
  const auto points = foot.points();
  // No stabilisation: RK4 at 1e-5 s keeps both points on their anchors to ~1e-15 m (printed).
  SaltusContactRk4 rk4(model, points, RigidGround{std::nullopt, 0.0}, Ni);
  SimbodyOptions opt;
  opt.tree_torques = constant_torques(Ni);
  opt.root_pin = foot.pin();
  SimbodyTree tree(tree_params(model), opt);
  tree.reset(U, W, false);
  MaxDiff md;
  double e_w = 0, e_m = 0, drift = 0, max_roll = 0;
  auto check = [&](const std::string& where) {
    const Data& d = rk4.eval(U, W);
    for (int i = 0; i < 4; ++i) {
      const double e_cog = rel_diff(tree.body_cog(i), d.X[i]);
      const double e_rot = rel_diff(tree.body_rotation(i), d.A[i]);
      md.cog = std::max(md.cog, e_cog);
      md.rot = std::max(md.rot, e_rot);
      EXPECT_LE(e_cog, kTol) << where << " body " << i + 1 << " CoG";
      EXPECT_LE(e_rot, kTol) << where << " body " << i + 1 << " rotation";
    }
    const double e_com = rel_diff(tree.system_cog(), center_of_mass(model, d));
    md.com = std::max(md.com, e_com);
    EXPECT_LE(e_com, kTol) << where << " whole-body CoG";
    Eigen::VectorXd U2, W2;
    tree.to_saltus(U2, W2);
    const double ew = rel_diff(W2, W);
    e_w = std::max(e_w, ew);
    EXPECT_LE(ew, kTol) << where << " W";
    const GroundForce g = ground_force(foot, rk4.forces());
    const double ef = rel_diff(tree.pin_force(), g.total),
                 em = rel_diff(tree.pin_moment(), g.moment);
    md.gamma = std::max(md.gamma, ef);
    e_m = std::max(e_m, em);
    EXPECT_LE(ef, kTol) << where << " ground force: simbody " << tree.pin_force().transpose()
                        << " saltus " << g.total.transpose();
    EXPECT_LE(em, kTol) << where << " moment about the toe: simbody "
                        << tree.pin_moment().transpose() << " saltus " << g.moment.transpose();
    for (const GroundPoint& gp : points)
      drift = std::max(drift, (point_position(d, gp.body, gp.position) - gp.anchor).norm());
  };
  check("flat foot t=0");
  const Eigen::Matrix3d A0 = tree.body_rotation(0);
  const double h = 1e-5, t_end = 0.3;
  long step = 0;
  for (int k = 1; k <= 6; ++k) {
    const double t = t_end * k / 6;
    const long n = std::lround(t / h);
    for (; step < n; ++step) {
      rk4.step(U, W, h);
      for (int i = 0; i < 4; ++i) max_roll = std::max(max_roll, std::abs(U(3 + 3 * i + kRoll)));
    }
    tree.step_to(t);
    ASSERT_NEAR(tree.time(), t, 1e-14);
    check("flat foot t=" + std::to_string(t));
  }
  // the foot rolls visibly about the toe-heel line, every body away from roll = +-pi/2
  const double foot_roll = Eigen::AngleAxisd(A0.transpose() * tree.body_rotation(0)).angle();
  EXPECT_GT(foot_roll, 0.05);
  EXPECT_LT(max_roll, 1.4);
  std::printf(
      "[flat foot segment] max differences: body CoG %.3e, whole CoG %.3e, rotation %.3e, W "
      "%.3e, ground force %.3e, moment about the toe %.3e; foot rolled %.3f rad, max |roll| %.3f "
      "rad; saltus's toe and heel off their anchors by up to %.2e m; Simbody: %ld steps\n",
      md.cog, md.com, md.rot, e_w, md.gamma, e_m, foot_roll, max_roll, drift, tree.steps_taken());
}

}  // namespace
