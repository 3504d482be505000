#pragma once
// Running a study, the driver of `heliwake study` (docs/scaling.md): the case loaded and
// fingerprinted, the folder cleaned, the configurations computed in this process or by forked
// worker processes (--jobs, reports/workers.hpp), unit by unit (reports/units.hpp), into
// configs/<config>.json; then the folder written from those files alone (reports/folder.hpp), or,
// for a shard (--shard K/N, reports/shards.hpp), a shard.json for `merge`; timing.json last.
// Interrupts (SIGINT/SIGTERM): the workers are stopped, files already written stay complete,
// run_study throws Interrupted. Layer 8 of reports/ (docs/architecture.md), its top: includes
// settings.hpp only; its source includes the rest of the runner.

#include <filesystem>
#include <string>
#include <vector>

#include "reports/settings.hpp"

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

/// Runs a study (see the file comment). Throws model::InputError / std::invalid_argument for
/// bad input, Interrupted on SIGINT/SIGTERM, std::runtime_error if a worker fails.
StudyOutcome run_study(const StudyRequest& request);

}  // namespace heliwake::reports
