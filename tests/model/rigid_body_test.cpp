// Rigid-body part of evaluate() against classical mechanics: torque-free motion conserves the
// angular momentum (in inertial axes) and the kinetic energy; with gravity only, the body
// accelerations are Euler's and Newton's equations in body axes; the kinematics are the
// Euler-angle rates and the rotated velocity, checked against rotations built independently
// with Eigen::AngleAxis.
//
// The aerodynamics are removed by building, in code, a Bo105 copy whose rotor blades have zero
// chord, whose lifting surfaces have zero area, whose fuselage tables are zero and which has no
// drag items; the centre springs and the blade first moment are set to zero so that the flapping
// exerts no load on the body; the rotor and inflow states are held fixed during the integrations.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "model/evaluate.hpp"
#include "model/test_support.hpp"

namespace heliwake::model {
namespace {

using test::all_near_rel;
using test::near_rel;

Aircraft inert_aircraft() {
  Aircraft ac = test::load_bo105();
  for (RotorParams* r : {&ac.main_rotor, &ac.tail_rotor}) {
    r->chord = 0.0;
    r->hub_stiffness = 0.0;
    r->blade_first_moment = 0.0;
  }
  for (auto& s : ac.surfaces) s.area = 0.0;
  ac.drag_items.clear();
  for (auto& seg : ac.segments) seg.fit = FuselageFit{};  // no fuselage loads
  return ac;
}

Environment still_air() {
  Environment env;
  env.density_from_altitude = false;
  env.density_kg_m3 = 1.225;
  return env;
}

State derivative(const Aircraft& ac, const State& x) {
  return evaluate(ac, x, Controls::Zero(), still_air(), WakeActivation::off()).x_dot;
}

/// The rigid-body part of the derivative: the rotor and inflow states are held (their loads on
/// the body vanish identically here, so they cannot affect the body; holding them keeps the test
/// independent of the rotor-state dynamics).
State rigid_derivative(const Aircraft& ac, const State& x) {
  State xd = derivative(ac, x);
  for (int i : kRotorStates) xd[i] = 0.0;
  return xd;
}

State rk4_step(const Aircraft& ac, const State& x, double dt) {
  const State k1 = rigid_derivative(ac, x);
  const State k2 = rigid_derivative(ac, x + 0.5 * dt * k1);
  const State k3 = rigid_derivative(ac, x + 0.5 * dt * k2);
  const State k4 = rigid_derivative(ac, x + dt * k3);
  return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// R_EB (body -> NED) from Z-Y-X Euler angles, built from elementary rotations.
Mat3 body_to_earth(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
          Eigen::AngleAxisd(phi, Vec3::UnitX()))
      .toRotationMatrix();
}

TEST(RigidBody, AerodynamicsRemoved) {
  const Aircraft ac = inert_aircraft();
  State x = State::Zero();
  x[sx::u] = 40.0;
  x[sx::v] = -5.0;
  x[sx::w] = 3.0;
  x[sx::lambda0] = 0.05;
  Controls u = Controls::Zero();
  u[cu::theta0] = 0.2;
  const Evaluation ev = evaluate(ac, x, u, still_air(), WakeActivation::off());
  // Every component load vanishes exactly (zero chord, area and tables); only weight remains.
  for (const auto& c : ev.components) {
    EXPECT_EQ(c.loads.force_B.norm(), 0.0);
    EXPECT_EQ(c.loads.moment_B.norm(), 0.0);
  }
  EXPECT_TRUE(all_near_rel(ev.total.force_B, ev.gravity.force_B, 0.0, 0.0));
}

TEST(RigidBody, EarthToBodyIsTheZyxRotation) {
  for (const Vec3& e : {Vec3(0.3, -0.2, 1.1), Vec3(-1.2, 0.7, -2.5), Vec3(0.0, 1.3, 0.4)}) {
    const Mat3 R = earth_to_body(e.x(), e.y(), e.z());
    EXPECT_TRUE(all_near_rel(R, body_to_earth(e.x(), e.y(), e.z()).transpose(), 0.0, 1e-15));
  }
}

// Torque-free rotation (gravity acts at the cg): the angular momentum h_E = R_EB I ω is constant
// in inertial axes, its magnitude |I ω| and the kinetic energy ½ ωᵀ I ω too. The inertia tensor has
// the case's Ixz, so the motion is a genuine nutation about tilted principal axes.
TEST(RigidBody, TorqueFreeMotionConservesAngularMomentumAndEnergy) {
  const Aircraft ac = inert_aircraft();
  const Mat3& I = ac.inertia;
  ASSERT_NE(I(0, 2), 0.0);
  State x = State::Zero();
  x[sx::phi] = 0.1;
  x[sx::theta] = 0.05;
  x[sx::psi] = -0.3;
  // Near the minor principal axis (1, 0, 0.234) of the x-z block (stable nutation), so the Euler
  // angles stay away from theta = ±90°.
  x[sx::p] = 1.0;
  x[sx::q] = 0.1;
  x[sx::r] = 0.3;
  x[sx::u] = 10.0;
  x[sx::lambda0] = 0.02;
  auto h_E = [&](const State& s) {
    const Vec3 w(s[sx::p], s[sx::q], s[sx::r]);
    return Vec3(body_to_earth(s[sx::phi], s[sx::theta], s[sx::psi]) * (I * w));
  };
  auto energy = [&](const State& s) {
    const Vec3 w(s[sx::p], s[sx::q], s[sx::r]);
    return 0.5 * w.dot(I * w);
  };
  const Vec3 h0 = h_E(x);
  const double e0 = energy(x);
  const double dt = 2e-3;
  double max_theta = 0.0;
  for (int i = 0; i < 2500; ++i) {  // 5 s: ~1 roll revolution, several nutation periods
    x = rk4_step(ac, x, dt);
    max_theta = std::max(max_theta, std::abs(x[sx::theta]));
  }
  EXPECT_LT(max_theta, 0.5);
  // RK4 global error ~ (|ω| dt)⁴ |ω| t ≈ (2e-3)⁴·5 ≈ 1e-10 relative (it scales as dt⁴: 2.8e-11,
  // 1.7e-12, 1.1e-13 at dt = 8, 4, 2 ms for the momentum), rounding over 2500 steps ~1e-13.
  const double tol = 1e-10;
  const Vec3 w(x[sx::p], x[sx::q], x[sx::r]);
  EXPECT_TRUE(all_near_rel(h_E(x), h0, 0.0, tol * h0.norm())) << "angular momentum, inertial axes";
  EXPECT_TRUE(near_rel((I * w).norm(), h0.norm(), tol, 0.0)) << "|I omega|";
  EXPECT_TRUE(near_rel(energy(x), e0, tol, 0.0)) << "kinetic energy";
  // The rotation really evolved (otherwise the conservation would be trivial).
  EXPECT_GT((w - Vec3(1.0, 0.1, 0.3)).norm(), 0.05);
}

// With gravity only, at an arbitrary state: Newton and Euler in body axes,
//   v̇ = g (−sin θ, cos θ sin φ, cos θ cos φ) − ω × v,   I ω̇ = −ω × I ω,
// the position rate is R_EB v and the Euler angles obey d/dt R_BE = −[ω]× R_BE.
TEST(RigidBody, GravityOnlyAccelerationsAndKinematics) {
  const Aircraft ac = inert_aircraft();
  const double g = ac.gravity;
  ASSERT_DOUBLE_EQ(g, 9.80665);
  const std::vector<std::vector<double>> states{
      {0.2, -0.15, 0.7, 0.3, -0.2, 0.1, 45.0, -3.0, 4.0},
      {-0.6, 0.4, -2.0, -0.5, 0.25, 0.8, -5.0, 12.0, -7.0},
      {1.2, -1.1, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
  };
  for (const auto& s : states) {
    State x = State::Zero();
    for (int k = 0; k < 9; ++k) x[k] = s[static_cast<std::size_t>(k)];  // phi ... w
    x[sx::z] = -300.0;
    x[sx::lambda0] = 0.03;
    const double phi = x[sx::phi], theta = x[sx::theta], psi = x[sx::psi];
    const Vec3 w(x[sx::p], x[sx::q], x[sx::r]), v(x[sx::u], x[sx::v], x[sx::w]);
    const State xd = derivative(ac, x);
    const Vec3 v_dot = g * Vec3(-std::sin(theta), std::cos(theta) * std::sin(phi),
                                std::cos(theta) * std::cos(phi)) -
                       w.cross(v);
    const Vec3 w_dot = ac.inertia.inverse() * (-w.cross(ac.inertia * w));
    const Mat3 R_EB = body_to_earth(phi, theta, psi);
    // Rounding of O(1-100) quantities: 1e-12 relative, floor 1e-12 (absolute, SI units).
    EXPECT_TRUE(all_near_rel(xd.segment<3>(sx::u), v_dot, 1e-12, 1e-12)) << "translational";
    EXPECT_TRUE(all_near_rel(xd.segment<3>(sx::p), w_dot, 1e-12, 1e-12)) << "rotational";
    EXPECT_TRUE(all_near_rel(xd.segment<3>(sx::x), R_EB * v, 1e-12, 1e-12)) << "position";
    // Euler rates: the derivative of R_BE along (φ̇, θ̇, ψ̇), by central differences, must be
    // −[ω]× R_BE. Truncation h² ~ 1e-10, rounding eps/h ~ 1e-11.
    const double h = 1e-5;
    const Vec3 e(phi, theta, psi), e_dot(xd[sx::phi], xd[sx::theta], xd[sx::psi]);
    const Vec3 ep = e + h * e_dot, em = e - h * e_dot;
    const Mat3 dR =
        (earth_to_body(ep.x(), ep.y(), ep.z()) - earth_to_body(em.x(), em.y(), em.z())) / (2 * h);
    Mat3 W;
    W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    EXPECT_TRUE(all_near_rel(dR, -W * earth_to_body(phi, theta, psi), 0.0, 1e-8)) << "Euler rates";
  }
}

// Free fall from rest, level: w = g t, z = z0 + g t²/2 (RK4 integrates polynomials of degree ≤ 4
// exactly, so only rounding remains).
TEST(RigidBody, FreeFallFromRest) {
  const Aircraft ac = inert_aircraft();
  State x = State::Zero();
  x[sx::z] = -1000.0;
  x[sx::lambda0] = 0.01;
  const double dt = 0.01, t = 3.0;
  for (int i = 0; i < 300; ++i) x = rk4_step(ac, x, dt);
  const double g = ac.gravity;
  EXPECT_TRUE(near_rel(x[sx::w], g * t, 1e-12, 0.0));
  EXPECT_TRUE(near_rel(x[sx::z], -1000.0 + 0.5 * g * t * t, 1e-12, 0.0));
  EXPECT_EQ(x[sx::u], 0.0);
  EXPECT_EQ(x[sx::v], 0.0);
  EXPECT_EQ(x[sx::q], 0.0);
}

}  // namespace
}  // namespace heliwake::model
