#pragma once
// Figures of a study folder: one gnuplot script per figure in figures/ reading the folder's CSV
// files (paths relative to figures/) or, for the large tables (bode.csv, time_response.csv), an
// extract figures/<name>.dat of them, rendered to SVG when gnuplot is installed. The scripts are
// always written; `cd figures && gnuplot NAME.gp` renders one by hand.

#include <filesystem>
#include <string>
#include <vector>

#include "reports/pool.hpp"
#include "reports/writers.hpp"

namespace heliwake::reports {

struct Figure {
  std::string name;    ///< file stem: figures/<name>.gp and figures/<name>.svg
  std::string title;   ///< one line for report.md
  std::string script;  ///< gnuplot text
  /// Optional data extract figures/<name>.dat (gnuplot index blocks) for figures whose source
  /// CSV is large: reading it once is ~50 times faster than filtering the CSV per series.
  std::string data;
};

struct FigureSet {
  std::vector<Figure> figures;
  std::vector<std::string> files;  ///< written, relative to the folder
  bool rendered = false;           ///< every SVG was produced
  std::string note;                ///< "rendered with gnuplot" or why not and how to get them
};

/// The figure scripts for a study (deterministic text).
std::vector<Figure> figure_scripts(const StudyData& d);

/// Writes figures/*.gp (and *.dat) and, if `render` and gnuplot runs, figures/*.svg (each through
/// a `.partial` name and a rename), running up to `jobs` gnuplot processes at a time.
FigureSet write_figures(const std::filesystem::path& dir, const StudyData& d, bool render,
                        int jobs = 1);

// write_figures in pieces, so the assembly can render while it writes the tables
// (reports/folder.cpp): write_figure_sources, then run_pool(render_tasks), then finish_figures
// with the tasks' exit statuses (or note_not_rendered without rendering).

/// Writes figures/*.gp and *.dat; returns the files written (relative to the folder).
std::vector<std::string> write_figure_sources(const std::filesystem::path& dir,
                                              const std::vector<Figure>& figures);
/// One gnuplot task per figure, writing figures/NAME.svg.partial (in `figures` order).
std::vector<PoolTask> render_tasks(const std::filesystem::path& dir,
                                   const std::vector<Figure>& figures);
/// Renames the SVGs of the figures whose status is 0, adds them to set.files, sets rendered and
/// note (all or nothing if gnuplot is missing: status 127); sorts set.files.
void finish_figures(const std::filesystem::path& dir, FigureSet& set,
                    const std::vector<int>& status);
/// The note when rendering was not asked for; sorts set.files.
void note_not_rendered(FigureSet& set);

/// The task running `gnuplot -e "outfile='OUT'" SCRIPT` in `working_dir`.
PoolTask gnuplot_task(const std::filesystem::path& working_dir, const std::string& script,
                      const std::string& outfile, double cost = 0);

/// Runs `gnuplot -e "outfile='OUT'" SCRIPT` in `working_dir` with stdout and stderr discarded;
/// returns its exit status (127 if gnuplot cannot be started).
int run_gnuplot(const std::filesystem::path& working_dir, const std::string& script,
                const std::string& outfile);

}  // namespace heliwake::reports
