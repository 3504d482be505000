#pragma once
// The units of work of a study run (docs/scaling.md): a configuration's sweep part (trims with
// continuation along speed, linearizations, modes, Bode, doublets) or its root locus at one
// detail speed (run_config_sweep / run_config_locus), how they are planned (longest first),
// computed and combined back into the configuration exactly as run_config would. Layer 8 of
// reports/ (docs/architecture.md), the runner's lowest part: includes the pipeline
// (reports/study.hpp) only.

#include <filesystem>
#include <string>
#include <vector>

#include "reports/study.hpp"

namespace heliwake::reports {

/// A unit of work: the sweep part of a configuration (trims along speed, linearizations, modes,
/// Bode, doublets) or its root locus at one detail speed (run_config_sweep / run_config_locus).
/// The warm-start chains stay inside a unit (continuation along speed in the sweep, along the
/// activation in a locus); a locus starts from the wake-off trim at its speed, which
/// locus_start_trims reproduces bitwise wherever it runs. So no result depends on the split.
struct Unit {
  std::string config;
  int locus = -1;   ///< index into settings.detail_speeds_kt; -1: the sweep part
  double cost = 0;  ///< estimated CPU time (scheduling only, longest first)
};

/// The unit's name in progress lines, error messages and timing.json: "<config>/sweep" or
/// "<config>/locus_<speed>kt".
std::string unit_name(const StudySettings& s, const Unit& u);

/// Where a worker leaves the result of a unit until its configuration is complete: the unit's
/// configuration JSON (config_to_json) encoded as CBOR (RFC 8949, nlohmann's to_cbor). Doubles
/// are stored in binary, so they round-trip exactly as in the text form, and the parent, which
/// reads every unit while the workers compute, spends half the CPU of a text parse on it.
std::filesystem::path unit_file(const std::filesystem::path& dir, const Unit& u);
/// The CBOR bytes of a unit file (nlohmann's to_cbor of the configuration JSON).
std::string unit_bytes(const Json& j);

/// Every unit of `configs`, longest first (ties in canonical order). Cost model in seconds of
/// CPU on the project VM (from timing.json unit_time_s, docs/performance.md): a trim with its
/// linearization ~8 ms with the wake off, ~12 ms with one wake target on, 40 % more for the
/// tail-rotor disc (its mesh is the largest) and for all targets; a doublet, linear and
/// nonlinear, ~50 ms (~35 ms wake off); a locus step = a trim and a linearization. Only the
/// order of the work depends on it, never a result.
std::vector<Unit> plan_units(const StudySettings& s, const std::vector<std::string>& configs);

/// Progress lines on stderr (say_line), or none if `quiet`.
Progress progress_of(bool quiet);

/// Computes one unit; the result holds only that unit's part of the configuration.
ConfigResult compute_unit(const model::Aircraft& aircraft, const StudySettings& settings,
                          const Unit& u, const std::vector<trim::TrimResult>& start,
                          const Progress& progress);
/// The configuration from its units' parts: the sweep part, then the loci in detail-speed order
/// (as run_config appends them).
ConfigResult combine_parts(ConfigResult sweep, std::vector<ConfigResult> loci);

}  // namespace heliwake::reports
