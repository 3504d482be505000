#pragma once
// Root locus of the flight-mechanics modes under wake activation (DESIGN.md §6, the paper's
// Figures 7/10; docs/analysis.md §3).
//
// Per flight condition (one wake-off trim):
//   * 'x' poles: the condensed 8-state model of the wake-off trim;
//   * 'o' poles, per wake configuration (HT, VF, TR, TB, CW alone, all): the 8-state model of the
//     trim with that configuration fully active, solved directly from the wake-off trim;
//   * the continuous locus per configuration: activation a_k = k / (n - 1), k = 0..n-1, applied
//     to the configuration's components (WakeActivation entries scaled by a); at every step a full
//     re-trim warm-started from the previous step's trim (a_0 from the wake-off trim), the same
//     linearization and condensation as the 'x'/'o' poles, modal analysis with the scaling of
//     helicopter_analysis.hpp; branches tracked across the steps with track_modes (MAC +
//     Hungarian) and labelled by its confidence-weighted vote.
// a = 0 is the wake-off configuration, so step 0 reproduces the 'x' poles (bitwise when the
// warm-started trim returns the start point; the tests bound it at 1e-9); step n-1 reproduces the
// 'o' poles to the trim tolerance (two solution paths of the same equations).

#include <string>
#include <vector>

#include "analysis/helicopter_analysis.hpp"
#include "analysis/modes.hpp"
#include "analysis/tracking.hpp"
#include "linearize/helicopter.hpp"
#include "model/evaluate.hpp"
#include "trim/trim.hpp"

namespace heliwake::analysis {

/// A named wake configuration: the activation of each wake target when "on".
struct WakeConfiguration {
  std::string name;  ///< "ht", "vf", "tr", "tb", "cw", "all" (or a caller's name)
  model::WakeActivation activation;
};

/// The paper's six configurations, in its Table 2 order: ht, vf, tr, tb, cw (one component at
/// activation 1, the rest 0) and all (every component at 1).
std::vector<WakeConfiguration> paper_wake_configurations();

/// The configuration of a name above; throws std::invalid_argument for an unknown name.
WakeConfiguration wake_configuration(const std::string& name);

/// `activation` with every entry multiplied by `a` (a in [0, 1]).
model::WakeActivation scaled_activation(const model::WakeActivation& activation, double a);

/// A trim with its linearization and the modes of its condensed model (the trim's operating
/// point, trim.operating_point(), is what was linearized).
struct LinearizedPoint {
  trim::TrimResult trim;
  linearize::HelicopterLinearization linearization;
  ModalAnalysis modes;  ///< helicopter_modes(linearization.reduced)
};

/// Linearizes `trim` and analyses the modes of the condensed model.
LinearizedPoint make_linearized_point(const model::Aircraft& aircraft, const trim::TrimResult& trim,
                                      const linearize::LinearizationOptions& linearization = {},
                                      const ModalScaling& scaling = {});

/// One activation step of a continuous locus.
struct LocusStep {
  double activation = 0.0;  ///< a
  bool converged = false;
  trim::SolveStatus trim_status = trim::SolveStatus::failed;
  int trim_iterations = 0;
  model::State x = model::State::Zero();        ///< trim state
  model::Controls u = model::Controls::Zero();  ///< trim controls
  ModalAnalysis modes;                          ///< 8-state modes (empty if the trim failed)
};

/// The continuous locus of one configuration.  Steps stop at the first failed trim (that step is
/// kept, with empty modes); `tracking` covers the converged steps 0..converged_steps-1.
struct ActivationLocus {
  WakeConfiguration configuration;
  std::vector<LocusStep> steps;
  int converged_steps = 0;
  bool complete = false;  ///< every requested step converged
  std::string message;    ///< why not complete
  TrackingResult tracking;
  trim::TrimResult final_trim;  ///< trim of the last converged step
};

struct RootLocusOptions {
  std::vector<WakeConfiguration> configurations = paper_wake_configurations();
  /// Number of activation steps n of the continuous locus (a = 0, 1/(n-1), ..., 1); 0 = 'x'/'o'
  /// poles only; otherwise >= 2.
  int activation_steps = 11;
  linearize::LinearizationOptions linearization;
  trim::TrimOptions trim;
  ModalScaling scaling;
  TrackingOptions tracking;
};

struct RootLocus {
  double airspeed_m_s = 0.0;
  LinearizedPoint wake_off;  ///< 'x'
  std::vector<WakeConfiguration> configurations;
  /// 'o', per configuration.  Direct trim from the wake-off trim; if that fails and the locus
  /// converged, the locus end point (wake_on_source "locus"); otherwise the failed direct trim
  /// (wake_on[i].trim.converged == false, modes empty; source "failed").
  std::vector<LinearizedPoint> wake_on;
  std::vector<std::string> wake_on_source;  ///< "direct", "locus" or "failed"
  std::vector<ActivationLocus> loci;        ///< per configuration; empty if activation_steps == 0
  double wall_time_s = 0.0;
};

/// Root locus about the converged wake-off trim `wake_off_trim` (its activation must be all
/// zero).  Never throws for a trim that fails (recorded); throws std::invalid_argument for an
/// unconverged or wake-on start, activation_steps == 1 or < 0, or activations outside [0, 1].
RootLocus root_locus(const model::Aircraft& aircraft, const trim::TrimResult& wake_off_trim,
                     const RootLocusOptions& options = {});

/// Largest |lambda_{k+1} - lambda_k| between consecutive steps along `branch` (0 for a branch of
/// one step); `step` receives the k of that jump (-1 if none).
double max_branch_jump(const Branch& branch, int* step = nullptr);

}  // namespace heliwake::analysis
