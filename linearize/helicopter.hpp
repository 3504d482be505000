#pragma once
// Linearization of the full helicopter model about a trim point (DESIGN.md §5, methods §5-§6.1).
//
// The perturbed dynamics are  x' = f(x, u) = evaluate(aircraft, x, u, env_frozen, activation).x_dot
// with the trim's wake activation and a FROZEN environment: density fixed at the trim density and
// the wind fixed in body axes at its trim value, wind_B = R_BE(phi0, theta0, psi0) wind_E.  Then
// heading psi and position x, y, z cannot feed back into the other equations (their A columns are
// exactly zero; linearize_point measures and reports it).
//
// Pipeline (all deterministic, inputs untouched):
//   1. full model: A (22 x 22), B (22 x 4), C = I, D = 0, names and units from model::kStateTable,
//      by the amplitude-aware `region` fit or small-step `central` differences (linearize/perturb);
//   2. heading and position removed -> 18 states;
//   3. the 10 fast states (model::kRotorStates: 6 flap, 3 main-rotor inflow, 1 tail-rotor inflow)
//      residualised quasi-statically,  A_r = A_ss - A_sf A_ff^-1 A_fs,  B_r = B_s - A_sf A_ff^-1
//      B_f;
//   4. the result in the paper's order {phi, theta, p, q, r, u, v, w}
//   (model::kFlightMechanicsStates)
//      with C = I, D = 0, and its Padfield derivative table (raw A, B entries; linear_model.hpp).
//
// The `auto` method of DESIGN.md (amplitudes derived from the nonlinear response to a control
// input) needs the CVODE integrator of analysis/, a later layer, and is not provided here.

#include <Eigen/Core>
#include <numbers>
#include <string>
#include <vector>

#include "linearize/condense.hpp"
#include "linearize/linear_model.hpp"
#include "linearize/perturb.hpp"
#include "model/evaluate.hpp"
#include "model/operating_point.hpp"
#include "model/state.hpp"
#include "trim/trim.hpp"

namespace heliwake::linearize {

/// Perturbation amplitude of each kind of variable (model::VariableKind), internal SI units
/// (rad, rad/s, m/s, m, -).  Defaults, all of the size of a small-amplitude handling-qualities
/// response (methods §5.2):
///   velocity 1 m/s       gust or doublet speed change; ~1/10 of the Bo105 hover induced velocity
///   rate 5 deg/s         body rate of a 0.5-1 deg cyclic doublet
///   angle 2 deg          attitude excursion of such a response
///   position 1 m         only for the zero-column check (position does not feed back)
///   flap 0.5 deg         flap change of a 0.5 deg cyclic input (hingeless: ~1 deg flap per deg)
///   flap_rate 10 deg/s   flap-rate change of a 0.5 deg flap excursion in the regressing mode
///   inflow 0.002         ~4% of the hover inflow ratio (lambda0 ~ 0.05)
///   control 0.5 deg      the smaller doublet of methods §5.2 (0.5-1 deg)
struct KindAmplitudes {
  static constexpr double kDeg = std::numbers::pi / 180.0;
  double angle = 2.0 * kDeg;       ///< rad
  double rate = 5.0 * kDeg;        ///< rad/s
  double velocity = 1.0;           ///< m/s
  double position = 1.0;           ///< m
  double flap = 0.5 * kDeg;        ///< rad
  double flap_rate = 10.0 * kDeg;  ///< rad/s
  double inflow = 0.002;           ///< -
  double control = 0.5 * kDeg;     ///< rad

  double of(model::VariableKind kind) const;
  double& of(model::VariableKind kind);
};

/// Amplitude (region) or reference size (central) of every state and control, SI.
struct Amplitudes {
  KindAmplitudes kinds;      ///< the kind values the per-variable ones started from
  model::State state;        ///< per state, order of model::kStateTable
  model::Controls controls;  ///< per control, order of model::kControlTable

  /// Every variable at the amplitude of its kind.
  static Amplitudes from_kinds(const KindAmplitudes& kinds = {});
};

struct LinearizationOptions {
  Method method = Method::region;
  int nodes = 4;  ///< Gauss-Legendre ladder of the region method, 2..8
  /// Central method: step h_j = central_step_fraction * amplitude_j.  1e-3 keeps the O(h^2)
  /// truncation error near 1e-6 relative while evaluate() (closed form, no inner iterations) is
  /// accurate to rounding, so the O(eps/h) noise stays ~1e-12 relative.
  double central_step_fraction = 1e-3;
  Amplitudes amplitudes = Amplitudes::from_kinds();
  /// Frequency grid of the full-vs-reduced mismatch (default 0.01-10 rad/s, 100 points).
  CondenseOptions condense{};
  /// Also split every derivative into its parts (DerivativeBreakdown): one more perturbation of
  /// the 8 body-state and 4 control columns (about half the model evaluations of the
  /// linearization again). Off by default: the study asks for it at its detail speeds only.
  bool derivative_breakdown = false;
};

/// Every Padfield derivative of the 8-state model (HelicopterLinearization::derivatives, raw
/// entries of A_red = A_ss - A_sf A_ff^-1 A_fs and B_red = B_s - A_sf A_ff^-1 B_f) split exactly
/// and additively (docs/linearization.md §"Derivative breakdown"):
///   * one part per airframe component, model::kComponentNames (main_rotor, tail_rotor, cabin,
///     cowlings, tail_boom, horizontal_tail, vertical_fin, drag_items): the columns of A_ss, B_s
///     due to that component's loads alone, rotor and inflow states frozen (for the main rotor also
///     its aerodynamic flap moments, which drive the body rows through the coupled mass matrix);
///   * "kinematic": the columns of A_ss, B_s of the loads-free part of the body equations
///     (gravity, -omega x v, -omega x I omega, the flap-equation inertial terms), computed from
///     that part, not as a remainder (model::acceleration_parts);
///   * "condensation_flapping", "condensation_mr_inflow", "condensation_tr_inflow": the
///     condensation term of the fast-state group, -sum_{k in group} A_sf[:, k] (A_ff^-1 A_fs)[k, :]
///     (and the same with B_f), groups {beta0 .. beta1s_dot}, {lambda0, lambda1c, lambda1s},
///     {lambda0_tr}.
/// The component and kinematic columns are perturbed with the same method, amplitudes, ladder
/// and representable steps as A itself, so they sum to A_ss, B_s up to the rounding of the parts'
/// sum in each model evaluation divided by the step (region method: ~1e-15 relative).
struct DerivativeBreakdown {
  std::vector<std::string> parts;  ///< names, in the order above (12 parts)
  /// Per part: its 8 x 8 share of reduced.A and 8 x 4 share of reduced.B (paper order).
  std::vector<Eigen::MatrixXd> A, B;
  /// values[i][k]: part k of derivatives[i] (order of padfield_derivatives).
  std::vector<std::vector<double>> values;
  /// max over the derivatives of |sum of parts - total| / max(1, |total|).
  double max_sum_error = 0.0;
  long evaluations = 0;  ///< model evaluations spent on the breakdown
  [[nodiscard]] bool empty() const { return parts.empty(); }
};

/// Names of the breakdown parts (DerivativeBreakdown::parts).
std::vector<std::string> breakdown_part_names();

/// How much the kept dynamics depend on heading and position (exactly 0 with the frozen
/// environment).
struct DecouplingCheck {
  std::vector<std::string> removed;     ///< {"psi", "x", "y", "z"}
  double max_abs_column_entry = 0.0;    ///< max |A(i, j)|, i kept, j removed (RemovalResult)
  double relative = 0.0;                ///< the same over max |A(i, k)|, i, k kept
  std::string worst_row, worst_column;  ///< state names of that entry ("" if all zero)
};

/// Quasi-static condensation of the 10 fast states.
struct CondensationReport {
  std::vector<std::string> fast;       ///< residualised states
  double time_scale_separation = 0.0;  ///< min |eig(A_ff)| / max |eig(A_red)|
  double condition_estimate = 0.0;     ///< of A_ff
  /// Worst relative frequency-response error of the 8-state model against the 18-state model,
  /// outputs = the 8 body states, inputs = the 4 controls, over the CondenseOptions grid.
  FrequencyMismatch mismatch;
  std::string mismatch_output, mismatch_input;  ///< names at the worst point
  /// The same with every error taken relative to the peak max_w |H_full,ij(jw)| of its pair
  /// (relative_floor = 1): not dominated by pairs whose response is small at high frequency.
  FrequencyMismatch peak_mismatch;
  std::string peak_mismatch_output, peak_mismatch_input;
  double omega_max = 0.0;  ///< top of the grid, rad/s
};

/// Summary of the per-column fit diagnostics of the full 22 x 26 Jacobian.
struct FitSummary {
  double max_nonlinearity_index = 0.0;
  std::string worst_nonlinearity;  ///< variable (state or control) name
  double max_slope_spread = 0.0;
  std::string worst_spread;
};

/// Wake transport delay terms (model::InterferenceOptions::transport_delay; docs/wake.md §7).
/// Filled only when the case enables the delay and some wake-affected target is active. Then the
/// 18-state model (HelicopterLinearization::without_heading_position, A, B) is the quasi-steady
/// (zero-delay) model and the delayed one is
///   x' = (A - sum_k c_k e^T) x + sum_k c_k e^T x(t - tau_k) + B u,
/// e^T x = lambda0: the wake that target k sees is built from the inflow tau_k ago. c_k is the
/// column of df/d(lambda0 seen by target k), perturbed with the same method and amplitude as the
/// lambda0 column of A, every other input held at trim. At zero delay the two models coincide
/// exactly. Perturbing tau itself has no first-order effect at trim (lambda0 is constant there).
struct WakeDelayTerms {
  std::vector<std::string> targets;  ///< active wake targets, model::kWakeTargetNames ("ht", ...)
  std::vector<double> tau_s;         ///< convection delay of each at trim, s
  Eigen::MatrixXd columns;           ///< 18 x targets: c_k, rows in the 18-state order
  int lambda0_index = -1;            ///< index of lambda0 among the 18 states
  /// How additive the wake's share of the lambda0 column is: max_i |A_held(i, lambda0) + sum_k
  /// c_ik - A(i, lambda0)| / max_i |A(i, lambda0)|, A_held linearized with every target's inflow
  /// held (0 for an affine model; the region fit of a nonlinear one makes it small, not 0).
  double additivity = 0.0;
  long evaluations = 0;  ///< model evaluations spent on the delay terms
  [[nodiscard]] bool empty() const { return targets.empty(); }
};

struct HelicopterLinearization {
  LinearModel full;                      ///< 22 states, 4 controls, C = I, D = 0
  LinearModel without_heading_position;  ///< 18 states (psi, x, y, z removed), C = I, D = 0
  LinearModel reduced;                   ///< 8 states {phi, theta, p, q, r, u, v, w}, C = I, D = 0
  std::vector<Derivative> derivatives;   ///< padfield_derivatives(reduced)
  DecouplingCheck decoupling;
  CondensationReport condensation;
  FitSummary fit;
  Amplitudes amplitudes;  ///< used (region: a_j; central: steps are fraction * a_j)
  Method method = Method::region;
  int nodes = 0;  ///< ladder nodes used (2 for central)
  double central_step_fraction = 0.0;
  model::Environment environment;          ///< the frozen environment of the perturbation
  model::State f0 = model::State::Zero();  ///< f(x0, u0) with the frozen environment
  /// max |f0_i| over the 18 kept equations (mixed units; rad/s, m/s^2, rad/s^2, 1/s): trim bias.
  double trim_residual = 0.0;
  long evaluations = 0;  ///< model evaluations
  double wall_time_s = 0.0;
  WakeDelayTerms wake_delay;      ///< empty unless the case's transport delay acts
  DerivativeBreakdown breakdown;  ///< empty unless LinearizationOptions::derivative_breakdown
};

/// The environment of the perturbation: point.environment with density frozen at the density
/// the model uses at the point (model::air_density, = Evaluation::density) and the wind frozen in
/// body axes at R_BE(phi, theta, psi) wind_E (an environment whose wind is already given in body
/// axes keeps it).
model::Environment frozen_environment(const model::OperatingPoint& point);

/// Linearizes `aircraft` about `point` (see the header comment): its state, controls and wake
/// activation, in its environment frozen (frozen_environment).  The point need not be a
/// converged trim (a sweep may linearize a failed point; a sensitivity linearizes a trim at
/// another activation).  Throws std::invalid_argument for invalid options or amplitudes (message
/// names the variable), std::runtime_error if the model returns non-finite values or A_ff is
/// singular.
HelicopterLinearization linearize_point(const model::Aircraft& aircraft,
                                        const model::OperatingPoint& point,
                                        const LinearizationOptions& options = {});

/// Linearizes about a trim: linearize_point(aircraft, trim.operating_point(), options).
inline HelicopterLinearization linearize_trim(const model::Aircraft& aircraft,
                                              const trim::TrimResult& trim,
                                              const LinearizationOptions& options = {}) {
  return linearize_point(aircraft, trim.operating_point(), options);
}

}  // namespace heliwake::linearize
