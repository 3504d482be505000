// The trim's result as the rest of the pipeline sees it (issue 22, deliverable 2): the operating
// point a TrimResult converts to carries its state, controls, environment and activation
// exactly, and it is the point the model was evaluated at (the evaluation and the density are
// reproduced bit for bit from it alone); its status is a SolveStatus whose text the outputs show;
// the solvers' options are set by name with the former defaults, and their summaries print one
// line (brief()).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "model/operating_point.hpp"
#include "model/test_support.hpp"
#include "trim/trim.hpp"

namespace heliwake::trim {
namespace {

namespace sx = model::sx;

TEST(TrimResult, OperatingPointCarriesStateControlsEnvironmentAndActivationExactly) {
  // Every field set to a distinct value that no default has: a dropped or swapped field shows.
  TrimResult r;
  for (int i = 0; i < model::kStateCount; ++i) r.x[i] = 0.1 * (i + 1) + 1.0 / 3.0;
  for (int k = 0; k < model::kControlCount; ++k) r.u[k] = -0.01 * (k + 1) - 1.0 / 7.0;
  r.environment.density_from_altitude = false;
  r.environment.density_kg_m3 = 1.0 / 1.1;
  r.environment.temperature_offset_k = 12.5;
  r.environment.wind_E = model::Vec3(1.0 / 3.0, -2.0, 0.25);
  r.environment.wind_in_body = true;
  r.environment.wind_B = model::Vec3(-0.5, 1.0 / 9.0, 3.0);
  for (int t = 0; t < model::kWakeTargetCount; ++t)
    r.activation.a[static_cast<std::size_t>(t)] = 0.125 * (t + 1);
  std::array<double, model::kWakeTargetCount> seen{};
  for (int t = 0; t < model::kWakeTargetCount; ++t)
    seen[static_cast<std::size_t>(t)] = 0.04 + 0.001 * t;
  r.activation.wake_lambda0 = seen;

  const model::OperatingPoint p = r.operating_point();
  EXPECT_EQ(p.x, r.x);
  EXPECT_EQ(p.u, r.u);
  EXPECT_EQ(p.environment.density_from_altitude, r.environment.density_from_altitude);
  EXPECT_EQ(p.environment.density_kg_m3, r.environment.density_kg_m3);
  EXPECT_EQ(p.environment.temperature_offset_k, r.environment.temperature_offset_k);
  EXPECT_EQ(p.environment.wind_E, r.environment.wind_E);
  EXPECT_EQ(p.environment.wind_in_body, r.environment.wind_in_body);
  EXPECT_EQ(p.environment.wind_B, r.environment.wind_B);
  EXPECT_EQ(p.activation.a, r.activation.a);
  ASSERT_TRUE(p.activation.wake_lambda0.has_value());
  EXPECT_EQ(*p.activation.wake_lambda0, seen);
}

TEST(TrimResult, OperatingPointIsWhereTheTrimEvaluatedTheModel) {
  // A trim away from the defaults (climb, sideslip, altitude, wind, wake partly on): the model
  // evaluated at the operating point alone is the trim's own evaluation, bit for bit, and
  // model::air_density (what the linearizer freezes) is the density that evaluation used, which
  // is independently the ISA density at the trim altitude.
  const model::Aircraft& ac = test::bo105();
  Trimmer trimmer(ac);
  FlightCondition c;
  c.airspeed_m_s = 30.0;
  c.flight_path_rad = 2.0 * test::kDeg;
  c.sideslip_rad = 3.0 * test::kDeg;
  c.altitude_m = 1500.0;
  c.wind_E = model::Vec3(2.0, -1.0, 0.0);
  const model::WakeActivation half = model::WakeActivation::all(0.5);
  const TrimResult r = trimmer.solve(c, half);
  ASSERT_TRUE(r.converged) << r.message;

  const model::OperatingPoint p = r.operating_point();
  const model::Evaluation ev = model::evaluate(ac, p.x, p.u, p.environment, p.activation);
  EXPECT_EQ(ev.x_dot, r.evaluation.x_dot);
  EXPECT_EQ(ev.density, r.evaluation.density);
  EXPECT_EQ(model::air_density(p), r.evaluation.density);
  EXPECT_EQ(p.x[sx::z], -c.altitude_m);
  EXPECT_EQ(model::air_density(p), model::isa_density(c.altitude_m));
  EXPECT_EQ(p.environment.wind_E, c.wind_E);
  EXPECT_EQ(p.activation.a, half.a);
  // A fixed density is taken as it is.
  model::OperatingPoint fixed = p;
  fixed.environment.density_from_altitude = false;
  fixed.environment.density_kg_m3 = 0.9;
  EXPECT_EQ(model::air_density(fixed), 0.9);
}

TEST(SolveStatus, TextIsWhatTheOutputsShowAndReadsBack) {
  // These texts are in trim.json, the linearization's JSON and the study's trim records: a
  // changed spelling changes output files.
  const std::array<std::pair<SolveStatus, std::string_view>, 6> texts{{
      {SolveStatus::converged, "converged"},
      {SolveStatus::max_iterations, "max_iterations"},
      {SolveStatus::time_limit, "time_limit"},
      {SolveStatus::infeasible, "infeasible"},
      {SolveStatus::evaluation_error, "evaluation_error"},
      {SolveStatus::failed, "failed"},
  }};
  for (const auto& [status, text] : texts) {
    EXPECT_EQ(to_string(status), text);
    EXPECT_EQ(solve_status_from_string(text), status) << text;
  }
  for (std::string_view other : {"", "Converged", "Solve_Succeeded", "unknown", "converged "})
    EXPECT_EQ(solve_status_from_string(other), std::nullopt) << "'" << other << "'";
  // A TrimResult that never ran is not converged.
  const TrimResult none;
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.status, SolveStatus::failed);
}

TEST(TrimOptions, NamedDefaultsAreTheFormerPositionalOnes) {
  // TrimOptions::solver was SolverOptions{1e-9, 60, 2.0, false, 1e-7}; the designated form must
  // leave every field as it was (the field order of that aggregate is tolerance, max_iterations,
  // max_time_s, verbose, fd_relative_step).
  const SolverOptions former{1e-9, 60, 2.0, false, 1e-7};
  const SolverOptions named = TrimOptions{}.solver;
  EXPECT_EQ(named.tolerance, former.tolerance);
  EXPECT_EQ(named.max_iterations, former.max_iterations);
  EXPECT_EQ(named.max_time_s, former.max_time_s);
  EXPECT_EQ(named.verbose, former.verbose);
  EXPECT_EQ(named.fd_relative_step, former.fd_relative_step);
  EXPECT_EQ(TrimOptions{}.max_retries, 2);
  // The square solver's own defaults (square_solver.hpp).
  const SolverOptions plain;
  EXPECT_EQ(plain.tolerance, 1e-10);
  EXPECT_EQ(plain.max_iterations, 100);
  EXPECT_EQ(plain.max_time_s, 5.0);
  EXPECT_FALSE(plain.verbose);
  EXPECT_EQ(plain.fd_relative_step, 1e-7);
  // A field set by name changes that field only.
  const TrimOptions one{.solver = {.max_iterations = 7}};
  EXPECT_EQ(one.solver.max_iterations, 7);
  EXPECT_EQ(one.solver.tolerance, plain.tolerance);
  EXPECT_EQ(one.max_retries, 2);
}

TEST(SolveSummary, BriefIsOneLineWithStatusIterationsResidualEvaluationsAndTime) {
  SolveSummary s;
  s.status = SolveStatus::converged;
  s.iterations = 12;
  s.scaled_residual = 3.1e-10;
  s.evaluations = 214;
  s.wall_time_s = 0.0042;
  EXPECT_EQ(s.brief(), "converged in 12 iterations, residual 3.1e-10, 214 evaluations, 4.2 ms");
  s.status = SolveStatus::max_iterations;
  s.iterations = 60;
  s.scaled_residual = 7.39;
  s.evaluations = 1189;
  s.failed_evaluations = 3;
  s.wall_time_s = 0.0123;
  EXPECT_EQ(s.brief(),
            "max_iterations after 60 iterations (3 failed evaluations), residual 7.4, 1189 "
            "evaluations, 12.3 ms");
  s.status = SolveStatus::evaluation_error;
  s.iterations = 1;
  s.failed_evaluations = 0;
  s.scaled_residual = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.brief(),
            "evaluation_error after 1 iteration, residual inf, 1189 evaluations, 12.3 ms");
}

TEST(TrimResult, BriefCountsAttemptsAndIsOneLine) {
  TrimResult r;
  r.converged = true;
  r.status = SolveStatus::converged;
  r.iterations = 9;
  r.attempts = 1;
  r.scaled_residual = 2.5e-11;
  r.evaluations = 180;
  r.wall_time_s = 0.0101;
  EXPECT_EQ(r.brief(),
            "converged in 9 iterations (1 attempt), residual 2.5e-11, 180 evaluations, 10.1 ms");
  r.converged = false;
  r.status = SolveStatus::infeasible;
  r.iterations = 63;
  r.attempts = 3;
  r.scaled_residual = 2.14;
  EXPECT_EQ(r.brief(),
            "infeasible after 63 iterations (3 attempts), residual 2.1, 180 evaluations, 10.1 ms");
  // A real trim: its own counts, on one line.
  Trimmer trimmer(test::bo105());
  const TrimResult hover = trimmer.solve(FlightCondition{}, model::WakeActivation::off());
  ASSERT_TRUE(hover.converged) << hover.message;
  const std::string line = hover.brief();
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.rfind("converged in " + std::to_string(hover.iterations) + " iterations (" +
                           std::to_string(hover.attempts) + " attempt",
                       0),
            0u)
      << line;
  EXPECT_NE(line.find(", " + std::to_string(hover.evaluations) + " evaluations, "),
            std::string::npos)
      << line;
}

}  // namespace
}  // namespace heliwake::trim
