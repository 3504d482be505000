// Closed-form checks of the derivative breakdown (linearize/helicopter.hpp DerivativeBreakdown,
// docs/linearization.md §5.2) in the linear-aerodynamics limit, wake off:
//   * the fuselage parts against the chain rule of the case's fit polynomials,
//     load = rho V^2 / (rho_ref V_ref^2) P(alpha_f or beta_f);
//   * the horizontal-tail and fin parts against flat-plate lift and drag of a surface with the
//     case's lift slope, drag polar and incidence in the trim local flow (omega x r for rates);
//   * the tail-rotor part plus the tail-rotor-inflow condensation against quasi-steady momentum
//     theory with linear blade-element thrust, uniform inflow and rigid blades (the classical
//     integrals, e.g. Padfield, Helicopter Flight Dynamics, 2nd ed., 2007, Ch. 3 for the thrust
//     and Ch. 4 for the hover heave damping 2 a0 s lambda0 / (16 lambda0 + a0 s)).
// Every closed form is derived and written out here from the case file's numbers, not taken
// from the model. CF_VERBOSE=1 prints every compared entry (model, closed form, difference).
//
// The aircraft is a copy of cases/bo105_helisim.json (the whole fuselage fit at the cg) changed
// only where the closed forms need it, each stated where it is made (cf_modified_helisim). The
// linearization uses central differences (step 1e-3 of the default amplitudes) so that each
// part is the tangent at the trim point, not the region slope over the amplitude ladder.
//
// The parts are body accelerations; with the blade first moment set to zero the coupled mass
// matrix's body rows are diag(m, m, m, I) (model/evaluate.cpp), so m times a part's u', v', w'
// rows and the inertia tensor times its p', q', r' rows are exactly the component's force and
// moment derivatives, which is what the closed forms give.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "linearize/helicopter.hpp"
#include "model/case_loader.hpp"
#include "model/units.hpp"

namespace {

namespace cfl = heliwake::linearize;
namespace cfm = heliwake::model;
namespace cft = heliwake::trim;
using heliwake::kDeg;
using heliwake::kKnot;
using heliwake::kPi;
using CfVec3 = Eigen::Vector3d;
using CfMat3 = Eigen::Matrix3d;
using CfJson = nlohmann::json;

/// Paper-order index of a body state in the reduced model and its breakdown.
enum : int { cf_phi, cf_theta, cf_p, cf_q, cf_r, cf_u, cf_v, cf_w };

/// Central-difference truncation and rounding: the step is 1e-3 of the amplitude (1e-3 m/s,
/// 0.005 deg/s, 2e-6 in lambda0_tr), so the O(h^2) truncation is ~(h/V)^2 ~ 1e-9 of a derivative
/// and the rounding eps |load| / h ~ 1e-11 of it; 1e-7 of the largest entry compared leaves
/// margin without hiding a modelling difference (measured: docs/linearization.md §5.2).
constexpr double kCfDifferenceTol = 1e-7;

CfJson cf_read_json(const std::string& path) {
  std::ifstream in(path);
  return CfJson::parse(in);
}

/// Writes `doc` to a per-process temporary file (ctest runs the tests of one binary in
/// parallel processes), compiles it and removes the file.
cfm::Aircraft cf_compile(const CfJson& doc, const std::string& stem, bool small_angle) {
  const std::string path =
      ::testing::TempDir() + "/" + stem + "_" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << doc.dump(2);
  cfm::Aircraft ac = cfm::load_case(path, cfm::CompileOptions{.small_angle_rotor = small_angle});
  std::remove(path.c_str());
  return ac;
}

/// cases/bo105_helisim.json with the changes the closed forms need:
///   main_rotor.blade_first_moment_kg_m = 0: the body rows of the coupled mass matrix become
///     m and I (see the file comment); the trim moves a little, the airframe loads do not change;
///   tail_rotor.tip_loss_factor = 1: lift to the tip, as in the classical integrals;
///   tail_rotor.hub_position_m y = 0: the tail rotor's in-plane (drag) forces then have no arm
///     about the body z and x axes, so its yaw and roll moments come from thrust and hub moment
///     alone (no profile-drag closed form needed).
CfJson cf_modified_helisim() {
  CfJson doc = cf_read_json(std::string(HELIWAKE_SOURCE_DIR) + "/cases/bo105_helisim.json");
  doc["main_rotor"]["blade_first_moment_kg_m"] = 0.0;
  doc["tail_rotor"]["tip_loss_factor"] = 1.0;
  doc["tail_rotor"]["hub_position_m"][1] = 0.0;
  return doc;
}

/// Force and moment derivatives of a sum of breakdown parts for one state column: m times the
/// u', v', w' rows, the inertia tensor (case file, [Ixx 0 -Ixz; 0 Iyy 0; -Ixz 0 Izz]) times the
/// p', q', r' rows.
struct CfLoadColumn {
  CfVec3 force = CfVec3::Zero(), moment = CfVec3::Zero();
};

CfLoadColumn cf_part_loads(const CfJson& doc, const cfl::DerivativeBreakdown& b,
                           const std::vector<std::string>& parts, int column) {
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(8, 8);
  for (const std::string& name : parts) {
    const auto it = std::find(b.parts.begin(), b.parts.end(), name);
    EXPECT_NE(it, b.parts.end()) << name;
    if (it != b.parts.end()) sum += b.A[static_cast<std::size_t>(it - b.parts.begin())];
  }
  const double m = doc["mass"]["mass_kg"].get<double>();
  const auto& in = doc["inertia"];
  CfMat3 I;
  I << in["ixx_kg_m2"].get<double>(), 0.0, -in["ixz_kg_m2"].get<double>(), 0.0,
      in["iyy_kg_m2"].get<double>(), 0.0, -in["ixz_kg_m2"].get<double>(), 0.0,
      in["izz_kg_m2"].get<double>();
  CfLoadColumn out;
  out.force = m * CfVec3(sum(cf_u, column), sum(cf_v, column), sum(cf_w, column));
  out.moment = I * CfVec3(sum(cf_p, column), sum(cf_q, column), sum(cf_r, column));
  return out;
}

CfVec3 cf_point(const CfJson& a) {
  return CfVec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

/// One compared entry: model value, closed form, allowed difference.
struct CfEntry {
  std::string name;
  double model = 0.0, closed = 0.0, extra_tol = 0.0;
};

/// Each entry must match to kCfDifferenceTol of the largest closed form of its group plus its
/// own stated allowance.
void cf_expect_group(const std::vector<CfEntry>& entries, const std::string& label) {
  double scale = 0.0;
  for (const CfEntry& e : entries) scale = std::max(scale, std::abs(e.closed));
  ASSERT_GT(scale, 0.0) << label;
  for (const CfEntry& e : entries) {
    if (std::getenv("CF_VERBOSE"))
      std::printf("%-50s %-10s model %+.10e closed %+.10e rel %+.2e allow %.2e\n", label.c_str(),
                  e.name.c_str(), e.model, e.closed, (e.model - e.closed) / scale,
                  e.extra_tol / scale);
    const double tol = kCfDifferenceTol * scale + e.extra_tol;
    EXPECT_NEAR(e.model, e.closed, tol)
        << label << " " << e.name << ": model " << e.model << ", closed form " << e.closed
        << ", relative difference " << (e.model - e.closed) / scale;
  }
}

/// The linearized points of the modified Helisim case: hover and 80 kt, wake off.
struct CfPoint {
  cft::TrimResult trim;
  cfl::HelicopterLinearization lin;
};

class ClosedFormBreakdown : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    doc_ = std::make_unique<CfJson>(cf_modified_helisim());
    // The linear small-angle element aerodynamics (CompileOptions::small_angle_rotor, both
    // rotors): cl = a0 (theta + U_P / U_T), normal force ~ lift; the airframe is unaffected.
    aircraft_ = std::make_unique<cfm::Aircraft>(cf_compile(*doc_, "closed_form_helisim", true));
    cft::Trimmer trimmer(*aircraft_);
    const auto sweep = trimmer.sweep({0.0, 40 * kKnot, 80 * kKnot}, {}, cfm::WakeActivation::off());
    cfl::LinearizationOptions o;
    o.method = cfl::Method::central;
    o.derivative_breakdown = true;
    hover_ = std::make_unique<CfPoint>();
    cruise_ = std::make_unique<CfPoint>();
    hover_->trim = sweep.front();
    cruise_->trim = sweep.back();
    for (CfPoint* p : {hover_.get(), cruise_.get()})
      if (p->trim.converged) p->lin = cfl::linearize_trim(*aircraft_, p->trim, o);
  }
  static void TearDownTestSuite() {
    doc_.reset();
    aircraft_.reset();
    hover_.reset();
    cruise_.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(hover_->trim.converged) << hover_->trim.message;
    ASSERT_TRUE(cruise_->trim.converged) << cruise_->trim.message;
  }
  static const CfJson& doc() { return *doc_; }
  static const cfm::Aircraft& aircraft() { return *aircraft_; }
  static const CfPoint& hover() { return *hover_; }
  static const CfPoint& cruise() { return *cruise_; }

 private:
  static inline std::unique_ptr<CfJson> doc_;
  static inline std::unique_ptr<cfm::Aircraft> aircraft_;
  static inline std::unique_ptr<CfPoint> hover_, cruise_;
};

// ---------------------------------------------------------------------------------------------
// (a) Fuselage fit slope.

/// A fuselage fit P(a) = c0 + c1 a + c2 a^2 + c3 a^3 (a in rad, load in N or N m at q_ref).
struct CfFit {
  std::array<double, 4> c{};
  double value(double a) const { return c[0] + a * (c[1] + a * (c[2] + a * c[3])); }
  double slope(double a) const { return c[1] + a * (2.0 * c[2] + 3.0 * a * c[3]); }
  double curvature(double a) const { return 2.0 * c[2] + 6.0 * a * c[3]; }
};

CfFit cf_fit(const CfJson& f, const char* key) {
  CfFit p;
  for (std::size_t k = 0; k < 4; ++k) p.c[k] = f[key][k].get<double>();
  return p;
}

/// The fuselage parts of the X, Y, Z, L, M, N rows against the chain rule of
///   G = k V^2 P(alpha_f) (X, Z, M) or k V^2 P(beta_f) (Y, L, N),  k = rho / (rho_ref V_ref^2),
///   alpha_f = atan2(w, u), beta_f = asin(v / V),  V^2 = u^2 + v^2 + w^2:
///   dG/du = k (2u P + V^2 P' dalpha/du),  dalpha/du = -w / (u^2 + w^2),
///   dG/dw = k (2w P + V^2 P' dalpha/dw),  dalpha/dw = u / (u^2 + w^2),
///   dG/dv = k (2v P + V^2 P' dbeta/dv),   dbeta/dv = sqrt(u^2 + w^2) / V^2.
/// The three segments sum to the whole fit for velocity perturbations (shares sum to 1; each
/// segment's own moment is share M_fit - r x F_seg: docs/model.md §5), so the check
/// holds for a split fuselage as for one at the cg. Trim body rates are zero (straight flight), so
/// every segment sees the aircraft's velocity.
void cf_check_fuselage(const CfJson& doc, const CfPoint& pt, const std::string& label) {
  const auto& f = doc["fuselage"];
  const cfm::State& x = pt.trim.x;
  const double u = x[cfm::sx::u], v = x[cfm::sx::v], w = x[cfm::sx::w];
  ASSERT_EQ(x[cfm::sx::p], 0.0);
  ASSERT_EQ(x[cfm::sx::q], 0.0);
  ASSERT_EQ(x[cfm::sx::r], 0.0);
  ASSERT_EQ(pt.trim.environment.wind_E.norm(), 0.0);
  const double V2 = u * u + v * v + w * w, V = std::sqrt(V2), uw2 = u * u + w * w;
  const double alpha = std::atan2(w, u), beta = std::asin(v / V);
  const double rho = pt.lin.environment.density_kg_m3;
  const double k = rho / (f["reference_density_kg_m3"].get<double>() *
                          std::pow(f["reference_speed_m_s"].get<double>(), 2));
  // Inside the fit range (the cross-flow blend starts at fit_range_deg): the model evaluates the
  // polynomials themselves (docs/model.md §5), so the parts are their exact chain rule.
  ASSERT_LT(std::abs(alpha), f["fit_range_deg"].get<double>() * kDeg) << label;
  ASSERT_LT(std::abs(beta), f["fit_range_deg"].get<double>() * kDeg) << label;

  const std::vector<std::string> parts{"cabin", "cowlings", "tail_boom"};
  const CfLoadColumn du = cf_part_loads(doc, pt.lin.breakdown, parts, cf_u);
  const CfLoadColumn dv = cf_part_loads(doc, pt.lin.breakdown, parts, cf_v);
  const CfLoadColumn dw = cf_part_loads(doc, pt.lin.breakdown, parts, cf_w);

  auto in_alpha = [&](const char* key, double& d_du, double& d_dw) {
    const CfFit p = cf_fit(f, key);
    d_du = k * (2.0 * u * p.value(alpha) + V2 * p.slope(alpha) * (-w / uw2));
    d_dw = k * (2.0 * w * p.value(alpha) + V2 * p.slope(alpha) * (u / uw2));
  };
  auto in_beta = [&](const char* key, double& d_dv) {
    const CfFit p = cf_fit(f, key);
    d_dv = k * (2.0 * v * p.value(beta) + p.slope(beta) * std::sqrt(uw2));
  };
  double Xu, Xw, Zu, Zw, Mu, Mw, Yv, Lv, Nv;
  in_alpha("x_force_n", Xu, Xw);
  in_alpha("z_force_n", Zu, Zw);
  in_alpha("pitch_moment_n_m", Mu, Mw);
  in_beta("y_force_n", Yv);
  in_beta("roll_moment_n_m", Lv);
  in_beta("yaw_moment_n_m", Nv);
  cf_expect_group({{"dX/du", du.force.x(), Xu, 0.0},
                   {"dX/dw", dw.force.x(), Xw, 0.0},
                   {"dZ/du", du.force.z(), Zu, 0.0},
                   {"dZ/dw", dw.force.z(), Zw, 0.0},
                   {"dY/dv", dv.force.y(), Yv, 0.0}},
                  label + " forces");
  cf_expect_group({{"dM/du", du.moment.y(), Mu, 0.0},
                   {"dM/dw", dw.moment.y(), Mw, 0.0},
                   {"dL/dv", dv.moment.x(), Lv, 0.0},
                   {"dN/dv", dv.moment.z(), Nv, 0.0}},
                  label + " moments");
  // The fuselage loads at trim are the fit itself.
  const auto& ev = pt.trim.evaluation.components;
  CfVec3 force = CfVec3::Zero(), moment = CfVec3::Zero();
  for (cfm::Component c :
       {cfm::Component::cabin, cfm::Component::cowlings, cfm::Component::tail_boom}) {
    force += ev[static_cast<std::size_t>(c)].loads.force_B;
    moment += ev[static_cast<std::size_t>(c)].loads.moment_B;
  }
  const double X = k * V2 * cf_fit(f, "x_force_n").value(alpha);
  const double Z = k * V2 * cf_fit(f, "z_force_n").value(alpha);
  const double M = k * V2 * cf_fit(f, "pitch_moment_n_m").value(alpha);
  const double N = k * V2 * cf_fit(f, "yaw_moment_n_m").value(beta);
  EXPECT_NEAR(force.x(), X, 1e-9 * std::abs(X)) << label;
  EXPECT_NEAR(force.z(), Z, 1e-9 * std::abs(Z)) << label;
  EXPECT_NEAR(moment.y(), M, 1e-9 * std::abs(M)) << label;
  EXPECT_NEAR(moment.z(), N, 1e-9 * std::max(1.0, std::abs(N))) << label;
}

TEST_F(ClosedFormBreakdown, FuselagePartsAreTheChainRuleOfTheFitPolynomials) {
  cf_check_fuselage(doc(), cruise(), "80 kt");
}

TEST(ClosedFormFuselageSegments, ThreeSegmentsSumToTheWholeFitsSlope) {
  // cases/bo105.json splits the fit over cabin, cowlings and tail boom at three reference points;
  // for velocity perturbations their parts sum to the whole fit's chain rule.
  CfJson doc = cf_read_json(std::string(HELIWAKE_SOURCE_DIR) + "/cases/bo105.json");
  doc["main_rotor"]["blade_first_moment_kg_m"] = 0.0;  // body rows m, I (file comment)
  const cfm::Aircraft ac = cf_compile(doc, "closed_form_bo105", false);
  cft::Trimmer trimmer(ac);
  const auto sweep = trimmer.sweep({0.0, 40 * kKnot, 80 * kKnot}, {}, cfm::WakeActivation::off());
  ASSERT_TRUE(sweep.back().converged) << sweep.back().message;
  cfl::LinearizationOptions o;
  o.method = cfl::Method::central;
  o.derivative_breakdown = true;
  const CfPoint pt{sweep.back(), cfl::linearize_trim(ac, sweep.back(), o)};
  cf_check_fuselage(doc, pt, "bo105 80 kt");
}

// ---------------------------------------------------------------------------------------------
// (b) Flat-plate tail surfaces.

/// The case's linear-range section: cl = a (alpha - alpha0), cd = d0 + d2 (alpha - alpha0)^2.
struct CfPolar {
  double a = 0, alpha0 = 0, d0 = 0, d2 = 0, stall = 0;
};

CfPolar cf_polar(const CfJson& airfoil) {
  return {airfoil["lift_slope_per_rad"].get<double>(),
          airfoil["zero_lift_angle_deg"].get<double>() * kDeg, airfoil["drag_0"].get<double>(),
          airfoil["drag_2_per_rad2"].get<double>(),
          airfoil["stall_angle_deg"].get<double>() * kDeg};
}

/// cl, dcl/dalpha, cd, dcd/dalpha at alpha: of the polar itself, or as the model tabulates it
/// (docs/model.md §5: 0.5-deg samples over [-pi, pi], linear interpolation; exact for the linear
/// lift, the chord of the parabola for the drag).
struct CfSection {
  double cl = 0, dcl = 0, cd = 0, dcd = 0;
};

CfSection cf_section(const CfPolar& s, double alpha, bool tabulated) {
  auto cd = [&](double a) { return s.d0 + s.d2 * (a - s.alpha0) * (a - s.alpha0); };
  CfSection out{s.a * (alpha - s.alpha0), s.a, cd(alpha), 2.0 * s.d2 * (alpha - s.alpha0)};
  if (tabulated) {
    const double step = 2.0 * kPi / 720.0;
    const double lo = -kPi + std::floor((alpha + kPi) / step) * step, hi = lo + step;
    out.cd = cd(lo) + (alpha - lo) / step * (cd(hi) - cd(lo));
    out.dcd = (cd(hi) - cd(lo)) / step;
  }
  return out;
}

/// A lifting surface: body -> surface rotation (rows x chordwise forward, z normal), reference
/// point, area, section.
struct CfSurface {
  CfMat3 R_SB = CfMat3::Identity();
  CfVec3 ref = CfVec3::Zero();
  double area = 0;
  CfPolar polar;
};

/// The tailplane: leading edge up by the incidence i (docs/model.md §5), chord x_S = (cos i, 0,
/// -sin i), normal z_S = (sin i, 0, cos i) (body z down), span y_B.
CfSurface cf_tailplane(const CfJson& doc) {
  const auto& h = doc["horizontal_tail"];
  const double i = h["incidence_deg"].get<double>() * kDeg;
  CfSurface s;
  s.R_SB.row(0) = CfVec3(std::cos(i), 0.0, -std::sin(i));
  s.R_SB.row(1) = CfVec3(0.0, 1.0, 0.0);
  s.R_SB.row(2) = CfVec3(std::sin(i), 0.0, std::cos(i));
  s.ref = cf_point(h["reference_point_m"]);
  s.area = h["area_m2"].get<double>();
  s.polar = cf_polar(h["airfoil"]);
  return s;
}

/// The fin: span z_B; positive incidence i turns the leading edge towards the side force
/// direction d (+1 right, -1 left), chord x_S = (cos i, d sin i, 0), so that a flow along -x_B
/// meets it at alpha = +i and lifts it along d y_B: normal z_S = (sin i, -d cos i, 0).
CfSurface cf_fin(const CfJson& doc) {
  const auto& h = doc["vertical_fin"];
  const double i = h["incidence_deg"].get<double>() * kDeg;
  const double d = h["side_force_direction"].get<std::string>() == "left" ? -1.0 : 1.0;
  CfSurface s;
  const CfVec3 xs(std::cos(i), d * std::sin(i), 0.0), zs(std::sin(i), -d * std::cos(i), 0.0);
  s.R_SB.row(0) = xs;
  s.R_SB.row(1) = zs.cross(xs);
  s.R_SB.row(2) = zs;
  s.ref = cf_point(h["reference_point_m"]);
  s.area = h["area_m2"].get<double>();
  s.polar = cf_polar(h["airfoil"]);
  return s;
}

/// Flat-plate load of a surface in its local flow V (surface axes, x-z plane; spanwise flow
/// ignored): with Vn = |(V_x, V_z)|, e = (V_x, V_z)/Vn, l = (V_z, -V_x)/Vn (lift direction),
/// alpha = atan2(V_z, V_x), Q = rho S / 2:
///   F = Q Vn^2 (cl l - cd e),
///   dF/dV = 2 Q Vn (cl l - cd e) e^T - Q Vn ((cl' + cd) l + (cl - cd') e) l^T
/// (de/dalpha = -l, dl/dalpha = e, dVn/dV = e^T, dalpha/dV = -l^T / Vn). Returned in body axes:
/// F_B = R^T F, dF_B/dv_B = R^T J R.
struct CfSurfaceLoad {
  CfVec3 force = CfVec3::Zero();
  CfMat3 jacobian = CfMat3::Zero();
  double alpha = 0, vn = 0, jacobian_bound = 0;
};

CfSurfaceLoad cf_surface_load(const CfSurface& s, const CfVec3& v_local_B, double rho,
                              bool tabulated) {
  const CfVec3 vs = s.R_SB * v_local_B;
  const Eigen::Vector2d V(vs.x(), vs.z());
  CfSurfaceLoad out;
  out.vn = V.norm();
  out.alpha = std::atan2(V.y(), V.x());
  const Eigen::Vector2d e = V / out.vn, l(e.y(), -e.x());
  const CfSection c = cf_section(s.polar, out.alpha, tabulated);
  const double Q = 0.5 * rho * s.area;
  const Eigen::Vector2d F = Q * out.vn * out.vn * (c.cl * l - c.cd * e);
  const Eigen::Matrix2d J = 2.0 * Q * out.vn * (c.cl * l - c.cd * e) * e.transpose() -
                            Q * out.vn * ((c.dcl + c.cd) * l + (c.cl - c.dcd) * e) * l.transpose();
  CfMat3 J3 = CfMat3::Zero();
  J3(0, 0) = J(0, 0);
  J3(0, 2) = J(0, 1);
  J3(2, 0) = J(1, 0);
  J3(2, 2) = J(1, 1);
  out.force = s.R_SB.transpose() * CfVec3(F.x(), 0.0, F.y());
  out.jacobian = s.R_SB.transpose() * J3 * s.R_SB;
  // Polar vs its table (the parabola's chord): |cd_tab - cd| <= d2 step^2 / 4,
  // |cd'_tab - cd'| <= d2 step; J changes by at most Q Vn (3 dcd + dcd') in norm.
  const double step = 2.0 * kPi / 720.0;
  out.jacobian_bound = tabulated ? 0.0 : Q * out.vn * s.polar.d2 * (3.0 * step * step / 4.0 + step);
  return out;
}

/// Checks the `part` of the rows `force_rows` (0 x, 1 y, 2 z) and `moment_rows` for the state
/// columns `columns` (cf_u.. velocity, cf_p.. rate) against the flat-plate closed form:
///   dv_local/dv = e_j, dv_local/domega_j = e_j x r (v_local = v + omega x r),
///   dF = J dv_local, dM = r x dF.
void cf_check_surface(const CfJson& doc, const CfPoint& pt, const CfSurface& s, cfm::Component comp,
                      const std::string& part, const std::vector<int>& force_rows,
                      const std::vector<int>& moment_rows, const std::vector<int>& columns) {
  const cfm::State& x = pt.trim.x;
  const CfVec3 v_B(x[cfm::sx::u], x[cfm::sx::v], x[cfm::sx::w]);
  const CfVec3 omega(x[cfm::sx::p], x[cfm::sx::q], x[cfm::sx::r]);
  const CfVec3 v_local = v_B + omega.cross(s.ref);
  const double rho = pt.lin.environment.density_kg_m3;
  const char* axis = "xyz";
  const char* names[] = {"phi", "theta", "p", "q", "r", "u", "v", "w"};
  for (const bool tabulated : {true, false}) {
    const CfSurfaceLoad load = cf_surface_load(s, v_local, rho, tabulated);
    // Linear range with margin: the stall blend starts at the stall angle.
    ASSERT_LT(std::abs(load.alpha - s.polar.alpha0), s.polar.stall - 2.0 * kDeg) << part;
    ASSERT_GT(load.vn, 10.0) << part;
    if (tabulated) {
      const CfVec3 f_model =
          pt.trim.evaluation.components[static_cast<std::size_t>(comp)].loads.force_B;
      EXPECT_LE((f_model - load.force).norm(), 1e-9 * load.force.norm())
          << part << ": trim load " << f_model.transpose() << ", closed form "
          << load.force.transpose();
    }
    std::vector<CfEntry> forces, moments;
    for (int j : columns) {
      const CfLoadColumn m = cf_part_loads(doc, pt.lin.breakdown, {part}, j);
      const bool rate = j == cf_p || j == cf_q || j == cf_r;
      const CfVec3 e_j = CfVec3::Unit(rate ? j - cf_p : j - cf_u);
      const CfVec3 dv = rate ? CfVec3(e_j.cross(s.ref)) : e_j;
      const CfVec3 dF = load.jacobian * dv;
      const CfVec3 dM = s.ref.cross(dF);
      const double bF = load.jacobian_bound * dv.norm(), bM = s.ref.norm() * bF;
      for (int i : force_rows)
        forces.push_back({std::string("dF") + axis[i] + "/d" + names[j], m.force[i], dF[i], bF});
      for (int i : moment_rows)
        moments.push_back({std::string("dM") + axis[i] + "/d" + names[j], m.moment[i], dM[i], bM});
    }
    const std::string l = part + (tabulated ? " (polar as tabulated)" : " (polar)");
    cf_expect_group(forces, l + " forces");
    cf_expect_group(moments, l + " moments");
  }
}

TEST_F(ClosedFormBreakdown, HorizontalTailPartsAreFlatPlateLiftAndDrag) {
  // Z_w, M_w, M_q (and the other symmetric-plane entries) of the tailplane at 80 kt.
  cf_check_surface(doc(), cruise(), cf_tailplane(doc()), cfm::Component::horizontal_tail,
                   "horizontal_tail", {0, 2}, {1}, {cf_u, cf_w, cf_q});
}

TEST_F(ClosedFormBreakdown, VerticalFinPartsAreFlatPlateLiftAndDrag) {
  // Y_v, L_v, N_v, N_r (and L_p, N_p, L_r, Y_p, Y_r) of the fin at 80 kt.
  cf_check_surface(doc(), cruise(), cf_fin(doc()), cfm::Component::vertical_fin, "vertical_fin",
                   {1}, {0, 2}, {cf_v, cf_p, cf_r});
  // The fin's incidence unloads the tail rotor: its trim side force is along +y (case "right").
  EXPECT_GT(cruise()
                .trim.evaluation.components[static_cast<std::size_t>(cfm::Component::vertical_fin)]
                .loads.force_B.y(),
            0.0);
}

// ---------------------------------------------------------------------------------------------
// (c) Momentum-theory tail rotor.

/// The case's tail rotor as the classical closed forms take it: rigid untwisted blades from the
/// centre to the tip (checked), thrust axis n, hub r_h, rotation vector along s_hat.
struct CfTailRotor {
  double Nb = 0, R = 0, c = 0, Om = 0, a = 0, solidity = 0, K = 0;
  CfVec3 hub = CfVec3::Zero(), n = CfVec3::Zero();
  double sense = 0;  ///< s_hat . n: +1 when the rotor turns anticlockwise seen from the thrust side
};

CfTailRotor cf_tail_rotor(const CfJson& doc) {
  const auto& t = doc["tail_rotor"];
  EXPECT_EQ(t["twist_deg"].get<double>(), 0.0);
  EXPECT_EQ(t["root_cutout_m"].get<double>(), 0.0);
  EXPECT_EQ(t["tip_loss_factor"].get<double>(), 1.0);
  EXPECT_EQ(t["cant_deg"].get<double>(), 0.0);
  EXPECT_EQ(t["airfoil"]["zero_lift_angle_deg"].get<double>(), 0.0);
  CfTailRotor tr;
  tr.Nb = t["blade_count"].get<double>();
  tr.R = t["radius_m"].get<double>();
  tr.c = t["chord_m"].get<double>();
  tr.Om = t["rotor_speed_rad_s"].get<double>();
  tr.a = t["airfoil"]["lift_slope_per_rad"].get<double>();
  tr.solidity = tr.Nb * tr.c / (kPi * tr.R);
  tr.K = tr.a * tr.solidity / 2.0;
  tr.hub = cf_point(t["hub_position_m"]);
  tr.n = CfVec3(0.0, t["thrust_direction"].get<std::string>() == "left" ? -1.0 : 1.0, 0.0);
  // The top blade sits at -z_B from the hub and moves with s_hat x (-z_B): -x_B (aft) for
  // s_hat = +y_B.
  const CfVec3 s_hat(0.0, t["top_blade_moves"].get<std::string>() == "aft" ? 1.0 : -1.0, 0.0);
  tr.sense = s_hat.dot(tr.n);
  return tr;
}

/// Quasi-steady tail-rotor loads and their derivatives. Blade element with cl = a (theta + phi),
/// U_T = Omega R (x + mu_t(psi)), U_P = Omega R (mu_z - lambda0) + r (omega . e_t) (the hub rate
/// omega_in in the disc plane), integrated from 0 to R and averaged over azimuth:
///   C_T = K [theta0 (1/3 + mu^2/2) + (mu_z - lambda0)/2 + sense (mu . omega_in / Omega)/4]
/// (mu_z = -(v_hub . n)/(Omega R), air up through the disc positive; mu = in-plane hub velocity
/// / (Omega R); the last term is Padfield's mu p/4 for a hub rate about the flow); hub moment of
/// the normal forces
///   M_hub = -sense rho pi R^3 (Omega R)^2 K (theta0/3 + (mu_z - lambda0)/4) mu
///           - rho c a Omega R^4 Nb / 16 omega_in,
/// (a rigid rotor rolls about its in-plane flow; the last term is the disc's aerodynamic damping);
/// uniform inflow in momentum equilibrium g = 2 lambda0 Lambda - C_T = 0,
/// Lambda = sqrt(mu^2 + (lambda0 - mu_z)^2). Linearized, with D = dg/dlambda0 = 2 Lambda + E,
/// E = 2 lambda0 (lambda0 - mu_z) / Lambda, F = E dmu_z - (lambda0 / Lambda) d(mu^2) and dc the
/// direct change of the bracket's theta0 and rate terms:
///   dC_T = [K D (dc + dmu_z/2) - K F/2] / (D + K/2),   dlambda0 = (dC_T + F) / D;
/// in hover (mu = mu_z = 0) dC_T/dmu_z = 2 a s lambda0 / (16 lambda0 + a s) (Padfield Ch. 4's
/// hover Z_w; positive here because mu_z is positive for air up through the disc).
struct CfTailRotorPoint {
  CfTailRotor tr;
  double rho = 0, OR = 0, theta0 = 0, lambda0 = 0, mu_z = 0, mu2 = 0, ct = 0, Lambda = 0, D = 0,
         E = 0;
  CfVec3 v_in = CfVec3::Zero(), w_in = CfVec3::Zero();
  /// Quasi-steady dC_T and dlambda0 for a change of hub velocity dv and hub rate dw.
  void response(const CfVec3& dv, const CfVec3& dw, double& dct, double& dlambda) const {
    const double dmuz = -dv.dot(tr.n) / OR;
    const CfVec3 dv_in = dv - dv.dot(tr.n) * tr.n, dw_in = dw - dw.dot(tr.n) * tr.n;
    const double dmu2 = 2.0 * v_in.dot(dv_in) / (OR * OR);
    const double dc =
        theta0 * dmu2 / 2.0 + tr.sense * (dv_in.dot(w_in) + v_in.dot(dw_in)) / (4.0 * OR * tr.Om);
    const double F = E * dmuz - lambda0 / Lambda * dmu2;
    dct = (tr.K * D * (dc + dmuz / 2.0) - tr.K * F / 2.0) / (D + tr.K / 2.0);
    dlambda = (dct + F) / D;
  }
  /// Derivative of the force (along n) and moment about the cg.
  CfLoadColumn loads(const CfVec3& dv, const CfVec3& dw) const {
    double dct = 0, dlambda = 0;
    response(dv, dw, dct, dlambda);
    const CfVec3 dv_in = dv - dv.dot(tr.n) * tr.n, dw_in = dw - dw.dot(tr.n) * tr.n;
    const double dmuz = -dv.dot(tr.n) / OR;
    const double C = tr.sense * rho * kPi * std::pow(tr.R, 3) * OR * OR * tr.K;
    const double Cd = rho * tr.c * tr.a * tr.Om * std::pow(tr.R, 4) * tr.Nb / 16.0;
    CfLoadColumn out;
    out.force = rho * kPi * tr.R * tr.R * OR * OR * dct * tr.n;
    const CfVec3 dM_hub = -C * ((dmuz - dlambda) / 4.0 * v_in / OR +
                                (theta0 / 3.0 + (mu_z - lambda0) / 4.0) * dv_in / OR) -
                          Cd * dw_in;
    out.moment = tr.hub.cross(out.force) + dM_hub;
    return out;
  }
};

CfTailRotorPoint cf_tail_rotor_point(const CfJson& doc, const CfPoint& pt) {
  CfTailRotorPoint p;
  p.tr = cf_tail_rotor(doc);
  const cfm::State& x = pt.trim.x;
  const CfVec3 v_B(x[cfm::sx::u], x[cfm::sx::v], x[cfm::sx::w]);
  const CfVec3 omega(x[cfm::sx::p], x[cfm::sx::q], x[cfm::sx::r]);
  const CfVec3 v_hub = v_B + omega.cross(p.tr.hub);
  p.rho = pt.lin.environment.density_kg_m3;
  p.OR = p.tr.Om * p.tr.R;
  p.theta0 = pt.trim.u[cfm::cu::theta0_tr];
  p.lambda0 = x[cfm::sx::lambda0_tr];
  p.mu_z = -v_hub.dot(p.tr.n) / p.OR;
  p.v_in = v_hub - v_hub.dot(p.tr.n) * p.tr.n;
  p.w_in = omega - omega.dot(p.tr.n) * p.tr.n;
  p.mu2 = p.v_in.squaredNorm() / (p.OR * p.OR);
  p.ct = p.tr.K * (p.theta0 * (1.0 / 3.0 + p.mu2 / 2.0) + (p.mu_z - p.lambda0) / 2.0 +
                   p.tr.sense * p.v_in.dot(p.w_in) / (4.0 * p.OR * p.tr.Om));
  p.Lambda = std::hypot(std::sqrt(p.mu2), p.lambda0 - p.mu_z);
  p.E = 2.0 * p.lambda0 * (p.lambda0 - p.mu_z) / p.Lambda;
  p.D = 2.0 * p.Lambda + p.E;
  return p;
}

/// The tail-rotor part plus the tail-rotor-inflow condensation (the inflow re-equilibrated:
/// lambda0_tr's row of A_ff has only its diagonal wake off, so that condensation term is exactly
/// -A_sf[:, l] A_fs[l, :] / A_ff[l, l]) against the quasi-steady closed form, rows Y, L, N (the
/// ones the in-plane drag forces do not reach with the hub on the x-z plane), columns u, v, w,
/// p, r (q, along the shaft, changes the blade speed: not in the closed form).
void cf_check_tail_rotor(const CfJson& doc, const cfm::Aircraft& ac, const CfPoint& pt,
                         const std::string& label) {
  const CfTailRotorPoint p = cf_tail_rotor_point(doc, pt);
  ASSERT_EQ(p.tr.hub.y(), 0.0);
  // The geometry read from the case is the compiled one: thrust axis -z_H, sense det(R_HB).
  EXPECT_LE((p.tr.n + ac.tail_rotor.R_HB.row(2).transpose()).norm(), 1e-15) << label;
  EXPECT_EQ(p.tr.sense, ac.tail_rotor.mirror) << label;
  // Thrust of the blade-element closed form at trim (exact quadrature: 6 Gauss points in x, 12
  // azimuths, polynomials of degree <= 3 in x and harmonics <= 2) and the inflow equilibrium.
  const double ct_model = pt.trim.evaluation.tail_rotor.ct;
  EXPECT_NEAR(ct_model, p.ct, 1e-12 * std::abs(p.ct)) << label;
  EXPECT_NEAR(2.0 * p.lambda0 * p.Lambda, p.ct, 1e-8 * std::abs(p.ct)) << label;
  ASSERT_GT(p.lambda0, 0.0) << label;

  const std::vector<std::string> parts{"tail_rotor", "condensation_tr_inflow"};
  const char* names[] = {"phi", "theta", "p", "q", "r", "u", "v", "w"};
  std::vector<CfEntry> forces, moments;
  for (int j : {cf_u, cf_v, cf_w, cf_p, cf_r}) {
    const bool rate = j == cf_p || j == cf_r;
    const CfVec3 e_j = CfVec3::Unit(rate ? j - cf_p : j - cf_u);
    const CfVec3 dv = rate ? CfVec3(e_j.cross(p.tr.hub)) : e_j;
    const CfVec3 dw = rate ? e_j : CfVec3::Zero();
    const CfLoadColumn closed = p.loads(dv, dw);
    const CfLoadColumn model = cf_part_loads(doc, pt.lin.breakdown, parts, j);
    forces.push_back({std::string("dY/d") + names[j], model.force.y(), closed.force.y(), 0.0});
    moments.push_back({std::string("dL/d") + names[j], model.moment.x(), closed.moment.x(), 0.0});
    moments.push_back({std::string("dN/d") + names[j], model.moment.z(), closed.moment.z(), 0.0});
  }
  cf_expect_group(forces, label + " tail rotor forces");
  cf_expect_group(moments, label + " tail rotor moments");
}

TEST_F(ClosedFormBreakdown, TailRotorPartsAreQuasiSteadyMomentumTheoryInHover) {
  // Y_v, N_v, N_r (and L_v, L_p, L_r, N_p, Y_p, Y_r, the u and w columns) at hover.
  cf_check_tail_rotor(doc(), aircraft(), hover(), "hover");
  // The general closed form reduces to the classical hover result.
  const CfTailRotorPoint p = cf_tail_rotor_point(doc(), hover());
  ASSERT_EQ(p.mu2, 0.0);
  ASSERT_EQ(p.mu_z, 0.0);
  double dct = 0, dlambda = 0;
  p.response(-p.OR * p.tr.n, CfVec3::Zero(), dct, dlambda);  // dmu_z = 1
  const double as = p.tr.a * p.tr.solidity;
  EXPECT_NEAR(dct, 2.0 * as * p.lambda0 / (16.0 * p.lambda0 + as), 1e-14);
}

TEST_F(ClosedFormBreakdown, TailRotorPartsAreQuasiSteadyMomentumTheoryAt80Knots) {
  // Y_v, N_v, N_r (and the rest of the Y, L, N rows in u, v, w, p, r) at 80 kt.
  cf_check_tail_rotor(doc(), aircraft(), cruise(), "80 kt");
}

}  // namespace
