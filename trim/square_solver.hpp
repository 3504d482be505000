#pragma once
/// @file
/// Generic solver for square nonlinear systems F(x) = 0, F: R^n -> R^n, with bounds on x.
///
/// Used by helicopter trim (n ~ 16-18: controls, attitudes, rotor/inflow states; equations are
/// the accelerations). The system is handed to Ipopt as a feasibility problem
///
///     min_x̃  0    s.t.   g̃(x̃) = F(x̃ ∘ s_x) ⊘ s_f = 0,    l ⊘ s_x <= x̃ <= u ⊘ s_x,
///
/// in scaled unknowns x̃ = x ⊘ s_x and scaled equations g̃ = F ⊘ s_f (⊘, ∘: component-wise
/// division and product; s_x = x_scale, s_f = f_scale supplied by the caller). With as many
/// equations as unknowns and a nonsingular Jacobian, every Ipopt primal step solves
/// J̃ Δx̃ = −g̃ (a Newton step), damped by the filter line search and kept strictly inside the
/// bounds by the fraction-to-the-boundary rule. The Jacobian is dense and computed by forward
/// differences; the Lagrangian Hessian is taken as zero (for a square system it only affects
/// the multipliers, not the primal step).
///
/// Ipopt itself is an implementation detail: this header does not include any Ipopt header.

#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace heliwake::trim {

/// A square system F(x) = 0 with bounds lower <= x <= upper.
struct SquareProblem {
  /// Residual F(x) in physical units. `f` arrives sized to x.size(); the callback must leave it
  /// that size and fill it. Return false when F cannot be evaluated at x (outside the model's
  /// domain, NaN, ...): Ipopt then shortens its step and tries a closer point. Non-finite values
  /// in `f` are treated like a false return. A thrown exception aborts the solve with
  /// SolveStatus::evaluation_error (it never propagates through Ipopt).
  std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& f)> residual;
  /// Bounds on x (±infinity for none; |bound| >= 1e19 after scaling counts as none).
  /// lower_i < upper_i is required: a fixed unknown would make the system over-determined.
  Eigen::VectorXd lower, upper;
  /// Typical magnitudes of the unknowns and of the equations, finite and > 0. The solver works
  /// with x̃ = x / x_scale and g̃ = F / f_scale, so both should be O(1) near the solution; the
  /// convergence tolerance applies to g̃.
  Eigen::VectorXd x_scale, f_scale;
};

/// Solver settings, set by name (designated initialisers, e.g.
/// `SolverOptions{.tolerance = 1e-9, .max_iterations = 60}`); every field left out keeps the
/// default below. Every solve is bounded by max_iterations and max_time_s.
struct SolverOptions {
  /// Converged iff ||F(x) / f_scale||_inf <= tolerance at the returned x (checked by us).
  double tolerance = 1e-10;
  /// Ipopt iteration limit (restoration-phase iterations count too).
  int max_iterations = 100;
  /// Time limit of one solve, in seconds, applied both to Ipopt's CPU clock (max_cpu_time;
  /// Ipopt 3.11 measures the CPU time of the whole process) and to the wall clock (checked by
  /// us once per iteration; Ipopt 3.11 has no wall-time limit). Replaces the CPU-only limit of
  /// the original sketch so that a slow or sleeping residual cannot stall a solve either.
  double max_time_s = 5.0;
  /// Print Ipopt's iteration log (print level 5) to stderr; nothing is ever printed to stdout.
  bool verbose = false;
  /// Forward-difference step in scaled unknowns: h_j = fd_relative_step * max(|x̃_j|, 1), i.e.
  /// relative to max(|x_j|, x_scale_j) in physical units. The default suits residuals exact to
  /// ~1e-13 relative (the optimum for exact arithmetic is sqrt(eps) ~ 1.5e-8); use a larger
  /// step if the residual is noisy (e.g. contains inner iterations with loose tolerances).
  double fd_relative_step = 1e-7;
};

enum class SolveStatus {
  converged,         ///< ||F(x)/f_scale||_inf <= tolerance and x within bounds.
  max_iterations,    ///< Iteration limit reached before convergence.
  time_limit,        ///< CPU or wall time limit reached before convergence.
  infeasible,        ///< Ipopt converged to a point of local infeasibility (min of ||g̃||
                     ///< within bounds is not zero): most likely no solution inside the bounds.
  evaluation_error,  ///< The residual threw, returned a wrongly sized vector, or could not be
                     ///< evaluated where it was needed (start, final point, or Ipopt gave up).
  failed,            ///< Any other failure (Ipopt numerical trouble, restoration failure, ...).
};

/// Name of the enumerator ("converged", "max_iterations", ...): the text every output file and
/// message shows (trim.json, the linearization's and the study's trim records).
std::string_view to_string(SolveStatus status) noexcept;
/// Inverse of to_string; std::nullopt for any other text.
std::optional<SolveStatus> solve_status_from_string(std::string_view name) noexcept;
/// Writes to_string(status).
std::ostream& operator<<(std::ostream& os, SolveStatus status);

/// The one-line format of SolveSummary::brief and trim::TrimResult::brief: "<status> in|after
/// <iterations> iteration(s)<detail>, residual <%.2g>, <evaluations> evaluations, <%.1f> ms"
/// ("in" when converged); `detail` is inserted as given (e.g. " (2 attempts)").
std::string brief_line(SolveStatus status, int iterations, std::string_view detail,
                       double scaled_residual, long evaluations, double wall_time_s);

/// Outcome of one solve.
struct SolveSummary {
  SolveStatus status = SolveStatus::failed;
  std::string message;           ///< Human-readable summary (includes Ipopt's status name).
  int ipopt_code = 0;            ///< Ipopt::ApplicationReturnStatus as int.
  Eigen::VectorXd x;             ///< Final point in physical units (x0 if Ipopt never ran).
  Eigen::VectorXd f;             ///< F(x) in physical units (NaN if it cannot be evaluated).
  double scaled_residual = 0.0;  ///< ||f / f_scale||_inf (infinity if not evaluable).
  int iterations = 0;            ///< Ipopt iterations (including restoration phase).
  long evaluations = 0;          ///< Calls of the residual callback, finite differences included.
  long failed_evaluations = 0;   ///< Calls that returned false or non-finite values.
  double wall_time_s = 0.0;      ///< Wall time of the solve, excluding waiting for the Ipopt lock.

  /// One line, no newline (brief_line): "converged in 12 iterations, residual 3.1e-10, 214
  /// evaluations, 4.2 ms"; a failed solve says "<status> after ..." and, if any, how many
  /// evaluations failed ("... 7 iterations (3 failed evaluations), ..."). For logs and
  /// messages; no output file contains it (it holds the wall time).
  [[nodiscard]] std::string brief() const;
};

/// Solves square systems with one Ipopt application that is created and initialised once and
/// reused for every solve (each solve starts afresh from its x0; no warm start).
///
/// Thread safety: solves from different SquareSolver objects may be started from different
/// threads, but they are serialised by a process-wide lock around Ipopt (MUMPS in Debian's Ipopt
/// 3.11 is not thread-safe), so they do not run in parallel. The lock is recursive, so a residual
/// callback may itself call solve() (nested solves) on the same thread. One object must not be
/// used from two threads at the same time.
class SquareSolver {
 public:
  explicit SquareSolver(SolverOptions options = {});
  ~SquareSolver();
  SquareSolver(SquareSolver&&) noexcept;
  SquareSolver& operator=(SquareSolver&&) noexcept;
  SquareSolver(const SquareSolver&) = delete;
  SquareSolver& operator=(const SquareSolver&) = delete;

  /// Solves problem.residual(x) = 0 starting from x0 (moved inside the bounds by Ipopt if it is
  /// on or outside them). Throws std::invalid_argument if the problem is malformed (empty,
  /// mismatched sizes, missing residual, non-positive or non-finite scales, lower >= upper,
  /// non-finite x0); every other failure is reported in the result.
  [[nodiscard]] SolveSummary solve(const SquareProblem& problem, const Eigen::VectorXd& x0);

  [[nodiscard]] const SolverOptions& options() const noexcept;
  void set_verbose(bool verbose) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heliwake::trim
