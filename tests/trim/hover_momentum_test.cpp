// Hover trim of a simplified Bo105 and Puma (no fuselage, no tail surfaces) against momentum theory
// and the closed-form coning (issue: "hover trim of a simplified case matches momentum theory and
// the closed-form flapping"). The Puma's rotor turns clockwise: the same closed forms hold for its
// mirrored hub frame.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/case_loader.hpp"
#include "trim/trim.hpp"

namespace {

using namespace heliwake;

model::Aircraft rotors_only(const std::string& name) {
  model::Aircraft ac =
      model::load_case(std::string(HELIWAKE_SOURCE_DIR) + "/cases/" + name + ".json");
  for (auto& seg : ac.segments) seg.fit = model::FuselageFit{};  // no fuselage loads
  for (auto& s : ac.surfaces) s.area = 0.0;
  ac.drag_items.clear();
  // Momentum theory itself (kappa = 1); the case's kappa has its own tests
  // (tests/model/hover_performance_test.cpp, tests/trim/altitude_test.cpp).
  ac.main_rotor.induced_power_factor = 1.0;
  return ac;
}

void expect_momentum_theory_and_closed_form_coning(const std::string& name) {
  SCOPED_TRACE(name);
  const model::Aircraft ac = rotors_only(name);
  trim::Trimmer trimmer(ac);
  const trim::TrimResult r = trimmer.solve(trim::FlightCondition{}, model::WakeActivation::off());
  ASSERT_TRUE(r.converged) << r.message;
  const auto& mr = ac.main_rotor;
  const double rho = r.evaluation.density;
  const double T = r.evaluation.main_rotor.thrust_n;
  const double ct = T / (rho * mr.disc_area * mr.tip_speed * mr.tip_speed);

  // Vertical force balance: only the rotors carry the weight (tail-rotor thrust is horizontal);
  // the shaft-axis thrust differs from the weight by the tilt (cos ~ 1 - 2e-3) and the in-plane
  // hub force's share of the vertical: within 0.5 %.
  EXPECT_NEAR(T / (ac.mass * ac.gravity), 1.0, 5e-3);

  // Pitt-Peters in hover is momentum theory: lambda0 = sqrt(C_T / 2) (steady mean row with
  // V_T = lambda0; the trim residual 1e-9 bounds the error).
  EXPECT_NEAR(r.x[model::sx::lambda0], std::sqrt(ct / 2.0), 1e-8);

  // Induced power is at least the ideal T^1.5 / sqrt(2 rho A); with profile power from the drag
  // polar the total stays within 40 % above it at this C_T/sigma (FM ~ 0.7 typical).
  const double p_ideal = std::pow(T, 1.5) / std::sqrt(2.0 * rho * mr.disc_area);
  const double p = r.evaluation.main_rotor.power_w;
  EXPECT_GT(p, p_ideal);
  EXPECT_LT(p, 1.4 * p_ideal);
  const double figure_of_merit = p_ideal / p;
  EXPECT_GT(figure_of_merit, 0.6);

  // Closed-form coning (methods §4.3, uniform inflow, centre spring, rigid blade, lift inboard
  // of the tip-loss radius B): lambda_beta^2 beta0 = (gamma/8)[theta0 B^4 + 4/5 theta_tw B^5
  // - 4/3 lambda0 B^3] - S_beta g/(I_beta Omega^2) (blade weight, 1.5e-3 rad). The exact element
  // model (full inflow angle, drag) differs from the small-angle closed form by ~1 %: 3 %.
  const double B = mr.tip_loss, l0 = r.x[model::sx::lambda0];
  const double theta0 = r.u[model::cu::theta0];
  const double weight_term =
      mr.blade_first_moment * ac.gravity / (mr.flap_inertia * mr.omega * mr.omega);
  const double beta0_cf = (mr.lock_number / 8.0 *
                               (theta0 * std::pow(B, 4) + 0.8 * mr.twist * std::pow(B, 5) -
                                4.0 / 3.0 * l0 * std::pow(B, 3)) -
                           weight_term) /
                          mr.lambda_beta_sq;
  EXPECT_NEAR(r.x[model::sx::beta0], beta0_cf, 0.03 * std::abs(beta0_cf));

  // Closed-form collective from C_T = (a sigma/2)[theta0 B^3/3 + theta_tw B^4/4 - lambda0 B^2/2]:
  // same small-angle approximation, 3 %.
  const double theta0_cf = (2.0 * ct / (mr.lift_slope * mr.solidity) + l0 * B * B / 2.0 -
                            mr.twist * std::pow(B, 4) / 4.0) *
                           3.0 / std::pow(B, 3);
  EXPECT_NEAR(theta0, theta0_cf, 0.03 * theta0_cf);
}

TEST(HoverMomentumTheory, TrimMatchesMomentumTheoryAndClosedFormConing) {
  expect_momentum_theory_and_closed_form_coning("bo105");
}

TEST(HoverMomentumTheory, PumaTrimMatchesMomentumTheoryAndClosedFormConing) {
  expect_momentum_theory_and_closed_form_coning("puma");
}

}  // namespace
