#pragma once
// Running a study: configurations computed in this process or in forked worker processes
// (--jobs), or a deterministic subset of them into a shard folder (--shard K/N) that `merge`
// assembles later; then the folder written from the configs/*.json files alone (study.hpp).
//
// Worker processes, not threads: MUMPS inside Debian's Ipopt 3.11 is not thread-safe and
// trim/square_solver.cpp serialises every Ipopt solve behind one process-wide lock, so threads
// would not run trims in parallel. The unit of work is finer than a configuration: its sweep
// part (trims with continuation along speed, linearizations, modes, Bode, doublets) and its root
// locus at each detail speed (re-trims warm-started along the activation, from the wake-off trim
// at that speed). Warm-start chains never cross a unit, so no result depends on the split. The
// --jobs workers are forked once, after the case is loaded; the parent hands out units longest
// first over a socket pair, a worker computes one, writes it to configs/<config>.<unit>.cbor
// atomically, reports back and gets the next (each worker computes the loci's start trims
// itself on first need: locus_start_trims, bitwise the "off" sweep's); the parent hands the
// worker its next unit before it reads the finished unit's file, and when the last unit of a
// configuration is in it combines them into configs/<config>.json (exactly as run_config would)
// and removes the unit files. The result does not depend on the number of
// workers. The assembly then runs its tables and gnuplot figures as --jobs parallel tasks
// (reports/pool.hpp).
//
// Interrupts (SIGINT/SIGTERM): the parent forwards SIGTERM to running workers, each worker
// discards the unit in flight and exits; files already written stay complete;
// run_study throws Interrupted.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "reports/folder.hpp"
#include "reports/study.hpp"

namespace heliwake::reports {

struct StudyRequest {
  std::string case_path;
  std::filesystem::path out_dir;  ///< empty: reports/<case name>
  StudySettings settings;
  int jobs = 1;
  int shard_index = 0;  ///< K of --shard K/N (1-based); 0 = not a shard
  int shard_count = 0;  ///< N
  bool quiet = false;
  bool figures = true;
  /// --hq-boundaries FILE.json: the user's handling-qualities charts ("" none;
  /// reports/hq_charts.hpp). Read and validated before anything is written; not used by a shard.
  std::string hq_boundaries;
};

struct StudyOutcome {
  std::filesystem::path out_dir;
  int failed_points = 0;  ///< trims that failed plus converged points without a linear model
  std::vector<std::string> failures;  ///< one line per failed point with its reason (not shards)
  std::vector<std::string> computed;  ///< configurations computed by this run
  double wall_time_s = 0;
  /// 0 all good, 1 some points failed.
  int exit_code() const { return failed_points > 0 ? 1 : 0; }
};

/// The configurations of shard K of N: those whose position in `configs` (canonical order) is
/// congruent to K - 1 modulo N. Throws std::invalid_argument unless 1 <= K <= N.
std::vector<std::string> shard_configs(const std::vector<std::string>& configs, int k, int n);

/// Parses "K/N"; throws std::invalid_argument.
std::pair<int, int> parse_shard(const std::string& text);

/// Runs a study (see the file comment). Throws model::InputError / std::invalid_argument for
/// bad input, Interrupted on SIGINT/SIGTERM, std::runtime_error if a worker fails.
StudyOutcome run_study(const StudyRequest& request);

/// Reads configs/<config>.json of every configuration of `settings` from `dir` and writes the
/// study folder. Throws std::invalid_argument if a file is missing or belongs to other settings
/// or another case file. A configuration found in `loaded` (moved from it) is taken from there
/// instead of its file: only for results read back from the exchange format (config_from_json of
/// what configs/<config>.json holds), so the folder's bytes are the same either way.
FolderSummary assemble_study(const std::filesystem::path& dir, const StudySettings& settings,
                             const CaseInfo& info, const FolderOptions& options,
                             std::map<std::string, ConfigResult>* loaded = nullptr);

/// Removes what an earlier run left in `dir` that this run rewrites: stale *.partial files,
/// study.json, shard.json, timing.json, the top-level tables and report, configs/*.json,
/// linear_models/*.json, figures/*.gp, *.dat and *.svg. Nothing else is touched.
void clean_study_folder(const std::filesystem::path& dir);

/// Merges shard folders into `out` (configs/*.json copied byte for byte, then assemble_study):
/// the result is byte-identical to the single run (timing.json apart). Throws
/// std::invalid_argument if the shards disagree (case, settings), overlap or miss a
/// configuration. Returns the number of failed points. `hq_boundaries`: as StudyRequest's.
int merge_shards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out,
                 bool figures, bool quiet, const std::string& hq_boundaries = {});

}  // namespace heliwake::reports
