// The one record of a trim point and of a mode (reports/point_record.hpp): their keys, their order
// (the five keys every mode starts with), exact numbers, and the study mode's round trip.

#include "reports/point_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace rp = heliwake::reports;
namespace model = heliwake::model;
namespace analysis = heliwake::analysis;

namespace {

std::vector<std::string> keys_of(const rp::Json& j) {
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  return keys;
}

const std::vector<std::string> kModeStart{"real", "imag", "wn_rad_s", "damping", "label"};

}  // namespace

TEST(PointRecord, AnalysisModeStartsWithTheKeysEveryFileUsesAndKeepsNonFiniteTimes) {
  analysis::Mode m;
  m.real = -0.5;
  m.imag = 2.0;
  m.wn_rad_s = std::hypot(0.5, 2.0);
  m.zeta = 0.5 / m.wn_rad_s;
  m.label = "dutch_roll";
  m.t_double_s = std::numeric_limits<double>::infinity();
  m.participation = Eigen::Vector2d(0.25, 0.75);
  const rp::Json j = rp::mode_record(m, {"v", "r"});
  const std::vector<std::string> keys = keys_of(j);
  ASSERT_GE(keys.size(), kModeStart.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 5), kModeStart);
  EXPECT_EQ(j.at("damping").get<double>(), m.zeta);
  EXPECT_EQ(j.at("t_double_s"), "inf");  // JSON has no infinity
  EXPECT_EQ(j.at("participation").at("r").get<double>(), 0.75);
  EXPECT_EQ(rp::dump_json(j).find("zeta"), std::string::npos);
}

TEST(PointRecord, StudyModeRoundTripsBitwiseWithTheSameFirstKeys) {
  rp::ModeRecord m;
  m.real = 0.1 + 0.2;  // not a short decimal
  m.imag = -0.0;
  m.wn_rad_s = std::nextafter(1.0, 2.0);
  m.damping = -1.0;
  m.label = "phugoid";
  m.step_label = "heave";
  m.branch = 3;
  const rp::Json j = rp::mode_record(m);
  const std::vector<std::string> keys = keys_of(j);
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 5), kModeStart);
  const rp::ModeRecord r = rp::mode_from_record(rp::Json::parse(rp::dump_json(j)));
  EXPECT_EQ(r.real, m.real);
  EXPECT_TRUE(std::signbit(r.imag));
  EXPECT_EQ(r.wn_rad_s, m.wn_rad_s);
  EXPECT_EQ(r.damping, -1.0);
  EXPECT_EQ(r.label, "phugoid");
  EXPECT_EQ(r.step_label, "heave");
  EXPECT_EQ(r.branch, 3);
  rp::Json bad = j;
  bad.erase("branch");
  EXPECT_ANY_THROW((void)rp::mode_from_record(bad));
}

TEST(PointRecord, TrimPointHasEveryStateControlAndComponentByName) {
  rp::PointRecord p;
  p.speed_kt = 40;
  p.converged = false;
  p.status = "max_iterations";
  p.x[model::sx::u] = 20.5;
  p.u[model::cu::theta0_tr] = 0.1;
  p.scaled_residual = std::numeric_limits<double>::quiet_NaN();
  p.residual_names = {"u_dot", "w_dot"};
  p.residuals = {1e-9, -2e-9};
  p.activation[1] = 0.5;
  p.component_factor[0] = 0.25;
  p.loads[0].force_B = model::Vec3(1, 2, 3);
  const rp::Json j = rp::trim_point_record(p, {"vf", 2.0, -3.0, 1.5, 1000.0});
  const std::vector<std::string> expected{
      "speed_kt",        "config",     "condition",    "wake_activation", "converged",
      "status",          "message",    "iterations",   "attempts",        "model_evaluations",
      "scaled_residual", "residuals",  "airspeed_m_s", "density_kg_m3",   "state",
      "controls",        "main_rotor", "tail_rotor",   "total_power_w",   "components"};
  EXPECT_EQ(keys_of(j), expected);
  EXPECT_EQ(j.at("state").size(), static_cast<std::size_t>(model::kStateCount));
  EXPECT_EQ(j.at("state").at("u").get<double>(), 20.5);
  EXPECT_EQ(j.at("controls").at("theta0_tr").get<double>(), 0.1);
  EXPECT_EQ(j.at("condition").at("sideslip_deg").get<double>(), -3.0);
  EXPECT_EQ(j.at("condition").at("altitude_m").get<double>(), 1000.0);
  EXPECT_EQ(j.at("wake_activation").at("vf").get<double>(), 0.5);
  EXPECT_EQ(j.at("scaled_residual"), "nan");
  EXPECT_EQ(j.at("residuals").at("w_dot").get<double>(), -2e-9);
  EXPECT_EQ(j.at("components").size(), static_cast<std::size_t>(model::kComponentCount));
  const auto& first = j.at("components").at(model::kComponentNames[0]);
  EXPECT_EQ(first.at("factor").get<double>(), 0.25);
  EXPECT_EQ(first.at("force_n").at(2).get<double>(), 3.0);
  EXPECT_FALSE(j.at("converged").get<bool>());
}
