#pragma once
// The settings of a study (layer 2 of reports/, docs/architecture.md): the wake
// configurations and their activations, StudySettings (everything that determines a study's
// numbers besides the case file) built from the command line, the interference overrides and the
// settings' JSON form (stored in every configs/<config>.json, study.json and shard.json).
// Includes only format.hpp of reports/.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "model/evaluate.hpp"
#include "reports/format.hpp"
#include "trim/trim.hpp"

namespace heliwake::reports {

/// The wake configurations in canonical order: wake off, each component alone, all on.
inline constexpr std::array<std::string_view, 7> kConfigNames{"off", "ht", "vf", "tr",
                                                              "tb",  "cw", "all"};
/// The paper's speeds (kt) for the frequency responses and root loci.
inline constexpr std::array<double, 4> kPaperSpeedsKt{0.0, 20.0, 40.0, 60.0};
/// Speed (kt) of the doublet time responses (paper §4.2, Figure 9 at 40 kt).
inline constexpr double kDoubletSpeedKt = 40.0;

/// Activation of configuration `config` with factor `a` on its components ("off": none).
/// Throws std::invalid_argument for an unknown name.
model::WakeActivation config_activation(std::string_view config, double a = 1.0);
/// Parses "off,ht,all" (any order, no duplicates) into canonical order; throws
/// std::invalid_argument naming the bad entry.
std::vector<std::string> parse_configs(const std::string& text);

/// Everything that determines a study's numbers besides the case file.
struct StudySettings {
  std::vector<double> sweep_speeds_kt;   ///< trim, linearization, modes, loads, wake geometry
  std::vector<double> detail_speeds_kt;  ///< frequency responses and root loci
  double doublet_speed_kt = kDoubletSpeedKt;
  std::vector<std::string> configs;  ///< canonical order
  std::string linearization_method = "region";
  // Frequency responses of the full (18-state) model: log grid.
  double bode_min_rad_s = 0.05, bode_max_rad_s = 50.0;
  int bode_points = 121;
  // Doublets on each control at doublet_speed_kt: linear full model and nonlinear model.
  double doublet_amplitude_deg = 1.0, doublet_start_s = 1.0, doublet_width_s = 1.0;
  double response_duration_s = 10.0, response_dt_s = 0.05;
  /// Steps n of the continuous root loci: activation a = k / (n - 1), k = 0 .. n - 1.
  int locus_steps = 11;
  /// The steady flight condition of every point (default: level, straight, no sideslip):
  /// flight-path angle (climb positive), aerodynamic sideslip, heading rate (right turn positive).
  double climb_deg = 0.0, sideslip_deg = 0.0, turn_rate_deg_s = 0.0;
  /// ISA pressure altitude of every point (m; default sea level).
  double altitude_m = 0.0;
  /// Interference model of every wake-on configuration: "" keeps the case's own
  /// (`interference.model`, default paper); "paper", "helisim" or "immersed" override it.
  std::string interference;
  /// Wake transport delay of every wake-on configuration: "" keeps the case's own
  /// (`interference.transport_delay`, default off); "off" or "convection" override it.
  std::string transport_delay;
  /// The trim condition at `speed_kt` with these angles (SI inside).
  trim::FlightCondition condition(double speed_kt) const;
};

/// `aircraft` with the interference overrides of `s` (model, transport delay) applied (unchanged
/// if none); throws std::invalid_argument for an unknown name ("--interference: 'x' is not paper,
/// helisim or immersed", "--transport-delay: 'x' is not off or convection").
model::Aircraft with_interference(model::Aircraft aircraft, const StudySettings& s);

/// Settings from the command-line choices: `sweep_kt` sorted increasing; detail speeds = the
/// paper's speeds present in the sweep (all sweep speeds if none is); doublet speed = 40 kt if in
/// the sweep, else the sweep speed nearest to it (the lower one on a tie).
StudySettings make_settings(std::vector<double> sweep_kt, std::vector<std::string> configs);

Json settings_to_json(const StudySettings& s);
StudySettings settings_from_json(const Json& j);

/// Speed as used in file names: shortest round-trip text ("40", "42.5").
std::string speed_text(double speed_kt);

}  // namespace heliwake::reports
