// `auto` linearization amplitudes from the nonlinear doublet responses (analysis/auto_amplitudes).

#include "analysis/auto_amplitudes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "linearize/helicopter.hpp"
#include "model/case_loader.hpp"
#include "model/test_support.hpp"
#include "model/units.hpp"

namespace {

using namespace heliwake;
using heliwake::kDeg;

using heliwake::test::bo105;

const trim::TrimResult& trim_40kt() {
  static const trim::TrimResult tr = [] {
    trim::Trimmer t(bo105());
    std::vector<double> speeds;
    for (double v = 0.0; v <= 40.0; v += 10.0) speeds.push_back(v * 0.5144444444444445);
    return t.sweep(speeds, trim::FlightCondition{}, model::WakeActivation::off()).back();
  }();
  return tr;
}

const analysis::AutoAmplitudeReport& report_1deg() {
  static const analysis::AutoAmplitudeReport r =
      analysis::auto_amplitude_report(bo105(), trim_40kt());
  return r;
}

TEST(AutoAmplitudes, PositiveFiniteAndControlsAtTheDoubletAmplitude) {
  ASSERT_TRUE(trim_40kt().converged);
  const analysis::AutoAmplitudeReport& r = report_1deg();
  const linearize::KindAmplitudes defaults;
  // The amplitudes (SI), with the doublet that set each one.
  std::printf("auto amplitudes, Bo105 40 kt wake off, 1 deg doublets (%ld rhs evaluations):\n",
              r.total_rhs_evaluations);
  for (int i = 0; i < model::kStateCount; ++i) {
    const auto& info = model::kStateTable[static_cast<std::size_t>(i)];
    const int k = r.peak_control[static_cast<std::size_t>(i)];
    const std::string from =
        k >= 0 ? std::string(model::kControlTable[static_cast<std::size_t>(k)].name) : "-";
    std::printf("  %-12s %-10.4g %-6s (from %s%s)\n", info.name.data(), r.amplitudes.state[i],
                info.unit.data(), from.c_str(),
                r.floored[static_cast<std::size_t>(i)] ? ", floored" : "");
  }
  for (int i = 0; i < model::kStateCount; ++i) {
    const auto& info = model::kStateTable[static_cast<std::size_t>(i)];
    const double floor = 0.1 * defaults.of(info.kind);
    EXPECT_TRUE(std::isfinite(r.amplitudes.state[i])) << info.name;
    EXPECT_GE(r.amplitudes.state[i], floor) << info.name;
    EXPECT_EQ(r.amplitudes.state[i], std::max(r.peak[i], floor)) << info.name;
    EXPECT_EQ(r.floored[static_cast<std::size_t>(i)], !(r.peak[i] > floor)) << info.name;
  }
  for (int k = 0; k < model::kControlCount; ++k) EXPECT_EQ(r.amplitudes.controls[k], 1.0 * kDeg);
  EXPECT_EQ(r.amplitudes.kinds.control, 1.0 * kDeg);
  EXPECT_GT(r.total_rhs_evaluations, 0);
  // A 1 deg doublet moves the body clearly: roll rate and pitch rate well above their floors
  // (0.5 deg/s), speeds above 0.1 m/s, the flap above 0.05 deg.
  for (int i : {model::sx::p, model::sx::q, model::sx::phi, model::sx::theta, model::sx::u,
                model::sx::w, model::sx::beta1c, model::sx::beta1s})
    EXPECT_FALSE(r.floored[static_cast<std::size_t>(i)])
        << model::kStateTable[static_cast<std::size_t>(i)].name;
  // Heading changes, but x (forward position) is measured from the trim trajectory x0 + U t.
  EXPECT_LT(r.peak[model::sx::x], 50.0);
}

TEST(AutoAmplitudes, Deterministic) {
  const analysis::AutoAmplitudeReport again = analysis::auto_amplitude_report(bo105(), trim_40kt());
  for (int i = 0; i < model::kStateCount; ++i)
    EXPECT_EQ(again.amplitudes.state[i], report_1deg().amplitudes.state[i])
        << model::kStateTable[static_cast<std::size_t>(i)].name;
  EXPECT_EQ(again.total_rhs_evaluations, report_1deg().total_rhs_evaluations);
}

TEST(AutoAmplitudes, ScaleLinearlyWithSmallDoublets) {
  // For small inputs the response is that of the linearised model: twice the doublet, twice
  // every peak excursion.  Compared on the peaks (before the floor), for every state that moves
  // well above the integration tolerances.
  analysis::AutoAmplitudeOptions small;
  small.doublet_amplitude = 0.1 * kDeg;
  analysis::AutoAmplitudeOptions twice = small;
  twice.doublet_amplitude = 0.2 * kDeg;
  const auto a = analysis::auto_amplitude_report(bo105(), trim_40kt(), small);
  const auto b = analysis::auto_amplitude_report(bo105(), trim_40kt(), twice);
  const linearize::KindAmplitudes defaults;
  int compared = 0;
  double worst = 0.0;
  for (int i = 0; i < model::kStateCount; ++i) {
    const auto& info = model::kStateTable[static_cast<std::size_t>(i)];
    if (a.peak[i] < 1e-3 * defaults.of(info.kind)) continue;  // not excited
    EXPECT_NEAR(b.peak[i] / a.peak[i], 2.0, 0.1) << info.name;
    worst = std::max(worst, std::abs(b.peak[i] / a.peak[i] - 2.0));
    ++compared;
  }
  EXPECT_GE(compared, 16);
  std::printf("0.1 -> 0.2 deg doublets: %d states compared, worst |ratio - 2| = %.2e\n", compared,
              worst);
  // And the 1 deg doublet is still close to linear for the body states (within 30 %).
  for (int i :
       {model::sx::p, model::sx::q, model::sx::r, model::sx::u, model::sx::v, model::sx::w}) {
    EXPECT_NEAR(report_1deg().peak[i] / a.peak[i], 10.0, 3.0)
        << model::kStateTable[static_cast<std::size_t>(i)].name;
    std::printf("  1 deg / 0.1 deg peak ratio of %s: %.3f\n",
                std::string(model::kStateTable[static_cast<std::size_t>(i)].name).c_str(),
                report_1deg().peak[i] / a.peak[i]);
  }
}

TEST(AutoAmplitudes, LinearizeTrimRunsWithThem) {
  linearize::LinearizationOptions o;
  o.amplitudes = report_1deg().amplitudes;
  const linearize::HelicopterLinearization lin = linearize::linearize_trim(bo105(), trim_40kt(), o);
  EXPECT_EQ(lin.evaluations, 105);
  EXPECT_TRUE(lin.reduced.A.allFinite());
  EXPECT_TRUE(lin.reduced.B.allFinite());
  EXPECT_EQ(lin.decoupling.max_abs_column_entry, 0.0);
  // Same signs as with the default amplitudes for the dominant damping derivatives.
  const linearize::HelicopterLinearization ref = linearize::linearize_trim(bo105(), trim_40kt());
  for (int k : {2, 3}) {  // p, q rows and columns of the reduced model (phi, theta, p, q, ...)
    EXPECT_LT(lin.reduced.A(k, k), 0.0);
    EXPECT_NEAR(lin.reduced.A(k, k), ref.reduced.A(k, k), 0.2 * std::abs(ref.reduced.A(k, k)));
  }
}

TEST(AutoAmplitudes, RejectsInvalidOptions) {
  analysis::AutoAmplitudeOptions o;
  o.doublet_amplitude = 0.0;
  EXPECT_THROW(analysis::auto_amplitudes(bo105(), trim_40kt(), o), std::invalid_argument);
  o = {};
  o.duration_s = 1.5;  // shorter than the doublet
  EXPECT_THROW(analysis::auto_amplitudes(bo105(), trim_40kt(), o), std::invalid_argument);
  o = {};
  o.floor_fraction = 0.0;
  EXPECT_THROW(analysis::auto_amplitudes(bo105(), trim_40kt(), o), std::invalid_argument);
}

}  // namespace
