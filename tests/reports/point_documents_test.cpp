// The single-point documents built once for the CLI and the Python module
// (reports/point_documents.hpp): the mode record's keys, the column names, and the evaluation
// record against the evaluation it describes (force balance, one entry per component and target).

#include "reports/point_documents.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/case_loader.hpp"
#include "model/test_support.hpp"

namespace rp = heliwake::reports;
namespace model = heliwake::model;
namespace analysis = heliwake::analysis;

TEST(PointDocuments, ColumnNamesCarryTheDisplayUnit) {
  EXPECT_EQ(rp::display_column_name(model::sx::p), "p_deg_s");
  EXPECT_EQ(rp::display_column_name(model::sx::theta), "theta_deg");
  EXPECT_EQ(rp::display_column_name(model::sx::u), "u_m_s");
  EXPECT_EQ(rp::display_column_name(model::sx::x), "x_m");
  EXPECT_EQ(rp::display_column_name(model::sx::lambda0), "lambda0");
}

TEST(PointDocuments, EvaluationRecordBalancesTheForcesItLists) {
  const model::Aircraft& ac = heliwake::test::bo105();
  model::State x = model::State::Zero();
  x[model::sx::u] = 20.0;
  x[model::sx::lambda0] = 0.05;
  model::Controls u;
  u << 10.0 * std::acos(-1.0) / 180.0, 0.0, 0.0, 5.0 * std::acos(-1.0) / 180.0;
  model::WakeActivation all;
  all.a.fill(1.0);
  model::EvaluationDetail detail;
  const model::Evaluation ev = model::evaluate_detail(ac, x, u, model::Environment{}, all, detail);
  const rp::Json j = rp::evaluation_record(x, all, ev, detail);
  ASSERT_EQ(j.at("components").size(), static_cast<std::size_t>(model::kComponentCount));
  ASSERT_EQ(j.at("wake").at("targets").size(), static_cast<std::size_t>(model::kWakeTargetCount));
  // Total force = gravity + the sum of the components (the record's own numbers).
  for (int axis = 0; axis < 3; ++axis) {
    double sum = j.at("gravity_force_n").at(axis).get<double>();
    double scale = std::abs(sum);
    for (const auto& c : j.at("components")) {
      sum += c.at("force_n").at(axis).get<double>();
      scale = std::max(scale, std::abs(c.at("force_n").at(axis).get<double>()));
    }
    // Rounding of a dozen additions of loads up to ~2e4 N: 1e-9 relative is far above it.
    EXPECT_NEAR(sum, j.at("total_force_n").at(axis).get<double>(), 1e-9 * scale) << axis;
  }
  EXPECT_EQ(j.at("state_derivative").size(), static_cast<std::size_t>(model::kStateCount));
  EXPECT_EQ(j.at("state_derivative").at("u_dot").get<double>(), ev.x_dot[model::sx::u]);
  EXPECT_EQ(j.at("inflow").at("lambda0").get<double>(), 0.05);
  EXPECT_EQ(j.at("wake").at("targets").at("ht").at("activation").get<double>(), 1.0);
}
