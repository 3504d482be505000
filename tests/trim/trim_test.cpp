// Trim of the Bo105 (wake off) checked from outside the trimmer: convergence over the speed
// range confirmed by re-evaluating the model, a square problem, momentum theory in hover, the
// cg sensitivity of the hover attitude predicted by the hub-moment balance, graceful failure of
// impossible conditions, and mirror symmetry of the trims of the mirrored aircraft.

#include "trim/trim.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "model/case_loader.hpp"
#include "model/test_support.hpp"

namespace heliwake::trim {
namespace {

using model::cu::theta0;
using model::cu::theta0_tr;
using model::cu::theta1c;
using model::cu::theta1s;
namespace sx = model::sx;
using test::kDeg;
using test::kKnot;
using test::near_rel;

using heliwake::test::kTrimTolerance;

std::vector<double> speeds_kt(double from, double to, double step) {
  std::vector<double> v;
  for (double s = from; s <= to + 1e-9; s += step) v.push_back(s * kKnot);
  return v;
}

/// Equation rows of the trim (trim.hpp) with their natural scales: body accelerations in m/s²
/// and rad/s², flap rates in rad/s, flap accelerations in 1 % of Ω² rad/s², inflow rates in 1 % of
/// Ω (so 1e-8 is a flap acceleration of ~2e-7 rad/s² and an inflow rate of ~4e-9 1/s).
double scaled_model_residual(const model::Aircraft& ac, const TrimResult& r) {
  const model::Evaluation ev = model::evaluate(ac, r.x, r.u, r.environment, r.activation);
  const model::State& xd = ev.x_dot;
  const double om = ac.main_rotor.omega, om_tr = ac.tail_rotor.omega;
  double worst = 0.0;
  for (int i : {sx::u, sx::v, sx::w, sx::p, sx::q, sx::r, sx::beta0, sx::beta1c, sx::beta1s})
    worst = std::max(worst, std::abs(xd[i]));
  for (int i : {sx::beta0_dot, sx::beta1c_dot, sx::beta1s_dot})
    worst = std::max(worst, std::abs(xd[i]) / (0.01 * om * om));
  for (int i : {sx::lambda0, sx::lambda1c, sx::lambda1s})
    worst = std::max(worst, std::abs(xd[i]) / (0.01 * om));
  worst = std::max(worst, std::abs(xd[sx::lambda0_tr]) / (0.01 * om_tr));
  // Steady level flight, no turn: the attitude does not move either.
  for (int i : {sx::phi, sx::theta, sx::psi}) worst = std::max(worst, std::abs(xd[i]));
  return worst;
}

TEST(Trim, ProblemIsSquare) {
  FlightCondition c;
  EXPECT_EQ(Trimmer::unknown_count(c), 16);
  c.airspeed_m_s = 30.0;
  EXPECT_EQ(Trimmer::unknown_count(c), 17);
  const model::Aircraft ac = test::load_bo105();
  Trimmer t(ac);
  for (double v : {0.0, 30.0}) {
    c.airspeed_m_s = v;
    const TrimResult r = t.solve(c, model::WakeActivation::off());
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_EQ(static_cast<int>(r.residual_names.size()), Trimmer::unknown_count(c));
    EXPECT_EQ(r.residuals.size(), Trimmer::unknown_count(c));
  }
}

// The sweep: 0-140 kt every 10 kt, wake off, continuation. Every point converges with the
// scaled residual <= 1e-8, and the model re-evaluated at the reported state, controls and
// environment agrees.
TEST(Trim, Bo105SweepConvergesAndIsConfirmedByTheModel) {
  const model::Aircraft ac = test::load_bo105();
  Trimmer t(ac);
  const std::vector<double> speeds = speeds_kt(0, 140, 10);
  const std::vector<TrimResult> sweep =
      t.sweep(speeds, FlightCondition{}, model::WakeActivation::off());
  ASSERT_EQ(sweep.size(), speeds.size());
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const TrimResult& r = sweep[i];
    SCOPED_TRACE(std::to_string(speeds[i] / kKnot) + " kt");
    ASSERT_TRUE(r.converged) << r.status << ": " << r.message;
    EXPECT_LE(r.scaled_residual, kTrimTolerance);
    EXPECT_LE(scaled_model_residual(ac, r), kTrimTolerance);
    // The reported airspeed is the state's: |v_B - wind_B| = V.
    const model::Vec3 v(r.x[sx::u], r.x[sx::v], r.x[sx::w]);
    EXPECT_TRUE(near_rel(v.norm(), speeds[i], 1e-12, 1e-12));
    // Sanity of the physics: collective within its travel, the bucket shape of the power curve
    // shows in the collective (it falls from hover before rising again at 140 kt).
    EXPECT_GT(r.u[theta0], 0.0);
    EXPECT_LT(r.u[theta0], 25.0 * kDeg);
    if (speeds[i] / kKnot > 35 && speeds[i] / kKnot < 75) {
      EXPECT_LT(r.u[theta0], sweep[0].u[theta0]) << "collective below hover in the bucket";
    }
  }
  EXPECT_GT(sweep.back().u[theta0], sweep[6].u[theta0]) << "collective rising at high speed";
}

// At every trimmed point the fast states (flapping and inflow, the body states held) form a
// stable equilibrium: the flap modes are damped by the aerodynamics and the inflow relaxes to
// its momentum value; the flight-mechanics modes (the body) may be unstable, these may not.
TEST(Trim, RotorAndInflowStatesAreStableAtTrim) {
  const model::Aircraft ac = test::load_bo105();
  Trimmer t(ac);
  const std::vector<double> speeds = speeds_kt(0, 140, 20);
  const std::vector<TrimResult> sweep =
      t.sweep(speeds, FlightCondition{}, model::WakeActivation::off());
  const auto& fast = model::kRotorStates;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const TrimResult& r = sweep[k];
    SCOPED_TRACE(std::to_string(speeds[k] / kKnot) + " kt");
    ASSERT_TRUE(r.converged) << r.message;
    auto f = [&](const model::State& x) {
      return model::State(model::evaluate(ac, x, r.u, r.environment, r.activation).x_dot);
    };
    Eigen::MatrixXd J(10, 10);
    for (int j = 0; j < 10; ++j) {
      model::State xp = r.x, xm = r.x;
      const int sj = fast[static_cast<std::size_t>(j)];
      xp[sj] += 1e-7;
      xm[sj] -= 1e-7;
      const model::State d = (f(xp) - f(xm)) / 2e-7;
      for (int i = 0; i < 10; ++i) J(i, j) = d[fast[static_cast<std::size_t>(i)]];
    }
    const Eigen::VectorXcd ev = J.eigenvalues();
    EXPECT_LT(ev.real().maxCoeff(), 0.0)
        << "fast-state eigenvalues (1/s): " << ev.transpose() << "; wake skew "
        << r.evaluation.main_rotor.skew_rad / kDeg << " deg";
  }
}

// Hover: the Pitt-Peters mean row is momentum theory times the case's induced-power factor,
// λ0 = κ sqrt(C_T/2) (docs/model.md §4.1), and the induced power T v_i equals
// κ T^1.5 / sqrt(2ρA) at the trimmed thrust.
TEST(Trim, HoverInflowIsMomentumTheory) {
  const model::Aircraft ac = test::load_bo105();
  Trimmer t(ac);
  const TrimResult r = t.solve(FlightCondition{}, model::WakeActivation::off());
  ASSERT_TRUE(r.converged) << r.message;
  const auto& mr = ac.main_rotor;
  const double kappa = mr.induced_power_factor;
  const double ct = r.evaluation.main_rotor.ct, thrust = r.evaluation.main_rotor.thrust_n;
  const double rho = r.evaluation.density;
  // Trim residual: λ̇0 <= 1e-8 · 0.01 Ω, i.e. C_T − 2λ0² <= 1e-10 · M0: 1e-9 relative is ample.
  EXPECT_TRUE(near_rel(r.x[sx::lambda0], kappa * std::sqrt(ct / 2.0), 1e-9, 0.0));
  const double vi = r.x[sx::lambda0] * mr.tip_speed;
  EXPECT_TRUE(near_rel(
      thrust * vi, kappa * std::pow(thrust, 1.5) / std::sqrt(2.0 * rho * mr.disc_area), 1e-9, 0.0));
  // The thrust carries the weight within the fuselage and tail download (a few per cent).
  EXPECT_NEAR(thrust / (ac.mass * ac.gravity), 1.0, 0.05);
}

// Hover pitch attitude and the cg (docs: aircraft.md). The pitch-moment balance about the cg of a
// hingeless rotor with the disc level (thrust vertical),
//   T (x_hub − h Θ) + (Nb/2) Kβ (γs − Θ) = 0   =>   Θ = (T x_hub + (Nb/2) Kβ γs) / (T h + (Nb/2)
//   Kβ),
// gives Θ = 2.25° with the hub 0.08033 m aft of the cg and 3.01° with it 0.08033 m forward:
// ΔΘ = 2 T |x_hub| / (T h + (Nb/2) Kβ) = 0.77°. The balance leaves out the change of the fuselage,
// tail-plane and tail-rotor pitching moments with Θ, the H-force and the thrust's small tilt from
// the disc normal, each worth ~10 % of ΔΘ: the band is 0.6°-0.9°, and the sign must be a nose-up
// change.
TEST(Trim, HoverAttitudeFollowsTheCgAsTheHubMomentBalancePredicts) {
  const model::Aircraft aft = test::load_bo105();
  ASSERT_NEAR(aft.main_rotor.hub_B.x(), -0.08033, 1e-12) << "case: hub 0.08033 m aft of the cg";
  model::Aircraft fwd = aft;
  fwd.main_rotor.hub_B.x() = -aft.main_rotor.hub_B.x();
  Trimmer ta(aft), tf(fwd);
  const TrimResult ra = ta.solve(FlightCondition{}, model::WakeActivation::off());
  const TrimResult rf = tf.solve(FlightCondition{}, model::WakeActivation::off());
  ASSERT_TRUE(ra.converged) << ra.message;
  ASSERT_TRUE(rf.converged) << rf.message;
  const double d_theta = (rf.x[sx::theta] - ra.x[sx::theta]) / kDeg;
  EXPECT_GT(d_theta, 0.0) << "hub forward of the cg: nose-up hover attitude";
  EXPECT_GE(d_theta, 0.6);
  EXPECT_LE(d_theta, 0.9);
  // Against the balance evaluated with the trimmed thrust (same physics, ±20 %).
  const auto& mr = aft.main_rotor;
  const double T = ra.evaluation.main_rotor.thrust_n, h = -mr.hub_B.z();
  const double k = 0.5 * mr.blade_count * mr.hub_stiffness;
  const double predicted = 2.0 * T * std::abs(mr.hub_B.x()) / (T * h + k) / kDeg;
  EXPECT_NEAR(d_theta, predicted, 0.2 * predicted);
  RecordProperty("hover_theta_aft_deg", std::to_string(ra.x[sx::theta] / kDeg));
  RecordProperty("hover_theta_fwd_deg", std::to_string(rf.x[sx::theta] / kDeg));
}

// Impossible conditions fail cleanly and quickly (the solver's time limit is 2 s per attempt,
// three attempts), with a reason; a sweep through one still trims the others.
TEST(Trim, ImpossibleConditionsFailWithAMessage) {
  {
    model::Aircraft heavy = test::load_bo105();
    heavy.mass *= 4.0;
    Trimmer t(heavy);
    const TrimResult r = t.solve(FlightCondition{}, model::WakeActivation::off());
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.status, SolveStatus::converged);
    EXPECT_FALSE(r.message.empty());
    EXPECT_LT(r.wall_time_s, 10.0);
  }
  const model::Aircraft ac = test::load_bo105();
  Trimmer t(ac);
  {
    FlightCondition c;
    c.airspeed_m_s = 250.0 * kKnot;
    const TrimResult r = t.solve(c, model::WakeActivation::off());
    EXPECT_FALSE(r.converged);
    EXPECT_FALSE(r.message.empty());
    EXPECT_LT(r.wall_time_s, 10.0);
  }
  const std::vector<double> speeds{0.0, 40.0 * kKnot, 250.0 * kKnot, 80.0 * kKnot};
  const std::vector<TrimResult> sweep =
      t.sweep(speeds, FlightCondition{}, model::WakeActivation::off());
  ASSERT_EQ(sweep.size(), 4u);
  EXPECT_TRUE(sweep[0].converged) << sweep[0].message;
  EXPECT_EQ(sweep[0].status, SolveStatus::converged);
  EXPECT_TRUE(sweep[1].converged) << sweep[1].message;
  EXPECT_FALSE(sweep[2].converged);
  EXPECT_NE(sweep[2].status, SolveStatus::converged);
  EXPECT_TRUE(sweep[3].converged) << sweep[3].message;
  EXPECT_LE(scaled_model_residual(ac, sweep[3]), kTrimTolerance);
}

// The mirrored aircraft (model::mirrored: reflected in the x-z plane, rotors turning the other
// way) trims to the mirror image: bank angle and side velocity change sign, pitch attitude and
// every rotor quantity stay the same. That includes the lateral cyclic theta1c: the cyclic
// coefficients are defined in each rotor's own azimuth (from the tail in its direction of
// rotation), so the same numbers produce the reflected disc tilt — the pilot's stick moves the
// other way in body axes, the blade-pitch harmonic does not change.
TEST(Trim, MirroredAircraftTrimsToTheMirrorImage) {
  const model::Aircraft ac = test::load_bo105();
  const model::Aircraft mac = model::mirrored(ac);
  Trimmer t(ac), tm(mac);
  for (double kt : {0.0, 60.0}) {
    SCOPED_TRACE(std::to_string(kt) + " kt");
    FlightCondition c;
    c.airspeed_m_s = kt * kKnot;
    const TrimResult r = t.solve(c, model::WakeActivation::off());
    const TrimResult rm = tm.solve(c, model::WakeActivation::off());
    ASSERT_TRUE(r.converged) << r.message;
    ASSERT_TRUE(rm.converged) << rm.message;
    // Both are converged to a scaled residual of 1e-9; with the Jacobian's conditioning that
    // fixes the unknowns to ~1e-8 of their scales (0.1 rad, 0.05 for flap and inflow): 1e-7 abs.
    constexpr double tol = 1e-7;
    EXPECT_GT(std::abs(r.x[sx::phi]), 1e-3) << "a non-trivial bank angle to mirror";
    EXPECT_NEAR(rm.x[sx::phi], -r.x[sx::phi], tol);
    EXPECT_NEAR(rm.x[sx::theta], r.x[sx::theta], tol);
    EXPECT_NEAR(rm.x[sx::v], -r.x[sx::v], tol * (1.0 + c.airspeed_m_s));
    EXPECT_NEAR(rm.x[sx::u], r.x[sx::u], tol * (1.0 + c.airspeed_m_s));
    EXPECT_NEAR(rm.x[sx::w], r.x[sx::w], tol * (1.0 + c.airspeed_m_s));
    EXPECT_NEAR(rm.u[theta0], r.u[theta0], tol);
    EXPECT_NEAR(rm.u[theta1s], r.u[theta1s], tol);
    EXPECT_NEAR(rm.u[theta1c], r.u[theta1c], tol) << "rotor-azimuth lateral cyclic: same number";
    EXPECT_NEAR(rm.u[theta0_tr], r.u[theta0_tr], tol);
    for (int i : {sx::beta0, sx::beta1c, sx::beta1s, sx::lambda0, sx::lambda1c, sx::lambda1s,
                  sx::lambda0_tr})
      EXPECT_NEAR(rm.x[i], r.x[i], tol) << model::kStateTable[static_cast<std::size_t>(i)].name;
  }
}

TEST(Trim, SideslipTurnAndClimbTrimsAreLateralMirrorImages) {
  // Lateral symmetry of the flight-condition unknowns: the mirrored aircraft at sideslip -beta in
  // a turn of rate -Omega trims to the mirror image of the aircraft at +beta, +Omega (with the
  // wake off and on; climbing), to the same residual tolerance as level flight. Tolerances as in
  // MirroredAircraftTrimsToTheMirrorImage.
  const model::Aircraft ac = test::load_bo105();
  const model::Aircraft mac = model::mirrored(ac);
  Trimmer t(ac), tm(mac);
  for (const bool wake : {false, true}) {
    SCOPED_TRACE(wake ? "wake all" : "wake off");
    const model::WakeActivation a =
        wake ? model::WakeActivation::all() : model::WakeActivation::off();
    FlightCondition c;
    c.airspeed_m_s = 40.0 * kKnot;
    c.sideslip_rad = 8.0 * kDeg;
    c.turn_rate_rad_s = 5.0 * kDeg;
    c.flight_path_rad = 3.0 * kDeg;
    FlightCondition cm = c;
    cm.sideslip_rad = -c.sideslip_rad;
    cm.turn_rate_rad_s = -c.turn_rate_rad_s;
    const TrimResult r = t.solve(c, a);
    const TrimResult rm = tm.solve(cm, a);
    ASSERT_TRUE(r.converged) << r.message;
    ASSERT_TRUE(rm.converged) << rm.message;
    EXPECT_LE(r.scaled_residual, 1e-9);
    EXPECT_LE(rm.scaled_residual, 1e-9);
    // The condition is met: v = V sin(beta) (no wind) and the body rates are the turn rate
    // resolved in body axes (magnitude Omega).
    EXPECT_NEAR(r.x[sx::v], c.airspeed_m_s * std::sin(c.sideslip_rad), 1e-7 * c.airspeed_m_s);
    EXPECT_NEAR(std::hypot(r.x[sx::p], r.x[sx::q], r.x[sx::r]), c.turn_rate_rad_s, 1e-9);
    constexpr double tol = 1e-7;
    const double vtol = tol * (1.0 + c.airspeed_m_s);
    EXPECT_NEAR(rm.x[sx::phi], -r.x[sx::phi], tol);
    EXPECT_NEAR(rm.x[sx::theta], r.x[sx::theta], tol);
    EXPECT_NEAR(rm.x[sx::u], r.x[sx::u], vtol);
    EXPECT_NEAR(rm.x[sx::v], -r.x[sx::v], vtol);
    EXPECT_NEAR(rm.x[sx::w], r.x[sx::w], vtol);
    EXPECT_NEAR(rm.x[sx::p], -r.x[sx::p], tol);
    EXPECT_NEAR(rm.x[sx::q], r.x[sx::q], tol);
    EXPECT_NEAR(rm.x[sx::r], -r.x[sx::r], tol);
    for (int k : {theta0, theta1s, theta1c, theta0_tr}) EXPECT_NEAR(rm.u[k], r.u[k], tol) << k;
    for (int i : {sx::beta0, sx::beta1c, sx::beta1s, sx::lambda0, sx::lambda1c, sx::lambda1s,
                  sx::lambda0_tr})
      EXPECT_NEAR(rm.x[i], r.x[i], tol) << model::kStateTable[static_cast<std::size_t>(i)].name;
  }
}

}  // namespace
}  // namespace heliwake::trim
