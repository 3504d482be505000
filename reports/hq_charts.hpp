#pragma once
// `study --hq-boundaries FILE.json` (docs/handling_qualities.md): the user's handling-qualities
// charts (analysis/hq_levels.hpp) applied to a study's measured points. Without the option none
// of this runs and the folder is byte-identical to a study without it.
//
// The measured points, per configuration and detail speed with a linear model:
//   bandwidth  the pitch, roll and heading attitude responses of the 18-state model
//              (HandlingRecord: x = omega_bw_rad_s, y = phase_delay_s);
//   mid_term   the oscillatory modes (imag > 0, one per conjugate pair) of the 8-state model
//              whose tracked label (as in eigenvalues.csv) some damping/wn_rad_s chart of the
//              file names (x = damping, y = wn_rad_s).
// Each is classified once per task class of the file (HqBoundaries::task_classes order).

#include <memory>
#include <string>
#include <vector>

#include "analysis/hq_levels.hpp"
#include "reports/format.hpp"
#include "reports/records.hpp"

namespace heliwake::reports {

/// The boundaries file of a study and its fingerprint.
struct HqInput {
  std::string path;    ///< as given on the command line
  std::string sha256;  ///< of the file's bytes
  analysis::HqBoundaries boundaries;
};

/// Loads and validates FILE (model::InputError naming the file, the JSON path and the problem).
std::shared_ptr<const HqInput> load_hq_input(const std::string& path);

/// One measured point of a configuration (see the file comment).
struct HqMeasured {
  double speed_kt = 0;
  analysis::HqPlane plane = analysis::HqPlane::kBandwidth;
  const HandlingRecord* handling = nullptr;  ///< bandwidth points
  const ModeRecord* mode = nullptr;          ///< mid-term points
  std::string subject;                       ///< axis or mode label
  double x = 0, y = 0;
};
/// The measured points of `c`, in the rows' order: speeds as in c.handling, at each speed the
/// bandwidth points (pitch, roll, heading), then the mid-term modes in eigenvalues.csv order.
std::vector<HqMeasured> hq_measured(const ConfigResult& c, const analysis::HqBoundaries& b);

/// The columns of handling_qualities.csv (docs/formats.md §2.9b) without --hq-boundaries: the
/// first ten of the file with them.
std::vector<std::string> handling_qualities_columns();
/// One handling record's fields after speed_kt and config: axis, omega_180_rad_s, the three
/// bandwidths, phase_delay_s, sign, note (the one writer of these columns).
void handling_fields(CsvText& csv, const HandlingRecord& h);

/// handling_qualities.csv with the Level columns (docs/formats.md §2.9b): the rows of the file
/// without the option, each once per task class, then the mid-term rows; columns criterion,
/// mode, damping, wn_rad_s, task_class, chart, level appended.
std::string handling_qualities_levels_csv(const std::vector<ConfigResult>& configs,
                                          const HqInput& hq);

/// The `hq_boundaries` entry of study.json: the file, its source, each chart's scope and source.
Json hq_json(const HqInput& hq);

}  // namespace heliwake::reports
