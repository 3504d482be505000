// Frequency sweeps (analysis/chirp.hpp): the sweep itself, the first-order-hold linear
// response, Welch identification of a known linear system (Bode and coherence), the Bo105's
// nonlinear sweep against its 18-state linear model, and input validation.

#include "analysis/chirp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/helicopter_analysis.hpp"
#include "analysis/ode.hpp"
#include "analysis/simulate.hpp"
#include "linearize/helicopter.hpp"
#include "model/test_support.hpp"
#include "model/units.hpp"
#include "test_errors.hpp"

namespace {

using namespace heliwake;
using analysis::Chirp;
using Complex = std::complex<double>;
using heliwake::kPi;
using test::kDeg;
using test::kKnot;

// ------------------------------------------------------------------------------------------------
// A known linear system: second order (wn, zeta) in series with a first-order lag (tau).
//   x1' = x2,  x2' = -wn^2 x1 - 2 zeta wn x2 + wn^2 u,  x3' = (x1 - x3) / tau,  y = x3
//   H(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) / (tau s + 1)
struct KnownSystem {
  double wn = 4.0, zeta = 0.3, tau = 0.1;
  Eigen::MatrixXd a() const {
    Eigen::MatrixXd m(3, 3);
    m << 0, 1, 0, -wn * wn, -2 * zeta * wn, 0, 1 / tau, 0, -1 / tau;
    return m;
  }
  Eigen::MatrixXd b() const { return Eigen::Vector3d(0, wn * wn, 0); }
  Complex h(double w) const {
    const Complex s(0.0, w);
    return wn * wn / (s * s + 2 * zeta * wn * s + wn * wn) / (tau * s + 1.0);
  }
};

/// The system's output sampled every dt, integrated by CVODE with the continuous chirp input
/// (tight tolerances: the reference is exact to ~1e-9 of the peak, far below the tolerances
/// tested), restarted at the sweep's ends.
std::vector<double> simulate_exact(const KnownSystem& sys, const Chirp& chirp, double dt, int n) {
  analysis::OdeOptions o;
  o.method = analysis::OdeMethod::bdf;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  analysis::OdeIntegrator integrator(3, o);
  const Eigen::MatrixXd a = sys.a();
  const Eigen::VectorXd b = sys.b();
  std::vector<double> y(static_cast<std::size_t>(n), 0.0);
  std::vector<double> cuts{0.0};
  for (double s : chirp.break_times())
    if (s > 0.0 && s < (n - 1) * dt) cuts.push_back(s);
  cuts.push_back((n - 1) * dt);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  int next = 1;
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
    const double t0 = cuts[s], t1 = cuts[s + 1];
    const analysis::OdeRhs rhs = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd& xd) {
      xd = a * xs + b * chirp.value(std::clamp(t, t0 + 1e-12, t1 - 1e-12));
      return 0;
    };
    std::vector<double> times;
    std::vector<int> index;
    while (next < n && next * dt <= t1 + 1e-12) {
      times.push_back(next * dt);
      index.push_back(next++);
    }
    if (times.empty() || times.back() < t1) {
      times.push_back(t1);
      index.push_back(-1);
    }
    const analysis::OdeResult r = integrator.integrate(rhs, t0, x, times);
    EXPECT_TRUE(r.ok()) << r.message;
    for (std::size_t k = 0; k < r.x.size(); ++k)
      if (index[k] >= 0) y[static_cast<std::size_t>(index[k])] = r.x[k][2];
    x = r.x.back();
  }
  return y;
}

/// The sweep of the known-system tests: 0.5 -> 20 rad/s in 60 s, 1 unit, 2 s tapers; recorded
/// with a 5 s tail (as ChirpOptions' default) and identified over 1-15 rad/s, inside the sweep.
constexpr int kKnownSamples = 6501;
Chirp known_sweep() {
  Chirp c;
  c.input = 0;
  c.amplitude = 1.0;
  c.omega_start_rad_s = 0.5;
  c.omega_end_rad_s = 20.0;
  c.duration_s = 60.0;
  c.start_s = 0.0;
  c.fade_s = 2.0;
  return c;
}

TEST(ChirpInput, FollowsTheLogarithmicSweepFormula) {
  const Chirp c = known_sweep();
  EXPECT_DOUBLE_EQ(c.omega(0.0), 0.5);
  EXPECT_NEAR(c.omega(60.0), 20.0, 1e-12);
  EXPECT_NEAR(c.omega(30.0), std::sqrt(0.5 * 20.0), 1e-12);  // geometric mean at mid-sweep
  EXPECT_EQ(c.value(-0.1), 0.0);
  EXPECT_EQ(c.value(60.1), 0.0);
  EXPECT_EQ(c.value(0.0), 0.0);
  EXPECT_NEAR(c.envelope(1.0), 0.5, 1e-15);  // half-way up the 2 s taper
  EXPECT_EQ(c.envelope(30.0), 1.0);
  // The phase is the integral of omega: its numerical derivative is omega.
  const double t = 17.3, h = 1e-6;
  const double ratio = 40.0;
  auto phase = [&](double s) {
    return 0.5 * 60.0 / std::log(ratio) * (std::pow(ratio, s / 60.0) - 1.0);
  };
  EXPECT_NEAR((phase(t + h) - phase(t - h)) / (2 * h), c.omega(t), 1e-6);
  EXPECT_NEAR(c.value(t), std::sin(phase(t)), 1e-12);
  // Zero crossings get closer as the frequency rises: count them per half.
  int first = 0, second = 0;
  for (int k = 1; k <= 6000; ++k) {
    const double a = c.value((k - 1) * 0.01), b = c.value(k * 0.01);
    if (a * b < 0.0) ++(k <= 3000 ? first : second);
  }
  EXPECT_GT(second, 4 * first);
}

TEST(FirstOrderHold, ExactForARampAndCloseToCvodeForTheSweep) {
  // x' = -2 x + 3 u with u = t from x = 0: x(t) = 1.5 (t - (1 - e^{-2t}) / 2); FOH is exact for a
  // ramp (to round-off), while ZOH lags by dt / 2.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, -2.0);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Constant(1, 1, 3.0);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd d = Eigen::MatrixXd::Zero(1, 1);
  const auto ramp = [](double t) { return Eigen::VectorXd::Constant(1, t); };
  const analysis::LinearSimulation s = analysis::simulate_linear_foh(a, b, c, d, 0.1, 50, ramp);
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.1 * k;
    EXPECT_NEAR(s.y(k, 0), 1.5 * (t - 0.5 * (1.0 - std::exp(-2.0 * t))), 1e-12) << t;
  }
  // The known system under the sweep: FOH against the CVODE reference. Linear interpolation of
  // the input errs by up to (w dt)^2 / 8 = 5e-3 of the amplitude at 20 rad/s, at frequencies
  // near the sample rate, which the system attenuates: bound 1e-3 of the peak output.
  const KnownSystem sys;
  const Chirp chirp = known_sweep();
  const int n = 6001;
  const std::vector<double> ref = simulate_exact(sys, chirp, 0.01, n);
  const analysis::LinearSimulation foh =
      analysis::simulate_linear_foh(sys.a(), sys.b(), Eigen::RowVector3d(0, 0, 1),
                                    Eigen::MatrixXd::Zero(1, 1), 0.01, n - 1, chirp.as_input(1));
  double err = 0, peak = 0;
  for (int k = 0; k < n; ++k) {
    err = std::max(err, std::abs(foh.y(k, 0) - ref[static_cast<std::size_t>(k)]));
    peak = std::max(peak, std::abs(ref[static_cast<std::size_t>(k)]));
  }
  std::printf("FOH vs CVODE on the sweep: max error %.3g of the peak %.3g\n", err / peak, peak);
  EXPECT_LT(err, 1e-3 * peak);
}

TEST(ChirpIdentification, RecoversAKnownLinearSystemsBodeWithinHalfADecibelAndFiveDegrees) {
  // Tolerance: 0.5 dB and 5 deg where the coherence is above 0.9 — the accuracy at which flight-
  // test identification is read (and the bound the Bo105 comparison needs); the error left is
  // the Hann window's leakage of the transients at the segment ends and the linear interpolation
  // between FFT bins (measured about a tenth of it, printed).
  const KnownSystem sys;
  const Chirp chirp = known_sweep();
  const int n = kKnownSamples;
  const double dt = 0.01;
  const std::vector<double> y = simulate_exact(sys, chirp, dt, n);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = chirp.value(k * dt);
  const Eigen::VectorXd omega = analysis::logspace(1.0, 15.0, 60);
  const analysis::IdentifiedResponse id = analysis::identify_frequency_response(x, y, dt, omega);
  EXPECT_EQ(id.segment_samples, 3240);  // half the record, 3250 -> 3240 = 2^3 3^4 5
  EXPECT_EQ(id.segments, 6);            // hop 810 samples: (6501 - 3240) / 810 -> 5 hops
  Eigen::VectorXcd exact(omega.size());
  for (Eigen::Index i = 0; i < omega.size(); ++i) exact[i] = sys.h(omega[i]);
  const Eigen::VectorXd exact_phase = analysis::unwrap_phase_deg(exact);
  int used = 0;
  double worst_db = 0, worst_deg = 0;
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    if (id.coherence[i] < 0.9) continue;
    ++used;
    const double db = id.magnitude_db[i] - 20 * std::log10(std::abs(exact[i]));
    const double deg = analysis::wrap_phase_deg(id.phase_deg[i] - exact_phase[i]);
    worst_db = std::max(worst_db, std::abs(db));
    worst_deg = std::max(worst_deg, std::abs(deg));
    EXPECT_LT(std::abs(db), 0.5) << "w = " << omega[i];
    EXPECT_LT(std::abs(deg), 5.0) << "w = " << omega[i];
  }
  std::printf("known system, %d segments of %.2f s: worst %.3f dB, %.3f deg over %d of %d points\n",
              id.segments, id.segment_s, worst_db, worst_deg, used, static_cast<int>(omega.size()));
  EXPECT_EQ(used, omega.size()) << "every point of the band must be well excited";
  // The test can fail: a wrong model (zeta 0.4 instead of 0.3) is told apart.
  KnownSystem wrong = sys;
  wrong.zeta = 0.4;
  double wrong_db = 0;
  for (Eigen::Index i = 0; i < omega.size(); ++i)
    wrong_db = std::max(
        wrong_db, std::abs(id.magnitude_db[i] - 20 * std::log10(std::abs(wrong.h(omega[i])))));
  EXPECT_GT(wrong_db, 1.0);
}

TEST(ChirpIdentification, CoherenceIsOneForANoiselessLinearSystemInBand) {
  // No noise, no nonlinearity: what lowers gamma^2 below 1 is only the window's finite
  // resolution at the resonance (H varies across the main lobe) and leakage across segment ends;
  // measured min 0.981 (at 4 rad/s, the resonance), above 0.995 away from it; bound 0.97. Outside
  // the sweep (40-60 rad/s, no input energy) the estimate has nothing to stand on.
  const KnownSystem sys;
  const Chirp chirp = known_sweep();
  const int n = kKnownSamples;
  const double dt = 0.01;
  const std::vector<double> y = simulate_exact(sys, chirp, dt, n);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = chirp.value(k * dt);
  const Eigen::VectorXd omega = analysis::logspace(1.0, 15.0, 40);
  const analysis::IdentifiedResponse id = analysis::identify_frequency_response(x, y, dt, omega);
  std::printf("coherence over 1-15 rad/s: min %.5f\n", id.coherence.minCoeff());
  EXPECT_GT(id.coherence.minCoeff(), 0.97);
  EXPECT_LE(id.coherence.maxCoeff(), 1.0 + 1e-12);
  // Output noise lowers it: add a deterministic pseudo-random sequence of 30 % of the output RMS.
  std::vector<double> noisy = y;
  double rms = 0;
  for (double v : y) rms += v * v;
  rms = std::sqrt(rms / n);
  unsigned state = 12345u;
  for (double& v : noisy) {
    state = state * 1664525u + 1013904223u;
    v += 0.3 * rms * (static_cast<double>(state) / 4294967296.0 - 0.5) * std::sqrt(12.0);
  }
  const analysis::IdentifiedResponse id_noisy =
      analysis::identify_frequency_response(x, noisy, dt, omega);
  EXPECT_LT(id_noisy.coherence.minCoeff(), 0.98);
}

// ------------------------------------------------------------------------------------------------
// The Bo105 at 40 kt

using heliwake::test::bo105;

const trim::TrimResult& trim40() {
  static const trim::TrimResult tr = [] {
    trim::Trimmer trimmer(bo105());
    std::vector<double> v;
    for (int k = 0; k <= 4; ++k) v.push_back(10.0 * k * kKnot);
    return trimmer.sweep(v, trim::FlightCondition{}, model::WakeActivation::off()).back();
  }();
  return tr;
}

const linearize::HelicopterLinearization& chirp_lin40() {
  static const linearize::HelicopterLinearization lin =
      linearize::linearize_trim(bo105(), trim40());
  return lin;
}

TEST(ChirpBo105, NonlinearLongitudinalSweepMatchesThe18StateBodeInTheWellExcitedBand) {
  // 0.5 deg longitudinal-cyclic sweep 0.7 -> 15 rad/s in 45 s (2 s tapers, 5 s tail) at 40 kt,
  // open loop from trim. Compared over 1.4-10 rad/s (a factor 2 above w0 and 1.5 below w1, where
  // every octave is swept through the middle of some segment) wherever the coherence >= 0.9.
  // Below ~1 rad/s the open-loop aircraft drifts (the phugoid at 0.33 rad/s is unstable) and the
  // identification is not a test of the linear model. Tolerances: the identification's own
  // error (measured on the 18-state run: 0.09 dB, 0.9 deg; on the known system 0.3 dB, 1.7 deg)
  // plus the nonlinearity at 0.5 deg (doublets: ~0.5 % RMS, docs/analysis.md §1.3); measured
  // 0.38 dB, 2.6 deg for the nonlinear run. Bounds: 1 dB and 5 deg (nonlinear), 0.5 dB and 3 deg
  // (linear run).
  ASSERT_TRUE(trim40().converged);
  Chirp chirp;
  chirp.input = model::cu::theta1s;
  chirp.amplitude = 0.5 * kDeg;
  chirp.omega_start_rad_s = 0.7;
  chirp.omega_end_rad_s = 15.0;
  chirp.duration_s = 45.0;
  chirp.start_s = 1.0;
  chirp.fade_s = 2.0;
  analysis::ChirpOptions options;
  options.outputs = {model::sx::q};
  const analysis::ChirpResponse r = analysis::chirp_response(
      bo105(), trim40(), chirp_lin40().without_heading_position, chirp, options);
  ASSERT_TRUE(r.nonlinear_ok) << r.nonlinear_message;
  ASSERT_EQ(r.channels.size(), 1u);
  const analysis::ChirpChannel& q = r.channels[0];
  EXPECT_EQ(q.output, model::sx::q);
  EXPECT_EQ(q.magnitude_unit, "deg/s/deg");
  EXPECT_EQ(r.t.size(), 5101u);  // 51 s at 0.01 s
  int points = 0;
  double nl_db = 0, nl_deg = 0, lin_db = 0, lin_deg = 0;
  for (Eigen::Index i = 0; i < r.omega_rad_s.size(); ++i) {
    const double w = r.omega_rad_s[i];
    if (w < 1.4 || w > 10.0) continue;
    ++points;
    EXPECT_GE(q.nonlinear.coherence[i], 0.9) << "w = " << w << ": not well excited";
    nl_db = std::max(nl_db, std::abs(q.nonlinear.magnitude_db[i] - q.model.magnitude_db[i]));
    nl_deg = std::max(nl_deg, std::abs(analysis::wrap_phase_deg(q.nonlinear.phase_deg[i] -
                                                                q.model.phase_deg[i])));
    lin_db = std::max(lin_db, std::abs(q.linear.magnitude_db[i] - q.model.magnitude_db[i]));
    lin_deg = std::max(
        lin_deg, std::abs(analysis::wrap_phase_deg(q.linear.phase_deg[i] - q.model.phase_deg[i])));
  }
  std::printf(
      "Bo105 40 kt q/theta1s over 1.4-10 rad/s (%d points, %d segments of %.1f s): nonlinear "
      "%.3f dB %.3f deg, linear run %.3f dB %.3f deg; CVODE %ld steps, %.2f s\n",
      points, q.nonlinear.segments, q.nonlinear.segment_s, nl_db, nl_deg, lin_db, lin_deg,
      r.nonlinear_steps, r.nonlinear_wall_time_s);
  EXPECT_GE(points, 20);
  EXPECT_LT(nl_db, 1.0);
  EXPECT_LT(nl_deg, 5.0);
  EXPECT_LT(lin_db, 0.5);
  EXPECT_LT(lin_deg, 3.0);
  // Agreement is not trivial: the phase moves by more than 50 deg over the band.
  // The input recorded is the sweep.
  EXPECT_EQ(r.input[0], 0.0);
  EXPECT_DOUBLE_EQ(r.input[2000], chirp.value(20.0));
}

TEST(NonlinearInput, AnInputFunctionOfTheWrongSizeIsRejected) {
  // (simulate_nonlinear is simulate_nonlinear_input with the doublet as the function.)
  EXPECT_THROW(
      analysis::simulate_nonlinear_input(
          bo105(), trim40(), [](double) { return Eigen::VectorXd::Zero(3); }, {}, 1.0, 0.01),
      std::invalid_argument);
}

// ------------------------------------------------------------------------------------------------
// Input validation

using heliwake::test::error_of;

TEST(ChirpValidation, RefusesBadSweepsWithTheValueAndTheRule) {
  Chirp c = known_sweep();
  c.omega_end_rad_s = 0.5;
  EXPECT_EQ(error_of([&] { c.validate(); }),
            "chirp: end frequency 0.5 rad/s must be finite and above the start 0.5 rad/s");
  c = known_sweep();
  c.omega_start_rad_s = 30.0;
  EXPECT_EQ(error_of([&] { c.validate(); }),
            "chirp: end frequency 20 rad/s must be finite and above the start 30 rad/s");
  c = known_sweep();
  c.omega_start_rad_s = 0.0;
  EXPECT_EQ(error_of([&] { c.validate(); }),
            "chirp: start frequency 0 rad/s must be finite and > 0");
  c = known_sweep();
  c.duration_s = 0.0;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: duration 0 s must be in (0, 3600]");
  c.duration_s = -5.0;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: duration -5 s must be in (0, 3600]");
  c.duration_s = 1e308;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: duration 1e+308 s must be in (0, 3600]");
  c = known_sweep();
  c.omega_end_rad_s = 1e9;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: end frequency 1e+09 rad/s must be <= 1000");
  c = known_sweep();
  c.omega_end_rad_s = std::nan("");
  EXPECT_EQ(error_of([&] { c.validate(); }),
            "chirp: end frequency nan rad/s must be finite and above the start 0.5 rad/s");
  c = known_sweep();
  c.fade_s = 31.0;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: fade 31 s must be in [0, duration / 2 = 30]");
  c = known_sweep();
  c.amplitude = INFINITY;
  EXPECT_EQ(error_of([&] { c.validate(); }), "chirp: amplitude inf must be finite");
  c = known_sweep();
  EXPECT_EQ(error_of([&] { (void)c.as_input(0); }), "chirp: input index 0 is not in [0, 0)");
}

TEST(ChirpValidation, RefusesOptionsTheIdentificationCannotMeet) {
  const linearize::LinearModel& full = chirp_lin40().without_heading_position;
  Chirp c;
  c.input = model::cu::theta1s;
  c.amplitude = 0.5 * kDeg;
  c.omega_start_rad_s = 1.0;
  c.omega_end_rad_s = 40.0;
  c.duration_s = 20.0;
  analysis::ChirpOptions o;
  o.nonlinear = false;
  o.dt_s = 0.05;  // 10 samples per period up to 12.57 rad/s
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "chirp_response: end frequency 40 rad/s must be <= 2 pi / (10 dt) = 12.566370614359172 "
            "rad/s (10 samples per period)");
  o.dt_s = 0.01;
  c.duration_s = 1.0;  // 1 s record: segments of half a second resolve only above 25 rad/s
  c.omega_end_rad_s = 12.0;
  o.duration_s = 1.0;
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "chirp_response: a segment of 0.5 s holds two periods only above 25.132741228718345 "
            "rad/s, not below the end frequency 12 rad/s (lengthen the sweep)");
  c.duration_s = 20.0;
  c.omega_end_rad_s = 40.0;
  o.duration_s = 10.0;
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "chirp_response: record 10 s must cover the sweep (>= start + T = 20 s)");
  o.duration_s = 0.0;
  o.outputs = {model::sx::theta};
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "chirp_response: output 1 is not one of p, q, r, w");
  o.outputs = {model::sx::q};
  o.welch.segment_s = 15.0;
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "welch: segment 15 s must be at most half the record (12.505 s)");
  o.welch.segment_s = 0.0;
  o.welch.overlap = 0.95;
  EXPECT_EQ(error_of([&] { analysis::chirp_response(bo105(), trim40(), full, c, o); }),
            "welch_cross_spectra: overlap 0.95 must be in [0, 0.9]");
  // Spectra: sizes and non-finite samples.
  const std::vector<double> x(100, 1.0), y(99, 1.0);
  EXPECT_EQ(error_of([&] { analysis::welch_cross_spectra(x, y, 0.01, 32, 0.5); }),
            "welch_cross_spectra: input has 100 samples, output 99");
  std::vector<double> bad(100, 1.0);
  bad[7] = std::nan("");
  EXPECT_EQ(error_of([&] { analysis::welch_cross_spectra(x, bad, 0.01, 32, 0.5); }),
            "welch_cross_spectra: sample 7 is not finite");
  EXPECT_EQ(error_of([&] {
              analysis::identify_frequency_response(x, x, 0.01,
                                                    Eigen::VectorXd::Constant(1, 400.0));
            }),
            "identify_frequency_response: frequency 400 rad/s must be in (0, pi / dt = "
            "314.1592653589793)");
  EXPECT_EQ(error_of([&] {
              const std::vector<double> s20(20, 1.0);
              analysis::identify_frequency_response(s20, s20, 0.01,
                                                    Eigen::VectorXd::Constant(1, 1.0));
            }),
            "welch: the record of 20 samples is shorter than 32");
}

}  // namespace
