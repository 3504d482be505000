#include "trim/square_solver.hpp"

// Ipopt's headers are not clean under our warning flags (-Wconversion, -Wshadow, unused
// parameters, ...); the CMake target's include directories are not guaranteed to be SYSTEM.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace heliwake::trim {

namespace {

using Clock = std::chrono::steady_clock;

/// The one lock around every use of Ipopt in the process.
///
/// Debian's Ipopt 3.11 uses sequential MUMPS, whose MPI stub library (libmpiseq) and parts of
/// MUMPS itself keep global state, so two factorisations running concurrently in different
/// threads corrupt each other (coin-or/Ipopt#733). Rather than trusting which other parts of
/// Ipopt 3.11 are reentrant, everything that touches Ipopt (construction, options, OptimizeTNLP,
/// destruction) runs under this lock. It is recursive because the residual is evaluated inside
/// OptimizeTNLP, i.e. while the lock is held, and a residual may legitimately run a nested solve
/// on the same thread (sequential reuse of MUMPS from one thread is safe). The function-local
/// static is initialised thread-safely on first use; it is deliberately never destroyed, so that
/// solvers with static storage duration can still lock it during program exit.
std::recursive_mutex& ipopt_mutex() {
  static auto* const mutex = new std::recursive_mutex;
  return *mutex;
}

constexpr double kIpoptInfinity = 1e19;  // Ipopt's default nlp_{lower,upper}_bound_inf.

std::string_view ipopt_status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown Ipopt status";
}

void validate(const SolverOptions& options) {
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
    throw std::invalid_argument("SquareSolver: tolerance must be finite and > 0");
  if (options.max_iterations < 0)
    throw std::invalid_argument("SquareSolver: max_iterations must be >= 0");
  if (!(options.max_time_s > 0.0))
    throw std::invalid_argument("SquareSolver: max_time_s must be > 0");
  if (!(options.fd_relative_step > 0.0) || !(options.fd_relative_step < 1.0))
    throw std::invalid_argument("SquareSolver: fd_relative_step must be in (0, 1)");
}

// Messages are built with ostringstream: GCC 12 at -O3 reports a false -Wrestrict (a known
// compiler bug) for some chains of std::string operator+.
[[noreturn]] void invalid(const char* name, Eigen::Index i, const char* rule) {
  std::ostringstream os;
  os << "SquareSolver::solve: " << name;
  if (i >= 0) os << '[' << i << ']';
  os << ' ' << rule;
  throw std::invalid_argument(os.str());
}

void validate(const SquareProblem& problem, const Eigen::VectorXd& x0) {
  const Eigen::Index n = x0.size();
  if (n == 0) invalid("x0", -1, "is empty");
  if (n > (1 << 15)) invalid("x0", -1, "is too large for a dense Jacobian");
  if (!problem.residual) invalid("residual", -1, "is not set");
  if (problem.lower.size() != n || problem.upper.size() != n || problem.x_scale.size() != n ||
      problem.f_scale.size() != n)
    invalid("lower, upper, x_scale and f_scale", -1, "must all have the size of x0");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(x0[i])) invalid("x0", i, "is not finite");
    if (!(problem.x_scale[i] > 0.0) || !std::isfinite(problem.x_scale[i]))
      invalid("x_scale", i, "must be finite and > 0");
    if (!(problem.f_scale[i] > 0.0) || !std::isfinite(problem.f_scale[i]))
      invalid("f_scale", i, "must be finite and > 0");
    if (!(problem.lower[i] < problem.upper[i]))  // also rejects NaN bounds
      invalid("lower", i, "must be < upper (no NaN; fixed unknowns are not allowed)");
  }
}

double scaled_inf_norm(const Eigen::VectorXd& f, const Eigen::VectorXd& f_scale) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    const double v = std::abs(f[i] / f_scale[i]);
    if (!(v <= norm)) norm = v;  // also propagates NaN/inf
  }
  return norm;
}

/// The square feasibility problem as an Ipopt TNLP, in scaled variables.
/// Lives for one solve; the residual callback is only called from inside OptimizeTNLP.
class SquareTnlp final : public Ipopt::TNLP {
 public:
  SquareTnlp(const SquareProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options,
             Clock::time_point start)
      : problem_(&problem),
        options_(options),
        n_(x0.size()),
        x0_scaled_(x0.cwiseQuotient(problem.x_scale)),
        lower_scaled_(problem.lower.cwiseQuotient(problem.x_scale)),
        upper_scaled_(problem.upper.cwiseQuotient(problem.x_scale)),
        start_(start),
        x_phys_(n_),
        f_phys_(n_),
        cache_x_(n_),
        cache_g_(n_),
        work_x_(n_),
        work_g_(n_),
        final_x_scaled_(x0_scaled_) {
    for (Eigen::Index i = 0; i < n_; ++i) {
      lower_scaled_[i] = std::max(lower_scaled_[i], -kIpoptInfinity);
      upper_scaled_[i] = std::min(upper_scaled_[i], kIpoptInfinity);
    }
  }

  // ---- Ipopt::TNLP -------------------------------------------------------------------------

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(n_);
    m = n;
    nnz_jac_g = n * n;  // dense
    nnz_h_lag = 0;      // the zero Hessian (set_fixed_options)
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Eigen::Index i = 0; i < n_; ++i) {
      x_l[i] = lower_scaled_[i];
      x_u[i] = upper_scaled_[i];
      g_l[i] = 0.0;  // equality constraints g̃(x̃) = 0
      g_u[i] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // we only provide x̃0
    for (Eigen::Index i = 0; i < n_; ++i) x[i] = x0_scaled_[i];
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number& obj_value) override {
    obj_value = 0.0;
    return true;
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number* grad_f) override {
    std::fill_n(grad_f, n_, 0.0);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    if (!base_point(x)) return false;
    std::copy_n(cache_g_.data(), n_, g);
    return true;
  }

  /// Dense forward-difference Jacobian of g̃ in scaled variables, row-major:
  ///   J̃_ij ≈ (g̃_i(x̃ + h_j e_j) − g̃_i(x̃)) / h_j,  h_j = ±δ max(|x̃_j|, 1).
  /// Forward rather than central differences: n instead of 2n residual calls per Jacobian. The
  /// O(h) Jacobian error (~1e-7 relative) only turns Newton's quadratic convergence into a very
  /// fast linear one; it does not limit the attainable accuracy, because the residual itself is
  /// evaluated exactly. The step goes backwards when a forward step would leave the bounds, so
  /// the residual is never evaluated outside [lower, upper].
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    const auto n = static_cast<Ipopt::Index>(n_);
    if (values == nullptr) {
      for (Ipopt::Index i = 0; i < n; ++i) {
        for (Ipopt::Index j = 0; j < n; ++j) {
          iRow[i * n + j] = i;
          jCol[i * n + j] = j;
        }
      }
      return true;
    }
    if (!base_point(x)) return false;
    std::copy_n(x, n_, work_x_.data());
    for (Ipopt::Index j = 0; j < n; ++j) {
      const double xj = x[j];
      double h = options_.fd_relative_step * std::max(std::abs(xj), 1.0);
      if (xj + h > upper_scaled_[j]) {
        if (xj - h >= lower_scaled_[j]) {
          h = -h;
        } else {  // bounds closer than h on both sides: half of the larger room
          const double up = upper_scaled_[j] - xj;
          const double down = xj - lower_scaled_[j];
          h = up >= down ? 0.5 * up : -0.5 * down;
        }
      }
      work_x_[j] = xj + h;
      h = work_x_[j] - xj;  // the step actually taken (exactly representable)
      if (h == 0.0 || !evaluate(work_x_.data(), work_g_)) return false;
      work_x_[j] = xj;
      for (Ipopt::Index i = 0; i < n; ++i) values[i * n + j] = (work_g_[i] - cache_g_[i]) / h;
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
              Ipopt::Number*) override {
    return true;  // no entries: the zero Hessian (set_fixed_options)
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (x != nullptr) std::copy_n(x, n_, final_x_scaled_.data());
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = std::max(iterations_, static_cast<int>(iter));
    if (aborted_) return false;  // the residual threw: stop as soon as Ipopt lets us
    const std::chrono::duration<double> elapsed = Clock::now() - start_;
    if (elapsed.count() > options_.max_time_s) {
      wall_time_exceeded_ = true;
      return false;
    }
    return true;
  }

  // ---- Results -----------------------------------------------------------------------------

  /// Final point in physical units and F there (re-using our own evaluation at exactly that
  /// point if we have one; otherwise evaluating it now). Returns false if F is not evaluable.
  bool final_point(Eigen::VectorXd& x, Eigen::VectorXd& f) {
    x = final_x_scaled_.cwiseProduct(problem_->x_scale);
    bool ok = !aborted_ && base_point(final_x_scaled_.data());
    f = ok ? Eigen::VectorXd(cache_g_.cwiseProduct(problem_->f_scale))
           : Eigen::VectorXd::Constant(n_, std::numeric_limits<double>::quiet_NaN());
    return ok;
  }

  [[nodiscard]] bool aborted() const { return aborted_; }
  [[nodiscard]] const std::string& abort_message() const { return abort_message_; }
  [[nodiscard]] bool wall_time_exceeded() const { return wall_time_exceeded_; }
  [[nodiscard]] int iterations() const { return iterations_; }
  [[nodiscard]] long evaluations() const { return evaluations_; }
  [[nodiscard]] long failed_evaluations() const { return failed_evaluations_; }
  [[nodiscard]] bool start_failed() const { return start_failed_; }

 private:
  /// Makes cache_g_ = g̃(x̃) for this x̃ (bitwise comparison with the cached point).
  bool base_point(const Ipopt::Number* x) {
    if (cache_valid_ && std::equal(x, x + n_, cache_x_.data())) return true;
    cache_valid_ = false;
    std::copy_n(x, n_, cache_x_.data());
    const bool first = evaluations_ == 0;
    if (!evaluate(cache_x_.data(), cache_g_)) {
      if (first) start_failed_ = true;
      return false;
    }
    cache_valid_ = true;
    return true;
  }

  /// g = F(x̃ ∘ s_x) ⊘ s_f. Never lets an exception escape into Ipopt.
  bool evaluate(const double* x_scaled, Eigen::VectorXd& g) {
    if (aborted_) return false;  // never call a residual again after it threw
    for (Eigen::Index i = 0; i < n_; ++i) x_phys_[i] = x_scaled[i] * problem_->x_scale[i];
    f_phys_.resize(n_);
    ++evaluations_;
    bool ok = false;
    try {
      ok = problem_->residual(x_phys_, f_phys_);
    } catch (const std::exception& e) {
      abort(std::string("residual threw an exception: ").append(e.what()));
      return false;
    } catch (...) {
      abort("residual threw an exception of unknown type");
      return false;
    }
    if (f_phys_.size() != n_) {
      std::ostringstream os;
      os << "residual returned a vector of size " << f_phys_.size() << ", expected " << n_;
      abort(os.str());
      return false;
    }
    if (ok) {
      g = f_phys_.cwiseQuotient(problem_->f_scale);
      ok = g.allFinite();
    }
    if (!ok) ++failed_evaluations_;
    return ok;
  }

  void abort(std::string message) {
    aborted_ = true;
    abort_message_ = std::move(message);
  }

  const SquareProblem* problem_;  // only dereferenced during the solve
  const SolverOptions options_;
  const Eigen::Index n_;
  const Eigen::VectorXd x0_scaled_;
  Eigen::VectorXd lower_scaled_, upper_scaled_;
  const Clock::time_point start_;

  Eigen::VectorXd x_phys_, f_phys_;    // callback arguments
  Eigen::VectorXd cache_x_, cache_g_;  // last base point and g̃ there
  bool cache_valid_ = false;
  Eigen::VectorXd work_x_, work_g_;  // finite-difference scratch
  Eigen::VectorXd final_x_scaled_;

  long evaluations_ = 0;
  long failed_evaluations_ = 0;
  bool start_failed_ = false;
  int iterations_ = 0;
  bool aborted_ = false;
  std::string abort_message_;
  bool wall_time_exceeded_ = false;
};

}  // namespace

std::string_view to_string(SolveStatus status) noexcept {
  switch (status) {
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::max_iterations:
      return "max_iterations";
    case SolveStatus::time_limit:
      return "time_limit";
    case SolveStatus::infeasible:
      return "infeasible";
    case SolveStatus::evaluation_error:
      return "evaluation_error";
    case SolveStatus::failed:
      return "failed";
  }
  return "unknown";
}

std::ostream& operator<<(std::ostream& os, SolveStatus status) { return os << to_string(status); }

std::string brief_line(SolveStatus status, int iterations, std::string_view detail,
                       double scaled_residual, long evaluations, double wall_time_s) {
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, ", residual %.2g, %ld evaluations, %.1f ms",
                scaled_residual, evaluations, 1e3 * wall_time_s);
  return std::string(to_string(status)) + (status == SolveStatus::converged ? " in " : " after ") +
         std::to_string(iterations) + (iterations == 1 ? " iteration" : " iterations") +
         std::string(detail) + numbers;
}

std::string SolveSummary::brief() const {
  const std::string detail =
      failed_evaluations > 0 ? " (" + std::to_string(failed_evaluations) + " failed evaluations)"
                             : std::string();
  return brief_line(status, iterations, detail, scaled_residual, evaluations, wall_time_s);
}

std::optional<SolveStatus> solve_status_from_string(std::string_view name) noexcept {
  for (SolveStatus s :
       {SolveStatus::converged, SolveStatus::max_iterations, SolveStatus::time_limit,
        SolveStatus::infeasible, SolveStatus::evaluation_error, SolveStatus::failed})
    if (to_string(s) == name) return s;
  return std::nullopt;
}

/// Every Ipopt solve makes MUMPS allocate and free its factorisation workspace (megabytes even
/// for a 17 x 17 system). With glibc's default thresholds the freed top of the heap goes back to
/// the kernel after each solve and the next solve page-faults it in again: a third of the solve
/// time of a trim point was brk/munmap/page faults (perf, docs/performance.md). Keeping up to
/// 64 MB of freed heap and serving blocks below 32 MB from the heap removes that churn; it does
/// not raise the peak resident memory (only pages that were used are resident). Set once per
/// process, before the first solver is built.
static void tune_allocator_for_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 16 << 20);
  });
}

struct SquareSolver::Impl {
  explicit Impl(SolverOptions opts) : options(opts) {
    validate(options);
    tune_allocator_for_ipopt();
    std::lock_guard lock(ipopt_mutex());
    // No console journal: it would print to stdout. Our own journal writes to stderr and is
    // silenced (J_NONE) unless verbose.
    try {
      app = new Ipopt::IpoptApplication(/*create_console_out=*/false, /*create_empty=*/false);
      journal = app->Jnlst()->AddFileJournal("heliwake_stderr", "stderr", Ipopt::J_NONE);
      if (!Ipopt::IsValid(journal))
        throw std::runtime_error("SquareSolver: cannot open Ipopt's stderr journal");
      set_fixed_options();
      // "" skips reading an options file, so a stray ipopt.opt in the working directory cannot
      // change the solver's behaviour.
      if (app->Initialize("") != Ipopt::Solve_Succeeded)
        throw std::runtime_error("SquareSolver: Ipopt initialisation failed");
    } catch (...) {
      journal = nullptr;  // release Ipopt objects while still holding the lock
      app = nullptr;
      throw;
    }
  }

  ~Impl() {
    std::lock_guard lock(ipopt_mutex());
    journal = nullptr;
    app = nullptr;
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void set(const char* name, const char* value) {
    if (!app->Options()->SetStringValue(name, value))
      throw std::logic_error(std::string("SquareSolver: Ipopt rejected option ") + name);
  }
  void set(const char* name, double value) {
    if (!app->Options()->SetNumericValue(name, value))
      throw std::logic_error(std::string("SquareSolver: Ipopt rejected option ") + name);
  }
  void set(const char* name, int value) {
    if (!app->Options()->SetIntegerValue(name, value))
      throw std::logic_error(std::string("SquareSolver: Ipopt rejected option ") + name);
  }

  /// Ipopt options tuned for square feasibility problems (set once per solver).
  void set_fixed_options() {
    set("sb", "yes");  // no copyright banner (it bypasses the print level)
    set("print_level", 0);
    set("print_user_options", "no");
    // Finite-difference Jacobian (ours) and a zero Hessian of the Lagrangian: for a square system
    // with a nonsingular Jacobian the primal step is fixed by J̃ Δx̃ = −g̃ whatever the Hessian
    // (the KKT matrix [W + Σ, J̃ᵀ; J̃, 0] has the right inertia for any W + Σ ⪰ 0), so second
    // derivatives would buy nothing. An L-BFGS Hessian (until 2026-12-21) cost two extra
    // low-rank solves per update and gave the same iterates: the 40 kt trim -20 % instructions
    // (docs/performance.md), iterations and evaluations unchanged.
    set("hessian_approximation", "exact");
    set("jac_c_constant", "no");
    set("jac_d_constant", "no");
    set("hessian_constant", "no");
    // We scale unknowns and equations ourselves; Ipopt's gradient-based scaling would rescale
    // g̃ at x̃0 and change what `tol` means relative to our tolerance.
    set("nlp_scaling_method", "none");
    // Bounds are not relaxed (default 1e-8 relative): every iterate, and thus every residual
    // evaluation, stays within the caller's bounds, and the returned x needs no projection.
    set("bound_relax_factor", 0.0);
    // The barrier only keeps x̃ interior (the bounds are normally inactive at a trim): a monotone
    // barrier from a small mu, and iterative refinement only when the residual asks for it. The
    // cost of a trim beyond its residual evaluations is the number of linear solves: MUMPS 5.5
    // recomputes its save/restore memory estimate (~180 k instructions) in every call, and the
    // adaptive quality-function oracle added two solves per iteration, the minimum refinement
    // step one. Measured (docs/performance.md): the 15-point trim sweep -18 % instructions, the
    // same iteration counts, the trims equal to 1.2e-8 relative (the solver tolerance); the
    // default Bo105 and Lynx studies have no failed point and compare equal except for the
    // nonlinear doublets, which move at the integrator's accuracy (docs/formats.md §4).
    set("mu_strategy", "monotone");
    set("mu_init", 1e-4);
    set("min_refinement_steps", 0);
    set("linear_solver", "mumps");
  }

  /// Options that depend on SolverOptions (cheap; set before every solve).
  void set_solve_options() {
    // Termination: overall NLP error and constraint violation (inf-norm of g̃) <= tolerance.
    // For square problems Ipopt recomputes least-squares feasibility multipliers every
    // iteration, so dual infeasibility is not what holds convergence back.
    set("tol", options.tolerance);
    set("constr_viol_tol", options.tolerance);
    // Safety net: stop after a few iterations that are feasible to our tolerance but where
    // complementarity/dual measures stagnate above `tol`. Our own residual check decides.
    set("acceptable_tol", std::max(1e-6, options.tolerance));
    set("acceptable_constr_viol_tol", options.tolerance);
    set("acceptable_iter", 5);
    set("max_iter", options.max_iterations);
    set("max_cpu_time", options.max_time_s);
    journal->SetAllPrintLevels(options.verbose ? Ipopt::J_ITERSUMMARY : Ipopt::J_NONE);
  }

  SolverOptions options;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Ipopt::Journal> journal;
};

SquareSolver::SquareSolver(SolverOptions options) : impl_(std::make_unique<Impl>(options)) {}
SquareSolver::~SquareSolver() = default;
SquareSolver::SquareSolver(SquareSolver&&) noexcept = default;
SquareSolver& SquareSolver::operator=(SquareSolver&&) noexcept = default;

const SolverOptions& SquareSolver::options() const noexcept { return impl_->options; }
void SquareSolver::set_verbose(bool verbose) noexcept { impl_->options.verbose = verbose; }

SolveSummary SquareSolver::solve(const SquareProblem& problem, const Eigen::VectorXd& x0) {
  validate(problem, x0);
  const SolverOptions& opts = impl_->options;

  std::lock_guard lock(ipopt_mutex());
  const Clock::time_point start = Clock::now();
  Ipopt::SmartPtr<SquareTnlp> tnlp = new SquareTnlp(problem, x0, opts, start);
  impl_->set_solve_options();
  const Ipopt::ApplicationReturnStatus code =
      impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));

  SolveSummary result;
  result.ipopt_code = static_cast<int>(code);
  const bool evaluable = tnlp->final_point(result.x, result.f);
  result.scaled_residual = evaluable ? scaled_inf_norm(result.f, problem.f_scale)
                                     : std::numeric_limits<double>::infinity();
  result.iterations = tnlp->iterations();
  result.evaluations = tnlp->evaluations();
  result.failed_evaluations = tnlp->failed_evaluations();

  const bool in_bounds = (result.x.array() >= problem.lower.array()).all() &&
                         (result.x.array() <= problem.upper.array()).all();
  std::ostringstream msg;
  msg.precision(3);
  const auto summary = [&] {
    msg << "scaled residual " << result.scaled_residual << " after " << result.iterations
        << " iterations, " << result.evaluations << " residual evaluations";
    if (result.failed_evaluations > 0) msg << " (" << result.failed_evaluations << " failed)";
  };

  if (tnlp->aborted()) {
    result.status = SolveStatus::evaluation_error;
    msg << tnlp->abort_message();
  } else if (tnlp->start_failed()) {
    result.status = SolveStatus::evaluation_error;
    msg << "residual cannot be evaluated at the starting point";
  } else if (!evaluable) {
    result.status = SolveStatus::evaluation_error;
    msg << "residual cannot be evaluated at the final point";
  } else if (!in_bounds) {  // cannot happen with bound_relax_factor 0; checked, not assumed
    result.status = SolveStatus::failed;
    msg << "final point violates the bounds; ";
    summary();
  } else if (result.scaled_residual <= opts.tolerance) {
    result.status = SolveStatus::converged;
    msg << "converged to tolerance " << opts.tolerance << ": ";
    summary();
  } else {
    switch (code) {
      case Ipopt::Maximum_Iterations_Exceeded:
        result.status = SolveStatus::max_iterations;
        break;
      case Ipopt::Maximum_CpuTime_Exceeded:
        result.status = SolveStatus::time_limit;
        break;
      case Ipopt::User_Requested_Stop:
        result.status = tnlp->wall_time_exceeded() ? SolveStatus::time_limit : SolveStatus::failed;
        break;
      case Ipopt::Infeasible_Problem_Detected:
        result.status = SolveStatus::infeasible;
        break;
      case Ipopt::Invalid_Number_Detected:
        result.status = SolveStatus::evaluation_error;
        break;
      default:
        // Ipopt gave up (restoration failure, tiny steps, ...): blame the residual if it
        // refused points along the way, since that is the likeliest cause.
        result.status =
            result.failed_evaluations > 0 ? SolveStatus::evaluation_error : SolveStatus::failed;
        break;
    }
    msg << to_string(result.status) << " (tolerance " << opts.tolerance << "): ";
    summary();
  }
  msg << " [Ipopt: " << ipopt_status_name(code) << ']';
  result.message = msg.str();
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace heliwake::trim
