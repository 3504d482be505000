// The case loader's two stages (issue 22, deliverable 4): read_case gives the file's fields in the
// file's own units, compile_case turns a spec into the aircraft the model evaluates. A spec can be
// edited between the two (a design sweep), and the compiled aircraft follows the edit exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "model/case_loader.hpp"
#include "model/evaluate.hpp"
#include "model/test_support.hpp"
#include "model/units.hpp"

namespace {

using namespace heliwake;
using model::CaseSpec;
using model::compile_case;
using model::kDeg;
using model::read_case;

nlohmann::json bo105_json() {
  std::ifstream in(test::source_path("cases/bo105.json"));
  return nlohmann::json::parse(in);
}

TEST(CaseSpec, ReadCaseKeepsTheFilesFieldsAndUnits) {
  const nlohmann::json j = bo105_json();
  const CaseSpec spec = read_case(test::source_path("cases/bo105.json"));
  EXPECT_EQ(spec.name, j["name"].get<std::string>());
  EXPECT_EQ(spec.mass_kg, j["mass"]["mass_kg"].get<double>());
  EXPECT_EQ(spec.ixz_kg_m2, j["inertia"]["ixz_kg_m2"].get<double>());
  EXPECT_EQ(spec.main_rotor.twist_deg, j["main_rotor"]["twist_deg"].get<double>());
  EXPECT_EQ(spec.main_rotor.shaft_tilt_deg,
            j["main_rotor"]["shaft_tilt_forward_deg"].get<double>());
  EXPECT_EQ(spec.tail_rotor.radius, j["tail_rotor"]["radius_m"].get<double>());
  EXPECT_EQ(spec.horizontal_tail.incidence_deg,
            j["horizontal_tail"]["incidence_deg"].get<double>());
  EXPECT_EQ(spec.fuselage.pitch_moment_n_m,
            j["fuselage"]["pitch_moment_n_m"].get<std::vector<double>>());
  EXPECT_EQ(spec.control_min_deg[0], j["controls"]["theta0_deg"][0].get<double>());
  EXPECT_EQ(spec.control_max_deg[3], j["controls"]["theta0_tr_deg"][1].get<double>());
}

TEST(CaseSpec, CompileConvertsToSiAndRadians) {
  const CaseSpec spec = read_case(test::source_path("cases/bo105.json"));
  const model::Aircraft ac = compile_case(spec);
  EXPECT_DOUBLE_EQ(ac.main_rotor.twist, spec.main_rotor.twist_deg * kDeg);
  EXPECT_DOUBLE_EQ(ac.control_min[1], spec.control_min_deg[1] * kDeg);
  EXPECT_DOUBLE_EQ(ac.main_rotor.root_cutout, spec.main_rotor.root_cutout / spec.main_rotor.radius);
  EXPECT_DOUBLE_EQ(ac.main_rotor.solidity, spec.main_rotor.blade_count * spec.main_rotor.chord /
                                               (std::numbers::pi * spec.main_rotor.radius));
  EXPECT_EQ(ac.surfaces[0].area, spec.horizontal_tail.area_m2);
}

// load_case is the two stages in a row: the same aircraft to the last bit (one evaluation's
// state derivative, wake on, compared exactly).
TEST(CaseSpec, LoadCaseIsReadThenCompile) {
  const std::string path = test::source_path("cases/bo105.json");
  const model::Aircraft a = model::load_case(path);
  const model::Aircraft b = compile_case(read_case(path));
  model::State x = model::State::Zero();
  x[model::sx::u] = 40.0;
  x[model::sx::w] = 1.0;
  x[model::sx::lambda0] = 0.03;
  x[model::sx::lambda0_tr] = 0.05;
  model::Controls c;
  c << 8 * kDeg, -2 * kDeg, 1 * kDeg, 5 * kDeg;
  const model::Environment env;
  // The wake on: its meshes are compiled too.
  const auto ea = model::evaluate(a, x, c, env, model::WakeActivation::all());
  const auto eb = model::evaluate(b, x, c, env, model::WakeActivation::all());
  for (int i = 0; i < x.size(); ++i) EXPECT_EQ(ea.x_dot[i], eb.x_dot[i]) << "state " << i;
}

// Editing the spec is a design change: doubling the horizontal-tail area doubles its loads, and
// nothing else in the aircraft changes.
TEST(CaseSpec, AnEditedSpecCompilesToTheEditedAircraft) {
  CaseSpec spec = read_case(test::source_path("cases/bo105.json"));
  const model::Aircraft base = compile_case(spec);
  spec.horizontal_tail.area_m2 *= 2.0;
  const model::Aircraft edited = compile_case(spec);
  EXPECT_EQ(edited.surfaces[0].area, 2.0 * base.surfaces[0].area);
  EXPECT_EQ(edited.surfaces[1].area, base.surfaces[1].area);
  EXPECT_EQ(edited.main_rotor.lock_number, base.main_rotor.lock_number);
  const model::Vec3 v(60.0, 0.0, 3.0);
  const auto l0 = model::surface_loads(base.surfaces[0], v, 1.225);
  const auto l1 = model::surface_loads(edited.surfaces[0], v, 1.225);
  EXPECT_NEAR((l1.force_B - 2.0 * l0.force_B).norm(), 0.0, 1e-12 * l0.force_B.norm());
}

}  // namespace
