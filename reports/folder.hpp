#pragma once
// The folder of a study: every file written (configs/*.json are written by the computation, not
// here) from the configurations' results only, so that every byte except timing.json depends
// only on the inputs -- the tables (reports/writers.hpp), the linear models, the figures
// (reports/figures.hpp), report.md (reports/report.hpp) and study.json last. Layer 7 of reports/
// (docs/architecture.md): includes everything below it, nothing of the runner above. Also:
// assemble_study (the folder from configs/*.json) and clean_study_folder.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "reports/hq_charts.hpp"
#include "reports/study.hpp"
#include "reports/writers.hpp"

namespace heliwake::reports {

/// Format tag and version of study.json.
inline constexpr const char* kStudyFormat = "heliwake-study";
inline constexpr int kStudyFormatVersion = 2;  // 2: one trim-point, mode and linear-model record

/// study.json (docs/formats.md §2.11): settings, case, summary, the files and every result.
std::string study_json(const StudyData& d, const std::vector<std::string>& files,
                       const std::string& figures_note);

struct FolderOptions {
  bool figures = true;  ///< run gnuplot on the scripts (the scripts are always written)
  int jobs = 1;         ///< processes at a time (table writers and gnuplot)
  Progress progress;
  /// --hq-boundaries (nullptr: none); assemble_study puts it into StudyData::hq.
  std::shared_ptr<const HqInput> hq;
};

struct FolderSummary {
  int failed_points = 0;  ///< trims that did not converge
  int unlinearized = 0;   ///< converged trims without a linear model
  /// One line per failed point, "<config> <speed> kt: <status>: <message>" (trim failures, then
  /// "... : not linearized: ..."), in configuration and speed order.
  std::vector<std::string> failures;
  bool figures_rendered = false;
  std::string figures_note;        ///< how the figures were (or can be) made
  std::vector<std::string> files;  ///< written, relative to the folder, sorted
  /// Wall times (s) of the assembly's phases and tasks, for timing.json only.
  std::vector<std::pair<std::string, double>> phases_s, tasks_s;
};

/// Writes every file of the folder (configs/*.json are written by the computation, not here):
/// tables, linear models, figure scripts and SVGs, report.md, and study.json last. Every file
/// goes through write_atomic.
FolderSummary write_study_folder(const std::filesystem::path& dir, const StudyData& d,
                                 const FolderOptions& options = {});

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

}  // namespace heliwake::reports
