#include "app/study_commands.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_util.hpp"
#include "model/case_loader.hpp"
#include "reports/compare.hpp"
#include "reports/files.hpp"
#include "reports/interference_compare.hpp"
#include "reports/interrupt.hpp"
#include "reports/load.hpp"
#include "reports/runner.hpp"
#include "reports/shards.hpp"

namespace heliwake::app {

namespace {

namespace fs = std::filesystem;

/// Runs a command body; an interrupt gives 128 + signal (files already written are complete).
template <typename F>
int interruptible(F&& body) {
  try {
    return body();
  } catch (const reports::Interrupted& e) {
    std::cerr << "interrupted (signal " << e.signal() << "); complete files are kept\n";
    return e.exit_code();
  }
}

struct StudyArgs {
  std::string case_path, out, speeds = "0:140:10", configs = "off,ht,vf,tr,tb,cw,all", shard;
  // The machine's cores (std::thread::hardware_concurrency, 1 when it cannot tell).
  int jobs = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 256);
  int bode_points = 121;
  double climb_deg = 0.0, sideslip_deg = 0.0, turn_rate_deg_s = 0.0, altitude_m = 0.0;
  std::string interference, transport_delay;
  std::string hq_boundaries;
  bool compare_interference = false;
  bool quiet = false, no_figures = false;
};

reports::StudyRequest study_request(const StudyArgs& a) {
  reports::StudyRequest r;
  r.case_path = a.case_path;
  r.out_dir = a.out;
  r.settings = reports::make_settings(parse_speeds(a.speeds), reports::parse_configs(a.configs));
  r.settings.bode_points = a.bode_points;
  r.settings.climb_deg = a.climb_deg;
  r.settings.sideslip_deg = a.sideslip_deg;
  r.settings.turn_rate_deg_s = a.turn_rate_deg_s;
  r.settings.altitude_m = a.altitude_m;
  (void)flight_condition_option(a.climb_deg, a.sideslip_deg, a.turn_rate_deg_s, a.altitude_m);
  r.settings.interference = a.interference;
  r.settings.transport_delay = a.transport_delay;
  r.jobs = a.jobs;
  if (!a.shard.empty()) std::tie(r.shard_index, r.shard_count) = reports::parse_shard(a.shard);
  r.quiet = a.quiet;
  r.figures = !a.no_figures;
  r.hq_boundaries = a.hq_boundaries;
  return r;
}

/// The failed points of one study on stderr (`prefix` names the model of a comparison).
void say_failures(const reports::StudyOutcome& out, const std::string& prefix) {
  if (out.failed_points == 0) return;
  std::cerr << prefix << out.failed_points
            << " points failed (listed in study.json and report.md)\n";
  for (const std::string& f : out.failures) std::cerr << "  " << f << "\n";
}

int run_study_command(const StudyArgs& a) {
  const reports::StudyRequest r = study_request(a);
  const reports::StudyOutcome out = reports::run_study(r);
  if (r.shard_count == 0) std::cout << "report: " << (out.out_dir / "report.md").string() << "\n";
  say_failures(out, "");
  return out.exit_code();
}

/// study --compare-interference: the study once per interference model, then their comparison.
int run_interference_command(const StudyArgs& a) {
  const reports::InterferenceOutcome out = reports::run_interference_comparison(study_request(a));
  for (std::size_t k = 0; k < out.studies.size(); ++k) {
    std::cout << "report: " << (out.studies[k].out_dir / "report.md").string() << "\n";
    say_failures(out.studies[k], std::string(reports::kInterferenceModels[k]) + ": ");
  }
  std::cout << "comparison: " << (out.out_dir / "interference_comparison.md").string() << "\n";
  return out.exit_code();
}

struct CompareArgs {
  std::string a, b;
  double rtol = 1e-6, atol = 1e-9;
  int max_rows = 20;
};

int run_compare_command(const CompareArgs& a) {
  reports::CompareOptions o;
  o.rtol = a.rtol;
  o.atol = a.atol;
  o.max_listed_rows = a.max_rows;
  const reports::CompareResult r = reports::compare_studies(a.a, a.b, o);
  std::cout << "compare " << a.a << " " << a.b << "\n" << r.summary(o);
  return r.differ() ? 1 : 0;
}

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  std::string hq_boundaries;
  bool quiet = false, no_figures = false;
};

int run_merge_command(const MergeArgs& a) {
  std::vector<fs::path> shards(a.shards.begin(), a.shards.end());
  const int failed = reports::merge_shards(shards, a.out, !a.no_figures, a.quiet, a.hq_boundaries);
  std::cout << "report: " << (fs::path(a.out) / "report.md").string() << "\n";
  return failed > 0 ? 1 : 0;
}

struct LoadArgs {
  std::string case_path, out;
  double sim_time = 60.0;
  int repeats = 5;
  double altitude_m = 0.0;
};

int run_load_command(const LoadArgs& a) {
  reports::LoadOptions o;
  o.sim_time_s = a.sim_time;
  o.repeats = a.repeats;
  o.altitude_m = flight_condition_option(0.0, 0.0, 0.0, a.altitude_m).altitude_m;
  const reports::LoadResult r = reports::measure_load(a.case_path, o);
  std::cout << r.table();
  fs::path dir = a.out;
  if (dir.empty()) dir = fs::path("reports") / (model::load_case(a.case_path).name + "_load");
  reports::write_atomic(dir / "load.csv", r.csv());
  std::cout << "written " << (dir / "load.csv").string() << "\n";
  for (const auto& row : r.rows)
    if (row.status != "ok") return 1;
  return 0;
}

}  // namespace

void register_study_commands(CLI::App& app, Handlers& handlers) {
  {
    auto* cmd = app.add_subcommand(
        "study",
        "The paper's whole study for one aircraft: trim, linearize, analyse every wake "
        "configuration over the speed sweep; writes reports/<case>/");
    auto a = std::make_shared<StudyArgs>();
    cmd->add_option("case", a->case_path, "Case file (JSON)")->required();
    cmd->add_option("--out", a->out, "Output folder (default reports/<case name>/)");
    cmd->add_option("--speeds", a->speeds,
                    "Trim/mode sweep in kt: A:B:STEP or a comma list (responses and root loci at "
                    "the paper's 0, 20, 40, 60 kt that are in it)")
        ->capture_default_str();
    cmd->add_option("--configs", a->configs, "Wake configurations: any of off,ht,vf,tr,tb,cw,all")
        ->capture_default_str();
    cmd->add_option("--jobs", a->jobs,
                    "Worker processes (each configuration's sweep and its root loci as separate "
                    "units in parallel; then as many table/gnuplot processes; default: the "
                    "machine's cores)")
        ->check(integer_in(1, 256))
        ->capture_default_str();
    auto* shard = cmd->add_option("--shard", a->shard,
                                  "Compute shard K of N (configurations K, K+N, ...) into a shard "
                                  "folder for `heliwake merge` (docs/scaling.md)");
    cmd->add_option("--bode-points", a->bode_points,
                    "Frequencies of the Bode grid (log-spaced 0.05 to 50 rad/s)")
        ->check(integer_in(2, 10000))
        ->capture_default_str();
    auto* interference =
        cmd->add_option(
               "--interference", a->interference,
               "Interference model of the wake-on configurations: paper, helisim or immersed "
               "(default: the case's interference.model, paper)")
            ->check(CLI::IsMember({"paper", "helisim", "immersed"}));
    cmd->add_option("--transport-delay", a->transport_delay,
                    "Wake transport delay of the wake-on configurations: off or convection (the "
                    "wake a surface sees lags the rotor inflow by its convection time; adds "
                    "wake_delay.csv; default: the case's interference.transport_delay, off; "
                    "docs/wake.md §7)")
        ->check(CLI::IsMember({"off", "convection"}));
    cmd->add_flag("--compare-interference", a->compare_interference,
                  "Run the study once per interference model into OUT/paper, OUT/helisim and "
                  "OUT/immersed (default OUT reports/<case>_interference/) and write their "
                  "differences to OUT/interference_comparison.csv and .md (docs/wake.md §6)")
        ->excludes(interference)
        ->excludes(shard);
    cmd->add_option("--climb-deg", a->climb_deg,
                    "Flight-path angle of every point (deg, climb positive; default level)");
    cmd->add_option("--sideslip-deg", a->sideslip_deg,
                    "Aerodynamic sideslip of every point (deg; in hover the flank angle)");
    cmd->add_option("--turn-rate-deg-s", a->turn_rate_deg_s,
                    "Heading rate of a steady coordinated turn (deg/s, right positive)");
    cmd->add_option("--altitude-m", a->altitude_m, kAltitudeHelp);
    cmd->add_option("--hq-boundaries", a->hq_boundaries,
                    "Handling-qualities charts of your own (JSON, docs/handling_qualities.md; "
                    "heliwake ships none): adds Level columns to handling_qualities.csv and a "
                    "figure per chart (with --shard: give it to merge)")
        ->excludes(shard);
    cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
    cmd->add_flag("--no-figures", a->no_figures,
                  "Write the gnuplot scripts but do not run gnuplot");
    cmd->callback([&handlers, a] {
      handlers.selected = [a] {
        return interruptible([&] {
          return a->compare_interference ? run_interference_command(*a) : run_study_command(*a);
        });
      };
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "compare",
        "Compare two study folders (trim, mode-matched eigenvalues, derivatives, "
        "Bode, Table 2, root loci, doublet responses); exit 1 on a difference beyond "
        "tolerance");
    auto a = std::make_shared<CompareArgs>();
    cmd->add_option("dir_a", a->a, "First study folder")->required();
    cmd->add_option("dir_b", a->b, "Second study folder")->required();
    cmd->add_option("--rtol", a->rtol, "Relative tolerance")
        ->check(number_in(0.0, std::numeric_limits<double>::infinity()))
        ->capture_default_str();
    cmd->add_option("--atol", a->atol, "Absolute tolerance")
        ->check(number_in(0.0, std::numeric_limits<double>::infinity()))
        ->capture_default_str();
    cmd->add_option("--max-rows", a->max_rows, "Differing rows listed per file")
        ->check(integer_in(0, 100000000))
        ->capture_default_str();
    cmd->callback([&handlers, a] { handlers.selected = [a] { return run_compare_command(*a); }; });
  }
  {
    auto* cmd =
        app.add_subcommand("merge",
                           "Assemble shard folders (study --shard K/N) into one study folder, "
                           "byte-identical to the single run");
    auto a = std::make_shared<MergeArgs>();
    cmd->add_option("shards", a->shards, "Shard folders")->required();
    cmd->add_option("--out", a->out, "Output folder")->required();
    cmd->add_option("--hq-boundaries", a->hq_boundaries,
                    "Handling-qualities charts of your own (as study --hq-boundaries)");
    cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
    cmd->add_flag("--no-figures", a->no_figures,
                  "Write the gnuplot scripts but do not run gnuplot");
    cmd->callback([&handlers, a] {
      handlers.selected = [a] { return interruptible([&] { return run_merge_command(*a); }); };
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "load",
        "Computational load (paper Table 1): nonlinear simulation run time with the wake "
        "off and on at 40 kt; table on stdout, DIR/load.csv");
    auto a = std::make_shared<LoadArgs>();
    cmd->add_option("case", a->case_path, "Case file (JSON)")->required();
    cmd->add_option("--sim-time", a->sim_time, "Simulated time per run (s)")->capture_default_str();
    cmd->add_option("--repeats", a->repeats, "Runs per configuration")
        ->check(integer_in(1, 1000))
        ->capture_default_str();
    cmd->add_option("--altitude-m", a->altitude_m, kAltitudeHelp);
    cmd->add_option("--out", a->out, "Output folder (default reports/<case name>_load/)");
    cmd->callback([&handlers, a] {
      handlers.selected = [a] { return interruptible([&] { return run_load_command(*a); }); };
    });
  }
}

}  // namespace heliwake::app
