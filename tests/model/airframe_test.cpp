// Airframe loads against independent references: inside the fit range the three fuselage
// segments must add up to Padfield's whole-body cubic fits (coefficients read from the case
// file itself, not from the compiled tables), with the interpolation error of the tables bounded
// by the fits' curvature; over the whole sphere of flow directions the tables are continuous
// (periodic in alpha, single-valued at the beta = ±90° poles); the lifting surfaces obey the
// flat-plate normal-force limit at 90° and thin-aerofoil lift in the attached range; the Lynx
// case's fuselage reproduces the wind-tunnel table it was fitted to.

#include "model/airframe.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "model/test_support.hpp"

namespace heliwake::model {
namespace {

using test::kDeg;
using test::near_rel;

/// The Padfield fits as written in cases/bo105.json.
struct Fits {
  double v_ref, rho_ref, fit_range_deg;
  std::array<std::vector<double>, 6> c;  // X(a) Y(b) Z(a) L(b) M(a) N(b): constant .. cubic
  std::array<bool, 6> in_alpha{true, false, true, false, true, false};
  double value(int ch, double a, double b) const {
    const auto& k = c[static_cast<std::size_t>(ch)];
    const double s = in_alpha[static_cast<std::size_t>(ch)] ? a : b;
    return k[0] + s * (k[1] + s * (k[2] + s * k[3]));
  }
};

Fits read_fits() {
  std::ifstream in(test::source_path("cases/bo105.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& f = j.at("fuselage");
  Fits fits;
  fits.v_ref = f.at("reference_speed_m_s").get<double>();
  fits.rho_ref = f.at("reference_density_kg_m3").get<double>();
  fits.fit_range_deg = f.at("fit_range_deg").get<double>();
  const std::array<const char*, 6> keys{"x_force_n",       "y_force_n",        "z_force_n",
                                        "roll_moment_n_m", "pitch_moment_n_m", "yaw_moment_n_m"};
  for (std::size_t i = 0; i < 6; ++i) fits.c[i] = f.at(keys[i]).get<std::vector<double>>();
  return fits;
}

/// Velocity through the air with flow angles (alpha, beta) as flow_angles() defines them.
Vec3 velocity(double speed, double alpha, double beta) {
  return speed *
         Vec3(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
}

/// Whole-fuselage loads (sum of the segments, moments about the cg), all segments in the same
/// flow (no rotation), as [X Y Z L M N].
std::array<double, 6> fuselage(const Aircraft& ac, const Vec3& v, double rho) {
  Loads sum;
  for (const BodySegment& s : ac.segments) sum += segment_loads(s, v, rho);
  return {sum.force_B.x(),  sum.force_B.y(),  sum.force_B.z(),
          sum.moment_B.x(), sum.moment_B.y(), sum.moment_B.z()};
}

const std::array<const char*, 6> kChannel{"X", "Y", "Z", "L", "M", "N"};

TEST(Airframe, FlowAnglesRoundTrip) {
  for (double a : {-170.0, -45.0, 0.0, 12.0, 95.0}) {
    for (double b : {-80.0, -10.0, 0.0, 33.0}) {
      const FlowAngles f = flow_angles(velocity(25.0, a * kDeg, b * kDeg));
      EXPECT_NEAR(f.alpha, a * kDeg, 1e-14);
      EXPECT_NEAR(f.beta, b * kDeg, 1e-14);
      EXPECT_NEAR(f.speed, 25.0, 1e-13);
    }
  }
}

// Inside the fit range the segments reproduce the fits exactly (to rounding: 1e-9 relative, floor
// 1e-9 N or N m on loads of 1e1-1e4), at every angle: the model evaluates the polynomials, it
// does not sample them. The angles step by 0.37° so that most fall between whole degrees, where a
// 1° table with linear interpolation would be off by up to h²/8 max|f''| (~0.4 N in X).
TEST(Airframe, SegmentsSumToPadfieldFitsInsideFitRange) {
  const Aircraft ac = test::load_bo105();
  const Fits fits = read_fits();
  for (double ad = -fits.fit_range_deg + 0.01; ad < fits.fit_range_deg; ad += 0.37) {
    for (double bd = -fits.fit_range_deg + 0.01; bd < fits.fit_range_deg; bd += 1.73) {
      const double a = ad * kDeg, b = bd * kDeg;
      // At the fits' own reference speed and density the loads are the fit values in N, N m.
      const auto l = fuselage(ac, velocity(fits.v_ref, a, b), fits.rho_ref);
      for (int ch = 0; ch < 6; ++ch)
        EXPECT_TRUE(near_rel(l[static_cast<std::size_t>(ch)], fits.value(ch, a, b), 1e-9, 1e-9))
            << kChannel[static_cast<std::size_t>(ch)] << " at alpha " << ad << ", beta " << bd;
    }
  }
  // Dynamic-pressure scaling: twice the speed, four times the loads; other density, in proportion.
  const auto l1 = fuselage(ac, velocity(fits.v_ref, 7 * kDeg, -3 * kDeg), fits.rho_ref);
  const auto l2 = fuselage(ac, velocity(2 * fits.v_ref, 7 * kDeg, -3 * kDeg), 0.9 * fits.rho_ref);
  for (std::size_t ch = 0; ch < 6; ++ch) EXPECT_TRUE(near_rel(l2[ch], 3.6 * l1[ch], 1e-12, 1e-9));
}

// Beyond the fit range (blend to the cross-flow model, then cross-flow alone) the loads must be
// continuous everywhere, including the periodic seam alpha = ±180° and the beta poles. Sampling
// each channel finely (step 0.07°) along lines of constant beta and of constant alpha, no
// difference may exceed twice the largest slope seen at the 1° scale times the step: a jump J
// anywhere would show as a fine difference ~J against a 1° slope ~J/1°. The largest slope is
// itself bounded by the smoothness of the data: a 1° change may not exceed 15 % of the channel's
// full range (the blend spreads the fit-to-cross-flow change over 15°).
TEST(Airframe, LoadsContinuousOverAllFlowDirections) {
  const Aircraft ac = test::load_bo105();
  const double V = 30.0, rho = 1.225;
  const double fine = 0.07 * kDeg, coarse = 1.0 * kDeg;
  auto check_line = [&](auto point, double lo, double hi, const std::string& what) {
    // Coarse pass: slope scale and range per channel.
    std::array<double, 6> slope{}, vmin, vmax;
    vmin.fill(1e300);
    vmax.fill(-1e300);
    auto prev = fuselage(ac, point(lo), rho);
    for (double s = lo + coarse; s <= hi + 1e-12; s += coarse) {
      const auto cur = fuselage(ac, point(s), rho);
      for (std::size_t ch = 0; ch < 6; ++ch) {
        slope[ch] = std::max(slope[ch], std::abs(cur[ch] - prev[ch]) / coarse);
        vmin[ch] = std::min(vmin[ch], cur[ch]);
        vmax[ch] = std::max(vmax[ch], cur[ch]);
      }
      prev = cur;
    }
    for (std::size_t ch = 0; ch < 6; ++ch)
      EXPECT_LE(slope[ch] * coarse, 0.15 * (vmax[ch] - vmin[ch]) + 1e-9)
          << what << " " << kChannel[ch];
    // Fine pass.
    prev = fuselage(ac, point(lo), rho);
    for (double s = lo + fine; s <= hi + 1e-12; s += fine) {
      const auto cur = fuselage(ac, point(s), rho);
      for (std::size_t ch = 0; ch < 6; ++ch)
        EXPECT_LE(std::abs(cur[ch] - prev[ch]), 2.0 * slope[ch] * fine + 1e-9)
            << what << " " << kChannel[ch] << " at " << s / kDeg << " deg";
      prev = cur;
    }
  };
  for (double bd : {-89.0, -60.0, -25.0, -5.0, 0.0, 17.0, 40.0, 75.0}) {
    // alpha over more than a full turn: crosses the ±180° seam twice.
    check_line([&](double a) { return velocity(V, a, bd * kDeg); }, -200 * kDeg, 200 * kDeg,
               "alpha line at beta " + std::to_string(bd));
  }
  for (double ad : {-179.0, -120.0, -30.0, 0.0, 10.0, 45.0, 90.0, 150.0}) {
    check_line([&](double b) { return velocity(V, ad * kDeg, b); }, -90 * kDeg, 90 * kDeg,
               "beta line at alpha " + std::to_string(ad));
  }
  // The poles: pure side flow is one direction whatever alpha says.
  for (double bp : {-90.0, 90.0}) {
    const auto ref = fuselage(ac, velocity(V, 0.0, bp * kDeg), rho);
    for (double ad = -180.0; ad < 180.0; ad += 15.0) {
      const auto l = fuselage(ac, velocity(V, ad * kDeg, bp * kDeg), rho);
      for (std::size_t ch = 0; ch < 6; ++ch)
        EXPECT_NEAR(l[ch], ref[ch], 1e-9 * (1.0 + std::abs(ref[ch])))
            << "pole " << bp << " " << kChannel[ch];
    }
  }
}

// Flat-plate limit: a lifting surface with the flow along its normal (alpha = ±90°) carries the
// normal force ½ρV²S·C_N (C_N = the case's flat_plate_normal_coefficient: 1.2 for both tail
// surfaces), opposing the motion, and no chordwise force.
TEST(Airframe, LiftingSurfaceFlatPlateNormalForceAt90Degrees) {
  const Aircraft ac = test::load_bo105();
  const double V = 20.0, rho = 1.225, q = 0.5 * rho * V * V, cn = 1.2;
  for (const LiftingSurface& s : ac.surfaces) {
    for (double sign : {1.0, -1.0}) {
      const Vec3 v_B = s.R_SB.transpose() * Vec3(0.0, 0.0, sign * V);  // along the normal z_S
      const Loads l = surface_loads(s, v_B, rho);
      const Vec3 f_S = s.R_SB * l.force_B;
      SCOPED_TRACE(std::string(kComponentNames[static_cast<std::size_t>(s.id)]) +
                   (sign > 0 ? " alpha = +90" : " alpha = -90"));
      EXPECT_TRUE(near_rel(-sign * f_S.z(), q * s.area * cn, 1e-9, 0.0)) << "normal force";
      EXPECT_NEAR(f_S.x(), 0.0, 1e-9 * q * s.area) << "chordwise force";
      EXPECT_NEAR(f_S.y(), 0.0, 1e-12) << "spanwise force";
      EXPECT_TRUE(test::all_near_rel(l.moment_B, Vec3(s.ref_B.cross(l.force_B)), 1e-12, 1e-9));
    }
  }
}

// Attached flow: lift ½ρV²S a α perpendicular to the flow (exact: the table is linear in α in the
// attached range and linear interpolation reproduces it), drag ½ρV²S (δ0 + δ2 α²) along it (the
// 0.5° table's interpolation error is h²/8·2δ2 ≈ 1.6e-5 in the coefficient).
TEST(Airframe, LiftingSurfaceAttachedFlow) {
  const Aircraft ac = test::load_bo105();
  const double V = 40.0, rho = 1.225, q = 0.5 * rho * V * V;
  const std::array<double, 2> slope{3.262, 2.704};  // case: horizontal tail, vertical fin
  for (std::size_t k = 0; k < 2; ++k) {
    const LiftingSurface& s = ac.surfaces[k];
    for (double ad : {-9.3, -2.0, 0.7, 5.0, 12.0}) {
      const double a = ad * kDeg;
      const Vec3 v_S(V * std::cos(a), 0.0, V * std::sin(a));
      const Loads l = surface_loads(s, s.R_SB.transpose() * v_S, rho);
      const Vec3 f_S = s.R_SB * l.force_B;
      const Vec3 e_drag = -v_S.normalized();
      const Vec3 e_lift(std::sin(a), 0.0, -std::cos(a));  // ⟂ flow, "up" (−z_S) at α = 0
      EXPECT_TRUE(near_rel(f_S.dot(e_lift), q * s.area * slope[k] * a, 1e-9, 1e-9)) << ad;
      EXPECT_NEAR(f_S.dot(e_drag) / (q * s.area), 0.01 + 0.85 * a * a, 2e-5) << ad;
    }
  }
}

// The Lynx case's X, Z and M fits against the wind-tunnel table they were made from (NASA
// TM-104000 tail off, data/lynx_tm104000_fuselage.json, ft² and ft³ in wind axes), converted
// here independently of the case file: ft → m, wind → body axes with the flow direction
// (cos α, 0, sin α) (lift ⟂ flow, up at α = 0; drag along −flow), the moment moved from the data's
// reference point to the cg. At every tabulated α inside the fit range the loaded aircraft (sum
// of the segments, uniform flow, β = 0) must be within the cubic's largest least-squares residual
// of the table (0.027 and 0.035 m² for X and Z, 0.115 m³ for M; scripts/lynx_fuselage_fit.py),
// rounded up to 0.04 m² and 0.12 m³. What this rejects: wind-axis forces taken as body axes (X
// off by 0.31 m² at 18°, 0.45 m² at −18°), ft² or ft³ taken as m² or m³, a sign error, the moment
// left about the reference point (0.41 m³ at −18°) or the former Bo105-scaled fit (pitch slope
// 45.8 against 17.6 m³/rad).
TEST(Airframe, LynxFuselageReproducesTheTm104000TailOffTable) {
  const Aircraft ac = load_case(test::source_path("cases/lynx.json"));
  std::ifstream in_case(test::source_path("cases/lynx.json"));
  const nlohmann::json fus = nlohmann::json::parse(in_case).at("fuselage");
  std::ifstream in_data(test::source_path("data/lynx_tm104000_fuselage.json"));
  const nlohmann::json data = nlohmann::json::parse(in_data);
  const nlohmann::json& t = data.at("tail_off");
  const auto ref = data.at("moment_reference").at("point_m").get<std::vector<double>>();
  const double v = fus.at("reference_speed_m_s").get<double>();
  const double rho = fus.at("reference_density_kg_m3").get<double>();
  const double range = fus.at("fit_range_deg").get<double>();
  const double q = 0.5 * rho * v * v, ft2 = 0.09290304, ft3 = 0.0283168466;
  const auto alpha = t.at("alpha_deg").get<std::vector<double>>();
  const auto lift = t.at("lift_ft2").get<std::vector<double>>();
  const auto drag = t.at("drag_ft2").get<std::vector<double>>();
  const auto pitch = t.at("pitch_moment_ft3").get<std::vector<double>>();
  ASSERT_EQ(alpha.size(), 15u);
  int compared = 0;
  for (std::size_t k = 0; k < alpha.size(); ++k) {
    if (std::abs(alpha[k]) > range) continue;
    const double a = alpha[k] * kDeg, L = lift[k] * ft2, D = drag[k] * ft2;
    const double X = L * std::sin(a) - D * std::cos(a), Z = -L * std::cos(a) - D * std::sin(a);
    const double M = pitch[k] * ft3 + ref[2] * X - ref[0] * Z;
    const auto l = fuselage(ac, velocity(v, a, 0.0), rho);
    EXPECT_NEAR(l[0] / q, X, 0.04) << "X/q (m^2) at alpha " << alpha[k];
    EXPECT_NEAR(l[2] / q, Z, 0.04) << "Z/q (m^2) at alpha " << alpha[k];
    EXPECT_NEAR(l[4] / q, M, 0.12) << "M/q (m^3) at alpha " << alpha[k];
    ++compared;
  }
  EXPECT_EQ(compared, 13);  // -18 .. 18 deg inside the 20 deg fit range
}

}  // namespace
}  // namespace heliwake::model
