#include "reports/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "model/case_loader.hpp"
#include "model/timing.hpp"
#include "reports/config_json.hpp"
#include "reports/files.hpp"
#include "reports/folder.hpp"
#include "reports/hq_charts.hpp"
#include "reports/interrupt.hpp"
#include "reports/run_timing.hpp"
#include "reports/sha256.hpp"
#include "reports/shards.hpp"
#include "reports/stderr_line.hpp"
#include "reports/units.hpp"
#include "reports/workers.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Every configuration in this process, unit by unit in canonical order; writes
/// configs/<config>.json.
ComputeTimes run_in_process(const model::Aircraft& aircraft, const StudySettings& settings,
                            const CaseInfo& info, const std::vector<std::string>& configs,
                            const fs::path& dir, bool quiet) {
  ComputeTimes times;
  const Progress progress = progress_of(quiet);
  std::optional<std::vector<trim::TrimResult>> start;
  const std::vector<Unit> units = plan_units(settings, configs);
  for (const auto& config : configs) {
    ConfigResult sweep;
    std::vector<ConfigResult> loci;
    std::vector<Unit> mine;
    for (const auto& u : units)
      if (u.config == config) mine.push_back(u);
    std::sort(mine.begin(), mine.end(),
              [](const Unit& a, const Unit& b) { return a.locus < b.locus; });
    for (const auto& u : mine) {
      const auto t0 = Clock::now();
      const double cpu0 = own_cpu_seconds();
      if (u.locus >= 0 && !start) start = locus_start_trims(aircraft, settings);
      ConfigResult r = compute_unit(aircraft, settings, u,
                                    start ? *start : std::vector<trim::TrimResult>{}, progress);
      if (u.locus < 0)
        sweep = std::move(r);
      else
        loci.push_back(std::move(r));
      record_time(times, settings, u, seconds_since(t0), own_cpu_seconds() - cpu0);
    }
    const ConfigResult r = combine_parts(std::move(sweep), std::move(loci));
    throw_if_interrupted();  // discard a configuration finished after the signal
    write_atomic(config_file(dir, config), dump_json(config_to_json(r, settings, info)));
  }
  return times;
}

}  // namespace

StudyOutcome run_study(const StudyRequest& request) {
  install_interrupt_handlers();
  const auto t0 = Clock::now();
  StudyOutcome outcome;

  // The case: load it once (before any fork) and fingerprint the file.
  const model::Aircraft aircraft =
      with_interference(model::load_case(request.case_path), request.settings);
  CaseInfo info{request.case_path, aircraft.name, sha256_file_hex(request.case_path)};
  // The handling-qualities charts: validated before the folder is touched.
  const std::shared_ptr<const HqInput> hq =
      request.hq_boundaries.empty() ? nullptr : load_hq_input(request.hq_boundaries);
  const double init_s = seconds_since(t0);
  const bool shard = request.shard_count > 0;
  fs::path dir = request.out_dir;
  if (dir.empty())
    dir = shard ? fs::path("reports") /
                      (aircraft.name + "_shard" + std::to_string(request.shard_index) + "of" +
                       std::to_string(request.shard_count))
                : fs::path("reports") / aircraft.name;
  outcome.out_dir = dir;
  const std::vector<std::string> configs =
      shard ? shard_configs(request.settings.configs, request.shard_index, request.shard_count)
            : request.settings.configs;
  outcome.computed = configs;
  if (request.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(dir.string() + ": cannot create (" + ec.message() + ")");
  clean_study_folder(dir);
  if (!request.quiet)
    say_line("study " + aircraft.name + ": " + std::to_string(configs.size()) +
             " configurations x " + std::to_string(request.settings.sweep_speeds_kt.size()) +
             " speeds -> " + dir.string() +
             (shard ? " (shard " + std::to_string(request.shard_index) + "/" +
                          std::to_string(request.shard_count) + ")"
                    : ""));

  // Compute every configuration of this run into configs/<config>.json.
  const int jobs = std::max(request.jobs, 1);
  const double compute_cpu0 = own_cpu_seconds();
  ComputeTimes times =
      jobs <= 1 ? run_in_process(aircraft, request.settings, info, configs, dir, request.quiet)
                : run_workers(aircraft, request.settings, info, configs, dir, jobs, request.quiet);
  const double compute_s = seconds_since(t0) - init_s;
  // This process's own CPU during the compute: with workers, what it spent reading their unit
  // files and writing configs/<config>.json (time the workers could not have).
  const double compute_own_cpu_s = own_cpu_seconds() - compute_cpu0;

  // Shard: record what it holds; the merge assembles the folder.
  double assemble_s = 0;
  Json assemble_phases = Json::object(), assemble_tasks = Json::object();
  if (shard) {
    write_atomic(dir / "shard.json",
                 dump_json(shard_json(request.settings, info, request.shard_index,
                                      request.shard_count, configs)));
    for (const auto& c : configs)
      outcome.failed_points +=
          config_from_json(Json::parse(read_text(config_file(dir, c)))).failed_points();
  } else {
    const auto ta = Clock::now();
    FolderOptions options;
    options.figures = request.figures;
    options.jobs = request.jobs;
    options.hq = hq;
    if (!request.quiet) options.progress = [](const std::string& s) { say_line(s); };
    const FolderSummary summary =
        assemble_study(dir, request.settings, info, options, &times.results);
    outcome.failed_points = summary.failed_points + summary.unlinearized;
    outcome.failures = summary.failures;
    if (request.figures && !summary.figures_rendered && request.quiet)
      say_line("figures: " + summary.figures_note);  // said even when quiet
    assemble_s = seconds_since(ta);
    for (const auto& [name, t] : summary.phases_s) assemble_phases[name] = t;
    for (const auto& [name, t] : summary.tasks_s) assemble_tasks[name] = t;
  }
  outcome.wall_time_s = seconds_since(t0);

  // Wall times and host: timing.json only.
  Json timing;
  timing["format"] = "heliwake-timing";
  timing["command"] = shard ? "study --shard" : "study";
  timing["jobs"] = jobs;
  timing["wall_time_s"] = outcome.wall_time_s;
  timing["init_s"] = init_s;
  timing["compute_s"] = compute_s;
  timing["compute_own_cpu_s"] = compute_own_cpu_s;
  timing["assemble_s"] = assemble_s;
  Json per = Json::object(), cpu = Json::object();
  for (const auto& c : configs) {
    const auto it = times.configs.find(c);
    per[c] = it == times.configs.end() ? 0.0 : it->second.wall_s;
    cpu[c] = it == times.configs.end() ? 0.0 : it->second.cpu_s;
  }
  timing["config_wall_time_s"] = per;
  timing["config_cpu_time_s"] = cpu;
  timing["unit_time_s"] = times.units;
  timing["assemble_phases_s"] = assemble_phases;
  timing["assemble_tasks_s"] = assemble_tasks;
  timing["host"] = host_json();
  write_atomic(dir / "timing.json", dump_json(timing));
  throw_if_interrupted();
  if (!request.quiet)
    say_line("study written to " + dir.string() + " (" +
             format_number(std::round(outcome.wall_time_s * 100) / 100) + " s" +
             (outcome.failed_points > 0
                  ? ", " + std::to_string(outcome.failed_points) + " failed points"
                  : "") +
             ")");
  return outcome;
}

}  // namespace heliwake::reports
