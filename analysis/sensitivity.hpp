#pragma once
// Eigenvalue sensitivity to wake activation (docs/analysis.md §7).
//
// The linearization at the wake-off trim (x0, u0) with one configuration's activation scaled by a
// gives the 18-state matrix A18(a). Nearly every term of the model is affine in a at a fixed
// state (the blended loads F = (1 - a f) F_free + a f F_wake, accelerations linear in the loads,
// and the least-squares perturbation fit linear in its samples); the tail-rotor inflow equation
// is not (momentum theory of the blended thrust at the blended hub velocity). So the derivative
// at a = 0 is taken by the one-sided three-point difference with step h (exact for polynomials
// of degree 2; truncation O(h^2) otherwise)
//   dA18 = (-3 A18(0) + 4 A18(h) - A18(2h)) / (2 h),      h = SensitivityOptions::step.
// The condensed model A_r(a) = A_ss - A_sf A_ff^-1 A_fs has the exact derivative along A18(0) +
// a dA18 (X = A_ff^-1 A_fs, Y = A_sf A_ff^-1)
//   dA_r = dA_ss - dA_sf X - Y dA_fs + Y dA_ff X,
// and the first-order eigenvalue sensitivity of each mode of A_r(0) with right and left
// eigenvectors v, w (w^T v = 1) in the modal scaling S of helicopter_analysis.hpp is
//   d lambda / d a = w^T (S^-1 dA_r S) v.
// "First-order, no re-trim": the trim stays the wake-off one. The continuous locus of
// root_locus.hpp re-trims at every activation step, so its slope at a = 0 also holds the trim's
// own change. With SensitivityOptions::retrim that slope is taken as a derivative too: trims at
// a = h and 2h (h = SensitivityOptions::retrim_step) warm-started from the wake-off trim, their
// condensed models' eigenvalues lambda~ matched to each mode by nearest eigenvalue, and the same
// one-sided three-point formula
//   d lambda~ / d a = (-3 lambda(0) + 4 lambda~(h) - lambda~(2 h)) / (2 h) + O(h^2)
// (activations below 0 are clamped to 0 by the model, so a central difference about a = 0 is not
// available). docs/analysis.md §7 compares the two derivatives.
//
// Ranking across configurations (sensitivity_ranks) matches modes by eigenvalue, not by their
// position in each configuration's list.

#include <Eigen/Core>
#include <complex>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "analysis/helicopter_analysis.hpp"
#include "analysis/root_locus.hpp"
#include "linearize/helicopter.hpp"
#include "model/evaluate.hpp"
#include "trim/trim.hpp"

namespace heliwake::analysis {

/// The sensitivity of one mode of the wake-off condensed model.
struct ModeSensitivity {
  std::string label;                ///< the mode's label (modes.hpp)
  std::complex<double> eigenvalue;  ///< lambda at a = 0, 1/s
  std::complex<double> derivative;  ///< d lambda / d a, 1/s per unit activation
  double wn_rad_s = 0.0;            ///< |lambda|
  double damping = 0.0;             ///< -Re(lambda) / |lambda| (1 for a stable real pole)
  double d_wn_rad_s = 0.0;          ///< d|lambda|/da = Re(conj(lambda) dlambda) / |lambda|
  double d_damping = 0.0;           ///< d(-Re lambda / |lambda|) / da
  /// d lambda / d a with the trim following the activation (three-point over re-trims at
  /// retrim_step and twice it, file comment), 1/s; NaN unless SensitivityOptions::retrim and both
  /// trims converged.
  std::complex<double> retrimmed_derivative{std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN()};
};

/// The sensitivities of every mode to one configuration's activation.
struct ConfigurationSensitivity {
  WakeConfiguration configuration;
  Eigen::MatrixXd d_full_A;            ///< dA18/da at a = 0, 18 x 18, 18-state model order
  Eigen::MatrixXd d_reduced_A;         ///< dA_r/da at a = 0, 8 x 8, paper order
  std::vector<ModeSensitivity> modes;  ///< order of SensitivityAnalysis::base.modes.modes
  long evaluations = 0;                ///< model evaluations of its linearizations and trims
  std::string retrim_note;             ///< why retrimmed_derivative is NaN ("" if computed)
};

struct SensitivityOptions {
  /// Activation step h of the three-point difference, in (0, 0.5]. The tail-rotor inflow row is
  /// nearly quadratic in a (at 40 kt A18(1/2) departs from the chord by a tenth of it), so the
  /// O(h^2) error is small: 2e-5 of the largest derivative entry at h = 0.1, ~1e-6 at the default
  /// 0.02, while the rounding of the fits (~1e-12 of max |A18| ~ 1e-10) divided by h stays far
  /// below it.
  double step = 0.02;
  linearize::LinearizationOptions linearization{};
  ModalScaling scaling{};
  /// Also compute ModeSensitivity::retrimmed_derivative (two trims and two linearizations more
  /// per configuration).
  bool retrim = false;
  /// Its activation step, in (0, 0.5]. The re-trimmed family is not polynomial in a: the paper's
  /// factors move with the trim attitude, triangle by triangle. At 40 kt the derivative moves by
  /// 1.2e-4 of the largest one from 0.01 to 0.005, but by 1.5e-3 from 0.02 to 0.01 and 3.4e-3
  /// from 0.04 to 0.02.
  double retrim_step = 0.01;
  trim::TrimOptions trim{};
};

struct SensitivityAnalysis {
  LinearizedPoint base;  ///< the wake-off trim, its linearization and its 8-state modes
  std::vector<ConfigurationSensitivity> configurations;
  long evaluations = 0;  ///< model evaluations of all the linearizations
};

/// Sensitivities at `off_trim` (a trim with the wake off) to each configuration of `configs`:
/// one linearization of the wake-off model and two per configuration (activation h and 2h), all
/// at the same state and controls. Throws std::invalid_argument if off_trim did not converge or
/// has any activation, or a step is outside (0, 0.5], and whatever linearize_trim throws. A
/// re-trim that fails is a result (retrim_note), not an exception.
SensitivityAnalysis activation_sensitivity(const model::Aircraft& aircraft,
                                           const trim::TrimResult& off_trim,
                                           const std::vector<WakeConfiguration>& configs,
                                           const SensitivityOptions& options = {});

/// The same about an operating point already linearized with options.linearization and analysed
/// with options.scaling (e.g. a root locus's wake-off point): two linearizations per
/// configuration. Throws std::invalid_argument, besides the above, if base.linearization was not
/// made with options.linearization (method, ladder nodes or central step fraction, amplitudes):
/// the difference A18(h) - A18(0) would then hold the difference of two fits, divided by h.
SensitivityAnalysis activation_sensitivity(const model::Aircraft& aircraft, LinearizedPoint base,
                                           const std::vector<WakeConfiguration>& configs,
                                           const SensitivityOptions& options = {});

/// The condensed 8 x 8 matrix (paper order) of the 18-state model with A = m0.A + a dA18: the
/// first-order frozen-trim family, for checks. `m0` is an 18-state model (heading and position
/// removed), `d_full_A` a matrix of its size.
Eigen::MatrixXd condensed_A(const linearize::LinearModel& m0, const Eigen::MatrixXd& d_full_A,
                            double a);

/// dA_r/da at a = 0 of the same family (the formula of the file comment).
Eigen::MatrixXd condensed_A_derivative(const linearize::LinearModel& m0,
                                       const Eigen::MatrixXd& d_full_A);

/// d lambda / d a of every mode of `modes` (an analysis of A_r(0) with its state scaling) for
/// the matrix derivative `d_reduced_A` (same state order as the analysis).
std::vector<ModeSensitivity> mode_sensitivities(const ModalAnalysis& modes,
                                                const Eigen::MatrixXd& d_reduced_A);

/// Ranks of single-component sensitivities. `eigenvalues[c]` and `derivatives[c]` are the
/// wake-off eigenvalues and d lambda / d a of configuration c (any mode order per
/// configuration). rank[c][k] = 1 + the number of other configurations whose mode matching mode
/// k of c has a larger |d lambda / d a| (1 = moves it most). The matching mode is the one with
/// the nearest eigenvalue, if within relative_tolerance (1 + |lambda|): every configuration
/// starts from the same wake-off trim, so the same pole agrees to rounding; an unmatched mode
/// does not count. Throws std::invalid_argument if the two lists differ in shape.
std::vector<std::vector<int>> sensitivity_ranks(
    const std::vector<std::vector<std::complex<double>>>& eigenvalues,
    const std::vector<std::vector<std::complex<double>>>& derivatives,
    double relative_tolerance = 1e-6);

/// Index in `eigenvalues` of the same pole as `target` (nearest, and within
/// relative_tolerance (1 + |target|)); -1 if there is none.
int matching_mode(std::span<const std::complex<double>> eigenvalues, std::complex<double> target,
                  double relative_tolerance = 1e-6);

}  // namespace heliwake::analysis
