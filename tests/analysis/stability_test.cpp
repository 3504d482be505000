// Wake-activation effect on stability (analysis/stability.hpp): the sign rule and its
// thresholds, the response energy against a closed form, identity and determinism of the table,
// every sign recomputed from the numbers reported beside it, static effects.

#include "analysis/stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "model/test_support.hpp"

namespace {

using namespace heliwake;
namespace sx = model::sx;
namespace cu = model::cu;
using test::kDeg;
using test::kKnot;

using heliwake::test::bo105;

TEST(StabilitySign, ThresholdsAreStrictAndSymmetric) {
  EXPECT_EQ(analysis::stability_sign(-0.0101, 0.01), "+");
  EXPECT_EQ(analysis::stability_sign(-0.01, 0.01), "");
  EXPECT_EQ(analysis::stability_sign(0.0, 0.01), "");
  EXPECT_EQ(analysis::stability_sign(0.01, 0.01), "");
  EXPECT_EQ(analysis::stability_sign(0.0101, 0.01), "-");
  EXPECT_EQ(analysis::stability_sign(std::numeric_limits<double>::quiet_NaN(), 0.01), "");
}

/// Closed-form int_0^T y^2 dt of y = K x, x' = -a x + b u, x(0) = 0, for a doublet u of
/// amplitude U on [s, s + w) and -U on [s + w, s + 2w), T >= s + 2w.
double first_order_doublet_energy(double a, double b, double K, double U, double s, double w,
                                  double T) {
  // On a segment with constant input c starting at x0: x(t) = xs + (x0 - xs) e^{-a t},
  // xs = b c / a; int_0^L x^2 = xs^2 L + 2 xs (x0 - xs)(1 - e^{-aL})/a
  //                           + (x0 - xs)^2 (1 - e^{-2aL}) / (2a).
  auto segment = [a](double x0, double xs, double L, double& x_end) {
    const double d = x0 - xs;
    x_end = xs + d * std::exp(-a * L);
    return xs * xs * L + 2.0 * xs * d * (1.0 - std::exp(-a * L)) / a +
           d * d * (1.0 - std::exp(-2.0 * a * L)) / (2.0 * a);
  };
  double x = 0.0, e = 0.0;
  e += segment(x, b * U / a, w, x);
  e += segment(x, -b * U / a, w, x);
  e += segment(x, 0.0, T - s - 2.0 * w, x);
  return K * K * e;
}

TEST(ResponseEnergy, FirstOrderSystemAgainstClosedForm) {
  // A one-state "roll" model p' = -a p + b theta1c.  The energy uses the exact-ZOH samples and
  // the trapezoidal rule, second order: for the decaying parts, e^{-2at}, the relative error is
  // about (dt^2 / 12)(2a)^2 = 1.3e-4 at dt = 0.01 s and a = 2 1/s, hence 2e-4; at dt = 1 ms it
  // must fall by 100.
  linearize::LinearModel m;
  const double a = 2.0, b = 30.0;
  m.A = Eigen::MatrixXd::Constant(1, 1, -a);
  m.B = Eigen::MatrixXd::Zero(1, 4);
  m.B(0, cu::theta1c) = b;
  m.C = Eigen::MatrixXd::Identity(1, 1);
  m.D = Eigen::MatrixXd::Zero(1, 4);
  m.states = linearize::state_layout({"p"});
  analysis::StabilityOptions o;
  const double expected =
      first_order_doublet_energy(a, b, 180.0 / std::numbers::pi, o.doublet_amplitude_rad,
                                 o.doublet_start_s, o.doublet_width_s, o.horizon_s);
  EXPECT_NEAR(analysis::response_energy(m, cu::theta1c, o), expected, 2e-4 * expected);
  o.dt_s = 0.001;
  EXPECT_NEAR(analysis::response_energy(m, cu::theta1c, o), expected, 2e-6 * expected);
  // A model without the on-axis output (q for theta1s) is rejected.
  EXPECT_THROW(analysis::response_energy(m, cu::theta1s, o), std::invalid_argument);
}

/// Wake-off trims 0, 20, 40, 60 kt (continuation in 10 kt steps) and their root loci for the
/// six configurations with 3 activation steps (a = 0, 0.5, 1).
struct Table {
  std::vector<analysis::RootLocus> loci;
  std::vector<analysis::StabilityRow> rows;
};

const Table& table() {
  static const Table t = [] {
    Table r;
    trim::Trimmer trimmer(bo105());
    std::vector<double> v;
    for (int k = 0; k <= 6; ++k) v.push_back(10.0 * k * kKnot);
    const auto trims = trimmer.sweep(v, trim::FlightCondition{}, model::WakeActivation::off());
    analysis::RootLocusOptions options;
    options.activation_steps = 3;
    for (int k : {0, 2, 4, 6}) {
      r.loci.push_back(analysis::root_locus(bo105(), trims[static_cast<std::size_t>(k)], options));
      r.rows.push_back(analysis::stability_row(r.loci.back()));
    }
    return r;
  }();
  return t;
}

TEST(ModeShiftLabel, SameKindTakesTheWakeOffLabelAnotherKindKeepsItsOwn) {
  analysis::Mode off, on;
  off.eigenvalue = {-0.30, 0.0};
  off.label = "heave_subsidence";
  on.eigenvalue = {-0.28, 0.0};
  on.label = "yaw_subsidence";  // labelled on its own, the wake-on root would be named otherwise
  EXPECT_EQ(analysis::mode_shift(off, on).on_label, "heave_subsidence");
  on.eigenvalue = {-0.28, 0.3};  // the wake made it a pair: another kind, its own label
  on.conjugate = 1;
  on.label = "coupled_oscillation";
  EXPECT_EQ(analysis::mode_shift(off, on).on_label, "coupled_oscillation");
  EXPECT_EQ(analysis::mode_shift(off, on).label, "heave_subsidence");
}

TEST(StabilityTable, SignsFollowTheStatedThresholdsFromTheReportedNumbers) {
  const Table& t = table();
  const analysis::StabilityOptions o;
  std::printf("%s", analysis::stability_markdown(t.rows).c_str());
  std::printf(
      "| V (kt) | config | mode | Re off | Re on | delta (1/s) | E_on/E_off p q r w | mean |\n");
  for (const analysis::StabilityRow& row : t.rows) {
    ASSERT_EQ(row.cells.size(), 6u);
    for (const analysis::StabilityCell& cell : row.cells) {
      ASSERT_TRUE(cell.valid) << cell.message;
      const analysis::EigenvalueMeasure& e = cell.eigenvalue;
      const analysis::ResponseMeasure& r = cell.response;
      std::printf("| %.0f | %s | %s | %.4f | %.4f | %+.4f | %.3f %.3f %.3f %.3f | %.3f |\n",
                  row.airspeed_m_s / kKnot, cell.configuration.c_str(), e.mode.label.c_str(),
                  e.mode.off.real(), e.mode.on.real(), e.mode.delta_real_1_s, r.axes[0].ratio,
                  r.axes[1].ratio, r.axes[2].ratio, r.axes[3].ratio, r.mean_ratio);
      EXPECT_EQ(e.matched_by, "locus");
      // (a) the sign is the threshold rule applied to the reported shift ...
      EXPECT_EQ(e.mode.delta_real_1_s, e.mode.on.real() - e.mode.off.real());
      EXPECT_EQ(e.sign, analysis::stability_sign(e.mode.delta_real_1_s, o.real_part_threshold_1_s));
      // ... of the least stable labelled wake-off mode, which is among the matched shifts.
      for (const analysis::ModeShift& s : e.mode_shifts) {
        if (s.label != "other") {
          EXPECT_LE(s.off.real(), e.mode.off.real());
        }
        // The matched wake-on root is the same root: the same label, unless the wake changed
        // its kind (real root against complex pair; docs/analysis.md).
        if (s.on_label != s.label) {
          EXPECT_NE(s.off.imag() != 0.0, s.on.imag() != 0.0)
              << s.label << " matched to " << s.on_label << " of the same kind";
        }
      }
      EXPECT_GT(e.mode.mac, 0.9);  // a tracked branch, not a different mode
      // (b) per axis and aggregate.
      double sum = 0.0;
      for (const analysis::AxisEnergy& axis : r.axes) {
        EXPECT_GT(axis.energy_off, 0.0);
        EXPECT_EQ(axis.ratio, axis.energy_on / axis.energy_off);
        EXPECT_EQ(axis.sign, analysis::stability_sign(axis.ratio - 1.0, o.energy_threshold));
        sum += axis.ratio;
      }
      EXPECT_EQ(r.mean_ratio, sum / 4.0);
      EXPECT_EQ(r.sign, analysis::stability_sign(r.mean_ratio - 1.0, o.energy_threshold));
    }
  }
  // A model fact the paper also reports: at 60 kt the horizontal tail, just outside the wake
  // in trim, changes the response strongly (w/theta0 energy down by more than 5 %).
  const analysis::StabilityCell& ht60 = t.rows[3].cells[0];
  ASSERT_EQ(ht60.configuration, "ht");
  EXPECT_LT(ht60.response.axes[3].ratio, 0.95);
}

TEST(StabilityTable, DeterministicAcrossRuns) {
  // The same inputs give the same table bit for bit: a second stability_row on the same loci and
  // a second root locus from the same trim.
  const Table& t = table();
  analysis::RootLocusOptions options;
  options.activation_steps = 3;
  const analysis::RootLocus again = analysis::root_locus(bo105(), t.loci[3].wake_off.trim, options);
  const analysis::StabilityRow row = analysis::stability_row(again);
  const analysis::StabilityRow same = analysis::stability_row(t.loci[3]);
  for (std::size_t c = 0; c < row.cells.size(); ++c) {
    for (const analysis::StabilityRow* r : {&row, &same}) {
      const analysis::StabilityCell& a = r->cells[c];
      const analysis::StabilityCell& b = t.rows[3].cells[c];
      EXPECT_EQ(a.eigenvalue.sign, b.eigenvalue.sign);
      EXPECT_EQ(a.eigenvalue.mode.on, b.eigenvalue.mode.on);
      EXPECT_EQ(a.response.mean_ratio, b.response.mean_ratio);
      EXPECT_EQ(a.response.sign, b.response.sign);
    }
  }
  EXPECT_EQ(analysis::stability_markdown({row}), analysis::stability_markdown({t.rows[3]}));
}

TEST(StabilityCell, IdenticalPointsShowNoChange) {
  // Wake off against itself: zero shift, energy ratios exactly 1, no load change, no sign.
  const analysis::LinearizedPoint& off = table().loci[2].wake_off;
  const analysis::StabilityCell cell = analysis::stability_cell(off, off, "off", nullptr);
  ASSERT_TRUE(cell.valid);
  EXPECT_EQ(cell.eigenvalue.matched_by, "mac");
  EXPECT_EQ(cell.eigenvalue.mode.delta_real_1_s, 0.0);
  EXPECT_NEAR(cell.eigenvalue.mode.mac, 1.0, 1e-12);
  EXPECT_EQ(cell.eigenvalue.sign, "");
  for (const analysis::AxisEnergy& axis : cell.response.axes) EXPECT_EQ(axis.ratio, 1.0);
  EXPECT_EQ(cell.response.sign, "");
  for (const analysis::ComponentLoadChange& l : cell.statics.loads) {
    EXPECT_EQ(l.delta_force_B.norm(), 0.0);
    EXPECT_EQ(l.delta_moment_B.norm(), 0.0);
  }
  // A failed wake-on trim gives an invalid cell with the reason, not an exception.
  analysis::LinearizedPoint failed = off;
  failed.trim.converged = false;
  failed.trim.status = trim::SolveStatus::max_iterations;
  const analysis::StabilityCell bad = analysis::stability_cell(off, failed, "ht", nullptr);
  EXPECT_FALSE(bad.valid);
  EXPECT_NE(bad.message.find("max_iterations"), std::string::npos);
}

TEST(StaticEffects, ActivatedComponentLoadsChangeOthersDoNot) {
  // At 40 kt with only the horizontal tail's wake on, the tail's own loads change (it sits in
  // the downwash), and the trimmed longitudinal cyclic moves; the components whose wake stays
  // off change only through the re-trim (the state), far less than the tail itself.
  const analysis::StabilityCell& ht = table().rows[2].cells[0];
  ASSERT_EQ(ht.configuration, "ht");
  const auto& loads = ht.statics.loads;
  const double d_ht = loads[static_cast<std::size_t>(model::WakeTarget::ht)].delta_force_B.norm();
  EXPECT_GT(d_ht, 1.0);  // N
  for (model::WakeTarget other :
       {model::WakeTarget::vf, model::WakeTarget::tb, model::WakeTarget::cw})
    EXPECT_LT(loads[static_cast<std::size_t>(other)].delta_force_B.norm(), 0.5 * d_ht);
  EXPECT_NE(ht.statics.controls_on[cu::theta1s], ht.statics.controls_off[cu::theta1s]);
  std::printf(
      "40 kt, HT wake on: HT dF = (%.1f, %.1f, %.1f) N, dM = (%.1f, %.1f, %.1f) N m; "
      "d theta1s = %.3f deg, d theta = %.3f deg\n",
      loads[0].delta_force_B.x(), loads[0].delta_force_B.y(), loads[0].delta_force_B.z(),
      loads[0].delta_moment_B.x(), loads[0].delta_moment_B.y(), loads[0].delta_moment_B.z(),
      (ht.statics.controls_on[cu::theta1s] - ht.statics.controls_off[cu::theta1s]) / kDeg,
      (ht.statics.theta_on - ht.statics.theta_off) / kDeg);
}

}  // namespace
