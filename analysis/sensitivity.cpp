#include "analysis/sensitivity.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "model/json_reader.hpp"
#include "model/state.hpp"

namespace heliwake::analysis {
namespace {

using linearize::LinearModel;

/// Positions in the model of the kept (paper order) and fast (kRotorStates order) states.
struct Partition {
  std::vector<int> kept, fast;
};

Partition partition(const LinearModel& m) {
  Partition p;
  p.kept = m.states.state_positions(
      {model::kFlightMechanicsStates.begin(), model::kFlightMechanicsStates.end()}, "sensitivity");
  p.fast = m.states.state_positions({model::kRotorStates.begin(), model::kRotorStates.end()},
                                    "sensitivity");
  if (p.kept.size() + p.fast.size() != static_cast<std::size_t>(m.state_count()))
    throw std::invalid_argument(
        "sensitivity: expected the 18-state model (heading and position removed)");
  return p;
}

/// linearize::residualise of the fast states out of `a` (no inputs); std::runtime_error if A_ff
/// is singular.
linearize::Residualisation residualised(const Eigen::MatrixXd& a, const Partition& p) {
  linearize::Residualisation r =
      linearize::residualise(a, Eigen::MatrixXd(a.rows(), 0), p.kept, p.fast);
  if (r.singular)
    throw std::runtime_error("sensitivity: the rotor and inflow block A_ff is singular");
  return r;
}

void check_size(const LinearModel& m0, const Eigen::MatrixXd& d) {
  if (d.rows() != m0.A.rows() || d.cols() != m0.A.cols())
    throw std::invalid_argument("sensitivity: the derivative matrix and the model differ in size");
}

}  // namespace

Eigen::MatrixXd condensed_A(const LinearModel& m0, const Eigen::MatrixXd& d_full_A, double a) {
  check_size(m0, d_full_A);
  const Partition p = partition(m0);
  return residualised(m0.A + a * d_full_A, p).a;
}

Eigen::MatrixXd condensed_A_derivative(const LinearModel& m0, const Eigen::MatrixXd& dA) {
  check_size(m0, dA);
  const Partition p = partition(m0);
  // The derivative of the residualisation's A_r = A_ss - A_sf X along A + a dA, with its
  // X = A_ff^-1 A_fs and Y = A_sf A_ff^-1 (a solve from the right, by the factorisation of A_ff^T).
  const linearize::Residualisation r = residualised(m0.A, p);
  const Eigen::MatrixXd& X = r.x_a;
  const Eigen::FullPivLU<Eigen::MatrixXd> ff_t(Eigen::MatrixXd(m0.A(p.fast, p.fast)).transpose());
  const Eigen::MatrixXd Y = ff_t.solve(r.a_sf.transpose()).transpose();
  // Dense copies of the blocks before the products (as in linearize::residualise).
  const Eigen::MatrixXd d_ss = dA(p.kept, p.kept), d_sf = dA(p.kept, p.fast),
                        d_fs = dA(p.fast, p.kept), d_ff = dA(p.fast, p.fast);
  return d_ss - d_sf * X - Y * d_fs + Y * d_ff * X;
}

std::vector<ModeSensitivity> mode_sensitivities(const ModalAnalysis& modes,
                                                const Eigen::MatrixXd& d_reduced_A) {
  const Eigen::Index n = d_reduced_A.rows();
  if (d_reduced_A.cols() != n || modes.state_scale.size() != n)
    throw std::invalid_argument("mode_sensitivities: matrix and analysis sizes differ");
  // The analysis vectors live in scaled coordinates x~ = S^-1 x, where A~ = S^-1 A S.
  const Eigen::VectorXd& s = modes.state_scale;
  const Eigen::MatrixXd dA_scaled = s.cwiseInverse().asDiagonal() * d_reduced_A * s.asDiagonal();
  std::vector<ModeSensitivity> out;
  out.reserve(modes.modes.size());
  for (const Mode& m : modes.modes) {
    ModeSensitivity r;
    r.label = m.label;
    r.eigenvalue = m.eigenvalue;
    // w^T dA v with w^T v = 1 (no conjugation, modes.hpp).
    const Eigen::VectorXcd dAv = dA_scaled.cast<std::complex<double>>() * m.eigenvector;
    r.derivative = m.left_eigenvector.transpose() * dAv;
    // A simple real eigenvalue of a real matrix stays real: drop the rounding of the imaginary
    // part.
    if (!m.is_complex()) r.derivative = {r.derivative.real(), 0.0};
    const double wn = std::abs(m.eigenvalue);
    r.wn_rad_s = wn;
    if (wn > 0.0) {
      r.damping = -m.eigenvalue.real() / wn;
      r.d_wn_rad_s = (std::conj(m.eigenvalue) * r.derivative).real() / wn;
      // A real pole's damping is +-1 whatever it moves to (until it meets another one): 0.
      r.d_damping =
          m.is_complex()
              ? -(r.derivative.real() * wn - m.eigenvalue.real() * r.d_wn_rad_s) / (wn * wn)
              : 0.0;
    }
    out.push_back(r);
  }
  return out;
}

namespace {

void check_inputs(const trim::TrimResult& off_trim, const SensitivityOptions& options) {
  if (!off_trim.converged)
    throw std::invalid_argument("activation_sensitivity: the wake-off trim did not converge (" +
                                std::string(trim::to_string(off_trim.status)) +
                                (off_trim.message.empty() ? "" : ": " + off_trim.message) +
                                "): a sensitivity needs the trim point");
  for (double a : off_trim.activation.a)
    if (a != 0.0)
      throw std::invalid_argument("activation_sensitivity: the trim must have the wake off");
  if (!(options.step > 0.0 && options.step <= 0.5))
    throw std::invalid_argument("activation_sensitivity: step = " +
                                model::format_value(options.step) + ": must be in (0, 0.5]");
  if (options.retrim && !(options.retrim_step > 0.0 && options.retrim_step <= 0.5))
    throw std::invalid_argument("activation_sensitivity: retrim_step = " +
                                model::format_value(options.retrim_step) + ": must be in (0, 0.5]");
}

/// "" if `lin` was made with `options` (the fields that change A18), else what differs.
std::string linearization_mismatch(const linearize::HelicopterLinearization& lin,
                                   const linearize::LinearizationOptions& options) {
  using linearize::Method;
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  if (lin.method != options.method) {
    add(std::string("method ") + (lin.method == Method::central ? "central" : "region") + " vs " +
        (options.method == Method::central ? "central" : "region"));
    return out;
  }
  if (lin.method == Method::region && lin.nodes != options.nodes)
    add("nodes " + std::to_string(lin.nodes) + " vs " + std::to_string(options.nodes));
  if (lin.method == Method::central && lin.central_step_fraction != options.central_step_fraction)
    add("central_step_fraction " + model::format_value(lin.central_step_fraction) + " vs " +
        model::format_value(options.central_step_fraction));
  if (lin.amplitudes.state != options.amplitudes.state ||
      lin.amplitudes.controls != options.amplitudes.controls)
    add("amplitudes differ");
  return out;
}

/// Eigenvalues of the condensed model of a trim linearized with `options`.
Eigen::VectorXcd reduced_eigenvalues(const model::Aircraft& aircraft, const trim::TrimResult& t,
                                     const linearize::LinearizationOptions& options,
                                     long& evaluations) {
  const linearize::HelicopterLinearization lin = linearize::linearize_trim(aircraft, t, options);
  evaluations += lin.evaluations;
  return Eigen::EigenSolver<Eigen::MatrixXd>(lin.reduced.A, false).eigenvalues();
}

/// The entry of `set` nearest to `target`.
std::complex<double> nearest(const Eigen::VectorXcd& set, std::complex<double> target) {
  std::complex<double> best = set[0];
  for (Eigen::Index i = 1; i < set.size(); ++i)
    if (std::abs(set[i] - target) < std::abs(best - target)) best = set[i];
  return best;
}

/// ModeSensitivity::retrimmed_derivative of every mode of `cs` (file comment): trims at a = h
/// and 2h of the configuration, each warm-started from the wake-off trim; a failed trim leaves
/// NaN and says why in retrim_note.
void add_retrimmed_derivatives(const model::Aircraft& aircraft, const trim::TrimResult& off_trim,
                               const SensitivityOptions& options, ConfigurationSensitivity& cs) {
  const double h = options.retrim_step;
  trim::Trimmer trimmer(aircraft, options.trim);
  std::array<Eigen::VectorXcd, 2> eig;
  for (int k = 0; k < 2; ++k) {
    const double a = (k + 1) * h;
    const trim::TrimResult t = trimmer.solve(
        off_trim.condition, scaled_activation(cs.configuration.activation, a), &off_trim);
    cs.evaluations += t.evaluations;
    if (!t.converged) {
      cs.retrim_note = "re-trim at a = " + model::format_value(a) + " did not converge (" +
                       std::string(trim::to_string(t.status)) +
                       (t.message.empty() ? "" : ": " + t.message) + ")";
      return;
    }
    eig[static_cast<std::size_t>(k)] =
        reduced_eigenvalues(aircraft, t, options.linearization, cs.evaluations);
  }
  for (ModeSensitivity& m : cs.modes) {
    // lambda~(h) nearest to lambda(0); lambda~(2h) nearest to its linear extrapolation.
    const std::complex<double> l0 = m.eigenvalue;
    const std::complex<double> l1 = nearest(eig[0], l0);
    const std::complex<double> l2 = nearest(eig[1], 2.0 * l1 - l0);
    m.retrimmed_derivative = (4.0 * l1 - l2 - 3.0 * l0) / (2.0 * h);
    if (m.eigenvalue.imag() == 0.0) m.retrimmed_derivative = {m.retrimmed_derivative.real(), 0.0};
  }
}

}  // namespace

SensitivityAnalysis activation_sensitivity(const model::Aircraft& aircraft,
                                           const trim::TrimResult& off_trim,
                                           const std::vector<WakeConfiguration>& configs,
                                           const SensitivityOptions& options) {
  check_inputs(off_trim, options);
  return activation_sensitivity(
      aircraft, make_linearized_point(aircraft, off_trim, options.linearization, options.scaling),
      configs, options);
}

SensitivityAnalysis activation_sensitivity(const model::Aircraft& aircraft, LinearizedPoint base,
                                           const std::vector<WakeConfiguration>& configs,
                                           const SensitivityOptions& options) {
  check_inputs(base.trim, options);
  if (const std::string diff = linearization_mismatch(base.linearization, options.linearization);
      !diff.empty())
    throw std::invalid_argument(
        "activation_sensitivity: the base point was linearized with other options than "
        "options.linearization (base vs options: " +
        diff + "); linearize it with the same options (make_linearized_point)");
  const double h = options.step;
  SensitivityAnalysis out;
  out.base = std::move(base);
  const trim::TrimResult& off_trim = out.base.trim;
  out.evaluations = out.base.linearization.evaluations;
  const LinearModel& m0 = out.base.linearization.without_heading_position;
  for (const WakeConfiguration& c : configs) {
    ConfigurationSensitivity cs;
    cs.configuration = c;
    auto linearized_at = [&](double a) {
      model::OperatingPoint point = off_trim.operating_point();  // not a trim at this activation
      point.activation = scaled_activation(c.activation, a);
      linearize::HelicopterLinearization lin =
          linearize::linearize_point(aircraft, point, options.linearization);
      cs.evaluations += lin.evaluations;
      return std::move(lin.without_heading_position.A);
    };
    const Eigen::MatrixXd a1 = linearized_at(h), a2 = linearized_at(2.0 * h);
    cs.d_full_A = (4.0 * a1 - a2 - 3.0 * m0.A) / (2.0 * h);
    cs.d_reduced_A = condensed_A_derivative(m0, cs.d_full_A);
    cs.modes = mode_sensitivities(out.base.modes, cs.d_reduced_A);
    if (options.retrim) add_retrimmed_derivatives(aircraft, off_trim, options, cs);
    out.evaluations += cs.evaluations;
    out.configurations.push_back(std::move(cs));
  }
  return out;
}

int matching_mode(std::span<const std::complex<double>> eigenvalues, std::complex<double> target,
                  double relative_tolerance) {
  int best = -1;
  for (std::size_t i = 0; i < eigenvalues.size(); ++i)
    if (best < 0 || std::abs(eigenvalues[i] - target) <
                        std::abs(eigenvalues[static_cast<std::size_t>(best)] - target))
      best = static_cast<int>(i);
  if (best < 0 || !(std::abs(eigenvalues[static_cast<std::size_t>(best)] - target) <=
                    relative_tolerance * (1.0 + std::abs(target))))
    return -1;
  return best;
}

std::vector<std::vector<int>> sensitivity_ranks(
    const std::vector<std::vector<std::complex<double>>>& eigenvalues,
    const std::vector<std::vector<std::complex<double>>>& derivatives, double relative_tolerance) {
  if (eigenvalues.size() != derivatives.size())
    throw std::invalid_argument(
        "sensitivity_ranks: eigenvalue and derivative lists differ in number");
  for (std::size_t c = 0; c < eigenvalues.size(); ++c)
    if (eigenvalues[c].size() != derivatives[c].size())
      throw std::invalid_argument("sensitivity_ranks: configuration " + std::to_string(c) +
                                  " has a different number of eigenvalues and derivatives");
  std::vector<std::vector<int>> rank(eigenvalues.size());
  for (std::size_t c = 0; c < eigenvalues.size(); ++c) {
    rank[c].assign(eigenvalues[c].size(), 1);
    for (std::size_t k = 0; k < eigenvalues[c].size(); ++k) {
      const double mine = std::abs(derivatives[c][k]);
      for (std::size_t o = 0; o < eigenvalues.size(); ++o) {
        if (o == c) continue;
        const int j = matching_mode(eigenvalues[o], eigenvalues[c][k], relative_tolerance);
        if (j >= 0 && std::abs(derivatives[o][static_cast<std::size_t>(j)]) > mine) ++rank[c][k];
      }
    }
  }
  return rank;
}

}  // namespace heliwake::analysis
