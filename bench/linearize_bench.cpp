// Benchmarks of the linearization: one linearize_trim (full 22-state Jacobians, heading and
// position removed, 10 fast states condensed, frequency-mismatch check) of the Bo105 about a
// 40 kt trim, wake off and wake all, region and central; and the `auto` amplitudes (four CVODE
// doublet runs).  The trim is done once, outside the timed loop.
// Run: build/release/bench/heliwake_bench --benchmark_filter='Linearize|AutoAmplitudes'
//        --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// Helper mode (not a benchmark), for scripts/validate_linear.py: with the environment variable
// HELIWAKE_EIGENVALUES_OF set to one or more `heliwake linearize` output files (separated by
// ':'), the binary prints the eigenvalues of each file's reduced 8-state model as JSON on stdout,
// {"FILE": [{"re", "im", "label", "confidence"}, ...], ...} (upper half-plane and real members;
// labels by analysis::analyze_modes), and exits before any benchmark runs.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/auto_amplitudes.hpp"
#include "analysis/modes.hpp"
#include "bench/bench_support.hpp"
#include "linearize/helicopter.hpp"
#include "linearize/linear_model.hpp"
#include "model/case_loader.hpp"
#include "reports/linear_record.hpp"
#include "trim/trim.hpp"

namespace {

using namespace heliwake;

using heliwake::bench::bo105;

/// Level-flight trim by continuation from hover in 10 kt steps, as `heliwake linearize` does.
trim::TrimResult trimmed_by_continuation(double speed_kt, const model::WakeActivation& wake) {
  trim::Trimmer t(bo105());
  std::vector<double> speeds;
  for (int k = 0; k * 10.0 < speed_kt; ++k) speeds.push_back(k * 10.0 * 0.5144444444444445);
  speeds.push_back(speed_kt * 0.5144444444444445);
  return t.sweep(speeds, trim::FlightCondition{}, wake).back();
}

/// `frequency_points` = the condensation's frequency-mismatch grid (default 100; 2 = the cheapest
/// allowed, to separate the cost of the check from the Jacobians and the condensation).
void BM_Linearize(benchmark::State& state, double speed_kt, bool wake_on, linearize::Method method,
                  int frequency_points = 100) {
  const model::WakeActivation wake =
      wake_on ? model::WakeActivation::all() : model::WakeActivation::off();
  const trim::TrimResult tr = trimmed_by_continuation(speed_kt, wake);
  if (!tr.converged) {
    state.SkipWithError("trim did not converge");
    return;
  }
  linearize::LinearizationOptions options;
  options.method = method;
  options.condense.omega_points = frequency_points;
  long evaluations = 0;
  for (auto _ : state) {
    linearize::HelicopterLinearization lin = linearize::linearize_trim(bo105(), tr, options);
    evaluations = lin.evaluations;
    benchmark::DoNotOptimize(lin);
  }
  state.counters["evals_per_linearization"] = static_cast<double>(evaluations);
}
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_off_region, 40.0, false, linearize::Method::region)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_off_central, 40.0, false, linearize::Method::central)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_all_region, 40.0, true, linearize::Method::region)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_all_central, 40.0, true, linearize::Method::central)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_off_region_2_frequencies, 40.0, false,
                  linearize::Method::region, 2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Linearize, 40kt_wake_all_region_2_frequencies, 40.0, true,
                  linearize::Method::region, 2)
    ->Unit(benchmark::kMillisecond);

void BM_AutoAmplitudes(benchmark::State& state, bool wake_on) {
  const model::WakeActivation wake =
      wake_on ? model::WakeActivation::all() : model::WakeActivation::off();
  const trim::TrimResult tr = trimmed_by_continuation(40.0, wake);
  if (!tr.converged) {
    state.SkipWithError("trim did not converge");
    return;
  }
  long evaluations = 0;
  for (auto _ : state) {
    const analysis::AutoAmplitudeReport r = analysis::auto_amplitude_report(bo105(), tr);
    evaluations = r.total_rhs_evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["rhs_evals"] = static_cast<double>(evaluations);
}
BENCHMARK_CAPTURE(BM_AutoAmplitudes, 40kt_wake_off, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AutoAmplitudes, 40kt_wake_all, true)->Unit(benchmark::kMillisecond);

// ---- helper mode: eigenvalues of linearization files --------------------------------------

nlohmann::ordered_json eigenvalues_of(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  const reports::Json doc = reports::Json::parse(in);
  const linearize::LinearModel m =
      reports::linear_model_from_record(doc.at("reduced_model"), path + ": reduced_model");
  const analysis::ModalAnalysis ma = analysis::analyze_modes(m.A, m.states.names());
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const analysis::Mode& mode : ma.modes) {
    if (!mode.is_upper_or_real()) continue;
    out.push_back({{"re", mode.real},
                   {"im", mode.imag},
                   {"label", mode.label},
                   {"confidence", mode.label_confidence}});
  }
  return out;
}

/// Runs before main(): prints the eigenvalues and exits if HELIWAKE_EIGENVALUES_OF is set.
const bool kEigenvalueHelper = [] {
  const char* files = std::getenv("HELIWAKE_EIGENVALUES_OF");
  if (files == nullptr || *files == '\0') return false;
  try {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    std::stringstream list(files);
    std::string path;
    while (std::getline(list, path, ':'))
      if (!path.empty()) out[path] = eigenvalues_of(path);
    std::cout << out.dump(1) << "\n" << std::flush;
  } catch (const std::exception& e) {
    std::cerr << "HELIWAKE_EIGENVALUES_OF: " << e.what() << "\n";
    std::exit(2);
  }
  std::exit(0);
}();

}  // namespace
