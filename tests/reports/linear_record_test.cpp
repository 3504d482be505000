// The one JSON record of a linear model and of the perturbation amplitudes
// (reports/linear_record.hpp): exact round trips through the text the files hold (dump_json),
// errors that name the record and the key, and the amplitudes file's rules and messages.

#include "reports/linear_record.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "linearize/test_support.hpp"
#include "model/json_reader.hpp"
#include "model/units.hpp"

namespace hl = heliwake::linearize;
namespace rp = heliwake::reports;
namespace model = heliwake::model;
namespace sx = heliwake::model::sx;
namespace cu = heliwake::model::cu;
using heliwake::kDeg;
using heliwake::test::two_time_scale;

namespace {

/// The record as a file holds it, read back.
hl::LinearModel through_text(const hl::LinearModel& m) {
  return rp::linear_model_from_record(rp::Json::parse(rp::dump_json(rp::linear_model_record(m))));
}

std::string record_error(const rp::Json& record) {
  try {
    (void)rp::linear_model_from_record(record, "f.json: reduced_model");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(LinearModelRecord, RoundTripThroughTheFileTextIsExact) {
  hl::LinearModel m = two_time_scale(40.0);
  // Awkward doubles: the shortest round-trip text must give every bit back.
  m.A(0, 1) = -0.0;
  m.A(2, 3) = 5e-324;                   // smallest subnormal
  m.A(3, 2) = 2.2250738585072009e-308;  // largest subnormal
  m.A(1, 1) = 0.1 + 0.2;
  m.A(1, 2) = std::numeric_limits<double>::max();
  m.A(2, 1) = 9007199254740993.0;  // rounds to 2^53
  m.B(0, 0) = std::nextafter(1.0, 2.0);
  m.state_fits[1].nonlinearity_index = std::numeric_limits<double>::infinity();  // zero slope
  m.input_fits[0].slope_spread = std::numeric_limits<double>::quiet_NaN();
  const hl::LinearModel r = through_text(m);
  EXPECT_TRUE(heliwake::test::same_bits(r.A, m.A));
  EXPECT_TRUE(heliwake::test::same_bits(r.B, m.B));
  EXPECT_TRUE(heliwake::test::same_bits(r.C, m.C));
  EXPECT_TRUE(heliwake::test::same_bits(r.D, m.D));
  EXPECT_TRUE(heliwake::test::same_bits(r.x0, m.x0));
  EXPECT_TRUE(heliwake::test::same_bits(r.u0, m.u0));
  EXPECT_TRUE(heliwake::test::same_bits(r.state_amplitudes, m.state_amplitudes));
  EXPECT_TRUE(heliwake::test::same_bits(r.input_amplitudes, m.input_amplitudes));
  EXPECT_EQ(r.states, m.states);
  EXPECT_EQ(r.inputs, m.inputs);
  EXPECT_EQ(r.outputs, m.outputs);
  EXPECT_EQ(r.method, m.method);
  EXPECT_EQ(r.ladder_nodes, m.ladder_nodes);
  ASSERT_EQ(r.state_fits.size(), m.state_fits.size());
  for (std::size_t i = 0; i < m.state_fits.size(); ++i) {
    EXPECT_TRUE(heliwake::test::same_bits(r.state_fits[i].amplitude, m.state_fits[i].amplitude));
    EXPECT_TRUE(heliwake::test::same_bits(r.state_fits[i].nonlinearity_index,
                                          m.state_fits[i].nonlinearity_index));
    EXPECT_TRUE(
        heliwake::test::same_bits(r.state_fits[i].slope_spread, m.state_fits[i].slope_spread));
  }
  EXPECT_TRUE(std::isnan(r.input_fits[0].slope_spread));
  EXPECT_EQ(r.input_fits[1].slope_spread, 1.0 / 3.0);
  // Matrices are arrays of rows; non-finite numbers are strings.
  const rp::Json j = rp::linear_model_record(m);
  ASSERT_EQ(j.at("B").size(), 7u);
  ASSERT_EQ(j.at("B").at(0).size(), 2u);
  EXPECT_EQ(j.at("B").at(3).at(1).get<double>(), m.B(3, 1));
  EXPECT_EQ(j.at("state_fits").at(1).at("nonlinearity_index"), "inf");
  EXPECT_EQ(j.at("dimensions").at("outputs"), 3);
  // The text is deterministic: writing the read-back model gives the same bytes.
  EXPECT_EQ(rp::dump_json(rp::linear_model_record(r)), rp::dump_json(j));
}

TEST(LinearModelRecord, EmptyBlocksAndListsRoundTrip) {
  hl::LinearModel m;
  m.A = Eigen::MatrixXd::Identity(2, 2);
  m.B = Eigen::MatrixXd::Zero(2, 0);
  m.C = Eigen::MatrixXd::Zero(0, 2);
  m.D = Eigen::MatrixXd::Zero(0, 0);
  m.x0 = Eigen::VectorXd::Zero(2);
  m.u0 = Eigen::VectorXd::Zero(0);
  const hl::LinearModel r = through_text(m);
  EXPECT_EQ(r.B.rows(), 2);
  EXPECT_EQ(r.B.cols(), 0);
  EXPECT_EQ(r.C.cols(), 2);
  EXPECT_EQ(r.state_amplitudes.size(), 0);
  EXPECT_TRUE(r.states.empty());
  m.states = hl::state_layout({"only one"});
  EXPECT_THROW((void)rp::linear_model_record(m), std::invalid_argument);
}

TEST(LinearModelRecord, MalformedRecordsNameTheRecordAndTheKey) {
  const rp::Json good = rp::linear_model_record(two_time_scale(40.0));
  rp::Json j = good;
  j["A"][1] = rp::Json::array({1.0});
  EXPECT_EQ(record_error(j), "f.json: reduced_model: \"A\": row 1 must have 7 entries");
  j = good;
  j.erase("C");
  EXPECT_EQ(record_error(j), "f.json: reduced_model: \"C\": missing");
  j = good;
  j["dimensions"]["states"] = -1;
  EXPECT_EQ(record_error(j),
            "f.json: reduced_model: \"dimensions.states\": must be a non-negative integer");
  j = good;
  j["x0"][0] = "fast";
  EXPECT_EQ(record_error(j),
            "f.json: reduced_model: \"x0\": expected a number or \"inf\"/\"-inf\"/\"nan\", got "
            "\"fast\"");
  j = good;
  j["state_amplitudes"] = rp::Json::array({1.0});
  EXPECT_EQ(record_error(j),
            "f.json: reduced_model: \"state_amplitudes\": has 1 entries, expected 7");
  j = good;
  j["output_names"] = rp::Json::array({"y0"});
  EXPECT_EQ(record_error(j),
            "f.json: reduced_model: \"output_names\": has 1 entries, expected 3 (or none)");
  EXPECT_EQ(record_error(rp::Json::array()), "f.json: reduced_model: is not a JSON object");
}

TEST(AmplitudesRecord, FileOverridesKindsThenVariablesInFileUnits) {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "kinds": {"velocity_m_s": 1.5, "rate_deg_s": 4, "inflow": 0.001},
    "variables": {"u_m_s": 2.0, "theta0_deg": 1.0, "beta1c_dot_deg_s": 20, "lambda0": 0.003}})");
  const hl::Amplitudes a = rp::amplitudes_from_record(doc, "amp.json");
  EXPECT_EQ(a.state[sx::u], 2.0);         // variable beats kind
  EXPECT_EQ(a.state[sx::v], 1.5);         // kind beats default
  EXPECT_EQ(a.state[sx::q], 4.0 * kDeg);  // deg/s -> rad/s
  EXPECT_EQ(a.state[sx::beta1c_dot], 20.0 * kDeg);
  EXPECT_EQ(a.state[sx::lambda0], 0.003);
  EXPECT_EQ(a.state[sx::lambda1s], 0.001);
  EXPECT_EQ(a.controls[cu::theta0], 1.0 * kDeg);
  EXPECT_EQ(a.controls[cu::theta1s], 0.5 * kDeg);  // default
  EXPECT_EQ(a.state[sx::phi], 2.0 * kDeg);         // default
  // Empty file: the defaults.
  const hl::Amplitudes d = rp::amplitudes_from_record(nlohmann::json::object(), "empty.json");
  EXPECT_TRUE(heliwake::test::same_bits(Eigen::VectorXd(d.state),
                                        Eigen::VectorXd(hl::Amplitudes::from_kinds().state)));
  // Written form reads back (deg round trip: within one rounding per conversion).
  const hl::Amplitudes r = rp::amplitudes_from_record(
      nlohmann::json::parse(rp::dump_json(rp::amplitudes_record(a))), "rt.json");
  for (int i = 0; i < model::kStateCount; ++i)
    EXPECT_NEAR(r.state[i], a.state[i], 4e-16 * a.state[i]) << i;
  for (int k = 0; k < model::kControlCount; ++k)
    EXPECT_NEAR(r.controls[k], a.controls[k], 4e-16 * a.controls[k]) << k;
  EXPECT_EQ(rp::amplitude_key(model::kStateTable[sx::beta0_dot]), "beta0_dot_deg_s");
  EXPECT_EQ(rp::amplitude_key(model::kStateTable[sx::lambda0_tr]), "lambda0_tr");
  EXPECT_EQ(rp::amplitude_key(model::kStateTable[sx::x]), "x_m");
  EXPECT_EQ(rp::kind_key(model::VariableKind::flap_rate), "flap_rate_deg_s");
}

TEST(AmplitudesRecord, BadFileListsEveryViolationWithPathValueAndRule) {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "kinds": {"velocity_m_s": -1, "rate": 5, "angle_deg": "2"},
    "variables": {"theta0_rad": 0.01, "lambda0": 0.5, "p_deg_s": 0, "foo": 1},
    "method": "region"})");
  try {
    rp::amplitudes_from_record(doc, "amp.json");
    FAIL() << "no throw";
  } catch (const model::InputError& e) {
    const std::vector<std::string> expected{
        "amp.json: method: unknown key: expected \"kinds\" and/or \"variables\"",
        "amp.json: kinds.angle_deg = \"2\": must be a number",
        "amp.json: kinds.rate: unknown key: expected one of angle_deg, rate_deg_s, velocity_m_s, "
        "position_m, flap_deg, flap_rate_deg_s, inflow, control_deg",
        "amp.json: kinds.velocity_m_s = -1: must be > 0",
        "amp.json: variables.foo: unknown key: expected <state or control name>_<unit> such as "
        "u_m_s, p_deg_s, theta_deg, beta1c_dot_deg_s, lambda0, theta0_deg",
        "amp.json: variables.lambda0 = 0.5: must be <= 0.05",
        "amp.json: variables.p_deg_s = 0: must be > 0",
        "amp.json: variables.theta0_rad: unknown key: wrong or missing unit, the amplitude of "
        "theta0 is given as \"theta0_deg\""};
    EXPECT_EQ(e.messages(), expected);
  }
  EXPECT_THROW(rp::amplitudes_from_record(nlohmann::json::array(), "a.json"), model::InputError);
  EXPECT_THROW(rp::amplitudes_from_record(nlohmann::json::parse(R"({"kinds": 3})"), "a.json"),
               model::InputError);
  EXPECT_THROW(rp::load_amplitudes("/nonexistent/amp.json"), model::InputError);
}
