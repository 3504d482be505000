#pragma once
// A linear state-space model  x' = A x + B u,  y = C x + D u  about an operating point, with the
// provenance of its Jacobians (method, amplitudes, per-column fit diagnostics) and the Padfield
// stability-derivative table. Its JSON record is reports/linear_record.hpp (no JSON below
// reports/).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "linearize/layout.hpp"
#include "linearize/perturb.hpp"

namespace heliwake::linearize {

/// Invariants (checked by validate()): A is nx x nx, B nx x nu, C ny x nx, D ny x nu,
/// x0 has nx entries and u0 nu.  Every layout and amplitude/fit list is either empty (unknown) or
/// has exactly one entry per state, input or output.
struct LinearModel {
  Eigen::MatrixXd A, B, C, D;
  /// What each state, input and output is (linearize/layout.hpp). The outputs are looked up in
  /// the state table (with C = I they are the states).
  Layout states, inputs, outputs;
  Eigen::VectorXd x0, u0;             ///< operating point (states, inputs)
  std::string method;                 ///< "region", "central", or free text for other origins
  int ladder_nodes = 0;               ///< Gauss-Legendre nodes (region), 2 (central), 0 unknown
  Eigen::VectorXd state_amplitudes;   ///< perturbation amplitude / step per state column
  Eigen::VectorXd input_amplitudes;   ///< ... per input column
  std::vector<ColumnFit> state_fits;  ///< fit diagnostics per column of A
  std::vector<ColumnFit> input_fits;  ///< ... per column of B

  Eigen::Index state_count() const { return A.rows(); }
  Eigen::Index input_count() const { return B.cols(); }
  Eigen::Index output_count() const { return C.rows(); }
};

/// Throws std::invalid_argument describing the first violated invariant.
void validate(const LinearModel& model);

/// Model from a perturbation result with y = x (C = I, D = 0); outputs take the state layout.
/// Layouts may be empty; otherwise they must match the sizes (validated).
LinearModel make_linear_model(const PerturbResult& result, Layout states = {}, Layout inputs = {});

/// One named stability or control derivative.
struct Derivative {
  std::string name;  ///< e.g. "X_u", "M_q", "N_theta0_tr"
  double value = 0.0;
  std::string unit;  ///< SI, e.g. "1/s"
};

/// Padfield-style derivative table of an 8-state flight-mechanics model with states
/// {phi, theta, p, q, r, u, v, w} and inputs {theta0, theta1s, theta1c, theta0_tr} (SI: rad,
/// rad/s, m/s; controls rad).  If the model carries a layout it must be exactly these, in this
/// order (std::invalid_argument otherwise); unnamed models are taken to be in this order.
///
/// Rows u', v', w' give X, Y, Z; rows p', q', r' give L, M, N.  Fixed order: the 36 state
/// derivatives row by row (X, Y, Z, L, M, N) with columns (u, v, w, p, q, r), then the 24 control
/// derivatives row by row with columns (theta0, theta1s, theta1c, theta0_tr):
///   X_u X_v X_w X_p X_q X_r  Y_u ... Y_r  Z_u ... Z_r  L_u ... L_r  M_u ... N_r
///   X_theta0 X_theta1s X_theta1c X_theta0_tr  Y_theta0 ... N_theta0_tr
/// The phi and theta columns (gravity and kinematic terms) are not named derivatives and are
/// omitted.
///
/// CONVENTION: every value is the raw entry of A or B.  The force/rate and force/velocity entries
/// therefore include the kinematic (Coriolis) terms of the body-axis equations, e.g.
/// A(u', q) = X_q - W_e, A(u', r) = X_r + V_e, A(v', p) = Y_p + W_e, A(v', r) = Y_r - U_e,
/// A(w', p) = Z_p - V_e, A(w', q) = Z_q + U_e (plus rate terms such as A(u', w) = X_w - Q_e in a
/// turning trim), and the moment rows are whatever the model's moment equations give (including
/// inertia-product coupling and gyroscopic terms).  No term is removed here: compare with a
/// published table only after checking which convention that table uses.
///
/// Units: force/velocity and moment/rate "1/s"; force/rate "m/(s rad)"; moment/velocity
/// "rad/(m s)"; force/control "m/(s^2 rad)"; moment/control "1/s^2".
std::vector<Derivative> padfield_derivatives(const LinearModel& model);

}  // namespace heliwake::linearize
