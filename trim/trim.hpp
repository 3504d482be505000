#pragma once
// Trim of the full nonlinear model (DESIGN.md §4) as a square nonlinear system solved by Ipopt.
//
// Unknowns z (16, or 17 with a sideslip specification in forward flight):
//   theta0 theta1s theta1c theta0_tr | phi theta | beta0 beta1c beta1s beta0_dot beta1c_dot
//   beta1s_dot | lambda0 lambda1c lambda1s lambda0_tr | [flank angle beta_f]
// Equations: u_dot v_dot w_dot p_dot q_dot r_dot, the 6 flap and 4 inflow derivatives = 0
//   [and v - V sin(beta) = 0].
// Body rates follow from the turn rate and the attitude, omega_B = Omega_turn (-s_theta,
// s_phi c_theta, c_phi c_theta); body velocities from airspeed V, flight-path angle gamma and
// flank angle beta_f through the attitude: v_B = R_BH(phi, theta) V (c_gamma c_bf, c_gamma s_bf,
// -s_gamma) + wind_B (linear in V: no |V| = V constraint, regular in hover). The heading is 0.

#include <optional>
#include <string>
#include <vector>

#include "model/evaluate.hpp"
#include "model/operating_point.hpp"
#include "trim/square_solver.hpp"

namespace heliwake::trim {

/// A steady flight condition.
struct FlightCondition {
  double airspeed_m_s = 0.0;
  double flight_path_rad = 0.0;  ///< climb positive
  double sideslip_rad = 0.0;     ///< aerodynamic sideslip asin(v_air / V)
  double turn_rate_rad_s = 0.0;  ///< heading rate, right turn positive
  double altitude_m = 0.0;
  model::Vec3 wind_E = model::Vec3::Zero();
};

/// Trim settings, set by name like SolverOptions (`TrimOptions{.max_retries = 0}`).
struct TrimOptions {
  /// The trim's solve settings (docs/model.md §7): scaled residual <= 1e-9, at most 60 iterations
  /// and 2 s per attempt (~10 ms needed, docs/scaling.md); verbose and fd_relative_step as in
  /// SolverOptions.
  SolverOptions solver{.tolerance = 1e-9, .max_iterations = 60, .max_time_s = 2.0};
  /// Extra starting guesses tried after the first one fails (momentum guess, reset rotor states).
  int max_retries = 2;
};

/// Outcome of one trim.
struct TrimResult {
  bool converged = false;  ///< status == SolveStatus::converged
  /// Status of the last attempt; to_string(status) is its text in every output.
  SolveStatus status = SolveStatus::failed;
  std::string message;   ///< reason when not converged
  int iterations = 0;    ///< over all attempts
  long evaluations = 0;  ///< model evaluations over all attempts
  int attempts = 0;
  double wall_time_s = 0.0;
  double scaled_residual = 0.0;
  std::vector<std::string> residual_names;
  Eigen::VectorXd residuals;  ///< physical units, order of residual_names
  model::State x = model::State::Zero();
  model::Controls u = model::Controls::Zero();
  model::Environment environment;
  model::WakeActivation activation;
  FlightCondition condition;
  model::Evaluation evaluation;  ///< the model at the trim point

  /// One line, no newline (trim::brief_line): "converged in 12 iterations (1 attempt), residual
  /// 3.1e-10, 214 evaluations, 4.2 ms", iterations and evaluations over all attempts. For logs
  /// and messages; no output file contains it (it holds the wall time).
  [[nodiscard]] std::string brief() const;

  /// The trimmed point: x, u, environment and activation, exactly (what the linearizer takes).
  [[nodiscard]] model::OperatingPoint operating_point() const {
    return {x, u, environment, activation};
  }
};

/// Reusable trim solver for one aircraft (one IpoptApplication).
class Trimmer {
 public:
  Trimmer(const model::Aircraft& aircraft, TrimOptions options = {});

  /// Trims at `condition`; starts from `start` if given (continuation) else from a
  /// momentum-theory guess. Never throws for a flight condition that cannot be trimmed.
  TrimResult solve(const FlightCondition& condition, const model::WakeActivation& activation,
                   const TrimResult* start = nullptr);

  /// Continuation over airspeed: each point starts from the previous converged one.
  std::vector<TrimResult> sweep(const std::vector<double>& airspeeds_m_s, FlightCondition base,
                                const model::WakeActivation& activation);

  /// Number of unknowns (= equations) for a condition.
  static int unknown_count(const FlightCondition& c);

  void set_verbose(bool v) { solver_.set_verbose(v); }

 private:
  const model::Aircraft& aircraft_;
  TrimOptions options_;
  SquareSolver solver_;
};

/// The state, controls and environment corresponding to trim unknowns z.
void assemble(const model::Aircraft& aircraft, const FlightCondition& c, const Eigen::VectorXd& z,
              model::State& x, model::Controls& u, model::Environment& env);

/// A momentum-theory starting guess for the unknowns at this condition.
Eigen::VectorXd momentum_guess(const model::Aircraft& aircraft, const FlightCondition& c);

}  // namespace heliwake::trim
