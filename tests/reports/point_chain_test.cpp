// Outputs chain into inputs: a trim written by the real writers (trim.json of `heliwake trim`,
// a study's linear_models/*.json) is read back by model::load_point and evaluated. The state
// derivative there is the trim's own, bit for bit, and ~zero in every trimmed equation: an
// independent check that the loader puts every state, control and activation where it belongs.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "linearize/helicopter.hpp"
#include "model/case_loader.hpp"
#include "model/json_reader.hpp"
#include "model/point_loader.hpp"
#include "model/units.hpp"
#include "reports/files.hpp"
#include "reports/point_documents.hpp"
#include "reports/study.hpp"
#include "reports/writers.hpp"
#include "trim/trim.hpp"

namespace {

namespace fs = std::filesystem;
namespace sx = heliwake::model::sx;
using namespace heliwake;

using heliwake::kKnot;

class PointChain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    aircraft = new model::Aircraft(model::load_case(HELIWAKE_SOURCE_DIR "/cases/bo105.json"));
    trim::Trimmer trimmer(*aircraft);
    trim::FlightCondition c;
    results = new std::vector<trim::TrimResult>(
        trimmer.sweep({0.0, 40.0 * kKnot}, c, reports::config_activation("ht")));
    dir = fs::temp_directory_path() / ("heliwake_point_chain_" + std::to_string(getpid()));
    fs::create_directories(dir);
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir);
    delete results;
    delete aircraft;
  }

  /// The trimmed equations (rigid body, flapping, inflow) of `x_dot`, all ~zero at a trim.
  static void expect_trimmed(const model::State& x_dot) {
    for (int i : {sx::phi, sx::theta, sx::psi, sx::p, sx::q, sx::r, sx::u, sx::v, sx::w, sx::beta0,
                  sx::beta1c, sx::beta1s, sx::beta0_dot, sx::beta1c_dot, sx::beta1s_dot,
                  sx::lambda0, sx::lambda1c, sx::lambda1s, sx::lambda0_tr})
      EXPECT_NEAR(x_dot[i], 0.0, 1e-6) << model::kStateTable[static_cast<std::size_t>(i)].name;
  }

  /// trim.json of these trims (speed kt each), all of configuration "ht", by the real writer.
  static std::string trim_file(const std::vector<std::pair<const trim::TrimResult*, double>>& t) {
    std::vector<reports::PointRecord> records;
    for (const auto& [r, v] : t) records.push_back(reports::point_from_trim(*aircraft, v, *r));
    std::vector<reports::TrimRow> rows;
    for (const auto& rec : records) rows.push_back({&rec, "ht"});
    return reports::trim_json("cases/bo105.json", rows);
  }

  static model::Aircraft* aircraft;
  static std::vector<trim::TrimResult>* results;
  static fs::path dir;
};
model::Aircraft* PointChain::aircraft = nullptr;
std::vector<trim::TrimResult>* PointChain::results = nullptr;
fs::path PointChain::dir;

TEST_F(PointChain, TrimJsonPointEvaluatesToItsTrim) {
  const auto& r = *results;
  ASSERT_TRUE(r.at(0).converged && r.at(1).converged);
  const fs::path file = dir / "trim.json";
  reports::write_atomic(file, trim_file({{&r[0], 0.0}, {&r[1], 40.0}}));
  const model::OperatingPoint pt = model::load_point(file.string(), {{}, 40.0, {}});
  EXPECT_EQ(pt.x, r[1].x);
  EXPECT_EQ(pt.u, r[1].u);
  EXPECT_EQ(pt.activation.a, r[1].activation.a);
  const model::Evaluation ev =
      model::evaluate(*aircraft, pt.x, pt.u, pt.environment, pt.activation);
  EXPECT_EQ(ev.x_dot, r[1].evaluation.x_dot);  // the same model input, bit for bit
  expect_trimmed(ev.x_dot);
  EXPECT_NEAR(ev.x_dot[sx::x], 40.0 * kKnot, 1e-4);  // flying forward at the trim speed
  // By index: the hover point.
  EXPECT_EQ(model::load_point(file.string(), {0, {}, {}}).x, r[0].x);
}

TEST_F(PointChain, TrimJsonPointLinearizesLikeItsTrim) {
  // The operating point read from trim.json is the trim's own (state, controls, default
  // environment, activation), so the linearizer, which takes nothing else, gives the trim's
  // linearization bit for bit.
  const auto& r = *results;
  ASSERT_TRUE(r.at(1).converged);
  const fs::path file = dir / "trim_linearize.json";
  reports::write_atomic(file, trim_file({{&r[1], 40.0}}));
  const model::OperatingPoint pt = model::load_point(file.string());
  const linearize::HelicopterLinearization from_file = linearize::linearize_point(*aircraft, pt);
  const linearize::HelicopterLinearization from_trim = linearize::linearize_trim(*aircraft, r[1]);
  EXPECT_EQ(from_file.environment.density_kg_m3, r[1].evaluation.density);
  EXPECT_EQ(from_file.full.A, from_trim.full.A);
  EXPECT_EQ(from_file.full.B, from_trim.full.B);
  EXPECT_EQ(from_file.reduced.A, from_trim.reduced.A);
  EXPECT_EQ(from_file.reduced.B, from_trim.reduced.B);
}

TEST_F(PointChain, TrimStatusIsWrittenAsItsTextAndNamedWhenLoaded) {
  // TrimResult::status is a trim::SolveStatus; trim.json and the study's trim record carry its
  // text (trim::to_string), and the loader names it when it refuses an unconverged point.
  const auto& r = *results;
  ASSERT_TRUE(r.at(0).converged && r.at(1).converged);
  trim::TrimResult failed = r[1];
  failed.converged = false;
  failed.status = trim::SolveStatus::max_iterations;
  const fs::path file = dir / "trim_status.json";
  reports::write_atomic(file, trim_file({{&r[0], 0.0}, {&failed, 40.0}}));
  const auto doc = nlohmann::json::parse(reports::read_text(file));
  EXPECT_EQ(doc.at("points").at(0).at("status"), "converged");
  EXPECT_EQ(doc.at("points").at(1).at("status"), "max_iterations");
  EXPECT_EQ(reports::point_from_trim(*aircraft, 0.0, r[0]).status, "converged");
  EXPECT_EQ(reports::point_from_trim(*aircraft, 40.0, failed).status, "max_iterations");
  try {
    (void)model::load_point(file.string(), {1, {}, {}});
    ADD_FAILURE() << "an unconverged point loaded";
  } catch (const model::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge (max_iterations)"), std::string::npos)
        << e.what();
  }
}

TEST_F(PointChain, LinearizationDocumentPointIsItsTrim) {
  // `heliwake linearize --out` writes the trim point record as its operating_point, and the
  // loader reads it with trim.json's reader: the point is the trim's own.
  const auto& r = *results;
  ASSERT_TRUE(r.at(1).converged);
  const linearize::HelicopterLinearization lin = linearize::linearize_trim(*aircraft, r[1]);
  const fs::path file = dir / "linearization.json";
  reports::write_atomic(file, reports::dump_json(reports::linearization_document(
                                  {"cases/bo105.json", 40.0, "ht", "region", {0, 10, 20, 30, 40}},
                                  *aircraft, r[1], lin)));
  const model::OperatingPoint pt = model::load_point(file.string());
  EXPECT_EQ(pt.x, r[1].x);
  EXPECT_EQ(pt.u, r[1].u);
  EXPECT_EQ(pt.activation.a, r[1].activation.a);
  const auto doc = nlohmann::json::parse(reports::read_text(file));
  EXPECT_EQ(doc.at("operating_point").at("config"), "ht");
  EXPECT_EQ(doc.at("operating_point").at("state").at("u").get<double>(), r[1].x[sx::u]);
  EXPECT_EQ(doc.at("operating_point").at("continuation_kt").size(), 5u);
}

TEST_F(PointChain, LinearModelTrimPointEvaluatesToItsTrim) {
  const auto& r = *results;
  ASSERT_TRUE(r.at(1).converged);
  reports::StudyData d;
  d.case_info = {"cases/bo105.json", aircraft->name, "0"};
  reports::ConfigResult c;
  c.config = "ht";
  c.points.push_back(reports::point_from_trim(*aircraft, 40.0, r[1]));
  const fs::path file = dir / "40kt_ht.json";
  reports::write_atomic(file, reports::linear_model_json(d, c, c.points[0]));
  const model::OperatingPoint pt = model::load_point(file.string());
  EXPECT_EQ(pt.x, r[1].x);
  EXPECT_EQ(pt.u, r[1].u);
  EXPECT_EQ(pt.activation.a, r[1].activation.a);
  const model::Evaluation ev =
      model::evaluate(*aircraft, pt.x, pt.u, pt.environment, pt.activation);
  EXPECT_EQ(ev.x_dot, r[1].evaluation.x_dot);
  expect_trimmed(ev.x_dot);
}

TEST_F(PointChain, LinearModelRecordsTheStudysFlightCondition) {
  // trim_point is the trim point record: the study's flight condition and the point's own
  // configuration and activation.
  const auto& r = *results;
  ASSERT_TRUE(r.at(1).converged);
  reports::StudyData d;
  d.case_info = {"cases/bo105.json", aircraft->name, "0"};
  reports::ConfigResult c;
  c.config = "ht";
  c.points.push_back(reports::point_from_trim(*aircraft, 40.0, r[1]));
  d.settings.climb_deg = 2.5;
  d.settings.altitude_m = 2000.0;
  const auto doc = nlohmann::json::parse(reports::linear_model_json(d, c, c.points[0]));
  const auto& t = doc.at("trim_point");
  EXPECT_EQ(doc.at("format_version"), 2);
  EXPECT_EQ(t.at("condition").at("climb_deg").get<double>(), 2.5);
  EXPECT_EQ(t.at("condition").at("altitude_m").get<double>(), 2000.0);
  EXPECT_EQ(t.at("config"), "ht");
  EXPECT_EQ(t.at("wake_activation").at("ht").get<double>(), 1.0);
  EXPECT_EQ(t.at("wake_activation").at("vf").get<double>(), 0.0);
  EXPECT_EQ(t.at("speed_kt").get<double>(), 40.0);
}

}  // namespace
