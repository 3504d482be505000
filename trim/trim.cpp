#include "trim/trim.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

namespace heliwake::trim {

namespace {
using model::State;
namespace sx = model::sx;
namespace cu = model::cu;

// Minimum airspeed (m/s) above which a sideslip specification adds the flank-angle unknown;
// below it the flank angle equals the specified sideslip (sideslip is undefined in hover).
constexpr double kSideslipMinSpeed = 1.0;

// Trim-unknown layout (after the 4 controls): attitude, the 6 flap and 4 inflow states.
constexpr std::array<int, 12> kStateUnknowns{
    sx::phi,        sx::theta,      sx::beta0,   sx::beta1c,   sx::beta1s,   sx::beta0_dot,
    sx::beta1c_dot, sx::beta1s_dot, sx::lambda0, sx::lambda1c, sx::lambda1s, sx::lambda0_tr};
constexpr std::array<int, 16> kEquationStates{
    sx::u,       sx::v,        sx::w,        sx::p,         sx::q,          sx::r,
    sx::beta0,   sx::beta1c,   sx::beta1s,   sx::beta0_dot, sx::beta1c_dot, sx::beta1s_dot,
    sx::lambda0, sx::lambda1c, sx::lambda1s, sx::lambda0_tr};

bool has_flank_unknown(const FlightCondition& c) { return c.airspeed_m_s >= kSideslipMinSpeed; }
}  // namespace

int Trimmer::unknown_count(const FlightCondition& c) { return 16 + (has_flank_unknown(c) ? 1 : 0); }

void assemble(const model::Aircraft& /*aircraft*/, const FlightCondition& c,
              const Eigen::VectorXd& z, State& x, model::Controls& u, model::Environment& env) {
  x.setZero();
  for (int k = 0; k < 4; ++k) u[k] = z[k];
  for (std::size_t k = 0; k < kStateUnknowns.size(); ++k)
    x[kStateUnknowns[k]] = z[4 + static_cast<int>(k)];
  const double phi = x[sx::phi], theta = x[sx::theta];
  const double flank = has_flank_unknown(c) ? z[16] : c.sideslip_rad;
  // Air-relative velocity in the heading frame, then body axes (heading 0).
  const double V = c.airspeed_m_s, g = c.flight_path_rad;
  const model::Vec3 v_h(V * std::cos(g) * std::cos(flank), V * std::cos(g) * std::sin(flank),
                        -V * std::sin(g));
  const model::Mat3 R_BE = model::earth_to_body(phi, theta, 0.0);
  const model::Vec3 v_B = R_BE * (v_h + c.wind_E);
  x[sx::u] = v_B.x();
  x[sx::v] = v_B.y();
  x[sx::w] = v_B.z();
  const double Om = c.turn_rate_rad_s;
  x[sx::p] = -Om * std::sin(theta);
  x[sx::q] = Om * std::sin(phi) * std::cos(theta);
  x[sx::r] = Om * std::cos(phi) * std::cos(theta);
  x[sx::z] = -c.altitude_m;
  env = model::Environment{};
  env.wind_E = c.wind_E;
}

Eigen::VectorXd momentum_guess(const model::Aircraft& ac, const FlightCondition& c) {
  const auto& mr = ac.main_rotor;
  const double rho = model::isa_density(c.altitude_m);
  const double W = ac.mass * ac.gravity;
  const double ct = W / (rho * mr.disc_area * mr.tip_speed * mr.tip_speed);
  const double mu = c.airspeed_m_s / mr.tip_speed;
  // Glauert inflow by fixed-point iteration (level flight, small disc tilt).
  double lambda = std::sqrt(ct / 2.0);
  for (int i = 0; i < 50; ++i) lambda = ct / (2.0 * std::sqrt(mu * mu + lambda * lambda));
  lambda *= mr.induced_power_factor;  // the case's kappa (model/inflow.cpp)
  // Collective from the closed-form thrust (methods §4.2) with theta_0.75 form.
  const double a = mr.lift_slope, s = mr.solidity;
  const double theta0 = (2.0 * ct / (a * s) + lambda / 2.0 - mr.twist / 4.0 * (1 + mu * mu)) /
                        (1.0 / 3.0 + mu * mu / 2.0);
  const double beta0 =
      mr.lock_number / 8.0 * (theta0 + 0.8 * mr.twist - 4.0 / 3.0 * lambda) / mr.lambda_beta_sq;
  // Tail rotor: thrust balancing the main-rotor torque (induced + profile power).
  const double power = W * lambda * mr.tip_speed * 1.15 + rho * mr.disc_area *
                                                              std::pow(mr.tip_speed, 3) * s *
                                                              0.0074 / 8.0 * (1 + 3 * mu * mu);
  const auto& tr = ac.tail_rotor;
  const double arm = std::abs(tr.hub_B.x() - mr.hub_B.x());
  const double t_tr = power / mr.omega / arm;
  const double ct_tr = t_tr / (rho * tr.disc_area * tr.tip_speed * tr.tip_speed);
  const double l_tr = tr.induced_power_factor * std::sqrt(std::abs(ct_tr) / 2.0);
  const double theta_tr = (2.0 * ct_tr / (tr.lift_slope * tr.solidity) + l_tr / 2.0) / (1.0 / 3.0);

  Eigen::VectorXd z = Eigen::VectorXd::Zero(Trimmer::unknown_count(c));
  z[0] = theta0;
  z[1] = -2.0 * mu * (4.0 / 3.0 * theta0 + mr.twist - lambda) / (1.0 - mu * mu / 2.0) * 0.5;
  z[4 + 2] = beta0;  // beta0
  z[4 + 8] = lambda;
  z[4 + 9] = lambda * std::tan(0.5 * std::atan2(mu, lambda));
  z[4 + 11] = l_tr;
  z[3] = theta_tr;
  if (has_flank_unknown(c)) z[16] = c.sideslip_rad;
  return z;
}

Trimmer::Trimmer(const model::Aircraft& aircraft, TrimOptions options)
    : aircraft_(aircraft), options_(options), solver_(options.solver) {}

TrimResult Trimmer::solve(const FlightCondition& c, const model::WakeActivation& activation,
                          const TrimResult* start) {
  const auto t0 = std::chrono::steady_clock::now();
  const model::Aircraft& ac = aircraft_;
  const int n = unknown_count(c);
  TrimResult result;
  result.condition = c;
  result.activation = activation;

  SquareProblem problem;
  problem.lower = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  problem.upper = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  for (int k = 0; k < 4; ++k) {
    problem.lower[k] = ac.control_min[static_cast<std::size_t>(k)];
    problem.upper[k] = ac.control_max[static_cast<std::size_t>(k)];
  }
  // Attitude within +-80 deg keeps the Euler kinematics regular.
  for (int k = 4; k < 6; ++k) {
    problem.lower[k] = -80.0 * std::numbers::pi / 180.0;
    problem.upper[k] = 80.0 * std::numbers::pi / 180.0;
  }
  problem.x_scale = Eigen::VectorXd::Constant(n, 0.1);
  for (int k = 6; k < 9; ++k) problem.x_scale[k] = 0.05;    // flap, rad
  for (int k = 9; k < 12; ++k) problem.x_scale[k] = 1.0;    // flap rates, rad/s
  for (int k = 12; k < 16; ++k) problem.x_scale[k] = 0.05;  // inflow ratios
  problem.f_scale = Eigen::VectorXd::Ones(n);
  const double om2 = ac.main_rotor.omega * ac.main_rotor.omega;
  for (int k = 9; k < 12; ++k) problem.f_scale[k] = 0.01 * om2;  // flap accelerations
  for (int k = 12; k < 15; ++k) problem.f_scale[k] = 0.01 * ac.main_rotor.omega;  // inflow rates
  problem.f_scale[15] = 0.01 * ac.tail_rotor.omega;

  long evaluations = 0;
  model::EvaluationScratch scratch;
  problem.residual = [&](const Eigen::VectorXd& z, Eigen::VectorXd& f) {
    State x;
    model::Controls u;
    model::Environment env;
    assemble(ac, c, z, x, u, env);
    const model::Evaluation ev = model::evaluate(ac, x, u, env, activation, scratch);
    ++evaluations;
    f.resize(n);
    for (std::size_t k = 0; k < kEquationStates.size(); ++k)
      f[static_cast<int>(k)] = ev.x_dot[kEquationStates[k]];
    if (n == 17) {
      // Aerodynamic sideslip: v_air = V sin(beta), with v_air the body velocity minus wind.
      const model::Vec3 wind_B = model::earth_to_body(x[sx::phi], x[sx::theta], 0.0) * c.wind_E;
      f[16] = (x[sx::v] - wind_B.y()) - c.airspeed_m_s * std::sin(c.sideslip_rad);
    }
    return f.allFinite();
  };

  // Starting guesses: continuation start, momentum guess, momentum guess with the start's
  // attitude and controls.
  std::vector<Eigen::VectorXd> guesses;
  const Eigen::VectorXd momentum = momentum_guess(ac, c);
  if (start != nullptr && start->converged) {
    Eigen::VectorXd z = momentum;
    for (int k = 0; k < 4; ++k) z[k] = start->u[k];
    for (std::size_t k = 0; k < kStateUnknowns.size(); ++k)
      z[4 + static_cast<int>(k)] = start->x[kStateUnknowns[k]];
    guesses.push_back(z);
  }
  guesses.push_back(momentum);
  if (start != nullptr && start->converged) {
    Eigen::VectorXd z = momentum;
    for (int k = 0; k < 6; ++k) z[k] = guesses.front()[k];
    guesses.push_back(z);
  }
  const int max_attempts = 1 + options_.max_retries;
  SolveSummary sr;
  for (std::size_t g = 0; g < guesses.size() && result.attempts < max_attempts; ++g) {
    Eigen::VectorXd z0 = guesses[g].cwiseMax(problem.lower).cwiseMin(problem.upper);
    sr = solver_.solve(problem, z0);
    ++result.attempts;
    result.iterations += sr.iterations;
    if (sr.status == SolveStatus::converged) break;
  }
  result.evaluations = evaluations;
  result.converged = sr.status == SolveStatus::converged;
  result.status = sr.status;
  result.message = result.converged ? std::string() : sr.message;
  result.scaled_residual = sr.scaled_residual;
  for (std::size_t k = 0; k < kEquationStates.size(); ++k)
    result.residual_names.push_back(
        std::string(model::kStateTable[static_cast<std::size_t>(kEquationStates[k])].name) +
        "_dot");
  if (n == 17) result.residual_names.push_back("sideslip");
  result.residuals = sr.f;
  assemble(ac, c, sr.x, result.x, result.u, result.environment);
  result.evaluation = model::evaluate(ac, result.x, result.u, result.environment, activation);
  // Name the control at its limit when that is why the trim failed.
  if (!result.converged) {
    for (int k = 0; k < 4; ++k) {
      const double lo = problem.lower[k], hi = problem.upper[k];
      const double tol = 1e-6 * (hi - lo);
      if (sr.x[k] <= lo + tol || sr.x[k] >= hi - tol)
        result.message += std::string("; control ") +
                          std::string(model::kControlTable[static_cast<std::size_t>(k)].name) +
                          " at its limit";
    }
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::string TrimResult::brief() const {
  return brief_line(status, iterations,
                    " (" + std::to_string(attempts) + (attempts == 1 ? " attempt)" : " attempts)"),
                    scaled_residual, evaluations, wall_time_s);
}

std::vector<TrimResult> Trimmer::sweep(const std::vector<double>& airspeeds, FlightCondition base,
                                       const model::WakeActivation& activation) {
  std::vector<TrimResult> out;
  const TrimResult* previous = nullptr;
  for (double V : airspeeds) {
    base.airspeed_m_s = V;
    out.push_back(solve(base, activation, previous));
    if (out.back().converged) previous = &out.back();
    // `out` may reallocate: refresh the pointer to the last converged result.
    previous = nullptr;
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (it->converged) {
        previous = &*it;
        break;
      }
  }
  return out;
}

}  // namespace heliwake::trim
