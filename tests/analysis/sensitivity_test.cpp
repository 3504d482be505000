// Eigenvalue sensitivity to wake activation (analysis/sensitivity.hpp): the model is affine in
// the activation at a fixed trim, the analytic derivative of the condensed matrix and of the
// eigenvalues matches finite differences of the frozen-trim locus, the sensitivities of the
// single components add up to that of 'all', the re-trimmed derivative has converged in its step
// and matches the root locus, and ranks match modes by eigenvalue.

#include "analysis/sensitivity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/test_support.hpp"

namespace {

using namespace heliwake;
using test::kKnot;

using heliwake::test::bo105;

/// Wake-off trim at 40 kt, where every wake target but the cowlings sees part of the wake.
const trim::TrimResult& off_trim_40kt() {
  static const trim::TrimResult t = [] {
    trim::Trimmer trimmer(bo105());
    return trimmer.sweep({40.0 * kKnot}, trim::FlightCondition{}, model::WakeActivation::off())
        .at(0);
  }();
  return t;
}

const analysis::SensitivityAnalysis& sensitivity_40kt() {
  static const analysis::SensitivityAnalysis s = [] {
    EXPECT_TRUE(off_trim_40kt().converged);
    return analysis::activation_sensitivity(bo105(), off_trim_40kt(),
                                            analysis::paper_wake_configurations());
  }();
  return s;
}

/// Eigenvalues of a real matrix.
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
}

/// The eigenvalue of `set` nearest to `target`.
std::complex<double> nearest(const Eigen::VectorXcd& set, std::complex<double> target) {
  std::complex<double> best = set[0];
  for (Eigen::Index i = 1; i < set.size(); ++i)
    if (std::abs(set[i] - target) < std::abs(best - target)) best = set[i];
  return best;
}

const analysis::ConfigurationSensitivity& config(const analysis::SensitivityAnalysis& s,
                                                 const std::string& name) {
  for (const auto& c : s.configurations)
    if (c.configuration.name == name) return c;
  throw std::invalid_argument("no configuration " + name);
}

Eigen::MatrixXd full_A_at(const std::string& name, double a) {
  model::OperatingPoint p = off_trim_40kt().operating_point();
  p.activation = analysis::scaled_activation(analysis::wake_configuration(name).activation, a);
  return linearize::linearize_point(bo105(), p).without_heading_position.A;
}

TEST(Sensitivity, ModelIsAffineInTheActivationExceptForTheTailRotorInflow) {
  // At a fixed trim A18(1/2) = (A18(0) + A18(1)) / 2 to the rounding of the fits (~1e-12 of the
  // largest entry; 1e-9 leaves room) for the surfaces and bodies, whose blended loads are affine
  // in a; there the three-point derivative is the chord A18(1) - A18(0). The tail rotor's inflow
  // equation is not affine (momentum theory at the blended hub velocity): its midpoint departs
  // from the chord by about a tenth of the chord (docs/analysis.md §7).
  const auto& s = sensitivity_40kt();
  const Eigen::MatrixXd& a0 = s.base.linearization.without_heading_position.A;
  const double scale = a0.cwiseAbs().maxCoeff();
  for (const std::string name : {"ht", "vf", "tb", "cw", "tr"}) {
    const Eigen::MatrixXd a1 = full_A_at(name, 1.0);
    const double deviation = (full_A_at(name, 0.5) - 0.5 * (a0 + a1)).cwiseAbs().maxCoeff();
    if (name == "tr") {
      EXPECT_GT(deviation, 1e-9 * scale);
      // Measured at 40 kt: 0.031 in d(lambda0_tr')/d(lambda0_tr) against a chord of 0.32.
      EXPECT_LT(deviation, 0.2 * (a1 - a0).cwiseAbs().maxCoeff());
    } else {
      EXPECT_LE(deviation, 1e-9 * scale) << name;
      EXPECT_LE((config(s, name).d_full_A - (a1 - a0)).cwiseAbs().maxCoeff(), 1e-8 * scale) << name;
    }
    // The wake does something at 40 kt (cowlings: nothing, they stay out of the wake).
    if (name != "cw") {
      EXPECT_GT((a1 - a0).cwiseAbs().maxCoeff(), 1e-6 * scale) << name;
    }
  }
}

TEST(Sensitivity, ThreePointDerivativeHasConvergedInItsStep) {
  // Halving h changes the derivative by 3/4 of its O(h^2) truncation error only (measured
  // 2e-5 of the largest entry from h = 0.1 to 0.05; the default 0.02 to 0.01 is 25 times less).
  analysis::SensitivityOptions half;
  half.step = 0.01;
  const auto fine = analysis::activation_sensitivity(
      bo105(), off_trim_40kt(),
      {analysis::wake_configuration("tr"), analysis::wake_configuration("all")}, half);
  for (const auto& c : fine.configurations) {
    const Eigen::MatrixXd& coarse = config(sensitivity_40kt(), c.configuration.name).d_full_A;
    EXPECT_LE((c.d_full_A - coarse).cwiseAbs().maxCoeff(), 1e-5 * coarse.cwiseAbs().maxCoeff())
        << c.configuration.name;
  }
}

TEST(Sensitivity, CondensedFamilyAtZeroIsTheWakeOffReducedModel) {
  // The condensation of sensitivity.cpp is the same residualisation as linearize_trim's: at
  // a = 0 it reproduces the reduced model to rounding (LU solves of the same blocks).
  const auto& s = sensitivity_40kt();
  const auto& m0 = s.base.linearization.without_heading_position;
  const Eigen::MatrixXd ar = analysis::condensed_A(m0, s.configurations.front().d_full_A, 0.0);
  const Eigen::MatrixXd& ref = s.base.linearization.reduced.A;
  EXPECT_LE((ar - ref).cwiseAbs().maxCoeff(), 1e-11 * ref.cwiseAbs().maxCoeff());
}

TEST(Sensitivity, CondensedDerivativeMatchesCentralDifferences) {
  // A_r(a) is smooth (rational) in a: central differences with h = 1e-4 have a truncation error
  // O(h^2) ~ 1e-8 relative and a rounding error ~1e-16 / h ~ 1e-12; 1e-6 of the largest entry.
  const auto& s = sensitivity_40kt();
  const auto& m0 = s.base.linearization.without_heading_position;
  const double h = 1e-4;
  for (const auto& c : s.configurations) {
    const Eigen::MatrixXd fd =
        (analysis::condensed_A(m0, c.d_full_A, h) - analysis::condensed_A(m0, c.d_full_A, -h)) /
        (2.0 * h);
    const double scale = std::max(c.d_reduced_A.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((fd - c.d_reduced_A).cwiseAbs().maxCoeff(), 1e-6 * scale) << c.configuration.name;
  }
}

TEST(Sensitivity, EigenvalueDerivativesMatchFiniteDifferencesOfTheCondensedFamily) {
  // d lambda / d a = w^T dA v against (lambda(h) - lambda(-h)) / 2h of the eigenvalues of
  // A_r(+-h), h = 1e-4 (the 8-state modes are simple: nearest-eigenvalue matching is exact).
  // Tolerance: 1e-5 of the largest derivative of the configuration plus 1e-9 1/s.
  const auto& s = sensitivity_40kt();
  const auto& m0 = s.base.linearization.without_heading_position;
  const double h = 1e-4;
  for (const auto& c : s.configurations) {
    const Eigen::VectorXcd plus = eigenvalues(analysis::condensed_A(m0, c.d_full_A, h));
    const Eigen::VectorXcd minus = eigenvalues(analysis::condensed_A(m0, c.d_full_A, -h));
    double largest = 0.0;
    for (const auto& m : c.modes) largest = std::max(largest, std::abs(m.derivative));
    ASSERT_EQ(c.modes.size(), 8u);
    for (const auto& m : c.modes) {
      const std::complex<double> fd =
          (nearest(plus, m.eigenvalue) - nearest(minus, m.eigenvalue)) / (2.0 * h);
      EXPECT_LE(std::abs(fd - m.derivative), 1e-5 * largest + 1e-9)
          << c.configuration.name << " " << m.label << ": fd " << fd << " vs " << m.derivative;
    }
  }
}

TEST(Sensitivity, EigenvalueDerivativesMatchTheRelinearizedFrozenTrimLocus) {
  // The independent check: eigenvalues of models linearized afresh at a = 0.01 and 0.02 (same
  // trim, no re-trim), three-point difference. Its truncation (~1e-4 relative) and the fits'
  // rounding over 0.01 (~1e-10 of max |A| per entry) bound the agreement: 1e-3 of the largest
  // derivative plus 1e-7 1/s.
  const auto& s = sensitivity_40kt();
  for (const std::string name : {"ht", "tr", "all"}) {
    model::OperatingPoint p = off_trim_40kt().operating_point();
    auto eig_at = [&](double a) {
      p.activation = analysis::scaled_activation(analysis::wake_configuration(name).activation, a);
      return eigenvalues(linearize::linearize_point(bo105(), p).reduced.A);
    };
    const Eigen::VectorXcd e1 = eig_at(0.01), e2 = eig_at(0.02);
    const auto& c = config(s, name);
    double largest = 0.0;
    for (const auto& m : c.modes) largest = std::max(largest, std::abs(m.derivative));
    for (const auto& m : c.modes) {
      const std::complex<double> fd =
          (4.0 * nearest(e1, m.eigenvalue) - nearest(e2, m.eigenvalue) - 3.0 * m.eigenvalue) / 0.02;
      EXPECT_LE(std::abs(fd - m.derivative), 1e-3 * largest + 1e-7)
          << name << " " << m.label << ": fd " << fd << " vs " << m.derivative;
    }
  }
}

TEST(Sensitivity, SingleComponentSensitivitiesAddUpToAll) {
  // The activation of 'all' is the sum of the five single ones, and a first derivative is linear
  // in the direction: dA(all) = sum dA(component), and the same for every eigenvalue derivative.
  // The components are coupled only through the tail-rotor term's O(h^2) error: 1e-6.
  const auto& s = sensitivity_40kt();
  const analysis::ConfigurationSensitivity* all = nullptr;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(8, 8);
  std::vector<std::complex<double>> dsum(8);
  for (const auto& c : s.configurations) {
    if (c.configuration.name == "all") {
      all = &c;
      continue;
    }
    sum += c.d_reduced_A;
    for (std::size_t k = 0; k < c.modes.size(); ++k) dsum[k] += c.modes[k].derivative;
  }
  ASSERT_NE(all, nullptr);
  const double scale = all->d_reduced_A.cwiseAbs().maxCoeff();
  EXPECT_LE((sum - all->d_reduced_A).cwiseAbs().maxCoeff(), 1e-6 * scale);
  double largest = 0.0;
  for (const auto& m : all->modes) largest = std::max(largest, std::abs(m.derivative));
  for (std::size_t k = 0; k < all->modes.size(); ++k)
    EXPECT_LE(std::abs(dsum[k] - all->modes[k].derivative), 1e-6 * largest) << all->modes[k].label;
}

TEST(Sensitivity, FrequencyAndDampingDerivativesFollowFromTheEigenvalueDerivative) {
  // d|lambda| and d zeta by the chain rule, checked by a finite step along d lambda (h = 1e-5:
  // truncation ~h |dlambda|^2 / |lambda|, rounding ~1e-16 |lambda| / h).
  const auto& s = sensitivity_40kt();
  const double h = 1e-5;
  for (const auto& c : s.configurations)
    for (const auto& m : c.modes) {
      const std::complex<double> l1 = m.eigenvalue + h * m.derivative;
      const double wn1 = std::abs(l1), z1 = -l1.real() / wn1;
      EXPECT_NEAR((wn1 - m.wn_rad_s) / h, m.d_wn_rad_s, 1e-4 * std::abs(m.derivative) + 1e-9);
      EXPECT_NEAR((z1 - m.damping) / h, m.d_damping,
                  1e-4 * std::abs(m.derivative) / m.wn_rad_s + 1e-9);
    }
}

TEST(Sensitivity, RefusesAnUnconvergedTrim) {
  trim::TrimResult failed = off_trim_40kt();
  failed.converged = false;
  failed.status = trim::SolveStatus::max_iterations;
  EXPECT_THROW((void)analysis::activation_sensitivity(bo105(), failed,
                                                      analysis::paper_wake_configurations()),
               std::invalid_argument);
  analysis::LinearizedPoint base = sensitivity_40kt().base;
  base.trim.converged = false;
  try {
    (void)analysis::activation_sensitivity(bo105(), base, {analysis::wake_configuration("ht")});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
  }
}

TEST(Sensitivity, RefusesABasePointLinearizedWithOtherOptions) {
  // A18(h) - A18(0) over h with the two models from different fits amplifies the fits'
  // difference by 1/h (x75 in a review): the overload taking a point checks the options.
  analysis::SensitivityOptions central;
  central.linearization.method = linearize::Method::central;
  const analysis::LinearizedPoint base_central =
      analysis::make_linearized_point(bo105(), off_trim_40kt(), central.linearization);
  const std::vector<analysis::WakeConfiguration> ht = {analysis::wake_configuration("ht")};
  try {
    (void)analysis::activation_sensitivity(bo105(), base_central, ht);  // default options: region
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("method central vs region"), std::string::npos)
        << e.what();
  }
  analysis::SensitivityOptions nodes;
  nodes.linearization.nodes = 6;
  EXPECT_THROW((void)analysis::activation_sensitivity(bo105(), sensitivity_40kt().base, ht, nodes),
               std::invalid_argument);
  analysis::SensitivityOptions amplitudes;
  amplitudes.linearization.amplitudes.state[0] *= 2.0;
  EXPECT_THROW(
      (void)analysis::activation_sensitivity(bo105(), sensitivity_40kt().base, ht, amplitudes),
      std::invalid_argument);
  // Matching options: the same result as the overload that linearizes the trim itself.
  const auto same = analysis::activation_sensitivity(bo105(), base_central, ht, central);
  const auto direct = analysis::activation_sensitivity(bo105(), off_trim_40kt(), ht, central);
  EXPECT_EQ(same.configurations.at(0).d_full_A, direct.configurations.at(0).d_full_A);
}

/// The re-trimmed sensitivity analysis at 40 kt with step h.
analysis::SensitivityAnalysis retrimmed_40kt(double h, const std::vector<std::string>& names) {
  analysis::SensitivityOptions o;
  o.retrim = true;
  o.retrim_step = h;
  std::vector<analysis::WakeConfiguration> configs;
  for (const auto& n : names) configs.push_back(analysis::wake_configuration(n));
  return analysis::activation_sensitivity(bo105(), off_trim_40kt(), configs, o);
}

TEST(Sensitivity, RetrimmedDerivativeHasConvergedInItsStep) {
  // The one-sided three-point derivative of the re-trimmed family: halving its step from the
  // default 0.01 moves it by 1.2e-4 of the configuration's largest derivative at 40 kt (measured;
  // the family is not polynomial in a, since the paper's factors follow the trim attitude
  // triangle by triangle, so from 0.02 to 0.01 it moves by 1.5e-3, not 1/4 of that). The trims'
  // tolerance (1e-9 scaled residual) over h stays far below. Tolerance 1e-3 of the largest
  // derivative plus 1e-6 1/s.
  const auto coarse = retrimmed_40kt(0.01, {"ht", "tr", "all"});
  const auto fine = retrimmed_40kt(0.005, {"ht", "tr", "all"});
  for (std::size_t c = 0; c < coarse.configurations.size(); ++c) {
    const auto& a = coarse.configurations[c];
    const auto& b = fine.configurations[c];
    ASSERT_EQ(a.retrim_note, "");
    ASSERT_EQ(b.retrim_note, "");
    double largest = 0.0;
    for (const auto& m : a.modes) largest = std::max(largest, std::abs(m.retrimmed_derivative));
    for (std::size_t k = 0; k < a.modes.size(); ++k) {
      const auto& m = a.modes[k];
      ASSERT_TRUE(std::isfinite(m.retrimmed_derivative.real())) << m.label;
      EXPECT_LE(std::abs(m.retrimmed_derivative - b.modes[k].retrimmed_derivative),
                1e-3 * largest + 1e-6)
          << a.configuration.name << " " << m.label << ": " << m.retrimmed_derivative << " vs "
          << b.modes[k].retrimmed_derivative;
    }
  }
}

TEST(Sensitivity, RetrimmedDerivativeMatchesTheSlopeOfTheRootLocus) {
  // The independent check: the continuous locus of root_locus (its own trims, a = 0, 0.1, 0.2,
  // branches matched by nearest eigenvalue) with the same three-point formula at h = 0.1, ten
  // times the step: 5 % of the largest derivative plus 1e-4 1/s (measured: 1 %).
  analysis::RootLocusOptions o;
  o.configurations = {analysis::wake_configuration("ht")};
  o.activation_steps = 11;
  const analysis::RootLocus rl = analysis::root_locus(bo105(), off_trim_40kt(), o);
  const auto& steps = rl.loci.at(0).steps;
  ASSERT_GE(rl.loci.at(0).converged_steps, 3);
  const auto s = retrimmed_40kt(0.01, {"ht"});
  const auto& c = s.configurations.at(0);
  double largest = 0.0;
  for (const auto& m : c.modes) largest = std::max(largest, std::abs(m.retrimmed_derivative));
  auto eig = [&](int k) {
    Eigen::VectorXcd e(
        static_cast<Eigen::Index>(steps[static_cast<std::size_t>(k)].modes.modes.size()));
    for (std::size_t i = 0; i < steps[static_cast<std::size_t>(k)].modes.modes.size(); ++i)
      e[static_cast<Eigen::Index>(i)] =
          steps[static_cast<std::size_t>(k)].modes.modes[i].eigenvalue;
    return e;
  };
  const Eigen::VectorXcd e1 = eig(1), e2 = eig(2);
  for (const auto& m : c.modes) {
    const std::complex<double> l1 = nearest(e1, m.eigenvalue);
    const std::complex<double> l2 = nearest(e2, 2.0 * l1 - m.eigenvalue);
    const std::complex<double> locus = (4.0 * l1 - l2 - 3.0 * m.eigenvalue) / 0.2;
    EXPECT_LE(std::abs(locus - m.retrimmed_derivative), 0.05 * largest + 1e-4)
        << m.label << ": locus " << locus << " vs " << m.retrimmed_derivative;
  }
}

TEST(Sensitivity, RanksMatchModesByEigenvalueNotByPosition) {
  // Each configuration's mode list in another order: the rank of a mode is that of the same pole,
  // found by eigenvalue. Ranking by position would compare different modes here.
  const auto& s = sensitivity_40kt();
  std::vector<std::vector<std::complex<double>>> eig, der;
  for (const auto& c : s.configurations) {
    if (c.configuration.name == "all") continue;
    eig.emplace_back();
    der.emplace_back();
    for (const auto& m : c.modes) {
      eig.back().push_back(m.eigenvalue);
      der.back().push_back(m.derivative);
    }
  }
  ASSERT_EQ(eig.size(), 5u);
  const auto ranks = analysis::sensitivity_ranks(eig, der);
  // Reverse the second configuration's list and rotate the third's by 3.
  auto permuted_eig = eig, permuted_der = der;
  std::reverse(permuted_eig[1].begin(), permuted_eig[1].end());
  std::reverse(permuted_der[1].begin(), permuted_der[1].end());
  std::rotate(permuted_eig[2].begin(), permuted_eig[2].begin() + 3, permuted_eig[2].end());
  std::rotate(permuted_der[2].begin(), permuted_der[2].begin() + 3, permuted_der[2].end());
  const auto permuted = analysis::sensitivity_ranks(permuted_eig, permuted_der);
  const std::size_t n = eig[0].size();
  bool by_position_differs = false;
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(permuted[0][k], ranks[0][k]) << k;
    EXPECT_EQ(permuted[1][n - 1 - k], ranks[1][k]) << k;
    EXPECT_EQ(permuted[2][(k + n - 3) % n], ranks[2][k]) << k;
    // The rank of configuration 0's mode k by position in the permuted lists.
    int by_position = 1;
    for (std::size_t o = 1; o < permuted_der.size(); ++o)
      by_position += std::abs(permuted_der[o][k]) > std::abs(permuted_der[0][k]);
    by_position_differs |= by_position != ranks[0][k];
  }
  EXPECT_TRUE(by_position_differs);  // the case does tell the two apart
  // The ranks of one mode across the five components are a permutation-like 1..5 (no ties here).
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<int> r;
    for (const auto& c : ranks) r.push_back(c[k]);
    std::sort(r.begin(), r.end());
    EXPECT_EQ(r.front(), 1) << k;
  }
  // No matching pole: no comparison.
  EXPECT_EQ(analysis::matching_mode(eig[0], {123.0, 4.0}), -1);
  EXPECT_EQ(analysis::matching_mode(eig[0], eig[0][2]), 2);
  EXPECT_THROW((void)analysis::sensitivity_ranks(eig, {der[0]}), std::invalid_argument);
}

TEST(Sensitivity, RefusesATrimWithTheWakeOnAndABadStep) {
  trim::TrimResult on = off_trim_40kt();
  on.activation = model::WakeActivation::all();
  EXPECT_THROW(
      (void)analysis::activation_sensitivity(bo105(), on, analysis::paper_wake_configurations()),
      std::invalid_argument);
  for (double step : {0.0, -0.1, 0.6, std::numeric_limits<double>::quiet_NaN()}) {
    analysis::SensitivityOptions o;
    o.step = step;
    EXPECT_THROW((void)analysis::activation_sensitivity(bo105(), off_trim_40kt(), {}, o),
                 std::invalid_argument)
        << step;
  }
}

}  // namespace
