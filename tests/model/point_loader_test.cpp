// Bad-input battery for the point loader: each test edits cases/points/bo105_hover.json once,
// writes it to a per-test temporary directory and asserts the exact messages of load_point.

#include "model/point_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "model/json_reader.hpp"
#include "model/test_support.hpp"
#include "model/units.hpp"

namespace {

namespace fs = std::filesystem;
using heliwake::model::InputError;
using heliwake::model::load_point;
using heliwake::model::OperatingPoint;
using heliwake::model::PointSelector;
using heliwake::model::WakeTarget;
using nlohmann::json;
using Messages = std::vector<std::string>;
namespace sx = heliwake::model::sx;
namespace cu = heliwake::model::cu;

using heliwake::kDeg;
using heliwake::test::kSourceDir;

class PointLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("heliwake_point_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    file_ = (dir_ / "point.json").string();
    std::ifstream in(kSourceDir + "/cases/points/bo105_hover.json");
    base_ = json::parse(in);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const json& j) const {
    std::ofstream(file_, std::ios::binary) << j.dump(2);
    return file_;
  }
  /// Messages for the point `j`, with the "<file>: " prefix removed (checked on every message).
  Messages errors(const json& j, const PointSelector& select = {}) const {
    Messages out;
    try {
      (void)load_point(write(j), select);
      ADD_FAILURE() << "point loaded without error";
    } catch (const InputError& e) {
      for (const std::string& m : e.messages()) {
        EXPECT_EQ(m.rfind(file_ + ": ", 0), 0U) << m;
        out.push_back(m.rfind(file_ + ": ", 0) == 0 ? m.substr(file_.size() + 2) : m);
      }
    }
    return out;
  }

  fs::path dir_;
  std::string file_;
  json base_;
};

// ---- valid points ------------------------------------------------------------------------------

TEST_F(PointLoader, HoverPointLoadsWithDegreesConvertedToRadians) {
  const OperatingPoint pt = load_point(kSourceDir + "/cases/points/bo105_hover.json");
  EXPECT_DOUBLE_EQ(pt.x[sx::theta], 2.2 * std::numbers::pi / 180.0);
  EXPECT_NEAR(pt.x[sx::theta], 0.038397243543875, 1e-15);  // 2.2 deg, independent value
  EXPECT_NEAR(pt.x[sx::phi], -0.043633231299858, 1e-15);   // -2.5 deg
  EXPECT_NEAR(pt.x[sx::beta0], 0.043633231299858, 1e-15);
  EXPECT_EQ(pt.x[sx::lambda0], 0.05);                       // inflow ratios are bare
  EXPECT_NEAR(pt.u[cu::theta0], 0.244346095279206, 1e-15);  // 14 deg
  EXPECT_NEAR(pt.u[cu::theta1s], 0.008726646259972, 1e-15);
  EXPECT_NEAR(pt.u[cu::theta1c], 0.008726646259972, 1e-15);
  EXPECT_NEAR(pt.u[cu::theta0_tr], 0.174532925199433, 1e-15);  // 10 deg
  // Everything not given is zero: other states, altitude (z), wind, wake activation.
  for (int i : {sx::psi, sx::p, sx::q, sx::r, sx::u, sx::v, sx::w, sx::x, sx::y, sx::z, sx::beta1c,
                sx::beta1s, sx::beta0_dot, sx::lambda1c, sx::lambda0_tr})
    EXPECT_EQ(pt.x[i], 0.0) << i;
  EXPECT_EQ(pt.environment.wind_E, heliwake::model::Vec3::Zero());
  EXPECT_EQ(pt.environment.temperature_offset_k, 0.0);
  for (double a : pt.activation.a) EXPECT_EQ(a, 0.0);
}

TEST_F(PointLoader, RadiansRatesAltitudeWindAndWakeAreRead) {
  base_["state"] = {
      {"theta_rad", 0.1},           {"q_deg_s", 90.0},   {"r_rad_s", -0.2}, {"u_m_s", 30.0},
      {"beta1c_dot_deg_s", -180.0}, {"lambda0_tr", 0.02}};
  base_["controls"]["theta1c_rad"] = 0.05;
  base_["controls"].erase("theta1c_deg");
  base_["environment"] = {
      {"altitude_m", 1500.0}, {"wind_ned_m_s", {5.0, -3.0, 1.0}}, {"temperature_offset_k", 15.0}};
  base_["wake"] = {{"ht", 0.25}, {"tr", 1.0}};
  const OperatingPoint pt = load_point(write(base_));
  EXPECT_EQ(pt.x[sx::theta], 0.1);
  EXPECT_NEAR(pt.x[sx::q], std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(pt.x[sx::r], -0.2);
  EXPECT_EQ(pt.x[sx::u], 30.0);
  EXPECT_NEAR(pt.x[sx::beta1c_dot], -std::numbers::pi, 1e-15);
  EXPECT_EQ(pt.x[sx::lambda0_tr], 0.02);
  EXPECT_EQ(pt.x[sx::z], -1500.0);  // NED: altitude up is -z
  EXPECT_EQ(pt.u[cu::theta1c], 0.05);
  EXPECT_NEAR(pt.u[cu::theta0], 14.0 * kDeg, 1e-15);
  EXPECT_EQ(pt.environment.wind_E, heliwake::model::Vec3(5.0, -3.0, 1.0));
  EXPECT_EQ(pt.environment.temperature_offset_k, 15.0);
  EXPECT_EQ(pt.activation[WakeTarget::ht], 0.25);
  EXPECT_EQ(pt.activation[WakeTarget::vf], 0.0);
  EXPECT_EQ(pt.activation[WakeTarget::tr], 1.0);
}

TEST_F(PointLoader, AltitudeMayBeGivenAsStateZ) {
  base_["environment"].erase("altitude_m");
  base_["state"]["z_m"] = -800.0;
  EXPECT_EQ(load_point(write(base_)).x[sx::z], -800.0);
}

// ---- file level --------------------------------------------------------------------------------

TEST_F(PointLoader, MissingFile) {
  const std::string path = (dir_ / "none.json").string();
  try {
    (void)load_point(path);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.messages(), Messages{path + ": cannot read file"});
  }
}

TEST_F(PointLoader, RootNotAnObject) {
  EXPECT_EQ(errors(json("hover")), Messages{"(root) = \"hover\": must be a JSON object"});
}

TEST_F(PointLoader, UnknownTopLevelKey) {
  base_["controlls"] = base_["controls"];
  EXPECT_EQ(errors(base_), Messages{"controlls: unknown key"});
}

// ---- states ------------------------------------------------------------------------------------

TEST_F(PointLoader, UnknownStateName) {
  base_["state"]["gamma_deg"] = 3.0;
  EXPECT_EQ(errors(base_), Messages{"state.gamma_deg: unknown key"});
}

TEST_F(PointLoader, StateWithoutUnitSuffixSuggestsTheUnits) {
  base_["state"]["theta"] = 2.2;
  base_["state"].erase("theta_deg");
  EXPECT_EQ(errors(base_),
            Messages{"state.theta: unknown key (did you mean \"theta_deg\" or \"theta_rad\"?)"});
}

TEST_F(PointLoader, HintNamesTheLongestMatchingState) {
  // "phi" and "psi" begin with "p" (roll rate); "beta0_dot" begins with "beta0".
  base_["state"] = {{"phi", 1.0}, {"psi", 1.0}, {"beta0_dot", 0.0}, {"pitch_deg", 2.0}};
  EXPECT_EQ(
      errors(base_),
      (Messages{
          "state.beta0_dot: unknown key (did you mean \"beta0_dot_deg_s\" or \"beta0_dot_rad_s\"?)",
          "state.phi: unknown key (did you mean \"phi_deg\" or \"phi_rad\"?)",
          "state.pitch_deg: unknown key",
          "state.psi: unknown key (did you mean \"psi_deg\" or \"psi_rad\"?)"}));
}

TEST_F(PointLoader, WrongUnitSuffixSuggestsTheRightOnes) {
  base_["state"] = {{"q_deg", 1.0}, {"u_kt", 60.0}, {"z_ft", 0.0}, {"lambda0_deg", 0.05}};
  EXPECT_EQ(errors(base_),
            (Messages{"state.lambda0_deg: unknown key (did you mean \"lambda0\"?)",
                      "state.q_deg: unknown key (did you mean \"q_deg_s\" or \"q_rad_s\"?)",
                      "state.u_kt: unknown key (did you mean \"u_m_s\"?)",
                      "state.z_ft: unknown key (did you mean \"z_m\"?)"}));
}

TEST_F(PointLoader, SameStateInTwoUnits) {
  base_["state"]["theta_rad"] = 0.04;
  EXPECT_EQ(errors(base_),
            Messages{"state.theta_rad: gives theta again (already given as \"theta_deg\")"});
}

TEST_F(PointLoader, DuplicateJsonKey) {
  std::string text = base_.dump(2);
  const std::string from = "\"theta_deg\": 2.2";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"theta_deg\": 2.2, \"theta_deg\": 3.0");
  std::ofstream(file_, std::ios::binary) << text;
  try {
    (void)load_point(file_);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.messages(),
              Messages{file_ + ": state.theta_deg: duplicate key (give each key once)"});
  }
}

TEST_F(PointLoader, StringForAStateValue) {
  base_["state"]["phi_deg"] = "-2.5";
  EXPECT_EQ(errors(base_), Messages{"state.phi_deg = \"-2.5\": must be a number"});
}

TEST_F(PointLoader, StateNotAnObject) {
  base_["state"] = json::array({0.0, 2.2});
  EXPECT_EQ(errors(base_), Messages{"state = [0.0,2.2]: must be an object"});
}

// ---- controls ----------------------------------------------------------------------------------

TEST_F(PointLoader, ControlsMissing) {
  base_.erase("controls");
  EXPECT_EQ(errors(base_), Messages{"controls: missing key"});
}

TEST_F(PointLoader, EachControlIsRequired) {
  base_["controls"].erase("theta0_tr_deg");
  EXPECT_EQ(
      errors(base_),
      Messages{"controls.theta0_tr: missing key (give \"theta0_tr_deg\" or \"theta0_tr_rad\")"});
}

TEST_F(PointLoader, ControlWithoutUnitSuffix) {
  base_["controls"]["theta0"] = 14.0;
  base_["controls"].erase("theta0_deg");
  EXPECT_EQ(
      errors(base_),
      (Messages{"controls.theta0: unknown key (did you mean \"theta0_deg\" or \"theta0_rad\"?)",
                "controls.theta0: missing key (give \"theta0_deg\" or \"theta0_rad\")"}));
}

TEST_F(PointLoader, StateNameAmongTheControls) {
  base_["controls"]["theta_deg"] = 1.0;
  EXPECT_EQ(errors(base_), Messages{"controls.theta_deg: unknown key"});
}

// ---- environment and wake ----------------------------------------------------------------------

TEST_F(PointLoader, WakeActivationOutsideZeroOne) {
  base_["wake"] = {{"ht", 1.5}, {"vf", -0.1}, {"cw", 1.0}};
  EXPECT_EQ(errors(base_),
            (Messages{"wake.ht = 1.5: must be <= 1", "wake.vf = -0.1: must be >= 0"}));
}

TEST_F(PointLoader, UnknownWakeTarget) {
  base_["wake"] = {{"horizontal_tail", 1.0}};
  EXPECT_EQ(errors(base_), Messages{"wake.horizontal_tail: unknown key"});
}

TEST_F(PointLoader, WindVectorOfWrongLength) {
  base_["environment"]["wind_ned_m_s"] = json::array({5.0, 0.0});
  EXPECT_EQ(errors(base_),
            Messages{"environment.wind_ned_m_s = [5.0,0.0]: must have exactly 3 entries"});
}

TEST_F(PointLoader, AltitudeOutOfRange) {
  base_["environment"]["altitude_m"] = -600.0;
  EXPECT_EQ(errors(base_), Messages{"environment.altitude_m = -600: must be >= -500"});
  // The ISA model covers the troposphere only.
  base_["environment"]["altitude_m"] = 12000.0;
  EXPECT_EQ(errors(base_), Messages{"environment.altitude_m = 12000: must be <= 11000"});
}

TEST_F(PointLoader, StateZOutOfTheAltitudeRange) {
  base_["environment"].erase("altitude_m");
  base_["state"]["z_m"] = -15000.0;
  EXPECT_EQ(errors(base_), Messages{"state.z_m = -15000: altitude -z must be in [-500, 11000] m"});
}

TEST_F(PointLoader, AltitudeGivenTwice) {
  base_["state"]["z_m"] = -800.0;  // and environment.altitude_m = 0
  EXPECT_EQ(
      errors(base_),
      Messages{"environment.altitude_m = 0: altitude already given by state.z_m (give it once)"});
}

TEST_F(PointLoader, TemperatureOffsetOutOfRange) {
  base_["environment"]["temperature_offset_k"] = 100;
  EXPECT_EQ(errors(base_), Messages{"environment.temperature_offset_k = 100: must be <= 80"});
}

TEST_F(PointLoader, SeveralErrorsAreReportedTogether) {
  base_["description"] = 7;
  base_["state"]["theta"] = 1.0;
  base_["controls"].erase("theta1s_deg");
  base_["environment"]["wind_ned_m_s"] = "calm";
  base_["wake"] = {{"tb", 2}};
  EXPECT_EQ(errors(base_),
            (Messages{"description = 7: must be a string",
                      "state.theta: unknown key (did you mean \"theta_deg\" or \"theta_rad\"?)",
                      "controls.theta1s: missing key (give \"theta1s_deg\" or \"theta1s_rad\")",
                      "environment.wind_ned_m_s = \"calm\": must be an array of numbers",
                      "wake.tb = 2: must be <= 1"}));
}

// ---- output files as point files: trim.json and linear_models/*.json ----------------------------
// (The round trip through the real writers, with the trimmer, is tests/reports/point_chain_test.)

/// One trim.json point as `heliwake trim` writes it (SI, radians, bare names).
json trim_point(double speed_kt, double sideslip_deg, double theta, bool converged = true) {
  json st = json::object(), ct = json::object();
  for (const auto& v : heliwake::model::kStateTable) st[std::string(v.name)] = 0.0;
  for (const auto& v : heliwake::model::kControlTable) ct[std::string(v.name)] = 0.1;
  st["theta"] = theta;
  st["z"] = -100.0;
  return {{"speed_kt", speed_kt},
          {"config", "ht+tr"},
          {"condition", {{"climb_deg", 0}, {"sideslip_deg", sideslip_deg}, {"turn_rate_deg_s", 0}}},
          {"converged", converged},
          {"status", converged ? "solved" : "max_iterations"},
          {"message", ""},
          {"iterations", 4},
          {"residuals", {{"u_dot", 1e-12}}},
          {"state", st},
          {"controls", ct},
          {"components", {{"fuselage", {{"factor", 0}}}}}};
}

json trim_file(std::vector<json> points) {
  return {{"format", "heliwake-trim"},
          {"case", "cases/bo105.json"},
          {"units", "SI, rad (state and controls as in the state table)"},
          {"points", points}};
}

TEST_F(PointLoader, TrimJsonPointIsSelectedByIndexOrSpeedAndSideslip) {
  const json doc = trim_file({trim_point(0, 0, 0.01), trim_point(40, -5, 0.02),
                              trim_point(40, 5, 0.03), trim_point(80, 0, 0.04)});
  write(doc);
  const OperatingPoint a = load_point(file_, PointSelector{2, {}, {}});
  EXPECT_EQ(a.x[sx::theta], 0.03);  // radians as written, no conversion
  EXPECT_EQ(a.x[sx::z], -100.0);
  EXPECT_EQ(a.u[cu::theta0_tr], 0.1);
  EXPECT_EQ(a.activation[WakeTarget::ht], 1.0);  // config "ht+tr"
  EXPECT_EQ(a.activation[WakeTarget::vf], 0.0);
  EXPECT_EQ(a.activation[WakeTarget::tr], 1.0);
  EXPECT_EQ(load_point(file_, PointSelector{{}, 80.0, {}}).x[sx::theta], 0.04);
  EXPECT_EQ(load_point(file_, PointSelector{{}, 40.0, -5.0}).x[sx::theta], 0.02);
  EXPECT_EQ(load_point(file_, PointSelector{{}, {}, 5.0}).x[sx::theta], 0.03);
  // One point: no selector needed.
  EXPECT_EQ(load_point(write(trim_file({trim_point(60, 0, 0.05)}))).x[sx::theta], 0.05);
}

TEST_F(PointLoader, TrimJsonSelectionMissingAmbiguousOrOutOfRange) {
  const json doc = trim_file({trim_point(0, 0, 0.01), trim_point(40, -5, 0.02),
                              trim_point(40, 5, 0.03), trim_point(80, 0, 0.04)});
  EXPECT_EQ(errors(doc), Messages{"points: the file holds 4 points: select one with --index (0 to "
                                  "3) or --speed (kt: 0, 40, 40, 80)"});
  EXPECT_EQ(errors(doc, {{}, 40.0, {}}),
            Messages{"points: --speed 40 is ambiguous: 2 points match (speeds 40, 40 kt, sideslips "
                     "-5, 5 deg); add --speed or --sideslip-deg, or use --index"});
  EXPECT_EQ(errors(doc, {{}, 50.0, {}}),
            Messages{"points: no point at --speed 50 (speeds 0, 40, 40, 80 kt, sideslips 0, -5, 5, "
                     "0 deg)"});
  EXPECT_EQ(errors(doc, {4, {}, {}}),
            Messages{"points: --index 4 is out of range: the file holds 4 points (0 to 3)"});
  EXPECT_EQ(errors(doc, {-1, {}, {}}),
            Messages{"points: --index -1 is out of range: the file holds 4 points (0 to 3)"});
  EXPECT_EQ(errors(doc, {1, 40.0, {}}),
            Messages{"points: --index 1 --speed 40: give --index or --speed, not both"});
  EXPECT_EQ(errors(trim_file({})), Messages{"points: must be a non-empty array of trim points"});
}

TEST_F(PointLoader, TrimJsonFailedPointIsRefused) {
  const json doc = trim_file({trim_point(0, 0, 0.01), trim_point(400, 0, 0.02, false)});
  EXPECT_EQ(errors(doc, {1, {}, {}}),
            Messages{"points[1].converged = false: the trim at 400 kt did not converge "
                     "(max_iterations): no trim point to load"});
}

TEST_F(PointLoader, TrimJsonStatesAreCheckedByName) {
  json p = trim_point(0, 0, 0.01);
  p["state"].erase("beta0");
  p["state"]["beta0_deg"] = 1.0;
  p["controls"]["theta0"] = "x";
  p["config"] = "ht+fin";
  EXPECT_EQ(
      errors(trim_file({p})),
      (Messages{"points[0].state.beta0_deg: unknown key", "points[0].state.beta0: missing key",
                "points[0].controls.theta0 = \"x\": must be a number",
                "points[0].config = \"ht+fin\": not a configuration (off, all, or ht, vf, "
                "tr, tb, cw joined by '+')"}));
}

TEST_F(PointLoader, LinearModelTrimPointIsLoaded) {
  json st = json::object(), ct = json::object();
  for (const auto& v : heliwake::model::kStateTable) st[std::string(v.name)] = 0.0;
  for (const auto& v : heliwake::model::kControlTable) ct[std::string(v.name)] = 0.2;
  st["u"] = 20.0;
  const json doc = {
      {"format", "heliwake-linear-model"},
      {"format_version", 1},
      {"config", "ht"},
      {"speed_kt", 40},
      {"A", json::array()},
      {"trim_point",
       {{"converged", true},
        {"airspeed_m_s", 20.0},
        {"wake_activation", {{"ht", 1}, {"vf", 0}, {"tr", 0}, {"tb", 0}, {"cw", 0.5}}},
        {"states", st},
        {"controls", ct},
        {"control_units", "rad"}}}};
  const OperatingPoint pt = load_point(write(doc));
  EXPECT_EQ(pt.x[sx::u], 20.0);
  EXPECT_EQ(pt.u[cu::theta1s], 0.2);
  EXPECT_EQ(pt.activation[WakeTarget::ht], 1.0);
  EXPECT_EQ(pt.activation[WakeTarget::cw], 0.5);
  EXPECT_EQ(errors(doc, {0, {}, {}}),
            Messages{"(root): --index 0: a linear model holds one point; give no selector"});
  json bad = doc;
  bad["trim_point"]["states"].erase("w");
  bad["format_version"] = 3;
  EXPECT_EQ(errors(bad), (Messages{"format_version = 3: must be an integer in [1, 2]",
                                   "trim_point.states.w: missing key"}));
}

TEST_F(PointLoader, PointFileTakesNoSelector) {
  EXPECT_EQ(errors(base_, {{}, 40.0, {}}),
            Messages{"(root): --speed 40: a point file holds one point; give no selector"});
}

}  // namespace
