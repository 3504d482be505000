#pragma once
// Wake-activation effect on stability: the paper's Table 2, computed two ways with stated
// thresholds, and the static (trim) effects (DESIGN.md §6; docs/analysis.md §4).
//
// Per flight condition and wake configuration, comparing the wake-off point with the point where
// the configuration is fully active:
//
// (a) EIGENVALUE MEASURE.  The least stable labelled flight-mechanics mode of the wake-off
//     condensed model — the real mode or upper pair member whose label is not "other" with the
//     LARGEST REAL PART (slowest decay or fastest growth; ties: mode order).  The damping ratio is
//     not used to pick it because it is +-1 for every real mode, so it cannot rank a slow spiral
//     against a phugoid.  It is matched to a wake-on mode — along the continuous activation
//     locus when a complete one is given (nearest pole at a = 0, its tracked branch, nearest
//     'o' pole to the branch end), otherwise by track_modes on the two analyses (MAC +
//     Hungarian).
//     delta = Re(lambda_on) - Re(lambda_off) [1/s];
//       "+" (improvement)   if delta < -real_part_threshold,
//       "-" (deterioration) if delta > +real_part_threshold,
//       ""  (no change)     otherwise.
//     Default threshold 0.01 1/s: a mode at Re = 0.01 1/s halves or doubles in 69 s, about the
//     resolution at which a change of the slow modes matters to a pilot; it is orders of
//     magnitude above the trim-tolerance noise of the poles (~1e-9 1/s).  The shift of every
//     other mode is reported too (`mode_shifts`), matched the same way.
// (b) RESPONSE MEASURE (like the paper's).  For each on-axis pair of kOnAxisPairs (p/theta1c,
//     q/theta1s, r/theta0_tr, w/theta0) the finite-horizon energy E = int_0^T y(t)^2 dt of the
//     on-axis response of the 18-state LINEAR model to a doublet (default 1 deg, 1 s per side,
//     start 1 s, T = 10 s; trapezoidal rule on the exact-ZOH grid dt = 0.01 s), y in deg/s or m/s.
//     Per axis ratio r_i = E_on / E_off; aggregate R = mean_i r_i (each axis normalised by its
//     own wake-off energy, so units cancel and the axes weigh equally);
//       "+" if R < 1 - energy_threshold, "-" if R > 1 + energy_threshold, "" otherwise
//     (the same rule gives the per-axis signs).  Default threshold 5 %.
// Static effects: the change of each wake target's component loads (body axes, about the cg) and
// the trimmed controls and attitudes, wake off vs the configuration on.
//
// Signs are the ASCII strings "+", "-" and "" (docs and CSV stay plain ASCII).

#include <array>
#include <complex>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/helicopter_analysis.hpp"
#include "analysis/root_locus.hpp"

namespace heliwake::analysis {

inline constexpr std::string_view kImproved = "+";
inline constexpr std::string_view kDeteriorated = "-";
inline constexpr std::string_view kUnchanged = "";

struct StabilityOptions {
  double real_part_threshold_1_s = 0.01;                    ///< (a), see the file comment
  double energy_threshold = 0.05;                           ///< (b), relative
  double doublet_amplitude_rad = std::numbers::pi / 180.0;  ///< 1 deg
  double doublet_width_s = 1.0;
  double doublet_start_s = 1.0;
  double horizon_s = 10.0;
  double dt_s = 0.01;
};

/// "+" if change < -threshold, "-" if change > threshold, "" otherwise (smaller is better:
/// a real part moving left, an energy ratio minus one below zero).  NaN gives "".
std::string stability_sign(double change, double threshold);

/// One wake-off mode and its matched wake-on mode.
struct ModeShift {
  std::string label;     ///< label of the wake-off mode
  std::string on_label;  ///< label of the matched wake-on mode
  std::complex<double> off{}, on{};
  double delta_real_1_s = 0.0;  ///< Re(on) - Re(off)
  double mac = 0.0;             ///< MAC of the two scaled eigenvectors
};

struct EigenvalueMeasure {
  ModeShift mode;  ///< the least stable labelled wake-off mode and its wake-on match
  double zeta_off = 0.0, zeta_on = 0.0;
  std::string matched_by;  ///< "locus" or "mac"
  std::string sign;        ///< from mode.delta_real_1_s
  /// Every real mode and upper pair member of the wake-off model (its mode order), matched.
  std::vector<ModeShift> mode_shifts;
};

struct AxisEnergy {
  int input = 0;                             ///< model::cu
  int output = 0;                            ///< model::sx
  double energy_off = 0.0, energy_on = 0.0;  ///< (deg/s)^2 s or (m/s)^2 s
  double ratio = 0.0;
  std::string sign;
};

struct ResponseMeasure {
  std::array<AxisEnergy, 4> axes{};  ///< kOnAxisPairs order
  double mean_ratio = 0.0;
  std::string sign;
};

struct ComponentLoadChange {
  std::string component;                             ///< model::kWakeTargetNames
  model::Vec3 delta_force_B = model::Vec3::Zero();   ///< N, on - off
  model::Vec3 delta_moment_B = model::Vec3::Zero();  ///< N m, on - off
};

struct StaticEffect {
  std::array<ComponentLoadChange, model::kWakeTargetCount> loads{};  ///< ht vf tr tb cw
  model::Controls controls_off = model::Controls::Zero(), controls_on = model::Controls::Zero();
  double phi_off = 0.0, phi_on = 0.0, theta_off = 0.0, theta_on = 0.0;  ///< rad
};

struct StabilityCell {
  std::string configuration;
  bool valid = false;   ///< both trims converged
  std::string message;  ///< why not valid
  EigenvalueMeasure eigenvalue;
  ResponseMeasure response;
  StaticEffect statics;
};

struct StabilityRow {
  double airspeed_m_s = 0.0;
  std::vector<StabilityCell> cells;  ///< per configuration of the root locus
};

/// The shift of wake-off mode `off` to its matched wake-on mode `on`. The matched root is the same
/// root, so `on_label` is the wake-off label unless the wake changed the root's kind (a real root
/// against a complex pair): then the wake-on root's own label (docs/analysis.md).
ModeShift mode_shift(const Mode& off, const Mode& on);

/// E = int_0^T y^2 dt of the on-axis output (display units) of the 18-state model to the
/// options' doublet on `input`.
double response_energy(const linearize::LinearModel& full_model, int input,
                       const StabilityOptions& options = {});

/// One cell (see the file comment).  `locus`, if given, must be the locus of `on`'s
/// configuration about `off`; it is used for the mode matching when it is complete.
StabilityCell stability_cell(const LinearizedPoint& off, const LinearizedPoint& on,
                             const std::string& configuration, const ActivationLocus* locus,
                             const StabilityOptions& options = {});

/// All cells of one root locus (configurations in its order).
StabilityRow stability_row(const RootLocus& locus, const StabilityOptions& options = {});

/// Markdown table, one row per speed (kt, 0 decimals), one column per configuration, each cell
/// "a/b" with a = eigenvalue sign and b = response sign ("." for no change), "n/a" if invalid.
std::string stability_markdown(const std::vector<StabilityRow>& rows);

}  // namespace heliwake::analysis
