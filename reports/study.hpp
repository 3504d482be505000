#pragma once
// The study pipeline of `heliwake study` (DESIGN.md §1, §6, §8): for each wake configuration,
// trim the whole speed sweep with continuation, linearize each converged point, condense, and
// analyse (modes tracked over speed, frequency responses, doublet time responses, continuous
// activation loci) into the records of reports/records.hpp. Layer 3 of reports/
// (docs/architecture.md): includes records.hpp and settings.hpp only; the records' file form
// is reports/config_json.hpp, the folder written from it reports/folder.hpp.
//
// DETERMINISM AND SCALE-OUT. A configuration is the unit of work: run_config() computes it from
// (aircraft, settings, config name) alone, with its own Trimmer, so its result does not depend on
// which process or in which order it runs. Every configuration's result is stored as
// `configs/<config>.json` (config_to_json, numbers in shortest round-trip form, parsed back
// exactly), and the folder's tables, figures and report are assembled from those files only —
// in a single run, a run with worker processes (--jobs) and a merge of shards (--shard + merge)
// alike — so the three give byte-identical folders (timing.json apart).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "reports/records.hpp"
#include "reports/settings.hpp"
#include "trim/trim.hpp"

namespace heliwake::reports {

/// The record of one trim at `speed_kt` (not linearized): the trim's fields and, from
/// evaluate_detail, the geometric factors, induced velocities and the wake. `heliwake trim` uses
/// it too, so that its trim.csv rows are the study's.
PointRecord point_from_trim(const model::Aircraft& aircraft, double speed_kt,
                            const trim::TrimResult& t);

/// Progress messages (one line each, no newline); may be empty.
using Progress = std::function<void(const std::string&)>;

/// Computes one configuration (see the file comment). Calls throw_if_interrupted() between units
/// of work (reports/interrupt.hpp). Never throws for a point that fails to trim or linearize:
/// the point records why.
ConfigResult run_config(const model::Aircraft& aircraft, const StudySettings& settings,
                        const std::string& config, const Progress& progress = {});

// run_config in pieces, for finer units of work (reports/units.hpp): run_config equals
// run_config_sweep, then run_config_locus at every detail speed (not for "off") appended to
// loci/stability, with start trims from locus_start_trims. Each piece depends only on its
// arguments (fresh Trimmers inside), so the pieces may run in any process and order.

/// The sweep part: trims with continuation along speed, linearizations, modes, Bode, doublets
/// (loci and stability left empty).
ConfigResult run_config_sweep(const model::Aircraft& aircraft, const StudySettings& settings,
                              const std::string& config, const Progress& progress = {});
/// The wake-off trims the root loci start from: the "off" sweep (fresh Trimmer) over the sweep
/// speeds up to the last detail speed, bitwise the first points of the "off" configuration.
std::vector<trim::TrimResult> locus_start_trims(const model::Aircraft& aircraft,
                                                const StudySettings& settings);
/// Root locus and Table 2 cell of `config` at detail speed settings.detail_speeds_kt[index]
/// about `start_trims` (locus_start_trims); never throws for a failed trim (recorded).
void run_config_locus(const model::Aircraft& aircraft, const StudySettings& settings,
                      const std::string& config, std::size_t detail_index,
                      const std::vector<trim::TrimResult>& start_trims, LocusRecord& locus,
                      StabilityRecord& stability);

}  // namespace heliwake::reports
