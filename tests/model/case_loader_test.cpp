// Bad-input battery for the case loader: every test applies one edit to cases/bo105.json (as
// nlohmann::json or as text), writes it to a per-test temporary directory and asserts the exact
// list of messages "<file>: <json.path> = <value>: <rule>" that load_case reports, in order.

#include "model/case_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "model/evaluate.hpp"
#include "model/json_reader.hpp"
#include "model/test_support.hpp"
#include "model/units.hpp"

namespace {

namespace fs = std::filesystem;
using heliwake::model::Aircraft;
using heliwake::model::InputError;
using heliwake::model::load_case;
using nlohmann::json;
using Messages = std::vector<std::string>;

using heliwake::kDeg;

using heliwake::test::kSourceDir;

json read(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

class CaseLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("heliwake_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    file_ = (dir_ / "case.json").string();
    base_ = read(kSourceDir + "/cases/bo105.json");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Writes `text` as the case file and returns its path.
  std::string write_text(const std::string& text) const {
    std::ofstream(file_, std::ios::binary) << text;
    return file_;
  }
  std::string write(const json& j) const { return write_text(j.dump(2)); }

  /// Messages of the InputError thrown when loading `path` (a failure if nothing is thrown).
  static Messages errors_of(const std::string& path) {
    try {
      (void)load_case(path);
    } catch (const InputError& e) {
      return e.messages();
    }
    ADD_FAILURE() << path << " loaded without error";
    return {};
  }
  /// Messages for the case `j`, with the "<file>: " prefix removed (checked on every message).
  Messages errors(const json& j) const {
    Messages out;
    for (const std::string& m : errors_of(write(j))) {
      EXPECT_EQ(m.rfind(file_ + ": ", 0), 0U) << m;
      out.push_back(m.rfind(file_ + ": ", 0) == 0 ? m.substr(file_.size() + 2) : m);
    }
    return out;
  }

  fs::path dir_;
  std::string file_;
  json base_;
};

// ---- valid cases -------------------------------------------------------------------------------

TEST_F(CaseLoader, Bo105LoadsWithFileValuesConvertedToSi) {
  const Aircraft ac = load_case(kSourceDir + "/cases/bo105.json");
  EXPECT_EQ(ac.name, "bo105");
  EXPECT_EQ(ac.mass, 2200.0);
  EXPECT_EQ(ac.gravity, 9.80665);
  EXPECT_EQ(ac.inertia(0, 0), 1433.0);
  EXPECT_EQ(ac.inertia(1, 1), 4973.0);
  EXPECT_EQ(ac.inertia(2, 2), 4099.0);
  EXPECT_EQ(ac.inertia(0, 2), -660.0);  // tensor [Ixx 0 -Ixz; 0 Iyy 0; -Ixz 0 Izz]
  EXPECT_EQ(ac.main_rotor.blade_count, 4);
  EXPECT_EQ(ac.main_rotor.radius, 4.91);
  EXPECT_DOUBLE_EQ(ac.main_rotor.twist, -8.0 * kDeg);
  EXPECT_DOUBLE_EQ(ac.main_rotor.solidity, 4 * 0.27 / (std::numbers::pi * 4.91));
  EXPECT_EQ(ac.tail_rotor.blade_count, 2);
  EXPECT_EQ(ac.inflow_model, heliwake::model::InflowModel::pitt_peters);
  EXPECT_DOUBLE_EQ(ac.control_min[0], 0.0);
  EXPECT_DOUBLE_EQ(ac.control_max[0], 25.0 * kDeg);
  EXPECT_DOUBLE_EQ(ac.control_min[3], -20.0 * kDeg);
}

TEST_F(CaseLoader, LynxLoads) {
  // cases/lynx.json is part of the tree: its absence is a failure, not a skip.
  const std::string lynx = kSourceDir + "/cases/lynx.json";
  ASSERT_TRUE(fs::exists(lynx)) << lynx << " is missing";
  EXPECT_NO_THROW((void)load_case(lynx));
}

TEST_F(CaseLoader, EveryCaseInTheCasesFolderLoads) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kSourceDir + "/cases")) {
    if (entry.path().extension() != ".json") continue;
    ++n;
    EXPECT_NO_THROW((void)load_case(entry.path().string())) << entry.path();
  }
  EXPECT_GE(n, 2);  // bo105.json and bo105_helisim.json at least
}

// Induced-power factor, drag items and power losses (issue 21): optional, so a case without them
// (the Helisim reproduction, the Lynx) keeps kappa = 1, no drag items and no losses; the Bo105
// case's values reach the compiled aircraft in SI.
TEST_F(CaseLoader, PowerFieldsDefaultToNoneAndConvertToSi) {
  const Aircraft helisim = load_case(kSourceDir + "/cases/bo105_helisim.json");
  EXPECT_EQ(helisim.main_rotor.induced_power_factor, 1.0);
  EXPECT_EQ(helisim.tail_rotor.induced_power_factor, 1.0);
  EXPECT_TRUE(helisim.drag_items.empty());
  EXPECT_EQ(helisim.power_losses.transmission_efficiency, 1.0);
  EXPECT_EQ(helisim.power_losses.accessory_power, 0.0);
  const Aircraft ac = load_case(kSourceDir + "/cases/bo105.json");
  EXPECT_EQ(ac.main_rotor.induced_power_factor,
            base_["main_rotor"]["induced_power_factor"].get<double>());
  EXPECT_EQ(ac.tail_rotor.induced_power_factor, 1.0);
  ASSERT_EQ(ac.drag_items.size(), base_["drag_items"].size());
  for (const auto& d : ac.drag_items) {
    const json& j = base_["drag_items"][d.name];
    EXPECT_EQ(d.area, j["area_m2"].get<double>());
    EXPECT_EQ(d.point_B.z(), j["point_m"][2].get<double>());
  }
  EXPECT_EQ(ac.power_losses.transmission_efficiency,
            base_["power_losses"]["transmission_efficiency"].get<double>());
  EXPECT_EQ(ac.power_losses.accessory_power,
            1000.0 * base_["power_losses"]["accessory_power_kw"].get<double>());
}

TEST_F(CaseLoader, PowerFieldsOutOfRange) {
  base_["main_rotor"]["induced_power_factor"] = 0.9;
  base_["power_losses"]["transmission_efficiency"] = 1.2;
  base_["power_losses"]["accessory_power_kw"] = -1;
  base_["drag_items"]["rotor_hub"]["area_m2"] = -0.1;
  base_["drag_items"]["rotor_hub"].erase("source");
  base_["drag_items"]["skid"] = 3;
  EXPECT_EQ(errors(base_), (Messages{"main_rotor.induced_power_factor = 0.9: must be >= 1",
                                     "drag_items.rotor_hub.source: missing key",
                                     "drag_items.rotor_hub.area_m2 = -0.1: must be >= 0",
                                     "drag_items.skid = 3: must be an object",
                                     "power_losses.transmission_efficiency = 1.2: must be <= 1",
                                     "power_losses.accessory_power_kw = -1: must be >= 0"}));
}

TEST_F(CaseLoader, NotesAreOptionalDocumentationStrings) {
  base_["main_rotor"]["notes"] = "free text";
  EXPECT_NO_THROW((void)load_case(write(base_)));
  base_["main_rotor"]["notes"] = 3;
  EXPECT_THROW((void)load_case(write(base_)), InputError);
}

// Closed form of the hub rates for the forward-tilted shaft (gs = 3 deg, anticlockwise rotor):
// the rigid-body projection x_H = (cos gs, 0, sin gs), z_H = (-sin gs, 0, cos gs) gives
// p_H = p cos gs + r sin gs, r_H = r cos gs - p sin gs; with rate_coupling_in_shaft_axes "no" the
// body rates pass unrotated. Hub velocities use the tilted axes either way.
TEST_F(CaseLoader, HubRatesFollowTheShaftTiltUnlessTheCaseOptsOut) {
  const double gs = 3.0 * std::numbers::pi / 180.0;
  const heliwake::model::Vec3 w(0.1, 0.2, 0.3), v(40.0, 1.0, 2.0);
  const Aircraft tilted = load_case(write(base_));
  const auto h = heliwake::model::hub_motion(tilted.main_rotor, v, w, 1.225);
  EXPECT_NEAR(h.omega_H.x(), 0.1 * std::cos(gs) + 0.3 * std::sin(gs), 1e-15);
  EXPECT_NEAR(h.omega_H.y(), 0.2, 1e-15);
  EXPECT_NEAR(h.omega_H.z(), 0.3 * std::cos(gs) - 0.1 * std::sin(gs), 1e-15);
  base_["main_rotor"]["rate_coupling_in_shaft_axes"] = "no";
  const Aircraft body = load_case(write(base_));
  const auto b = heliwake::model::hub_motion(body.main_rotor, v, w, 1.225);
  EXPECT_NEAR((b.omega_H - w).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.velocity_H - h.velocity_H).norm(), 0.0, 1e-12);
  base_["main_rotor"]["rate_coupling_in_shaft_axes"] = "maybe";
  EXPECT_THROW((void)load_case(write(base_)), InputError);
}

TEST_F(CaseLoader, ShaftRateInBladeVelocityDefaultsToTheKinematics) {
  EXPECT_EQ(load_case(write(base_)).main_rotor.shaft_rate_in_blade_velocity, 1.0);
  base_["main_rotor"]["shaft_rate_in_blade_velocity"] = "no";
  const Aircraft off = load_case(write(base_));
  EXPECT_EQ(off.main_rotor.shaft_rate_in_blade_velocity, 0.0);
  EXPECT_EQ(off.tail_rotor.shaft_rate_in_blade_velocity, 1.0) << "a main-rotor option";
  base_["main_rotor"]["shaft_rate_in_blade_velocity"] = true;
  EXPECT_THROW((void)load_case(write(base_)), InputError);
}

TEST_F(CaseLoader, RewrittenBaseCaseLoads) {
  // The harness itself: the unedited base case written through nlohmann loads.
  EXPECT_NO_THROW((void)load_case(write(base_)));
}

TEST_F(CaseLoader, OptionalKeysTakeTheirDefaults) {
  base_["mass"].erase("gravity_m_s2");
  base_["wake"]["affected"].erase("cabin");
  base_["main_rotor"]["airfoil"].erase("zero_lift_angle_deg");
  const Aircraft ac = load_case(write(base_));
  EXPECT_EQ(ac.gravity, 9.80665);
  EXPECT_FALSE(ac.wake_affected[static_cast<std::size_t>(heliwake::model::Component::cabin)]);
}

TEST_F(CaseLoader, FlatPlateInertiaOnTheTriangleEqualityIsAccepted) {
  // A thin plate in the x-y plane: Izz = Ixx + Iyy exactly, a physical limit, not an error.
  base_["inertia"]["ixx_kg_m2"] = 1000;
  base_["inertia"]["iyy_kg_m2"] = 2000;
  base_["inertia"]["izz_kg_m2"] = 3000;
  base_["inertia"]["ixz_kg_m2"] = 0;
  EXPECT_NO_THROW((void)load_case(write(base_)));
}

// ---- file level --------------------------------------------------------------------------------

TEST_F(CaseLoader, MissingFile) {
  const std::string path = (dir_ / "no_such_case.json").string();
  EXPECT_EQ(errors_of(path), Messages{path + ": cannot read file"});
}

TEST_F(CaseLoader, DirectoryInsteadOfFile) {
  EXPECT_EQ(errors_of(dir_.string()), Messages{dir_.string() + ": cannot read file (a directory)"});
}

TEST_F(CaseLoader, MalformedJsonTrailingComma) {
  std::string text = base_.dump(2);
  text.insert(text.rfind('}'), ",");
  const Messages m = errors_of(write_text(text));
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].rfind(
                file_ + ": invalid JSON: [json.exception.parse_error.101] parse error at line ", 0),
            0U)
      << m[0];
}

TEST_F(CaseLoader, EmptyFileIsInvalidJson) {
  const Messages m = errors_of(write_text(""));
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].rfind(file_ + ": invalid JSON: ", 0), 0U) << m[0];
}

TEST_F(CaseLoader, NumberOverflowIsInvalidJsonNotInfinity) {
  // JSON has no NaN or infinity; nlohmann refuses 1e400 with out_of_range.406 (not parse_error).
  std::string text = base_.dump(2);
  const std::string from = "\"mass_kg\": 2200";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"mass_kg\": 1e400");
  EXPECT_EQ(
      errors_of(write_text(text)),
      Messages{
          file_ +
          ": invalid JSON: [json.exception.out_of_range.406] number overflow parsing '1e400'"});
}

TEST_F(CaseLoader, NumberUnderflowBecomesZero) {
  std::string text = base_.dump(2);
  const std::string from = "\"chord_m\": 0.27";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"chord_m\": 1e-400");
  EXPECT_EQ(errors_of(write_text(text)), Messages{file_ + ": main_rotor.chord_m = 0: must be > 0"});
}

TEST_F(CaseLoader, DuplicateKeyIsReportedWithItsPath) {
  std::string text = base_.dump(2);
  const std::string from = "\"radius_m\": 4.91";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"radius_m\": 4.91, \"radius_m\": 5.5");
  const std::string from2 = "\"x\": 0.6";
  ASSERT_NE(text.find(from2), std::string::npos);
  text.replace(text.find(from2), from2.size(), "\"x\": 0.6, \"x\": 0.7");
  EXPECT_EQ(
      errors_of(write_text(text)),
      (Messages{file_ + ": fuselage.segments.cabin.share.x: duplicate key (give each key once)",
                file_ + ": main_rotor.radius_m: duplicate key (give each key once)"}));
}

TEST_F(CaseLoader, RootNotAnObject) {
  EXPECT_EQ(errors(json::array({1, 2})), Messages{"(root) = [1,2]: must be a JSON object"});
}

TEST_F(CaseLoader, EmptyObjectListsEveryMissingSection) {
  EXPECT_EQ(
      errors(json::object()),
      (Messages{"name: missing key", "description: missing key", "mass: missing key",
                "inertia: missing key", "main_rotor: missing key", "tail_rotor: missing key",
                "inflow: missing key", "fuselage: missing key", "horizontal_tail: missing key",
                "vertical_fin: missing key", "controls: missing key", "wake: missing key"}));
}

TEST_F(CaseLoader, MissingRotorSectionIsOneMessage) {
  base_.erase("main_rotor");  // no cross-field rule runs on the absent rotor
  EXPECT_EQ(errors(base_), Messages{"main_rotor: missing key"});
}

TEST_F(CaseLoader, MissingSegmentsIsOneMessage) {
  base_["fuselage"].erase("segments");  // no share-sum rule runs on absent segments
  EXPECT_EQ(errors(base_), Messages{"fuselage.segments: missing key"});
}

TEST_F(CaseLoader, SegmentNotAnObjectIsOneMessage) {
  base_["fuselage"]["segments"]["cabin"] = 1;
  EXPECT_EQ(errors(base_), Messages{"fuselage.segments.cabin = 1: must be an object"});
}

// ---- keys --------------------------------------------------------------------------------------

TEST_F(CaseLoader, UnknownTopLevelKey) {
  base_["colour"] = "red";
  EXPECT_EQ(errors(base_), Messages{"colour: unknown key"});
}

TEST_F(CaseLoader, NestedKeyWithoutUnitIsUnknownAndTheUnitKeyMissing) {
  base_["main_rotor"]["radius"] = 4.91;
  base_["main_rotor"].erase("radius_m");
  EXPECT_EQ(errors(base_),
            (Messages{"main_rotor.radius_m: missing key", "main_rotor.radius: unknown key"}));
}

TEST_F(CaseLoader, UnknownKeyTwoLevelsDown) {
  base_["main_rotor"]["airfoil"]["stall_angle"] = 15;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.airfoil.stall_angle: unknown key"});
}

TEST_F(CaseLoader, MainRotorOnlyKeyInTheTailRotorIsUnknown) {
  base_["tail_rotor"]["shaft_tilt_forward_deg"] = 0.0;
  base_["tail_rotor"]["flap_inertia_kg_m2"] = 1.0;
  EXPECT_EQ(errors(base_), (Messages{"tail_rotor.flap_inertia_kg_m2: unknown key",
                                     "tail_rotor.shaft_tilt_forward_deg: unknown key"}));
}

TEST_F(CaseLoader, MissingKey) {
  base_["mass"].erase("mass_kg");
  EXPECT_EQ(errors(base_), Messages{"mass.mass_kg: missing key"});
}

TEST_F(CaseLoader, MissingSection) {
  base_.erase("wake");
  EXPECT_EQ(errors(base_), Messages{"wake: missing key"});
}

TEST_F(CaseLoader, MissingSourceNote) {
  base_["inflow"].erase("source");
  EXPECT_EQ(errors(base_), Messages{"inflow.source: missing key"});
}

TEST_F(CaseLoader, EmptySourceNote) {
  base_["mass"]["source"] = "";
  EXPECT_EQ(errors(base_),
            Messages{"mass.source = \"\": must name the public source or state the assumption"});
}

// ---- types -------------------------------------------------------------------------------------

TEST_F(CaseLoader, StringForANumber) {
  base_["mass"]["mass_kg"] = "2200";
  EXPECT_EQ(errors(base_), Messages{"mass.mass_kg = \"2200\": must be a number"});
}

TEST_F(CaseLoader, BooleanAndNullForNumbers) {
  base_["main_rotor"]["chord_m"] = true;
  base_["tail_rotor"]["chord_m"] = nullptr;
  EXPECT_EQ(errors(base_), (Messages{"main_rotor.chord_m = true: must be a number",
                                     "tail_rotor.chord_m = null: must be a number"}));
}

TEST_F(CaseLoader, NumberForAString) {
  base_["main_rotor"]["rotation"] = 1;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.rotation = 1: must be a string"});
}

TEST_F(CaseLoader, ObjectForAnArray) {
  base_["main_rotor"]["hub_position_m"] = {{"x", 0}};
  EXPECT_EQ(errors(base_),
            Messages{"main_rotor.hub_position_m = {\"x\":0}: must be an array of numbers"});
}

TEST_F(CaseLoader, ArrayForAnObject) {
  base_["inertia"] = json::array({1433, 4973, 4099, 660});
  EXPECT_EQ(errors(base_), Messages{"inertia = [1433,4973,4099,660]: must be an object"});
}

TEST_F(CaseLoader, StringInsideAnArray) {
  base_["main_rotor"]["hub_position_m"][1] = "0";
  EXPECT_EQ(errors(base_), Messages{"main_rotor.hub_position_m[1] = \"0\": must be a number"});
}

TEST_F(CaseLoader, LongValuesAreShortenedInMessages) {
  base_["name"] =
      json::array({1234567890, 1234567890, 1234567890, 1234567890, 1234567890, 1234567890});
  EXPECT_EQ(
      errors(base_),
      Messages{
          "name = [1234567890,1234567890,1234567890,1234567890,1234567890,1...: must be a string"});
}

// ---- ranges ------------------------------------------------------------------------------------

TEST_F(CaseLoader, NegativeAndZeroMass) {
  base_["mass"]["mass_kg"] = -2200;
  EXPECT_EQ(errors(base_), Messages{"mass.mass_kg = -2200: must be > 0"});
  base_["mass"]["mass_kg"] = 0;
  EXPECT_EQ(errors(base_), Messages{"mass.mass_kg = 0: must be > 0"});
}

TEST_F(CaseLoader, GravityOutOfRange) {
  base_["mass"]["gravity_m_s2"] = 0.5;
  EXPECT_EQ(errors(base_), Messages{"mass.gravity_m_s2 = 0.5: must be >= 1"});
}

TEST_F(CaseLoader, ZeroRadius) {
  base_["main_rotor"]["radius_m"] = 0;
  // The root cut-out rule needs a valid rotor, so the radius is the only message.
  EXPECT_EQ(errors(base_), Messages{"main_rotor.radius_m = 0: must be > 0"});
}

TEST_F(CaseLoader, NegativeRotorSpeed) {
  base_["tail_rotor"]["rotor_speed_rad_s"] = -232.5;
  EXPECT_EQ(errors(base_), Messages{"tail_rotor.rotor_speed_rad_s = -232.5: must be > 0"});
}

TEST_F(CaseLoader, ZeroChord) {
  base_["main_rotor"]["chord_m"] = 0.0;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.chord_m = 0: must be > 0"});
}

TEST_F(CaseLoader, NegativeFlapInertia) {
  base_["main_rotor"]["flap_inertia_kg_m2"] = -231.7;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.flap_inertia_kg_m2 = -231.7: must be > 0"});
}

TEST_F(CaseLoader, BladeCountOne) {
  base_["main_rotor"]["blade_count"] = 1;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.blade_count = 1: must be an integer in [2, 12]"});
}

TEST_F(CaseLoader, BladeCountThirteen) {
  base_["tail_rotor"]["blade_count"] = 13;
  EXPECT_EQ(errors(base_), Messages{"tail_rotor.blade_count = 13: must be an integer in [2, 12]"});
}

TEST_F(CaseLoader, BladeCountFractional) {
  base_["main_rotor"]["blade_count"] = 2.5;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.blade_count = 2.5: must be an integer"});
}

TEST_F(CaseLoader, BladeCountWrittenAsFloatIsNotAnInteger) {
  base_["main_rotor"]["blade_count"] = 4.0;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.blade_count = 4.0: must be an integer"});
}

TEST_F(CaseLoader, BladeCountBeyondLongLongDoesNotWrap) {
  base_["main_rotor"]["blade_count"] = 18446744073709551615ULL;  // would read as -1 if wrapped
  EXPECT_EQ(
      errors(base_),
      Messages{"main_rotor.blade_count = 18446744073709551615: must be an integer in [2, 12]"});
}

TEST_F(CaseLoader, TwistOutOfRange) {
  base_["main_rotor"]["twist_deg"] = -31;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.twist_deg = -31: must be >= -30"});
}

TEST_F(CaseLoader, TipLossBelowAndAboveItsRange) {
  base_["main_rotor"]["tip_loss_factor"] = 0.7;
  base_["tail_rotor"]["tip_loss_factor"] = 1.01;
  EXPECT_EQ(errors(base_), (Messages{"main_rotor.tip_loss_factor = 0.7: must be >= 0.8",
                                     "tail_rotor.tip_loss_factor = 1.01: must be <= 1"}));
}

TEST_F(CaseLoader, NegativeRootCutout) {
  base_["main_rotor"]["root_cutout_m"] = -0.1;
  EXPECT_EQ(errors(base_), Messages{"main_rotor.root_cutout_m = -0.1: must be >= 0"});
}

TEST_F(CaseLoader, RootCutoutBeyondTheTipLossRadius) {
  // 0.97 * 4.91 = 4.7627 m: a cut-out of 4.8 m leaves no lifting blade.
  base_["main_rotor"]["root_cutout_m"] = 4.8;
  EXPECT_EQ(errors(base_),
            Messages{"main_rotor.root_cutout_m = 4.8: must be below tip_loss_factor * radius_m"});
}

TEST_F(CaseLoader, TailRootCutoutBeyondTheTipLossRadius) {
  base_["tail_rotor"]["root_cutout_m"] = 0.95;
  EXPECT_EQ(errors(base_),
            Messages{"tail_rotor.root_cutout_m = 0.95: must be below tip_loss_factor * radius_m"});
}

TEST_F(CaseLoader, InertiaIndefinite) {
  base_["inertia"]["ixz_kg_m2"] = 3000;  // 3000^2 > 1433 * 4099
  EXPECT_EQ(
      errors(base_),
      Messages{
          "inertia.ixz_kg_m2 = 3000: inertia tensor must be positive definite (ixz^2 < ixx izz)"});
}

TEST_F(CaseLoader, InertiaDiagonalViolatesTheTriangleInequality) {
  base_["inertia"]["izz_kg_m2"] = 7000;  // > ixx + iyy = 6406
  base_["inertia"]["ixz_kg_m2"] = 0;
  EXPECT_EQ(
      errors(base_),
      Messages{"inertia: principal moments violate the triangle inequality (not a physical body)"});
}

TEST_F(CaseLoader, InertiaPrincipalMomentsViolateTheTriangleInequality) {
  // Diagonal 1000, 1000, 1000 satisfies the inequality, but with ixz = 900 the principal moments
  // are 100, 1000, 1900 and 100 + 1000 < 1900.
  base_["inertia"]["ixx_kg_m2"] = 1000;
  base_["inertia"]["iyy_kg_m2"] = 1000;
  base_["inertia"]["izz_kg_m2"] = 1000;
  base_["inertia"]["ixz_kg_m2"] = 900;
  EXPECT_EQ(
      errors(base_),
      Messages{"inertia: principal moments violate the triangle inequality (not a physical body)"});
}

TEST_F(CaseLoader, HubPositionWithTwoEntries) {
  base_["main_rotor"]["hub_position_m"] = json::array({-0.08033, 0.0});
  EXPECT_EQ(errors(base_),
            Messages{"main_rotor.hub_position_m = [-0.08033,0.0]: must have exactly 3 entries"});
}

TEST_F(CaseLoader, FuselageFitWithThreeCoefficients) {
  base_["fuselage"]["x_force_n"] = json::array({-580.6, -454.0, 6.2});
  EXPECT_EQ(errors(base_),
            Messages{"fuselage.x_force_n = [-580.6,-454.0,6.2]: must have exactly 4 entries"});
}

TEST_F(CaseLoader, AirfoilStallAngleOutOfRange) {
  base_["main_rotor"]["airfoil"]["stall_angle_deg"] = 70;
  base_["horizontal_tail"]["airfoil"]["stall_angle_deg"] = 1;
  EXPECT_EQ(errors(base_), (Messages{"main_rotor.airfoil.stall_angle_deg = 70: must be <= 60",
                                     "horizontal_tail.airfoil.stall_angle_deg = 1: must be >= 2"}));
}

TEST_F(CaseLoader, QuadratureTooCoarse) {
  base_["tail_rotor"]["quadrature"]["azimuth_points"] = 4;
  EXPECT_EQ(errors(base_),
            Messages{"tail_rotor.quadrature.azimuth_points = 4: must be an integer in [8, 720]"});
}

TEST_F(CaseLoader, SegmentSharesNotSummingToOneNameTheChannel) {
  base_["fuselage"]["segments"]["cabin"]["share"]["l"] = 0.09;     // 0.09 + 0.33 + 0.33 = 0.75
  base_["fuselage"]["segments"]["tail_boom"]["share"]["y"] = 0.6;  // 0.5 + 0.15 + 0.6 = 1.25
  EXPECT_EQ(
      errors(base_),
      (Messages{"fuselage.segments.*.share.y = 1.25: shares of the three segments must sum to 1",
                "fuselage.segments.*.share.l = 0.75: shares of the three segments must sum to 1"}));
}

TEST_F(CaseLoader, SegmentShareOutOfRange) {
  base_["fuselage"]["segments"]["cowlings"]["share"]["z"] = -0.15;
  // The sum rule is not applied to shares already reported.
  EXPECT_EQ(errors(base_), Messages{"fuselage.segments.cowlings.share.z = -0.15: must be >= 0"});
}

TEST_F(CaseLoader, ControlLimitsReversed) {
  base_["controls"]["theta0_deg"] = json::array({25.0, 0.0});
  base_["controls"]["theta1c_deg"] = json::array({5, 5});
  EXPECT_EQ(errors(base_),
            (Messages{"controls.theta0_deg = [25, 0]: upper limit must exceed the lower limit",
                      "controls.theta1c_deg = [5, 5]: upper limit must exceed the lower limit"}));
}

TEST_F(CaseLoader, ControlLimitOutOfRange) {
  base_["controls"]["theta1s_deg"] = json::array({-70.0, 15.0});
  EXPECT_EQ(errors(base_), Messages{"controls.theta1s_deg[0] = -70: must be >= -60"});
}

TEST_F(CaseLoader, InvalidRotationListsTheAllowedValues) {
  base_["main_rotor"]["rotation"] = "counterclockwise";
  EXPECT_EQ(errors(base_), Messages{"main_rotor.rotation = \"counterclockwise\": must be one of "
                                    "\"anticlockwise_from_above\", \"clockwise_from_above\""});
}

TEST_F(CaseLoader, InvalidThrustDirectionListsTheAllowedValues) {
  base_["tail_rotor"]["thrust_direction"] = "starboard";
  EXPECT_EQ(
      errors(base_),
      Messages{"tail_rotor.thrust_direction = \"starboard\": must be one of \"right\", \"left\""});
}

TEST_F(CaseLoader, InvalidInflowModelListsTheAllowedValues) {
  base_["inflow"]["model"] = "Pitt-Peters";
  EXPECT_EQ(
      errors(base_),
      Messages{
          "inflow.model = \"Pitt-Peters\": must be one of \"pitt_peters\", \"uniform_dynamic\""});
}

TEST_F(CaseLoader, WakeFlagsAreYesOrNoStrings) {
  base_["wake"]["affected"]["cowlings"] = true;
  base_["wake"]["affected"]["tail_boom"] = "true";
  EXPECT_EQ(errors(base_),
            (Messages{"wake.affected.tail_boom = \"true\": must be one of \"yes\", \"no\"",
                      "wake.affected.cowlings = true: must be a string"}));
}

// ---- many at once ------------------------------------------------------------------------------

TEST_F(CaseLoader, SeveralErrorsAreReportedTogetherInReadingOrder) {
  base_["extra"] = 1;                          // root unknown key: reported at root's end
  base_["mass"]["mass_kg"] = -1;               // field
  base_["inertia"]["ixz_kg_m2"] = 3000;        // cross-field: after the fields
  base_["main_rotor"]["blade_count"] = 1;      // field
  base_["main_rotor"]["rotation"] = "cw";      // enum
  base_["tail_rotor"]["root_cutout_m"] = 1.0;  // cross-field of a valid section
  base_["inflow"].erase("model");              // missing key
  base_["fuselage"]["segments"]["cabin"]["share"]["x"] = 0.85;  // sum 1.25, valid segments
  base_["controls"]["theta0_tr_deg"] = json::array({30, -20});
  base_["wake"]["affected"]["radome"] = "yes";  // nested unknown key
  EXPECT_EQ(
      errors(base_),
      (Messages{
          "mass.mass_kg = -1: must be > 0",
          "main_rotor.blade_count = 1: must be an integer in [2, 12]",
          "main_rotor.rotation = \"cw\": must be one of \"anticlockwise_from_above\", "
          "\"clockwise_from_above\"",
          "inflow.model: missing key",
          "fuselage.segments.*.share.x = 1.25: shares of the three segments must sum to 1",
          "controls.theta0_tr_deg = [30, -20]: upper limit must exceed the lower limit",
          "wake.affected.radome: unknown key",
          "extra: unknown key",
          "tail_rotor.root_cutout_m = 1: must be below tip_loss_factor * radius_m",
          "inertia.ixz_kg_m2 = 3000: inertia tensor must be positive definite (ixz^2 < ixx izz)",
      }));
}

TEST_F(CaseLoader, WhatListsEveryMessageOnItsOwnLine) {
  base_["mass"]["mass_kg"] = 0;
  base_["main_rotor"]["chord_m"] = 0;
  try {
    (void)load_case(write(base_));
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file_ + ": mass.mass_kg = 0: must be > 0\n" + file_ +
                                         ": main_rotor.chord_m = 0: must be > 0");
  }
}

// load_case_text (the Python module's load_case_text): the same compiled aircraft as load_case of
// a file with that text (its evaluation bitwise), and the same messages naming the given name.
TEST_F(CaseLoader, TextGivesTheFilesAircraftAndNamesItsName) {
  std::ifstream in(kSourceDir + "/cases/bo105.json", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const Aircraft from_file = load_case(kSourceDir + "/cases/bo105.json");
  const Aircraft from_text = heliwake::model::load_case_text(text.str(), "bo105 text");
  EXPECT_EQ(from_text.source_file, "bo105 text");
  EXPECT_EQ(from_text.name, from_file.name);
  heliwake::model::State x = heliwake::model::State::Zero();
  x[heliwake::model::sx::u] = 30.0;
  x[heliwake::model::sx::lambda0] = 0.03;
  heliwake::model::Controls u;
  u << 8.0 * kDeg, 2.0 * kDeg, -1.0 * kDeg, 5.0 * kDeg;
  const heliwake::model::Environment env;
  const auto wake_on = heliwake::model::WakeActivation::all();
  const auto ev_file = heliwake::model::evaluate(from_file, x, u, env, wake_on);
  const auto ev_text = heliwake::model::evaluate(from_text, x, u, env, wake_on);
  for (int i = 0; i < heliwake::model::kStateCount; ++i)
    EXPECT_EQ(ev_text.x_dot[i], ev_file.x_dot[i]);

  base_["mass"]["mass_kg"] = 0;
  const std::string bad = base_.dump(2);
  Messages from_bad_text;
  try {
    (void)heliwake::model::load_case_text(bad, "my case");
  } catch (const InputError& e) {
    from_bad_text = e.messages();
  }
  EXPECT_EQ(from_bad_text, Messages{"my case: mass.mass_kg = 0: must be > 0"});
  EXPECT_EQ(errors_of(write_text(bad)), Messages{file_ + ": mass.mass_kg = 0: must be > 0"});
  try {
    (void)heliwake::model::load_case_text("{\"name\": ", "cut");
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cut: invalid JSON", 0), 0u) << e.what();
  }
}

}  // namespace
