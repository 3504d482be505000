#pragma once
// The one JSON record of a trim point and of a mode (issue 22: one schema per record). Every file
// that describes a trim point writes trim_point_record: the points of trim.json (`heliwake trim`),
// the trim_point of a study's linear_models/*.json, the trim of each point in study.json, and the
// operating point of the `heliwake linearize` and `analyse` documents; model::load_point reads
// the record back from trim.json and the linear-model files with one reader. Every file that lists
// modes starts a mode with the keys of mode_record.
//
// Layer 2 of reports/ (docs/architecture.md): needs only the records.

#include <string>
#include <vector>

#include "analysis/modes.hpp"
#include "reports/format.hpp"
#include "reports/records.hpp"

namespace heliwake::reports {

/// What a trim point record says of the point besides the trim itself.
struct TrimPointContext {
  std::string config;  ///< "off", "all", a target ("ht") or targets joined by '+' ("ht+vf")
  double climb_deg = 0, sideslip_deg = 0, turn_rate_deg_s = 0;  ///< the steady flight condition
  double altitude_m = 0;                                        ///< ISA pressure altitude
};

/// The record of a trim point (docs/formats.md §2.14), keys in this order:
///   "speed_kt", "config", "condition" {climb_deg, sideslip_deg, turn_rate_deg_s, altitude_m},
///   "wake_activation" {ht, vf, tr, tb, cw}, "converged", "status", "message", "iterations",
///   "attempts", "model_evaluations", "scaled_residual", "residuals" {equation: value},
///   "airspeed_m_s", "density_kg_m3", "state" {all 22 by name, SI}, "controls" {4, rad},
///   "main_rotor" {thrust_n, power_w}, "tail_rotor" {thrust_n, power_w}, "total_power_w",
///   "components" {name: {force_n [3], moment_n_m [3], factor}} (body axes, about the cg).
/// Non-finite numbers (a failed point's) are the strings "inf", "-inf", "nan".
Json trim_point_record(const PointRecord& point, const TrimPointContext& context);

/// The record of a mode of the study: "real", "imag" (1/s), "wn_rad_s", "damping" (zeta; -1 for
/// a real root > 0), "label" (the tracked branch's), then "step_label" (this step's own label)
/// and "branch" (-1 untracked).
Json mode_record(const ModeRecord& mode);
/// Inverse of mode_record (bitwise); throws std::invalid_argument on a missing key.
ModeRecord mode_from_record(const Json& record);

/// The record of a mode of a modal analysis: the five keys above, then "label_confidence",
/// "period_s", "t_half_s", "t_double_s" (non-finite as strings), "longitudinal_share",
/// "lateral_share", "rotor_share" and "participation" {state: share} of every state in
/// `state_names`.
Json mode_record(const analysis::Mode& mode, const std::vector<std::string>& state_names);

}  // namespace heliwake::reports
