#include "analysis/stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"

namespace heliwake::analysis {

namespace {

/// Index of the least stable labelled mode (largest real part; see the header), -1 if none.
int least_stable_labelled(const ModalAnalysis& modes) {
  int best = -1;
  for (std::size_t i = 0; i < modes.modes.size(); ++i) {
    const Mode& m = modes.modes[i];
    if (!m.is_upper_or_real() || m.label == "other") continue;
    if (best < 0 || m.real > modes.modes[static_cast<std::size_t>(best)].real)
      best = static_cast<int>(i);
  }
  return best;
}

/// Index of the real mode or upper pair member of `modes` nearest to lambda (or its conjugate).
int nearest_upper(const ModalAnalysis& modes, std::complex<double> lambda) {
  const std::complex<double> target(lambda.real(), std::abs(lambda.imag()));
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < modes.modes.size(); ++i) {
    const Mode& m = modes.modes[i];
    if (!m.is_upper_or_real()) continue;
    const double d = std::abs(m.eigenvalue - target);
    if (d < best_distance) {
      best_distance = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// The upper member of the pair of mode i (or i itself for a real mode).
int upper_member(const ModalAnalysis& modes, int i) {
  const Mode& m = modes.modes[static_cast<std::size_t>(i)];
  return m.is_upper_or_real() ? i : m.conjugate;
}

/// Matches wake-off modes to wake-on modes (see the header): along the tracked locus if it is
/// complete (reaches a = 1), else by a two-step track_modes.  One instance per cell.
class ModeMatcher {
 public:
  ModeMatcher(const ModalAnalysis& off, const ModalAnalysis& on, const ActivationLocus* locus)
      : off_(off), on_(on) {
    if (locus != nullptr && locus->complete && locus->converged_steps >= 2) {
      locus_ = locus;
    } else {
      const std::vector<ModalAnalysis> sweep{off, on};
      pair_tracking_ = track_modes(sweep);
    }
  }
  const char* matched_by() const { return locus_ != nullptr ? "locus" : "mac"; }

  /// Index in `on` (real mode or upper member) matched to off mode `i_off`.
  int operator()(int i_off) const {
    const std::complex<double> lambda_off = off_.modes[static_cast<std::size_t>(i_off)].eigenvalue;
    if (locus_ != nullptr) {
      // Nearest pole at a = 0, its branch, the nearest 'o' pole to the branch end.
      const int i0 = nearest_upper(locus_->steps.front().modes, lambda_off);
      const int id = locus_->tracking.branch_of_mode[0][static_cast<std::size_t>(i0)];
      const Branch& branch = locus_->tracking.branches[static_cast<std::size_t>(id)];
      const int last = locus_->converged_steps - 1;
      if (!branch.alive(last)) return nearest_upper(on_, lambda_off);
      return nearest_upper(on_, branch.eigenvalue[static_cast<std::size_t>(last)]);
    }
    const int id = pair_tracking_.branch_of_mode[0][static_cast<std::size_t>(i_off)];
    const Branch& branch = pair_tracking_.branches[static_cast<std::size_t>(id)];
    if (!branch.alive(1)) return nearest_upper(on_, lambda_off);
    return upper_member(on_, branch.mode_index[1]);
  }

 private:
  const ModalAnalysis& off_;
  const ModalAnalysis& on_;
  const ActivationLocus* locus_ = nullptr;
  TrackingResult pair_tracking_;
};

/// The trapezoidal integral of y^2 over a uniform grid.
double trapezoid_energy(const Eigen::VectorXd& y, double dt) {
  if (y.size() < 2) return 0.0;
  const double inner = y.squaredNorm() - 0.5 * (y[0] * y[0] + y[y.size() - 1] * y[y.size() - 1]);
  return inner * dt;
}

ComponentLoadChange load_change(const trim::TrimResult& off, const trim::TrimResult& on, int k) {
  const auto c = static_cast<std::size_t>(model::kWakeTargetComponent[static_cast<std::size_t>(k)]);
  ComponentLoadChange change;
  change.component = model::kWakeTargetNames[static_cast<std::size_t>(k)];
  change.delta_force_B =
      on.evaluation.components[c].loads.force_B - off.evaluation.components[c].loads.force_B;
  change.delta_moment_B =
      on.evaluation.components[c].loads.moment_B - off.evaluation.components[c].loads.moment_B;
  return change;
}

}  // namespace

ModeShift mode_shift(const Mode& off, const Mode& on) {
  ModeShift shift;
  shift.label = off.label;
  // The matched wake-on root is the same root: it carries the wake-off root's label unless the
  // wake changed its kind (a real root become a pair, or the reverse), as in the study's
  // eigenvalue tables (docs/analysis.md, labels across configurations).
  shift.on_label = on.is_complex() == off.is_complex() ? off.label : on.label;
  shift.off = off.eigenvalue;
  shift.on = on.eigenvalue;
  shift.delta_real_1_s = on.real - off.real;
  shift.mac = modal_assurance(off.eigenvector, on.eigenvector);
  return shift;
}

std::string stability_sign(double change, double threshold) {
  if (change < -threshold) return std::string(kImproved);
  if (change > threshold) return std::string(kDeteriorated);
  return std::string(kUnchanged);
}

double response_energy(const linearize::LinearModel& full_model, int input,
                       const StabilityOptions& options) {
  const Doublet doublet{input, options.doublet_amplitude_rad, options.doublet_width_s,
                        options.doublet_start_s};
  const int output = on_axis_output(input);
  const Eigen::Index column = full_model.states.find_state(output);
  if (column < 0) throw std::invalid_argument("response_energy: the model has no on-axis output");
  const double steps_real = options.horizon_s / options.dt_s;
  const int steps = static_cast<int>(std::lround(steps_real));
  if (!(options.dt_s > 0.0) || std::abs(steps_real - steps) > 1e-9 * std::max(1.0, steps_real) ||
      !doublet.switch_times_on_grid(options.dt_s))
    throw std::invalid_argument(
        "response_energy: horizon and doublet switch times must be "
        "multiples of dt");
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, full_model.state_count());
  c(0, column) = display_factor(output);
  const LinearSimulation sim = simulate_linear(
      full_model.A, full_model.B, c, Eigen::MatrixXd::Zero(1, full_model.input_count()),
      options.dt_s, steps, doublet.as_input(static_cast<int>(full_model.input_count())));
  return trapezoid_energy(sim.y.col(0), options.dt_s);
}

StabilityCell stability_cell(const LinearizedPoint& off, const LinearizedPoint& on,
                             const std::string& configuration, const ActivationLocus* locus,
                             const StabilityOptions& options) {
  StabilityCell cell;
  cell.configuration = configuration;
  if (!off.trim.converged || !on.trim.converged || on.modes.modes.empty()) {
    cell.message = !off.trim.converged ? "wake-off trim not converged"
                                       : "wake-on trim not converged (" +
                                             std::string(trim::to_string(on.trim.status)) + ")";
    return cell;
  }
  cell.valid = true;

  // (a) Eigenvalue measure: every mode matched, the least stable labelled one decides.
  EigenvalueMeasure& e = cell.eigenvalue;
  const int i_off = least_stable_labelled(off.modes);
  if (i_off < 0) {
    cell.valid = false;
    cell.message = "no labelled flight-mechanics mode at wake off";
    return cell;
  }
  const ModeMatcher match(off.modes, on.modes, locus);
  e.matched_by = match.matched_by();
  for (std::size_t i = 0; i < off.modes.modes.size(); ++i) {
    const Mode& m = off.modes.modes[i];
    if (!m.is_upper_or_real()) continue;
    e.mode_shifts.push_back(
        mode_shift(m, on.modes.modes[static_cast<std::size_t>(match(static_cast<int>(i)))]));
  }
  const Mode& m_off = off.modes.modes[static_cast<std::size_t>(i_off)];
  const Mode& m_on = on.modes.modes[static_cast<std::size_t>(match(i_off))];
  e.mode = mode_shift(m_off, m_on);
  e.zeta_off = m_off.zeta;
  e.zeta_on = m_on.zeta;
  e.sign = stability_sign(e.mode.delta_real_1_s, options.real_part_threshold_1_s);

  // (b) Response measure on the 18-state linear models.
  ResponseMeasure& r = cell.response;
  double sum = 0.0;
  for (std::size_t k = 0; k < kOnAxisPairs.size(); ++k) {
    AxisEnergy& axis = r.axes[k];
    axis.input = kOnAxisPairs[k].input;
    axis.output = kOnAxisPairs[k].output;
    axis.energy_off =
        response_energy(off.linearization.without_heading_position, axis.input, options);
    axis.energy_on =
        response_energy(on.linearization.without_heading_position, axis.input, options);
    axis.ratio = axis.energy_on / axis.energy_off;
    axis.sign = stability_sign(axis.ratio - 1.0, options.energy_threshold);
    sum += axis.ratio;
  }
  r.mean_ratio = sum / static_cast<double>(kOnAxisPairs.size());
  r.sign = stability_sign(r.mean_ratio - 1.0, options.energy_threshold);

  // Static effects.
  StaticEffect& s = cell.statics;
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    s.loads[static_cast<std::size_t>(k)] = load_change(off.trim, on.trim, k);
  s.controls_off = off.trim.u;
  s.controls_on = on.trim.u;
  s.phi_off = off.trim.x[model::sx::phi];
  s.phi_on = on.trim.x[model::sx::phi];
  s.theta_off = off.trim.x[model::sx::theta];
  s.theta_on = on.trim.x[model::sx::theta];
  return cell;
}

StabilityRow stability_row(const RootLocus& locus, const StabilityOptions& options) {
  StabilityRow row;
  row.airspeed_m_s = locus.airspeed_m_s;
  for (std::size_t i = 0; i < locus.configurations.size(); ++i) {
    const ActivationLocus* path = i < locus.loci.size() ? &locus.loci[i] : nullptr;
    row.cells.push_back(stability_cell(locus.wake_off, locus.wake_on[i],
                                       locus.configurations[i].name, path, options));
  }
  return row;
}

std::string stability_markdown(const std::vector<StabilityRow>& rows) {
  std::ostringstream os;
  if (rows.empty()) return "";
  os << "| speed (kt) |";
  for (const StabilityCell& cell : rows.front().cells) os << ' ' << cell.configuration << " |";
  os << "\n|---|";
  for (std::size_t i = 0; i < rows.front().cells.size(); ++i) os << "---|";
  os << '\n';
  auto mark = [](const std::string& sign) { return sign.empty() ? std::string(".") : sign; };
  for (const StabilityRow& row : rows) {
    char speed[32];
    std::snprintf(speed, sizeof speed, "%.0f", row.airspeed_m_s / kKnot);
    os << "| " << speed << " |";
    for (const StabilityCell& cell : row.cells)
      os << ' '
         << (cell.valid ? mark(cell.eigenvalue.sign) + "/" + mark(cell.response.sign)
                        : std::string("n/a"))
         << " |";
    os << '\n';
  }
  return os.str();
}

}  // namespace heliwake::analysis
