#include "reports/load.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "analysis/simulate.hpp"
#include "model/case_loader.hpp"
#include "model/units.hpp"
#include "reports/format.hpp"
#include "reports/interrupt.hpp"
#include "reports/settings.hpp"
#include "trim/trim.hpp"

namespace heliwake::reports {

namespace {

using Clock = std::chrono::steady_clock;

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
/// Sample standard deviation (0 for fewer than two values).
double spread(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

LoadResult measure_load(const std::string& case_path, const LoadOptions& o) {
  if (!(o.sim_time_s > 0 && o.sim_time_s <= 3600))
    throw std::invalid_argument("--sim-time must be in (0, 3600] s");
  if (o.repeats < 1 || o.repeats > 1000)
    throw std::invalid_argument("--repeats must be in [1, 1000]");
  install_interrupt_handlers();
  LoadResult result;
  for (const char* c : {"off", "all"}) {
    LoadRow row;
    row.config = c;
    row.sim_time_s = o.sim_time_s;
    row.status = "ok";
    result.rows.push_back(row);
  }
  const analysis::Doublet doublet{model::cu::theta1s, o.doublet_deg * std::numbers::pi / 180.0, 1.0,
                                  1.0};
  for (int rep = 0; rep < o.repeats; ++rep)
    for (auto& row : result.rows) {
      throw_if_interrupted();
      // Initialisation: case load and trim.
      const auto t0 = Clock::now();
      const model::Aircraft aircraft = model::load_case(case_path);
      trim::Trimmer trimmer(aircraft);
      std::vector<double> speeds;
      for (int k = 0; k * 10.0 < o.speed_kt; ++k) speeds.push_back(k * 10.0 * kKnot);
      speeds.push_back(o.speed_kt * kKnot);
      trim::FlightCondition condition;
      condition.altitude_m = o.altitude_m;
      const trim::TrimResult trim =
          trimmer.sweep(speeds, condition, config_activation(row.config)).back();
      const auto t1 = Clock::now();
      if (!trim.converged) {
        row.status = "trim failed at " + format_number(o.speed_kt) + " kt: " + trim.message;
        continue;
      }
      // Run: the nonlinear simulation.
      const analysis::NonlinearResponse r =
          analysis::simulate_nonlinear(aircraft, trim, doublet, o.sim_time_s, o.output_dt_s);
      const auto t2 = Clock::now();
      if (!r.ok()) {
        row.status = "simulation failed: " + r.message;
        continue;
      }
      row.steps = r.steps;
      row.rhs_evaluations = r.rhs_evaluations;
      row.init_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      row.run_s.push_back(std::chrono::duration<double>(t2 - t1).count());
    }
  for (auto& row : result.rows) {
    row.mean_run_s = mean(row.run_s);
    row.std_run_s = spread(row.run_s);
    row.mean_init_s = mean(row.init_s);
    row.std_init_s = spread(row.init_s);
    row.realtime_factor = row.mean_run_s > 0 ? row.sim_time_s / row.mean_run_s : NAN;
  }
  const double off = result.rows[0].mean_run_s, on = result.rows[1].mean_run_s;
  result.delta_run_s = on - off;
  result.delta_load_percent = off > 0 ? 100.0 * (on - off) / off : NAN;
  const auto n_off = static_cast<double>(result.rows[0].rhs_evaluations);
  const auto n_on = static_cast<double>(result.rows[1].rhs_evaluations);
  result.delta_load_per_rhs_percent =
      off > 0 && n_off > 0 && n_on > 0 ? 100.0 * (on / n_on - off / n_off) / (off / n_off) : NAN;
  return result;
}

std::string LoadResult::table() const {
  // The paper's Table 1 layout: case, sim time, mean run time (plus spread and real-time factor).
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-10s %-20s %14s %11s %10s %7s %7s\n", "case", "sim time",
                "mean run time", "std", "realtime", "steps", "rhs");
  s += buf;
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%-10s %-20s %12.4f s %9.4f s %9.1fx %7ld %7ld\n",
                  r.config == "off" ? "wake off" : "wake on",
                  (format_number(r.sim_time_s) + " s").c_str(), r.mean_run_s, r.std_run_s,
                  r.realtime_factor, r.steps, r.rhs_evaluations);
    s += buf;
  }
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%-10s %-20s %12.4f s %9.4f s\n",
                  r.config == "off" ? "wake off" : "wake on", "only initialisation", r.mean_init_s,
                  r.std_init_s);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "%-31s %12.4f s\n", "delta run time", delta_run_s);
  s += buf;
  std::snprintf(buf, sizeof buf, "%-31s %12.1f %%\n", "delta computational load",
                delta_load_percent);
  s += buf;
  std::snprintf(buf, sizeof buf, "%-31s %12.1f %%\n", "  per rhs evaluation",
                delta_load_per_rhs_percent);
  s += buf;
  for (const auto& r : rows)
    if (r.status != "ok") s += r.config + ": " + r.status + "\n";
  std::snprintf(buf, sizeof buf, "(%zu repeats each; wall-clock times)\n",
                rows.empty() ? std::size_t{0} : rows[0].run_s.size());
  s += buf;
  return s;
}

std::string LoadResult::csv() const {
  // The columns issue 7 specifies, no more (the step counts are in the table on stdout).
  CsvText csv{"config", "sim_time_s", "mean_run_s", "std_run_s", "init_s", "realtime_factor"};
  for (const auto& r : rows) {
    csv.text(r.config).number(r.sim_time_s).number(r.mean_run_s).number(r.std_run_s);
    csv.number(r.mean_init_s).number(r.realtime_factor);
    csv.end_row();
  }
  return csv.str();
}

}  // namespace heliwake::reports
