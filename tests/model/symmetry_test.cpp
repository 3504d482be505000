// Mirror symmetry of the model: mirrored(ac) is the reflection of the aircraft in its x-z plane
// (S = diag(1, -1, 1); the rotors turn the other way). Reflecting the state — polar lateral
// quantities v, y, the axial rates p, r and the angles phi, psi change sign — must reflect the
// derivatives in the same way. The rotor states are expressed in each rotor's own azimuth
// (measured from the tail in its direction of rotation), so the mirror image of a blade motion
// has the same multi-blade coordinates, and the rotor-azimuth controls theta1s, theta1c are the
// same numbers too: only their meaning in body axes is reflected (see trim_test for the trims).

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "model/evaluate.hpp"
#include "model/test_support.hpp"

namespace heliwake::model {
namespace {

constexpr std::array<int, 6> kLateral{sx::phi, sx::psi, sx::p, sx::r, sx::v, sx::y};

State mirror_state(State x) {
  for (int i : kLateral) x[i] = -x[i];
  return x;
}

Environment mirror_env(Environment e) {
  e.wind_E.y() = -e.wind_E.y();
  e.wind_B.y() = -e.wind_B.y();
  return e;
}

// Rounding only: both evaluations perform the same operations on numbers that differ at most in
// sign (the mirrored fuselage cubics in beta, odd terms kept and even ones negated, evaluate to
// the negated values exactly), except the trigonometry of negated angles. 1e-12 of the largest
// derivative magnitude in the block (flap accelerations ~1e2-1e3) is still far above that.
constexpr double kSymmetryRel = 1e-12;

void expect_mirrored(const State& xd, const State& xd_m, const std::string& what) {
  const double scale = xd.cwiseAbs().maxCoeff();
  for (int i = 0; i < kStateCount; ++i) {
    bool lateral = false;
    for (int k : kLateral) lateral = lateral || k == i;
    const double expected = lateral ? -xd[i] : xd[i];
    EXPECT_TRUE(test::near_rel(xd_m[i], expected, kSymmetryRel, kSymmetryRel * scale))
        << what << ": d/dt " << kStateTable[static_cast<std::size_t>(i)].name
        << (lateral ? " (lateral: negated)" : " (equal)");
  }
}

TEST(Symmetry, MirroredAircraftHasMirroredDerivatives) {
  const Aircraft ac = test::load_bo105();
  const Aircraft mac = mirrored(ac);
  std::mt19937 rng(20240611);
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int n = 0; n < 12; ++n) {
    State x = State::Zero();
    x[sx::phi] = uni(-0.4, 0.4);
    x[sx::theta] = uni(-0.3, 0.3);
    x[sx::psi] = uni(-3.0, 3.0);
    x[sx::p] = uni(-0.5, 0.5);
    x[sx::q] = uni(-0.5, 0.5);
    x[sx::r] = uni(-0.5, 0.5);
    // Hover, low speed and forward flight up to 140 kt, with sideslip and vertical speed.
    x[sx::u] = n < 3 ? uni(-2.0, 2.0) : uni(5.0, 72.0);
    x[sx::v] = n % 2 == 0 ? uni(-15.0, 15.0) : uni(-2.0, 2.0);
    x[sx::w] = uni(-6.0, 6.0);
    x[sx::x] = uni(-100.0, 100.0);
    x[sx::y] = uni(-100.0, 100.0);
    x[sx::z] = uni(-800.0, 0.0);
    x[sx::beta0] = uni(-0.02, 0.08);
    x[sx::beta1c] = uni(-0.05, 0.05);
    x[sx::beta1s] = uni(-0.05, 0.05);
    x[sx::beta0_dot] = uni(-0.5, 0.5);
    x[sx::beta1c_dot] = uni(-0.5, 0.5);
    x[sx::beta1s_dot] = uni(-0.5, 0.5);
    x[sx::lambda0] = uni(0.005, 0.07);
    x[sx::lambda1c] = uni(-0.03, 0.03);
    x[sx::lambda1s] = uni(-0.03, 0.03);
    x[sx::lambda0_tr] = uni(0.01, 0.1);
    Controls u;
    u[cu::theta0] = uni(0.1, 0.3);
    u[cu::theta1s] = uni(-0.15, 0.1);
    u[cu::theta1c] = uni(-0.08, 0.08);
    u[cu::theta0_tr] = uni(-0.05, 0.25);
    Environment env;
    if (n % 3 == 2) env.wind_E = Vec3(uni(-8, 8), uni(-8, 8), uni(-2, 2));
    SCOPED_TRACE("state " + std::to_string(n));
    const Evaluation ev = evaluate(ac, x, u, env, WakeActivation::off());
    const Evaluation ev_m =
        evaluate(mac, mirror_state(x), u, mirror_env(env), WakeActivation::off());
    expect_mirrored(ev.x_dot, ev_m.x_dot, "state " + std::to_string(n));
    // Loads reflect too: forces as polar vectors, moments as axial vectors.
    const Vec3 F = ev.total.force_B, M = ev.total.moment_B;
    const double fs = F.norm(), ms = M.norm();
    EXPECT_TRUE(test::all_near_rel(ev_m.total.force_B, Vec3(F.x(), -F.y(), F.z()), kSymmetryRel,
                                   kSymmetryRel * fs));
    EXPECT_TRUE(test::all_near_rel(ev_m.total.moment_B, Vec3(-M.x(), M.y(), -M.z()), kSymmetryRel,
                                   kSymmetryRel * ms));
    EXPECT_TRUE(
        test::near_rel(ev_m.main_rotor.thrust_n, ev.main_rotor.thrust_n, kSymmetryRel, 0.0));
    EXPECT_TRUE(
        test::near_rel(ev_m.tail_rotor.thrust_n, ev.tail_rotor.thrust_n, kSymmetryRel, 1e-9));
    // With the wake interference on (the meshes are reflected too), the same holds.
    const State xd_w = evaluate(ac, x, u, env, WakeActivation::all()).x_dot;
    const State xd_wm =
        evaluate(mac, mirror_state(x), u, mirror_env(env), WakeActivation::all()).x_dot;
    expect_mirrored(xd_w, xd_wm, "wake on, state " + std::to_string(n));
  }
}

// The mirror of the mirror is the original aircraft.
TEST(Symmetry, MirrorIsAnInvolution) {
  const Aircraft ac = test::load_bo105();
  const Aircraft back = mirrored(mirrored(ac));
  State x = State::Zero();
  x[sx::phi] = 0.1;
  x[sx::theta] = 0.05;
  x[sx::r] = 0.2;
  x[sx::u] = 30.0;
  x[sx::v] = 4.0;
  x[sx::beta0] = 0.04;
  x[sx::lambda0] = 0.03;
  x[sx::lambda0_tr] = 0.05;
  Controls u(0.2, -0.03, 0.01, 0.1);
  const State a = evaluate(ac, x, u, Environment{}, WakeActivation::off()).x_dot;
  const State b = evaluate(back, x, u, Environment{}, WakeActivation::off()).x_dot;
  EXPECT_TRUE(test::all_near_rel(b, a, kSymmetryRel, kSymmetryRel * a.cwiseAbs().maxCoeff()));
}

// The loader's clockwise path against the mirror: the Puma (main rotor clockwise from above,
// tail-rotor thrust and fin side force to the left) written as its own mirror image in JSON
// (anticlockwise, thrust and side force to the right, every y coordinate negated; its fuselage
// fits' lateral channels are odd in beta, so their coefficients stay) must load to exactly
// mirrored(puma): the same aircraft reached by two routes. Compared through evaluate() at random
// states, wake off and on, to rounding (kSymmetryRel as above).
TEST(Symmetry, ClockwisePumaIsTheMirrorImageOfItsAnticlockwiseJsonMirror) {
  const std::string path = test::source_path("cases/puma.json");
  const Aircraft puma = load_case(path);
  const Aircraft mirror_of_loaded = mirrored(puma);
  nlohmann::json j;
  std::ifstream(path) >> j;
  ASSERT_EQ(j["main_rotor"]["rotation"], "clockwise_from_above");
  ASSERT_EQ(j["tail_rotor"]["thrust_direction"], "left");
  ASSERT_EQ(j["vertical_fin"]["side_force_direction"], "left");
  for (const char* fit : {"y_force_n", "roll_moment_n_m", "yaw_moment_n_m"}) {
    const auto c = j["fuselage"][fit].get<std::vector<double>>();
    ASSERT_EQ(c[0], 0.0) << fit << ": even terms must vanish for the coefficients to stay";
    ASSERT_EQ(c[2], 0.0) << fit;
  }
  j["main_rotor"]["rotation"] = "anticlockwise_from_above";
  j["tail_rotor"]["thrust_direction"] = "right";
  j["vertical_fin"]["side_force_direction"] = "right";
  auto flip = [](nlohmann::json& p) { p[1] = -p[1].get<double>(); };
  for (const char* g : {"main_rotor", "tail_rotor"}) flip(j[g]["hub_position_m"]);
  for (const char* g : {"horizontal_tail", "vertical_fin"}) flip(j[g]["reference_point_m"]);
  for (auto& [name, seg] : j["fuselage"]["segments"].items())
    if (seg.is_object()) flip(seg["reference_point_m"]);
  for (auto& [name, surface] : j["wake"]["surfaces"].items())
    for (auto& p : surface["outline_m"]) flip(p);
  const auto mirror_path = std::filesystem::temp_directory_path() / "heliwake_puma_mirror.json";
  std::ofstream(mirror_path) << j.dump();
  const Aircraft from_json = load_case(mirror_path.string());

  std::mt19937 rng(20261222);
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int n = 0; n < 8; ++n) {
    State x = State::Zero();
    x[sx::phi] = uni(-0.3, 0.3);
    x[sx::theta] = uni(-0.2, 0.2);
    x[sx::p] = uni(-0.3, 0.3);
    x[sx::q] = uni(-0.3, 0.3);
    x[sx::r] = uni(-0.3, 0.3);
    x[sx::u] = n < 2 ? uni(-2.0, 2.0) : uni(5.0, 72.0);
    x[sx::v] = uni(-8.0, 8.0);
    x[sx::w] = uni(-5.0, 5.0);
    x[sx::beta0] = uni(0.0, 0.08);
    x[sx::beta1c] = uni(-0.05, 0.05);
    x[sx::beta1s] = uni(-0.05, 0.05);
    x[sx::lambda0] = uni(0.005, 0.06);
    x[sx::lambda1c] = uni(-0.02, 0.02);
    x[sx::lambda1s] = uni(-0.02, 0.02);
    x[sx::lambda0_tr] = uni(0.01, 0.1);
    Controls u;
    u[cu::theta0] = uni(0.15, 0.3);
    u[cu::theta1s] = uni(-0.1, 0.08);
    u[cu::theta1c] = uni(-0.05, 0.05);
    u[cu::theta0_tr] = uni(0.0, 0.2);
    SCOPED_TRACE("state " + std::to_string(n));
    for (const auto& wake : {WakeActivation::off(), WakeActivation::all()}) {
      const State a = evaluate(mirror_of_loaded, x, u, Environment{}, wake).x_dot;
      const State b = evaluate(from_json, x, u, Environment{}, wake).x_dot;
      EXPECT_TRUE(test::all_near_rel(b, a, kSymmetryRel, kSymmetryRel * a.cwiseAbs().maxCoeff()))
          << (wake.a[0] > 0 ? "wake on" : "wake off");
    }
  }
}

}  // namespace
}  // namespace heliwake::model
