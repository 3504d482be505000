#include "trim/square_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "model/units.hpp"

namespace heliwake::trim {
namespace {

using heliwake::kInf;

SquareProblem unbounded(Eigen::Index n) {
  SquareProblem p;
  p.lower = Eigen::VectorXd::Constant(n, -kInf);
  p.upper = Eigen::VectorXd::Constant(n, kInf);
  p.x_scale = Eigen::VectorXd::Ones(n);
  p.f_scale = Eigen::VectorXd::Ones(n);
  return p;
}

/// x² + y² = 4, x − y = 0: roots ±(√2, √2).
SquareProblem circle_line() {
  SquareProblem p = unbounded(2);
  p.residual = [](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f[0] = x[0] * x[0] + x[1] * x[1] - 4.0;
    f[1] = x[0] - x[1];
    return true;
  };
  return p;
}

/// A smooth 16-unknown system whose unknowns are ~1e-2 (even i) and ~1e2 (odd i) and whose
/// equations are ~1e3 (even i) and ~1e-3 (odd i). In u = x / s the system is
///   G_i(u) = 4 u_i + u_{i−1} + u_{i+1} + 0.3 u_i² + 0.2 sin(u_{i+1}) u_i + 0.1 exp(0.2 u_{i−1}) −
///   b_i,
/// with b chosen such that u* is the solution, and F_i = c_i G_i(x / s).
struct ScaledSystem {
  static constexpr Eigen::Index n = 16;
  Eigen::VectorXd s, c, u_star, b;

  ScaledSystem() : s(n), c(n), u_star(n), b(n) {
    for (Eigen::Index i = 0; i < n; ++i) {
      s[i] = i % 2 == 0 ? 1e-2 : 1e2;
      c[i] = i % 2 == 0 ? 1e3 : 1e-3;
      u_star[i] = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i));
    }
    b.setZero();
    b = -g(u_star);
  }

  [[nodiscard]] Eigen::VectorXd g(const Eigen::VectorXd& u) const {
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double prev = i > 0 ? u[i - 1] : 0.0;
      const double next = i + 1 < n ? u[i + 1] : 0.0;
      r[i] = 4.0 * u[i] + prev + next + 0.3 * u[i] * u[i] + 0.2 * std::sin(next) * u[i] +
             0.1 * std::exp(0.2 * prev) + b[i];
    }
    return r;
  }

  [[nodiscard]] Eigen::VectorXd x_star() const { return u_star.cwiseProduct(s); }

  /// The caller's scales are only typical magnitudes: off from the true ones by factors 0.3-3.
  [[nodiscard]] SquareProblem problem() const {
    SquareProblem p = unbounded(n);
    p.x_scale = s;
    p.f_scale = c;
    for (Eigen::Index i = 0; i < n; ++i) {
      p.x_scale[i] *= i % 3 == 0 ? 0.3 : (i % 3 == 1 ? 1.0 : 3.0);
      p.f_scale[i] *= i % 4 == 0 ? 3.0 : (i % 4 == 1 ? 0.3 : 1.0);
    }
    p.residual = [this](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
      f = c.cwiseProduct(g(x.cwiseQuotient(s)));
      return true;
    };
    return p;
  }

  /// Start 30 % (in u) away from the solution, varying with k.
  [[nodiscard]] Eigen::VectorXd start(int k = 0) const {
    Eigen::VectorXd u0(n);
    for (Eigen::Index i = 0; i < n; ++i)
      u0[i] = u_star[i] * (1.0 + 0.3 * std::cos(static_cast<double>(i + 3 * k)));
    return u0.cwiseProduct(s);
  }
};

double max_relative_error(const Eigen::VectorXd& x, const Eigen::VectorXd& x_ref) {
  return (x - x_ref).cwiseQuotient(x_ref.cwiseAbs()).cwiseAbs().maxCoeff();
}

TEST(SquareSolver, LinearSystemMatchesExactSolution) {
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::Vector3d b(1, 2, 3);
  SquareProblem p = unbounded(3);
  p.residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f = a * x - b;
    return true;
  };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector3d(10, -10, 10));
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  const Eigen::Vector3d exact = a.lu().solve(b);
  // ||A⁻¹||_inf < 1, so a residual <= 1e-10 bounds the error by 1e-10; 1e-9 leaves margin.
  EXPECT_LT((r.x - exact).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(r.scaled_residual, 1e-10);
  // Forward differences are exact for a linear map up to rounding: Newton needs ~1-2 steps.
  EXPECT_LE(r.iterations, 5);
  EXPECT_GE(r.evaluations, 4);  // at least one base point + 3 difference columns
  EXPECT_EQ(r.failed_evaluations, 0);
}

TEST(SquareSolver, BoundSelectsPositiveRootOfCircleAndLine) {
  SquareProblem p = circle_line();
  p.lower[0] = 0.0;  // x >= 0 excludes the root −(√2, √2)
  SquareSolver solver;
  const Eigen::Vector2d x0(1.0, 0.0);
  const SolveSummary r = solver.solve(p, x0);
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  // The Jacobian at the root has singular values ~1-4: error <= ~1e-10; 1e-9 leaves margin.
  EXPECT_NEAR(r.x[0], std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.x[1], std::sqrt(2.0), 1e-9);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, 30);  // a 2x2 Newton-type iteration needs far fewer

  // From the same start without the bound, Ipopt's filter line search ends at the negative
  // root: the bound is what selects the root, not the start.
  const SolveSummary free = solver.solve(circle_line(), x0);
  ASSERT_EQ(free.status, SolveStatus::converged) << free.message;
  EXPECT_NEAR(free.x[0], -std::sqrt(2.0), 1e-9);  // same reasoning as above
}

TEST(SquareSolver, WidelyScaledSixteenUnknownsConverge) {
  const ScaledSystem sys;
  const SquareProblem p = sys.problem();
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, sys.start());
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  // Scaled residual <= 1e-10 and a well-conditioned scaled Jacobian (diagonally dominant, scales
  // off by <= 3x) give a relative error ~1e-9 at worst; 1e-8 leaves margin.
  EXPECT_LT(max_relative_error(r.x, sys.x_star()), 1e-8);
  EXPECT_LE(r.scaled_residual, 1e-10);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LE(r.iterations, 20);  // Newton from 30 % off with mild nonlinearity: ~5 steps
  // Every Jacobian costs 16 difference evaluations on top of the base point.
  EXPECT_GE(r.evaluations, 17L * r.iterations);
  std::printf("16-unknown solve: %d iterations, %ld evaluations, %.3f ms\n", r.iterations,
              r.evaluations, 1e3 * r.wall_time_s);
}

TEST(SquareSolver, NoSolutionInsideBoundsGivesUpAsInfeasible) {
  SquareProblem p = circle_line();
  p.lower = Eigen::Vector2d(-1.0, -1.0);  // the roots ±(√2, √2) lie outside the box
  p.upper = Eigen::Vector2d(1.0, 1.0);
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(0.5, 0.2));
  EXPECT_EQ(r.status, SolveStatus::infeasible) << r.message;
  EXPECT_GT(r.scaled_residual, 1.0);  // min of |x²+y²−4| over the box (x = y) is 2
  EXPECT_TRUE((r.x.array() >= -1.0).all() && (r.x.array() <= 1.0).all());
}

TEST(SquareSolver, IterationLimitIsReported) {
  SolverOptions options;
  options.max_iterations = 1;
  SquareSolver solver(options);
  const SolveSummary r = solver.solve(circle_line(), Eigen::Vector2d(50.0, 1.0));
  EXPECT_EQ(r.status, SolveStatus::max_iterations) << r.message;
  EXPECT_LE(r.iterations, 1);
}

TEST(SquareSolver, WallTimeLimitIsReported) {
  SolverOptions options;
  options.max_time_s = 0.05;
  SquareSolver solver(options);
  SquareProblem p = circle_line();
  const auto slow = p.residual;
  p.residual = [slow](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // sleeping uses no CPU time
    return slow(x, f);
  };
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(50.0, 1.0));  // needs ~8 iterations
  EXPECT_EQ(r.status, SolveStatus::time_limit) << r.message;
}

TEST(SquareSolver, ResidualRefusingEverythingIsAnEvaluationError) {
  SquareProblem p = circle_line();
  p.residual = [](const Eigen::VectorXd&, Eigen::VectorXd&) { return false; };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(r.status, SolveStatus::evaluation_error);
  EXPECT_NE(r.message.find("starting point"), std::string::npos) << r.message;
  EXPECT_GE(r.evaluations, 1);
  EXPECT_EQ(r.failed_evaluations, r.evaluations);
}

TEST(SquareSolver, NonFiniteResidualIsAnEvaluationError) {
  SquareProblem p = circle_line();
  p.residual = [](const Eigen::VectorXd&, Eigen::VectorXd& f) {
    f.setConstant(std::numeric_limits<double>::quiet_NaN());
    return true;
  };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(r.status, SolveStatus::evaluation_error) << r.message;
}

TEST(SquareSolver, ThrowingResidualIsAnEvaluationErrorWithItsMessage) {
  SquareProblem p = circle_line();
  const auto good = p.residual;
  long calls = 0;
  p.residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    if (++calls == 5) throw std::runtime_error("rotor model exploded");
    return good(x, f);
  };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(r.status, SolveStatus::evaluation_error);
  EXPECT_NE(r.message.find("rotor model exploded"), std::string::npos) << r.message;
  EXPECT_EQ(calls, 5);  // never called again after throwing
  EXPECT_EQ(r.evaluations, 5);

  p.residual = [](const Eigen::VectorXd&, Eigen::VectorXd&) -> bool { throw 42; };
  const SolveSummary r2 = solver.solve(p, Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(r2.status, SolveStatus::evaluation_error);
  EXPECT_NE(r2.message.find("unknown type"), std::string::npos) << r2.message;

  // The solver is still usable afterwards.
  const SolveSummary r3 = solver.solve(circle_line(), Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(r3.status, SolveStatus::converged) << r3.message;
}

TEST(SquareSolver, WronglySizedResidualIsAnEvaluationError) {
  SquareProblem p = circle_line();
  p.residual = [](const Eigen::VectorXd&, Eigen::VectorXd& f) {
    f = Eigen::VectorXd::Zero(3);
    return true;
  };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(r.status, SolveStatus::evaluation_error);
  EXPECT_NE(r.message.find("size 3"), std::string::npos) << r.message;
}

TEST(SquareSolver, DomainRestrictedResidualBacktracksAndConverges) {
  // sqrt(x) = 1, defined for x >= 0 only and signalled by returning false (no bounds given):
  // the full Newton step from x = 9 lands at x = −3, which is refused, so Ipopt backtracks.
  SquareProblem p = unbounded(1);
  p.residual = [](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    if (x[0] < 0.0) return false;
    f[0] = std::sqrt(x[0]) - 1.0;
    return true;
  };
  SquareSolver solver;
  const SolveSummary r = solver.solve(p, Eigen::VectorXd::Constant(1, 9.0));
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-9);  // |F'(1)| = 1/2: error = 2 x residual <= 2e-10
  EXPECT_GT(r.failed_evaluations, 0);
}

TEST(SquareSolver, ReusedSolverMatchesFreshSolversBitwise) {
  const ScaledSystem sys;
  const SquareProblem scaled = sys.problem();
  SquareProblem bounded = circle_line();
  bounded.lower[0] = 0.0;
  SquareProblem boxed = circle_line();  // no solution inside the box
  boxed.lower = Eigen::Vector2d(-1.0, -1.0);
  boxed.upper = Eigen::Vector2d(1.0, 1.0);
  SquareSolver reused;
  for (int k = 0; k < 20; ++k) {
    // Cycle through a converging scaled solve, a converging bounded solve and a failing one,
    // so that a failed solve could leak state into the next one if there were any.
    const int kind = k % 3;
    const SquareProblem& p = kind == 0 ? scaled : (kind == 1 ? bounded : boxed);
    const Eigen::VectorXd x0 =
        kind == 0 ? sys.start(k)
                  : Eigen::VectorXd(Eigen::Vector2d(kind == 1 ? 1.0 + 0.2 * k : 0.5 - 0.02 * k,
                                                    -0.5 + 0.05 * k));
    const SolveSummary a = reused.solve(p, x0);
    SquareSolver fresh;
    const SolveSummary b = fresh.solve(p, x0);
    const SolveStatus expected = kind == 2 ? SolveStatus::infeasible : SolveStatus::converged;
    ASSERT_EQ(a.status, expected) << "k=" << k << ": " << a.message;
    ASSERT_EQ(b.status, expected) << "k=" << k << ": " << b.message;
    for (Eigen::Index i = 0; i < a.x.size(); ++i) {
      EXPECT_EQ(a.x[i], b.x[i]) << "k=" << k << " i=" << i;  // bitwise: exact comparison
      EXPECT_EQ(a.f[i], b.f[i]) << "k=" << k << " i=" << i;
    }
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.ipopt_code, b.ipopt_code);
  }
}

TEST(SquareSolver, TimeLimitIsPerSolveNotPerSolverLifetime) {
  // One solver doing many solves whose total time exceeds its per-solve limit: every solve must
  // still converge (a reused Ipopt application once counted its CPU-time limit from the first
  // solve, so that after the limit every later solve stopped at iteration 0).
  // One solve takes a few milliseconds (tens under ASan); the limit of 0.5 s is far above that so
  // that a loaded machine cannot trip it, and the loop runs until the process has used 2.5 times
  // the limit in CPU time (std::clock is the clock Ipopt's max_cpu_time counts).
  const ScaledSystem sys;
  const SquareProblem p = sys.problem();
  SolverOptions o;
  o.max_time_s = 0.5;
  SquareSolver solver(o);
  const std::clock_t c0 = std::clock();
  int solves = 0;
  while (static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC < 2.5 * o.max_time_s) {
    const SolveSummary r = solver.solve(p, sys.start(solves));
    ASSERT_EQ(r.status, SolveStatus::converged) << "solve " << solves << ": " << r.message;
    ++solves;
  }
  EXPECT_GT(solves, 2);
}

TEST(SquareSolver, ConcurrentSolvesFromTwoThreadsBothConverge) {
  const ScaledSystem sys;
  const SquareProblem scaled = sys.problem();
  SquareProblem bounded = circle_line();
  bounded.lower[0] = 0.0;
  constexpr int kSolves = 10;
  std::vector<SolveSummary> results_a(kSolves), results_b(kSolves);
  std::thread ta([&] {
    SquareSolver solver;
    for (int k = 0; k < kSolves; ++k)
      results_a[static_cast<std::size_t>(k)] = solver.solve(scaled, sys.start(k));
  });
  std::thread tb([&] {
    SquareSolver solver;
    for (int k = 0; k < kSolves; ++k)
      results_b[static_cast<std::size_t>(k)] =
          solver.solve(bounded, Eigen::Vector2d(1.0 + 0.3 * k, -0.5 + 0.1 * k));
  });
  ta.join();
  tb.join();
  for (std::size_t k = 0; k < kSolves; ++k) {
    ASSERT_EQ(results_a[k].status, SolveStatus::converged) << results_a[k].message;
    ASSERT_EQ(results_b[k].status, SolveStatus::converged) << results_b[k].message;
    EXPECT_LT(max_relative_error(results_a[k].x, sys.x_star()), 1e-8);  // as in the serial test
    EXPECT_NEAR(results_b[k].x[0], std::sqrt(2.0), 1e-9);               // as in the serial test
    EXPECT_NEAR(results_b[k].x[1], std::sqrt(2.0), 1e-9);
  }
}

TEST(SquareSolver, NestedSolveInsideResidualWorks) {
  // Outer: y(x) = 2 where y(x) solves y³ + y − x = 0 (inner solve): x* = 8 + 2 = 10.
  SolverOptions inner_options;
  inner_options.tolerance = 1e-13;  // inner noise << outer finite-difference step effects
  SquareSolver inner(inner_options);
  SquareProblem inner_problem = unbounded(1);
  double x_outer = 0.0;
  inner_problem.residual = [&](const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    f[0] = y[0] * y[0] * y[0] + y[0] - x_outer;
    return true;
  };
  SquareProblem outer = unbounded(1);
  outer.residual = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    x_outer = x[0];
    const SolveSummary r = inner.solve(inner_problem, Eigen::VectorXd::Constant(1, 1.0));
    if (r.status != SolveStatus::converged) return false;
    f[0] = r.x[0] - 2.0;
    return true;
  };
  SolverOptions outer_options;
  outer_options.tolerance = 1e-9;
  SquareSolver solver(outer_options);
  const SolveSummary r = solver.solve(outer, Eigen::VectorXd::Constant(1, 5.0));
  ASSERT_EQ(r.status, SolveStatus::converged) << r.message;
  EXPECT_NEAR(r.x[0], 10.0, 1e-7);  // dx/dy = 3y²+1 = 13 at y = 2: error <= 13 x 1e-9 + inner
}

TEST(SquareSolver, OutputOnlyOnStderrAndOnlyWhenVerbose) {
  SquareSolver solver;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const SolveSummary quiet = solver.solve(circle_line(), Eigen::Vector2d(3.0, 1.0));
  const std::string quiet_out = testing::internal::GetCapturedStdout();
  const std::string quiet_err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(quiet.status, SolveStatus::converged);
  EXPECT_EQ(quiet_out, "");
  EXPECT_EQ(quiet_err, "");

  solver.set_verbose(true);
  EXPECT_TRUE(solver.options().verbose);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const SolveSummary loud = solver.solve(circle_line(), Eigen::Vector2d(3.0, 1.0));
  const std::string loud_out = testing::internal::GetCapturedStdout();
  const std::string loud_err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(loud.status, SolveStatus::converged);
  EXPECT_EQ(loud_out, "");
  EXPECT_NE(loud_err.find("iter"), std::string::npos);
  // Verbosity changes nothing numerically.
  EXPECT_EQ(loud.x[0], quiet.x[0]);
  EXPECT_EQ(loud.x[1], quiet.x[1]);
}

TEST(SquareSolver, MalformedProblemsThrow) {
  SquareSolver solver;
  const Eigen::Vector2d x0(1.0, 1.0);
  SquareProblem p = circle_line();
  p.x_scale[1] = 0.0;
  EXPECT_THROW((void)solver.solve(p, x0), std::invalid_argument);
  p = circle_line();
  p.lower[0] = p.upper[0] = 1.0;
  EXPECT_THROW((void)solver.solve(p, x0), std::invalid_argument);
  p = circle_line();
  p.f_scale.resize(3);
  EXPECT_THROW((void)solver.solve(p, x0), std::invalid_argument);
  p = circle_line();
  p.residual = nullptr;
  EXPECT_THROW((void)solver.solve(p, x0), std::invalid_argument);
  EXPECT_THROW((void)solver.solve(circle_line(), Eigen::Vector2d(kInf, 1.0)),
               std::invalid_argument);
  SolverOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(SquareSolver{bad}, std::invalid_argument);
}

TEST(SquareSolver, StatusNames) {
  EXPECT_EQ(to_string(SolveStatus::converged), "converged");
  EXPECT_EQ(to_string(SolveStatus::max_iterations), "max_iterations");
  EXPECT_EQ(to_string(SolveStatus::time_limit), "time_limit");
  EXPECT_EQ(to_string(SolveStatus::infeasible), "infeasible");
  EXPECT_EQ(to_string(SolveStatus::evaluation_error), "evaluation_error");
  EXPECT_EQ(to_string(SolveStatus::failed), "failed");
}

}  // namespace
}  // namespace heliwake::trim
