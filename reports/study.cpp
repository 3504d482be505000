#include "reports/study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "analysis/frequency_response.hpp"
#include "analysis/handling_qualities.hpp"
#include "analysis/helicopter_analysis.hpp"
#include "analysis/modes.hpp"
#include "analysis/root_locus.hpp"
#include "analysis/sensitivity.hpp"
#include "analysis/stability.hpp"
#include "analysis/tracking.hpp"
#include "analysis/wake_delay.hpp"
#include "model/units.hpp"
#include "reports/interrupt.hpp"
#include "reports/names.hpp"
#include "trim/trim.hpp"

namespace heliwake::reports {

namespace {

constexpr const char* kConfigFormat = "heliwake-study-config";
constexpr int kConfigFormatVersion = 1;

}  // namespace

// ---- trim and linearization of one point -----------------------------------------------------

PointRecord point_from_trim(const model::Aircraft& aircraft, double speed_kt,
                            const trim::TrimResult& t) {
  PointRecord p;
  p.speed_kt = speed_kt;
  p.converged = t.converged;
  p.status = trim::to_string(t.status);
  p.message = t.message;
  p.iterations = t.iterations;
  p.attempts = t.attempts;
  p.evaluations = t.evaluations;
  p.scaled_residual = t.scaled_residual;
  p.residual_names = t.residual_names;
  p.residuals.assign(t.residuals.data(), t.residuals.data() + t.residuals.size());
  p.x = t.x;
  p.u = t.u;
  p.airspeed_m_s = t.condition.airspeed_m_s;
  p.density_kg_m3 = t.evaluation.density;
  p.main_rotor_thrust_n = t.evaluation.main_rotor.thrust_n;
  p.main_rotor_power_w = t.evaluation.main_rotor.power_w;
  p.tail_rotor_thrust_n = t.evaluation.tail_rotor.thrust_n;
  p.tail_rotor_power_w = t.evaluation.tail_rotor.power_w;
  p.total_power_w = t.evaluation.total_power_w;
  for (int c = 0; c < model::kComponentCount; ++c)
    p.loads[static_cast<std::size_t>(c)] =
        t.evaluation.components[static_cast<std::size_t>(c)].loads;
  // Geometric factors, induced velocities and the wake: evaluate_detail builds them whatever the
  // activation, so a wake-off configuration still reports where its surfaces sit in the wake.
  model::EvaluationDetail detail;
  (void)model::evaluate_detail(aircraft, t.x, t.u, t.environment, t.activation, detail);
  p.factor = detail.factor;
  p.induced_B = detail.induced_B;
  for (std::size_t k = 0; k < p.target_T.size(); ++k)
    p.target_T[k] = detail.tpp.to_tpp(aircraft.wake.reference_B[k]);
  const auto stations = detail.wake.station_span();
  p.wake.assign(stations.begin(), stations.end());
  return p;
}

namespace {

void fill_linearization(PointRecord& p, const linearize::HelicopterLinearization& lin) {
  p.linearized = true;
  p.full = lin.without_heading_position;
  p.reduced = lin.reduced;
  p.derivatives = lin.derivatives;
  p.breakdown_parts = lin.breakdown.parts;
  p.derivative_breakdown = lin.breakdown.values;
  auto& s = p.linearization;
  const auto& c = lin.condensation;
  s.time_scale_separation = c.time_scale_separation;
  s.condition_estimate = c.condition_estimate;
  s.mismatch = c.mismatch.value;
  s.mismatch_omega_rad_s = c.mismatch.omega;
  s.mismatch_output = c.mismatch_output;
  s.mismatch_input = c.mismatch_input;
  s.peak_mismatch = c.peak_mismatch.value;
  s.max_nonlinearity_index = lin.fit.max_nonlinearity_index;
  s.worst_nonlinearity = lin.fit.worst_nonlinearity;
  s.max_slope_spread = lin.fit.max_slope_spread;
  s.worst_spread = lin.fit.worst_spread;
  s.trim_residual = lin.trim_residual;
  s.decoupling_relative = lin.decoupling.relative;
  s.evaluations = lin.evaluations;
  p.wake_delay = lin.wake_delay;
}

// ---- modes -----------------------------------------------------------------------------------

/// One analysis as records; `tracked` gives branch ids and labels (nullptr: branch -1 and the
/// step labels).
std::vector<ModeRecord> mode_records(const analysis::ModalAnalysis& a,
                                     const analysis::TrackingResult* tracked, std::size_t step) {
  std::vector<ModeRecord> out;
  for (std::size_t j = 0; j < a.modes.size(); ++j) {
    const analysis::Mode& m = a.modes[j];
    ModeRecord r;
    r.real = m.real;
    r.imag = m.imag;
    r.wn_rad_s = m.wn_rad_s;
    r.damping = m.zeta;
    r.step_label = m.label;
    r.label = m.label;
    if (tracked != nullptr) {
      r.branch = tracked->branch_of_mode[step][j];
      r.label = tracked->branches[static_cast<std::size_t>(r.branch)].label;
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// The wake-off linear models of a sweep's points (the label reference; docs/analysis.md §2):
/// per point the reduced and the full model, nullptr where the wake-off trim or its
/// linearization failed.
struct ReferenceModels {
  std::vector<const linearize::LinearModel*> reduced, full;
  std::vector<linearize::HelicopterLinearization> storage;  ///< for a configuration other than off
};

/// Modes of the reduced or the full model at every linearized point, tracked over the sweep
/// (failed points are skipped: the branches continue across a gap, nothing is interpolated).
/// The branch id follows a root along the sweep; its label is the one of the MAC-matched root
/// of the wake-off model at the same speed (analysis::reference_labels), or the root's own
/// per-speed label where there is no wake-off model.
void analyse_modes(const model::Aircraft& aircraft, std::vector<PointRecord>& points, bool reduced,
                   const ReferenceModels& reference) {
  std::vector<analysis::ModalAnalysis> sweep;
  std::vector<std::size_t> where;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointRecord& p = points[i];
    if (!p.linearized) continue;
    sweep.push_back(analysis::helicopter_modes(reduced ? p.reduced : p.full, aircraft));
    where.push_back(i);
  }
  const analysis::TrackingResult tracked = analysis::track_modes(sweep);
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    std::vector<ModeRecord> records = mode_records(sweep[k], &tracked, k);
    const linearize::LinearModel* ref = (reduced ? reference.reduced : reference.full).at(where[k]);
    if (ref != nullptr) {
      const auto labels =
          analysis::reference_labels(sweep[k], analysis::helicopter_modes(*ref, aircraft));
      for (std::size_t j = 0; j < records.size(); ++j) records[j].label = labels[j].label;
    } else {
      for (ModeRecord& r : records) r.label = r.step_label;
    }
    (reduced ? points[where[k]].reduced_modes : points[where[k]].full_modes) = std::move(records);
  }
  // With the wake transport delay: the delay system's root continuing each mode.
  for (PointRecord& p : points) {
    if (!p.linearized || p.wake_delay.empty()) continue;
    const auto& modes = reduced ? p.reduced_modes : p.full_modes;
    std::vector<std::complex<double>> starts;
    for (const ModeRecord& m : modes) starts.emplace_back(m.real, m.imag);
    auto& out = reduced ? p.reduced_delayed : p.full_delayed;
    out.clear();
    for (const analysis::DelayedRoot& r :
         analysis::delayed_roots(analysis::delay_system(p.full, p.wake_delay, reduced), starts))
      out.push_back(r.converged ? r.root
                                : std::complex<double>(std::numeric_limits<double>::quiet_NaN(),
                                                       std::numeric_limits<double>::quiet_NaN()));
  }
}

// ---- frequency responses ---------------------------------------------------------------------

std::vector<HandlingRecord> handling_of(const PointRecord& p) {
  const analysis::AxisBandwidths a = analysis::attitude_bandwidths(p.full);
  std::vector<HandlingRecord> out;
  for (const auto& [axis, b] :
       {std::pair<const char*, const analysis::Bandwidth*>{"pitch", &a.pitch},
        {"roll", &a.roll},
        {"heading", &a.heading}}) {
    HandlingRecord h;
    h.speed_kt = p.speed_kt;
    h.axis = axis;
    h.omega_180_rad_s = b->omega_180_rad_s;
    h.omega_bw_phase_rad_s = b->omega_bw_phase_rad_s;
    h.omega_bw_gain_rad_s = b->omega_bw_gain_rad_s;
    h.omega_bw_rad_s = b->omega_bw_rad_s;
    h.phase_delay_s = b->phase_delay_s;
    h.sign = b->sign;
    h.note = b->note;
    out.push_back(std::move(h));
  }
  return out;
}

BodeRecord bode_of(const PointRecord& p, const StudySettings& s) {
  BodeRecord b;
  b.speed_kt = p.speed_kt;
  const Eigen::VectorXd omega =
      analysis::logspace(s.bode_min_rad_s, s.bode_max_rad_s, s.bode_points);
  b.omega_rad_s.assign(omega.data(), omega.data() + omega.size());
  // The on-axis pairs of the full model: deg/s per deg (rates), m/s per deg (w).
  const analysis::FrequencyResponseSet fr = analysis::helicopter_frequency_response(p.full, omega);
  for (const analysis::ChannelResponse& ch : fr.channels) {
    BodeChannel c;
    c.output = ch.output_name;
    c.input = ch.input_name;
    c.magnitude_db.assign(ch.magnitude_db.data(), ch.magnitude_db.data() + ch.magnitude_db.size());
    c.phase_deg.assign(ch.phase_deg.data(), ch.phase_deg.data() + ch.phase_deg.size());
    b.channels.push_back(std::move(c));
  }
  return b;
}

// ---- doublet responses -----------------------------------------------------------------------

std::vector<ResponseRecord> responses_of(const model::Aircraft& aircraft, const PointRecord& p,
                                         const trim::TrimResult& trim, const StudySettings& s) {
  std::vector<ResponseRecord> out;
  const std::vector<int> outputs(model::kFlightMechanicsStates.begin(),
                                 model::kFlightMechanicsStates.end());
  for (int input = 0; input < model::kControlCount; ++input) {
    throw_if_interrupted();
    const analysis::Doublet doublet{input, s.doublet_amplitude_deg * kDeg, s.doublet_width_s,
                                    s.doublet_start_s};
    const analysis::DoubletResponse d = analysis::doublet_response(
        aircraft, trim, p.full, doublet, s.response_duration_s, s.response_dt_s, true, outputs);
    ResponseRecord r;
    r.input = control_name(input);
    r.on_axis = state_name(analysis::on_axis_output(input));
    r.t_s = d.t;
    for (double t : d.t) r.input_rad.push_back(doublet.value(t));
    const auto samples = static_cast<Eigen::Index>(d.t.size());
    r.linear = d.linear;
    // Rows the integration did not reach stay NaN (a gap).
    r.nonlinear = Eigen::MatrixXd::Constant(samples, 8, std::numeric_limits<double>::quiet_NaN());
    const Eigen::Index reached = std::min(samples, d.nonlinear.rows());
    if (reached > 0) r.nonlinear.topRows(reached) = d.nonlinear.topRows(reached);
    r.errors.assign(d.normalised_rms_error.data(),
                    d.normalised_rms_error.data() + d.normalised_rms_error.size());
    r.nonlinear_ok = d.nonlinear_ok;
    r.nonlinear_message = d.nonlinear_message;
    out.push_back(std::move(r));
  }
  return out;
}

// ---- root locus and stability ----------------------------------------------------------------

StabilityRecord stability_record(double speed_kt, const analysis::StabilityCell& c) {
  StabilityRecord r;
  r.speed_kt = speed_kt;
  r.valid = c.valid;
  r.message = c.message;
  const auto& e = c.eigenvalue;
  r.mode = e.mode.label;
  r.on_mode = e.mode.on_label;
  r.matched_by = e.matched_by;
  r.eigenvalue_sign = e.sign;
  r.real_off = e.mode.off.real();
  r.imag_off = e.mode.off.imag();
  r.real_on = e.mode.on.real();
  r.imag_on = e.mode.on.imag();
  r.damping_off = e.zeta_off;
  r.damping_on = e.zeta_on;
  r.delta_real_1_s = e.mode.delta_real_1_s;
  r.mac = e.mode.mac;
  for (std::size_t k = 0; k < r.energy_ratio.size(); ++k) {
    r.energy_ratio[k] = c.response.axes[k].ratio;
    r.axis_sign[k] = c.response.axes[k].sign;
  }
  r.mean_energy_ratio = c.response.mean_ratio;
  r.response_sign = c.response.sign;
  return r;
}

/// First-order eigenvalue sensitivities of the wake-off modes of `rl` to its configuration, at
/// the wake-off trim and with the trim following the activation (re-trimmed three-point
/// derivative, docs/analysis.md §7). A failure is a note.
void sensitivity_records(const model::Aircraft& aircraft, const StudySettings& s,
                         const analysis::RootLocus& rl, LocusRecord& locus) {
  analysis::SensitivityOptions options;
  options.linearization.method = linearize::method_from_string(s.linearization_method);
  options.retrim = true;
  analysis::SensitivityAnalysis sa;
  try {
    sa = analysis::activation_sensitivity(aircraft, rl.wake_off, {rl.loci.at(0).configuration},
                                          options);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    locus.sensitivity_note = e.what();
    return;
  }
  const auto& modes = sa.configurations.at(0).modes;
  if (!sa.configurations.at(0).retrim_note.empty())
    locus.sensitivity_note = sa.configurations.at(0).retrim_note;
  for (const analysis::ModeSensitivity& m : modes) {
    SensitivityRecord r;
    r.mode = m.label;
    r.real = m.eigenvalue.real();
    r.imag = m.eigenvalue.imag();
    r.d_real = m.derivative.real();
    r.d_imag = m.derivative.imag();
    r.d_wn_rad_s = m.d_wn_rad_s;
    r.d_damping = m.d_damping;
    r.locus_d_real = m.retrimmed_derivative.real();  // NaN if a re-trim failed
    r.locus_d_imag = m.retrimmed_derivative.imag();
    locus.sensitivity.push_back(r);
  }
}

/// Root locus and Table 2 cell of `config` about the wake-off trim `off` (converged).
void locus_and_stability(const model::Aircraft& aircraft, const StudySettings& s,
                         const std::string& config, double speed_kt, const trim::TrimResult& off,
                         LocusRecord& locus, StabilityRecord& stability) {
  analysis::RootLocusOptions options;
  options.configurations = {analysis::wake_configuration(config)};
  options.activation_steps = s.locus_steps;
  options.linearization.method = linearize::method_from_string(s.linearization_method);
  const analysis::RootLocus rl = analysis::root_locus(aircraft, off, options);
  locus.off_modes = mode_records(rl.wake_off.modes, nullptr, 0);
  locus.on_source = rl.wake_on_source.at(0);
  if (locus.on_source != "failed") locus.on_modes = mode_records(rl.wake_on[0].modes, nullptr, 0);
  if (!rl.loci.empty()) {
    const analysis::ActivationLocus& l = rl.loci[0];
    for (std::size_t k = 0; k < l.steps.size(); ++k) {
      locus.activation.push_back(l.steps[k].activation);
      locus.converged.push_back(l.steps[k].converged);
      locus.modes.push_back(static_cast<int>(k) < l.converged_steps
                                ? mode_records(l.steps[k].modes, &l.tracking, k)
                                : std::vector<ModeRecord>{});
    }
    locus.note = l.message;
  }
  stability = stability_record(speed_kt, analysis::stability_row(rl).cells.at(0));
  sensitivity_records(aircraft, s, rl, locus);
}

// ---- JSON helpers ----------------------------------------------------------------------------

Json vector_json(const double* v, std::size_t n) {
  Json a = Json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(json_number(v[i]));
  return a;
}
Json vector_json(const std::vector<double>& v) { return vector_json(v.data(), v.size()); }
template <typename Derived>
Json eigen_vector_json(const Eigen::MatrixBase<Derived>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(json_number(v(i)));
  return a;
}
Json matrix_json(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(eigen_vector_json(m.row(i)));
  return rows;
}

std::vector<double> vector_from(const Json& j) {
  std::vector<double> v;
  for (const auto& e : j) v.push_back(number_from_json(e));
  return v;
}
Eigen::VectorXd eigen_vector_from(const Json& j) {
  const auto v = vector_from(j);
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}
Eigen::MatrixXd matrix_from(const Json& j, Eigen::Index cols_if_empty = 0) {
  const auto rows = static_cast<Eigen::Index>(j.size());
  const Eigen::Index cols = rows > 0 ? static_cast<Eigen::Index>(j[0].size()) : cols_if_empty;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Json& row = j[static_cast<std::size_t>(i)];
    if (static_cast<Eigen::Index>(row.size()) != cols)
      throw std::invalid_argument("ragged matrix in a config file");
    for (Eigen::Index k = 0; k < cols; ++k)
      m(i, k) = number_from_json(row[static_cast<std::size_t>(k)]);
  }
  return m;
}

Json model_json(const linearize::LinearModel& m) {
  Json j;
  j["state_names"] = m.states.names();
  j["state_units"] = m.states.units();
  j["input_names"] = m.inputs.names();
  j["input_units"] = m.inputs.units();
  j["A"] = matrix_json(m.A);
  j["B"] = matrix_json(m.B);
  j["x0"] = eigen_vector_json(m.x0);
  j["u0"] = eigen_vector_json(m.u0);
  j["method"] = m.method;
  return j;
}

linearize::LinearModel model_from(const Json& j) {
  linearize::LinearModel m;
  m.states = linearize::Layout::from_names(j.at("state_names").get<std::vector<std::string>>(),
                                           j.at("state_units").get<std::vector<std::string>>(),
                                           /*controls=*/false, "config file model");
  m.inputs = linearize::Layout::from_names(j.at("input_names").get<std::vector<std::string>>(),
                                           j.at("input_units").get<std::vector<std::string>>(),
                                           /*controls=*/true, "config file model");
  m.A = matrix_from(j.at("A"));
  m.B = matrix_from(j.at("B"));
  m.x0 = eigen_vector_from(j.at("x0"));
  m.u0 = eigen_vector_from(j.at("u0"));
  m.method = j.at("method").get<std::string>();
  // y = x: C = I, D = 0, outputs named as the states.
  m.C = Eigen::MatrixXd::Identity(m.A.rows(), m.A.rows());
  m.D = Eigen::MatrixXd::Zero(m.A.rows(), m.B.cols());
  m.outputs = m.states;
  linearize::validate(m);
  return m;
}

Json modes_json(const std::vector<ModeRecord>& modes) {
  Json a = Json::array();
  for (const auto& m : modes)
    a.push_back(Json{{"real", json_number(m.real)},
                     {"imag", json_number(m.imag)},
                     {"wn_rad_s", json_number(m.wn_rad_s)},
                     {"damping", json_number(m.damping)},
                     {"step_label", m.step_label},
                     {"branch", m.branch},
                     {"label", m.label}});
  return a;
}

std::vector<ModeRecord> modes_from(const Json& j) {
  std::vector<ModeRecord> out;
  for (const auto& e : j) {
    ModeRecord m;
    m.real = number_from_json(e.at("real"));
    m.imag = number_from_json(e.at("imag"));
    m.wn_rad_s = number_from_json(e.at("wn_rad_s"));
    m.damping = number_from_json(e.at("damping"));
    m.step_label = e.at("step_label").get<std::string>();
    m.branch = e.at("branch").get<int>();
    m.label = e.at("label").get<std::string>();
    out.push_back(std::move(m));
  }
  return out;
}

Json sensitivity_json(const std::vector<SensitivityRecord>& records) {
  Json a = Json::array();
  for (const auto& r : records)
    a.push_back({{"mode", r.mode},
                 {"real", json_number(r.real)},
                 {"imag", json_number(r.imag)},
                 {"d_real", json_number(r.d_real)},
                 {"d_imag", json_number(r.d_imag)},
                 {"d_wn_rad_s", json_number(r.d_wn_rad_s)},
                 {"d_damping", json_number(r.d_damping)},
                 {"locus_d_real", json_number(r.locus_d_real)},
                 {"locus_d_imag", json_number(r.locus_d_imag)}});
  return a;
}

std::vector<SensitivityRecord> sensitivity_from(const Json& a) {
  std::vector<SensitivityRecord> out;
  for (const auto& j : a) {
    SensitivityRecord r;
    r.mode = j.at("mode").get<std::string>();
    r.real = number_from_json(j.at("real"));
    r.imag = number_from_json(j.at("imag"));
    r.d_real = number_from_json(j.at("d_real"));
    r.d_imag = number_from_json(j.at("d_imag"));
    r.d_wn_rad_s = number_from_json(j.at("d_wn_rad_s"));
    r.d_damping = number_from_json(j.at("d_damping"));
    r.locus_d_real = number_from_json(j.at("locus_d_real"));
    r.locus_d_imag = number_from_json(j.at("locus_d_imag"));
    out.push_back(r);
  }
  return out;
}

Json point_json(const PointRecord& p) {
  Json j;
  j["speed_kt"] = json_number(p.speed_kt);
  j["converged"] = p.converged;
  j["status"] = p.status;
  j["message"] = p.message;
  j["iterations"] = p.iterations;
  j["attempts"] = p.attempts;
  j["evaluations"] = p.evaluations;
  j["scaled_residual"] = json_number(p.scaled_residual);
  j["residual_names"] = p.residual_names;
  j["residuals"] = vector_json(p.residuals);
  j["x"] = eigen_vector_json(p.x);
  j["u"] = eigen_vector_json(p.u);
  j["airspeed_m_s"] = json_number(p.airspeed_m_s);
  j["density_kg_m3"] = json_number(p.density_kg_m3);
  j["rotors"] = vector_json(std::vector<double>{p.main_rotor_thrust_n, p.main_rotor_power_w,
                                                p.tail_rotor_thrust_n, p.tail_rotor_power_w,
                                                p.total_power_w});
  Json loads = Json::array();
  for (const auto& l : p.loads)
    loads.push_back(
        vector_json(std::vector<double>{l.force_B.x(), l.force_B.y(), l.force_B.z(), l.moment_B.x(),
                                        l.moment_B.y(), l.moment_B.z()}));
  j["loads"] = loads;
  j["factor"] = vector_json(p.factor.data(), p.factor.size());
  Json induced = Json::array();
  for (const auto& v : p.induced_B) induced.push_back(eigen_vector_json(v));
  j["induced_B"] = induced;
  Json targets = Json::array();
  for (const auto& v : p.target_T) targets.push_back(eigen_vector_json(v));
  j["target_T"] = targets;
  Json wake = Json::array();
  for (const auto& s : p.wake)
    wake.push_back(vector_json(
        std::vector<double>{s.depth, s.x_mid, s.y_mid, s.radius, s.v_i, s.chi, s.arc_length}));
  j["wake"] = wake;
  j["linearized"] = p.linearized;
  j["linearization_error"] = p.linearization_error;
  if (p.linearized) {
    j["full"] = model_json(p.full);
    j["reduced"] = model_json(p.reduced);
    Json d = Json::array();
    for (const auto& der : p.derivatives)
      d.push_back(Json::array({der.name, json_number(der.value), der.unit}));
    j["derivatives"] = d;
    if (!p.breakdown_parts.empty()) {
      Json values = Json::array();
      for (const auto& row : p.derivative_breakdown) values.push_back(vector_json(row));
      j["derivative_breakdown"] = {{"parts", p.breakdown_parts}, {"values", values}};
    }
    const auto& s = p.linearization;
    j["linearization"] = {{"time_scale_separation", json_number(s.time_scale_separation)},
                          {"condition_estimate", json_number(s.condition_estimate)},
                          {"mismatch", json_number(s.mismatch)},
                          {"mismatch_omega_rad_s", json_number(s.mismatch_omega_rad_s)},
                          {"mismatch_output", s.mismatch_output},
                          {"mismatch_input", s.mismatch_input},
                          {"peak_mismatch", json_number(s.peak_mismatch)},
                          {"max_nonlinearity_index", json_number(s.max_nonlinearity_index)},
                          {"worst_nonlinearity", s.worst_nonlinearity},
                          {"max_slope_spread", json_number(s.max_slope_spread)},
                          {"worst_spread", s.worst_spread},
                          {"trim_residual", json_number(s.trim_residual)},
                          {"decoupling_relative", json_number(s.decoupling_relative)},
                          {"evaluations", s.evaluations}};
    j["reduced_modes"] = modes_json(p.reduced_modes);
    j["full_modes"] = modes_json(p.full_modes);
    if (!p.wake_delay.empty()) {
      const auto& w = p.wake_delay;
      Json tau = Json::array(), columns = Json::array();
      for (double t : w.tau_s) tau.push_back(json_number(t));
      for (Eigen::Index i = 0; i < w.columns.rows(); ++i) {
        Json row = Json::array();
        for (Eigen::Index k = 0; k < w.columns.cols(); ++k)
          row.push_back(json_number(w.columns(i, k)));
        columns.push_back(row);
      }
      const auto roots = [](const std::vector<std::complex<double>>& v) {
        Json a = Json::array();
        for (const auto& z : v)
          a.push_back(Json::array({json_number(z.real()), json_number(z.imag())}));
        return a;
      };
      j["wake_delay"] = {{"targets", w.targets},
                         {"tau_s", tau},
                         {"lambda0_index", w.lambda0_index},
                         {"additivity", json_number(w.additivity)},
                         {"evaluations", w.evaluations},
                         {"columns", columns},
                         {"reduced_roots", roots(p.reduced_delayed)},
                         {"full_roots", roots(p.full_delayed)}};
    }
  }
  return j;
}

PointRecord point_from(const Json& j) {
  PointRecord p;
  p.speed_kt = number_from_json(j.at("speed_kt"));
  p.converged = j.at("converged").get<bool>();
  p.status = j.at("status").get<std::string>();
  p.message = j.at("message").get<std::string>();
  p.iterations = j.at("iterations").get<int>();
  p.attempts = j.at("attempts").get<int>();
  p.evaluations = j.at("evaluations").get<long>();
  p.scaled_residual = number_from_json(j.at("scaled_residual"));
  p.residual_names = j.at("residual_names").get<std::vector<std::string>>();
  p.residuals = vector_from(j.at("residuals"));
  const Eigen::VectorXd x = eigen_vector_from(j.at("x")), u = eigen_vector_from(j.at("u"));
  if (x.size() != model::kStateCount || u.size() != model::kControlCount)
    throw std::invalid_argument("config file: state or control vector of the wrong size");
  p.x = x;
  p.u = u;
  p.airspeed_m_s = number_from_json(j.at("airspeed_m_s"));
  p.density_kg_m3 = number_from_json(j.at("density_kg_m3"));
  const auto rotors = vector_from(j.at("rotors"));
  p.main_rotor_thrust_n = rotors.at(0);
  p.main_rotor_power_w = rotors.at(1);
  p.tail_rotor_thrust_n = rotors.at(2);
  p.tail_rotor_power_w = rotors.at(3);
  p.total_power_w = rotors.at(4);
  const Json& loads = j.at("loads");
  for (std::size_t c = 0; c < p.loads.size(); ++c) {
    const auto l = vector_from(loads.at(c));
    p.loads[c].force_B = model::Vec3(l.at(0), l.at(1), l.at(2));
    p.loads[c].moment_B = model::Vec3(l.at(3), l.at(4), l.at(5));
  }
  const auto factor = vector_from(j.at("factor"));
  for (std::size_t k = 0; k < p.factor.size(); ++k) p.factor[k] = factor.at(k);
  for (std::size_t k = 0; k < p.induced_B.size(); ++k) {
    const auto v = vector_from(j.at("induced_B").at(k));
    p.induced_B[k] = model::Vec3(v.at(0), v.at(1), v.at(2));
    const auto t = vector_from(j.at("target_T").at(k));
    p.target_T[k] = model::Vec3(t.at(0), t.at(1), t.at(2));
  }
  for (const auto& e : j.at("wake")) {
    const auto v = vector_from(e);
    model::WakeStation s;
    s.depth = v.at(0);
    s.x_mid = v.at(1);
    s.y_mid = v.at(2);
    s.radius = v.at(3);
    s.v_i = v.at(4);
    s.chi = v.at(5);
    s.arc_length = v.at(6);
    p.wake.push_back(s);
  }
  p.linearized = j.at("linearized").get<bool>();
  p.linearization_error = j.at("linearization_error").get<std::string>();
  if (p.linearized) {
    p.full = model_from(j.at("full"));
    p.reduced = model_from(j.at("reduced"));
    for (const auto& d : j.at("derivatives"))
      p.derivatives.push_back(
          {d.at(0).get<std::string>(), number_from_json(d.at(1)), d.at(2).get<std::string>()});
    if (j.contains("derivative_breakdown")) {
      const Json& b = j.at("derivative_breakdown");
      p.breakdown_parts = b.at("parts").get<std::vector<std::string>>();
      for (const auto& row : b.at("values")) p.derivative_breakdown.push_back(vector_from(row));
    }
    const Json& l = j.at("linearization");
    auto& s = p.linearization;
    s.time_scale_separation = number_from_json(l.at("time_scale_separation"));
    s.condition_estimate = number_from_json(l.at("condition_estimate"));
    s.mismatch = number_from_json(l.at("mismatch"));
    s.mismatch_omega_rad_s = number_from_json(l.at("mismatch_omega_rad_s"));
    s.mismatch_output = l.at("mismatch_output").get<std::string>();
    s.mismatch_input = l.at("mismatch_input").get<std::string>();
    s.peak_mismatch = number_from_json(l.at("peak_mismatch"));
    s.max_nonlinearity_index = number_from_json(l.at("max_nonlinearity_index"));
    s.worst_nonlinearity = l.at("worst_nonlinearity").get<std::string>();
    s.max_slope_spread = number_from_json(l.at("max_slope_spread"));
    s.worst_spread = l.at("worst_spread").get<std::string>();
    s.trim_residual = number_from_json(l.at("trim_residual"));
    s.decoupling_relative = number_from_json(l.at("decoupling_relative"));
    s.evaluations = l.at("evaluations").get<long>();
    p.reduced_modes = modes_from(j.at("reduced_modes"));
    p.full_modes = modes_from(j.at("full_modes"));
    if (j.contains("wake_delay")) {
      const Json& w = j.at("wake_delay");
      auto& d = p.wake_delay;
      d.targets = w.at("targets").get<std::vector<std::string>>();
      for (const auto& t : w.at("tau_s")) d.tau_s.push_back(number_from_json(t));
      d.lambda0_index = w.at("lambda0_index").get<int>();
      d.additivity = number_from_json(w.at("additivity"));
      d.evaluations = w.at("evaluations").get<long>();
      const Json& c = w.at("columns");
      d.columns.resize(static_cast<Eigen::Index>(c.size()),
                       static_cast<Eigen::Index>(d.targets.size()));
      for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t k = 0; k < d.targets.size(); ++k)
          d.columns(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
              number_from_json(c.at(i).at(k));
      const auto roots = [](const Json& a) {
        std::vector<std::complex<double>> v;
        for (const auto& z : a)
          v.emplace_back(number_from_json(z.at(0)), number_from_json(z.at(1)));
        return v;
      };
      p.reduced_delayed = roots(w.at("reduced_roots"));
      p.full_delayed = roots(w.at("full_roots"));
    }
  }
  return p;
}

}  // namespace

// ---- configurations and settings -------------------------------------------------------------

model::WakeActivation config_activation(std::string_view config, double a) {
  if (config == "off") return model::WakeActivation::off();
  if (config == "all") return model::WakeActivation::all(a);
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    if (config == model::kWakeTargetNames[static_cast<std::size_t>(k)]) {
      model::WakeActivation w;
      w.a[static_cast<std::size_t>(k)] = a;
      return w;
    }
  throw std::invalid_argument("unknown wake configuration '" + std::string(config) +
                              "' (off, ht, vf, tr, tb, cw, all)");
}

std::vector<std::string> parse_configs(const std::string& text) {
  std::array<bool, kConfigNames.size()> chosen{};
  std::stringstream ss(text);
  std::string item;
  bool any = false;
  while (std::getline(ss, item, ',')) {
    const auto it = std::find(kConfigNames.begin(), kConfigNames.end(), item);
    if (it == kConfigNames.end())
      throw std::invalid_argument("--configs: '" + item +
                                  "' is not one of off, ht, vf, tr, tb, cw, all");
    const auto k = static_cast<std::size_t>(it - kConfigNames.begin());
    if (chosen[k]) throw std::invalid_argument("--configs: '" + item + "' is given twice");
    chosen[k] = true;
    any = true;
  }
  if (!any) throw std::invalid_argument("--configs: no configuration given");
  // getline yields no field after a trailing comma: "off," names an empty configuration too.
  if (text.back() == ',')
    throw std::invalid_argument("--configs: '' is not one of off, ht, vf, tr, tb, cw, all");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < kConfigNames.size(); ++k)
    if (chosen[k]) out.emplace_back(kConfigNames[k]);
  return out;
}

StudySettings make_settings(std::vector<double> sweep_kt, std::vector<std::string> configs) {
  if (sweep_kt.empty()) throw std::invalid_argument("a study needs at least one speed");
  if (configs.empty()) throw std::invalid_argument("a study needs at least one configuration");
  std::sort(sweep_kt.begin(), sweep_kt.end());
  StudySettings s;
  s.sweep_speeds_kt = sweep_kt;
  s.configs = std::move(configs);
  for (double v : kPaperSpeedsKt)
    if (std::find(sweep_kt.begin(), sweep_kt.end(), v) != sweep_kt.end())
      s.detail_speeds_kt.push_back(v);
  if (s.detail_speeds_kt.empty()) s.detail_speeds_kt = sweep_kt;
  s.doublet_speed_kt = sweep_kt.front();
  for (double v : sweep_kt)
    if (std::abs(v - kDoubletSpeedKt) < std::abs(s.doublet_speed_kt - kDoubletSpeedKt))
      s.doublet_speed_kt = v;
  return s;
}

Json settings_to_json(const StudySettings& s) {
  Json j;
  j["sweep_speeds_kt"] = vector_json(s.sweep_speeds_kt);
  j["detail_speeds_kt"] = vector_json(s.detail_speeds_kt);
  j["doublet_speed_kt"] = json_number(s.doublet_speed_kt);
  j["configs"] = s.configs;
  j["linearization_method"] = s.linearization_method;
  j["bode"] = {{"min_rad_s", json_number(s.bode_min_rad_s)},
               {"max_rad_s", json_number(s.bode_max_rad_s)},
               {"points", s.bode_points}};
  j["doublet"] = {{"amplitude_deg", json_number(s.doublet_amplitude_deg)},
                  {"start_s", json_number(s.doublet_start_s)},
                  {"width_s", json_number(s.doublet_width_s)},
                  {"duration_s", json_number(s.response_duration_s)},
                  {"dt_s", json_number(s.response_dt_s)}};
  j["locus_steps"] = s.locus_steps;
  if (!s.interference.empty()) j["interference"] = s.interference;
  if (!s.transport_delay.empty()) j["transport_delay"] = s.transport_delay;
  // Written only when not level straight flight, so the paper's study keeps its settings text.
  if (s.climb_deg != 0.0 || s.sideslip_deg != 0.0 || s.turn_rate_deg_s != 0.0 ||
      s.altitude_m != 0.0)
    j["flight_condition"] = {{"climb_deg", json_number(s.climb_deg)},
                             {"sideslip_deg", json_number(s.sideslip_deg)},
                             {"turn_rate_deg_s", json_number(s.turn_rate_deg_s)},
                             {"altitude_m", json_number(s.altitude_m)}};
  return j;
}

trim::FlightCondition StudySettings::condition(double speed_kt) const {
  trim::FlightCondition c;
  c.airspeed_m_s = speed_kt * kKnot;
  c.flight_path_rad = climb_deg * kDeg;
  c.sideslip_rad = sideslip_deg * kDeg;
  c.turn_rate_rad_s = turn_rate_deg_s * kDeg;
  c.altitude_m = altitude_m;
  return c;
}

model::Aircraft with_interference(model::Aircraft aircraft, const StudySettings& s) {
  if (s.transport_delay == "off" || s.transport_delay == "convection")
    aircraft.wake.interference.transport_delay = s.transport_delay == "convection";
  else if (!s.transport_delay.empty())
    throw std::invalid_argument("--transport-delay: '" + s.transport_delay +
                                "' is not off or convection");
  if (s.interference.empty()) return aircraft;
  if (s.interference == "paper")
    aircraft.wake.interference.model = model::InterferenceModel::paper;
  else if (s.interference == "helisim")
    aircraft.wake.interference.model = model::InterferenceModel::helisim;
  else if (s.interference == "immersed")
    aircraft.wake.interference.model = model::InterferenceModel::immersed;
  else
    throw std::invalid_argument("--interference: '" + s.interference +
                                "' is not paper, helisim or immersed");
  return aircraft;
}

StudySettings settings_from_json(const Json& j) {
  StudySettings s;
  s.sweep_speeds_kt = vector_from(j.at("sweep_speeds_kt"));
  s.detail_speeds_kt = vector_from(j.at("detail_speeds_kt"));
  s.doublet_speed_kt = number_from_json(j.at("doublet_speed_kt"));
  s.configs = j.at("configs").get<std::vector<std::string>>();
  s.linearization_method = j.at("linearization_method").get<std::string>();
  const Json& b = j.at("bode");
  s.bode_min_rad_s = number_from_json(b.at("min_rad_s"));
  s.bode_max_rad_s = number_from_json(b.at("max_rad_s"));
  s.bode_points = b.at("points").get<int>();
  const Json& d = j.at("doublet");
  s.doublet_amplitude_deg = number_from_json(d.at("amplitude_deg"));
  s.doublet_start_s = number_from_json(d.at("start_s"));
  s.doublet_width_s = number_from_json(d.at("width_s"));
  s.response_duration_s = number_from_json(d.at("duration_s"));
  s.response_dt_s = number_from_json(d.at("dt_s"));
  s.locus_steps = j.at("locus_steps").get<int>();
  if (j.contains("interference")) s.interference = j.at("interference").get<std::string>();
  if (j.contains("transport_delay")) s.transport_delay = j.at("transport_delay").get<std::string>();
  if (j.contains("flight_condition")) {
    const Json& f = j.at("flight_condition");
    s.climb_deg = number_from_json(f.at("climb_deg"));
    s.sideslip_deg = number_from_json(f.at("sideslip_deg"));
    s.turn_rate_deg_s = number_from_json(f.at("turn_rate_deg_s"));
    // Absent in folders written before --altitude-m: sea level.
    if (f.contains("altitude_m")) s.altitude_m = number_from_json(f.at("altitude_m"));
  }
  return s;
}

std::string speed_text(double speed_kt) { return format_number(speed_kt); }

double ResponseRecord::on_axis_error() const {
  for (std::size_t j = 0; j < model::kFlightMechanicsStates.size() && j < errors.size(); ++j)
    if (state_name(model::kFlightMechanicsStates[j]) == on_axis) return errors[j];
  return std::numeric_limits<double>::quiet_NaN();
}

int ConfigResult::failed_points() const {
  int n = 0;
  for (const auto& p : points) n += p.converged ? 0 : 1;
  return n;
}

// ---- the computation of one configuration ----------------------------------------------------

ConfigResult run_config_sweep(const model::Aircraft& aircraft, const StudySettings& settings,
                              const std::string& config, const Progress& progress) {
  const auto say = [&](const std::string& text) {
    if (progress) progress(config + ": " + text);
  };
  ConfigResult r;
  r.config = config;
  const model::WakeActivation activation = config_activation(config);

  // Trim the whole sweep with continuation (each point starts from the last converged one).
  throw_if_interrupted();
  trim::Trimmer trimmer(aircraft);
  std::vector<double> v_m_s;
  for (double s : settings.sweep_speeds_kt) v_m_s.push_back(s * kKnot);
  const std::vector<trim::TrimResult> trims =
      trimmer.sweep(v_m_s, settings.condition(0.0), activation);
  throw_if_interrupted();

  // Linearize and condense each converged point.
  linearize::LinearizationOptions options;
  options.method = linearize::method_from_string(settings.linearization_method);
  for (std::size_t i = 0; i < trims.size(); ++i) {
    PointRecord p = point_from_trim(aircraft, settings.sweep_speeds_kt[i], trims[i]);
    if (p.converged) {
      try {
        // The derivative breakdown only at the detail speeds (it costs another half
        // linearization).
        linearize::LinearizationOptions point_options = options;
        point_options.derivative_breakdown =
            std::find(settings.detail_speeds_kt.begin(), settings.detail_speeds_kt.end(),
                      settings.sweep_speeds_kt[i]) != settings.detail_speeds_kt.end();
        fill_linearization(p, linearize::linearize_trim(aircraft, trims[i], point_options));
      } catch (const std::exception& e) {
        p.linearization_error = e.what();
      }
    }
    r.points.push_back(std::move(p));
    throw_if_interrupted();
  }
  const int failed = r.failed_points();
  say("trimmed " + std::to_string(trims.size() - static_cast<std::size_t>(failed)) + "/" +
      std::to_string(trims.size()) + " speeds");

  // The label reference: the wake-off models at the same speeds (for "off" its own; otherwise
  // the wake-off sweep with a fresh Trimmer, the same solves as the "off" configuration's, so
  // bitwise its models whichever configurations the study runs).
  ReferenceModels reference;
  reference.reduced.assign(r.points.size(), nullptr);
  reference.full.assign(r.points.size(), nullptr);
  if (config == "off") {
    for (std::size_t i = 0; i < r.points.size(); ++i)
      if (r.points[i].linearized) {
        reference.reduced[i] = &r.points[i].reduced;
        reference.full[i] = &r.points[i].full;
      }
  } else {
    trim::Trimmer off_trimmer(aircraft);
    const std::vector<trim::TrimResult> off_trims =
        off_trimmer.sweep(v_m_s, settings.condition(0.0), model::WakeActivation::off());
    throw_if_interrupted();
    std::vector<std::size_t> index;
    reference.storage.reserve(off_trims.size());
    for (std::size_t i = 0; i < off_trims.size(); ++i) {
      if (!off_trims[i].converged) continue;
      try {
        reference.storage.push_back(linearize::linearize_trim(aircraft, off_trims[i], options));
        index.push_back(i);
      } catch (const std::exception&) {
        // no reference at this speed: the roots keep their own per-speed labels
      }
      throw_if_interrupted();
    }
    for (std::size_t n = 0; n < index.size(); ++n) {
      reference.reduced[index[n]] = &reference.storage[n].reduced;
      reference.full[index[n]] = &reference.storage[n].without_heading_position;
    }
  }

  // Modes of the reduced and full models, tracked over the sweep.
  analyse_modes(aircraft, r.points, true, reference);
  analyse_modes(aircraft, r.points, false, reference);
  throw_if_interrupted();

  // Frequency responses at the detail speeds.
  for (double speed : settings.detail_speeds_kt)
    for (const auto& p : r.points)
      if (p.speed_kt == speed && p.linearized) {
        r.bode.push_back(bode_of(p, settings));
        for (auto& h : handling_of(p)) r.handling.push_back(std::move(h));
      }

  // Doublets at the doublet speed.
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    if (r.points[i].speed_kt != settings.doublet_speed_kt) continue;
    if (r.points[i].linearized)
      r.responses = responses_of(aircraft, r.points[i], trims[i], settings);
    else
      r.responses_note = "no linear model at " + speed_text(settings.doublet_speed_kt) + " kt (" +
                         (r.points[i].converged ? r.points[i].linearization_error
                                                : "trim failed: " + r.points[i].message) +
                         ")";
  }
  return r;
}

std::vector<trim::TrimResult> locus_start_trims(const model::Aircraft& aircraft,
                                                const StudySettings& settings) {
  // The wake-off sweep over the sweep speeds up to the last detail speed, with a fresh Trimmer:
  // the same solves in the same order as the first points of the "off" configuration's sweep,
  // so bitwise its trims whichever process computes it.
  const double last =
      *std::max_element(settings.detail_speeds_kt.begin(), settings.detail_speeds_kt.end());
  std::vector<double> prefix;
  for (std::size_t i = 0;
       i < settings.sweep_speeds_kt.size() && settings.sweep_speeds_kt[i] <= last; ++i)
    prefix.push_back(settings.sweep_speeds_kt[i] * kKnot);
  throw_if_interrupted();
  trim::Trimmer off_trimmer(aircraft);
  return off_trimmer.sweep(prefix, settings.condition(0.0), model::WakeActivation::off());
}

void run_config_locus(const model::Aircraft& aircraft, const StudySettings& settings,
                      const std::string& config, std::size_t detail_index,
                      const std::vector<trim::TrimResult>& start_trims, LocusRecord& locus,
                      StabilityRecord& stability) {
  throw_if_interrupted();
  const double speed = settings.detail_speeds_kt.at(detail_index);
  const auto it =
      std::find(settings.sweep_speeds_kt.begin(), settings.sweep_speeds_kt.end(), speed);
  const auto i = static_cast<std::size_t>(it - settings.sweep_speeds_kt.begin());
  locus = LocusRecord{};
  stability = StabilityRecord{};
  locus.speed_kt = stability.speed_kt = speed;
  if (i >= start_trims.size() || !start_trims[i].converged) {
    locus.note = stability.message = "wake-off trim failed at " + speed_text(speed) + " kt";
    return;
  }
  try {
    locus_and_stability(aircraft, settings, config, speed, start_trims[i], locus, stability);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    locus.note = stability.message = e.what();
  }
}

ConfigResult run_config(const model::Aircraft& aircraft, const StudySettings& settings,
                        const std::string& config, const Progress& progress) {
  ConfigResult r = run_config_sweep(aircraft, settings, config, progress);
  // Root loci and Table 2 cells at the detail speeds, about the wake-off trims.
  if (config != "off") {
    const std::vector<trim::TrimResult> start = locus_start_trims(aircraft, settings);
    for (std::size_t k = 0; k < settings.detail_speeds_kt.size(); ++k) {
      LocusRecord locus;
      StabilityRecord stability;
      run_config_locus(aircraft, settings, config, k, start, locus, stability);
      r.loci.push_back(std::move(locus));
      r.stability.push_back(std::move(stability));
    }
    if (progress) progress(config + ": root loci done");
  }
  return r;
}

// ---- serialisation ---------------------------------------------------------------------------

Json config_to_json(const ConfigResult& r, const StudySettings& settings, const CaseInfo& info) {
  Json j;
  j["format"] = kConfigFormat;
  j["format_version"] = kConfigFormatVersion;
  j["config"] = r.config;
  j["case"] = {{"path", info.path}, {"name", info.name}, {"sha256", info.sha256}};
  j["settings"] = settings_to_json(settings);
  Json points = Json::array();
  for (const auto& p : r.points) points.push_back(point_json(p));
  j["points"] = points;
  Json bode = Json::array();
  for (const auto& b : r.bode) {
    Json channels = Json::array();
    for (const auto& c : b.channels)
      channels.push_back({{"output", c.output},
                          {"input", c.input},
                          {"magnitude_db", vector_json(c.magnitude_db)},
                          {"phase_deg", vector_json(c.phase_deg)}});
    bode.push_back({{"speed_kt", json_number(b.speed_kt)},
                    {"omega_rad_s", vector_json(b.omega_rad_s)},
                    {"channels", channels}});
  }
  j["bode"] = bode;
  Json handling = Json::array();
  for (const auto& h : r.handling)
    handling.push_back({{"speed_kt", json_number(h.speed_kt)},
                        {"axis", h.axis},
                        {"omega_180_rad_s", json_number(h.omega_180_rad_s)},
                        {"omega_bw_phase_rad_s", json_number(h.omega_bw_phase_rad_s)},
                        {"omega_bw_gain_rad_s", json_number(h.omega_bw_gain_rad_s)},
                        {"omega_bw_rad_s", json_number(h.omega_bw_rad_s)},
                        {"phase_delay_s", json_number(h.phase_delay_s)},
                        {"sign", json_number(h.sign)},
                        {"note", h.note}});
  j["handling_qualities"] = handling;
  Json responses = Json::array();
  for (const auto& t : r.responses)
    responses.push_back({{"input", t.input},
                         {"on_axis", t.on_axis},
                         {"t_s", vector_json(t.t_s)},
                         {"input_rad", vector_json(t.input_rad)},
                         {"linear", matrix_json(t.linear)},
                         {"nonlinear", matrix_json(t.nonlinear)},
                         {"nonlinear_ok", t.nonlinear_ok},
                         {"nonlinear_message", t.nonlinear_message},
                         {"errors", vector_json(t.errors)}});
  j["responses"] = responses;
  j["responses_note"] = r.responses_note;
  Json loci = Json::array();
  for (const auto& l : r.loci) {
    Json steps = Json::array();
    for (std::size_t k = 0; k < l.activation.size(); ++k)
      steps.push_back({{"activation", json_number(l.activation[k])},
                       {"converged", static_cast<bool>(l.converged[k])},
                       {"modes", modes_json(l.modes[k])}});
    loci.push_back({{"speed_kt", json_number(l.speed_kt)},
                    {"note", l.note},
                    {"off_modes", modes_json(l.off_modes)},
                    {"on_source", l.on_source},
                    {"on_modes", modes_json(l.on_modes)},
                    {"steps", steps},
                    {"sensitivity", sensitivity_json(l.sensitivity)},
                    {"sensitivity_note", l.sensitivity_note}});
  }
  j["loci"] = loci;
  Json stability = Json::array();
  for (const auto& c : r.stability) {
    Json ratios = Json::array(), signs = Json::array();
    for (std::size_t k = 0; k < c.energy_ratio.size(); ++k) {
      ratios.push_back(json_number(c.energy_ratio[k]));
      signs.push_back(c.axis_sign[k]);
    }
    stability.push_back(
        {{"speed_kt", json_number(c.speed_kt)},
         {"valid", c.valid},
         {"message", c.message},
         {"mode", c.mode},
         {"on_mode", c.on_mode},
         {"matched_by", c.matched_by},
         {"eigenvalue_sign", c.eigenvalue_sign},
         {"off", vector_json(std::vector<double>{c.real_off, c.imag_off, c.damping_off})},
         {"on", vector_json(std::vector<double>{c.real_on, c.imag_on, c.damping_on})},
         {"delta_real_1_s", json_number(c.delta_real_1_s)},
         {"mac", json_number(c.mac)},
         {"energy_ratio", ratios},
         {"axis_sign", signs},
         {"mean_energy_ratio", json_number(c.mean_energy_ratio)},
         {"response_sign", c.response_sign}});
  }
  j["stability"] = stability;
  return j;
}

ConfigResult config_from_json(const Json& j) {
  if (j.at("format").get<std::string>() != kConfigFormat ||
      j.at("format_version").get<int>() != kConfigFormatVersion)
    throw std::invalid_argument("not a heliwake study config file (format " +
                                j.at("format").dump() + ")");
  ConfigResult r;
  r.config = j.at("config").get<std::string>();
  for (const auto& p : j.at("points")) r.points.push_back(point_from(p));
  for (const auto& b : j.at("bode")) {
    BodeRecord rec;
    rec.speed_kt = number_from_json(b.at("speed_kt"));
    rec.omega_rad_s = vector_from(b.at("omega_rad_s"));
    for (const auto& c : b.at("channels"))
      rec.channels.push_back({c.at("output").get<std::string>(), c.at("input").get<std::string>(),
                              vector_from(c.at("magnitude_db")), vector_from(c.at("phase_deg"))});
    r.bode.push_back(std::move(rec));
  }
  for (const auto& h : j.at("handling_qualities")) {
    HandlingRecord rec;
    rec.speed_kt = number_from_json(h.at("speed_kt"));
    rec.axis = h.at("axis").get<std::string>();
    rec.omega_180_rad_s = number_from_json(h.at("omega_180_rad_s"));
    rec.omega_bw_phase_rad_s = number_from_json(h.at("omega_bw_phase_rad_s"));
    rec.omega_bw_gain_rad_s = number_from_json(h.at("omega_bw_gain_rad_s"));
    rec.omega_bw_rad_s = number_from_json(h.at("omega_bw_rad_s"));
    rec.phase_delay_s = number_from_json(h.at("phase_delay_s"));
    rec.sign = number_from_json(h.at("sign"));
    rec.note = h.at("note").get<std::string>();
    r.handling.push_back(std::move(rec));
  }
  for (const auto& t : j.at("responses")) {
    ResponseRecord rec;
    rec.input = t.at("input").get<std::string>();
    rec.on_axis = t.at("on_axis").get<std::string>();
    rec.t_s = vector_from(t.at("t_s"));
    rec.input_rad = vector_from(t.at("input_rad"));
    rec.linear = matrix_from(t.at("linear"), 8);
    rec.nonlinear = matrix_from(t.at("nonlinear"), 8);
    rec.nonlinear_ok = t.at("nonlinear_ok").get<bool>();
    rec.nonlinear_message = t.at("nonlinear_message").get<std::string>();
    rec.errors = vector_from(t.at("errors"));
    r.responses.push_back(std::move(rec));
  }
  r.responses_note = j.at("responses_note").get<std::string>();
  for (const auto& l : j.at("loci")) {
    LocusRecord rec;
    rec.speed_kt = number_from_json(l.at("speed_kt"));
    rec.note = l.at("note").get<std::string>();
    rec.off_modes = modes_from(l.at("off_modes"));
    rec.on_source = l.at("on_source").get<std::string>();
    rec.on_modes = modes_from(l.at("on_modes"));
    for (const auto& s : l.at("steps")) {
      rec.activation.push_back(number_from_json(s.at("activation")));
      rec.converged.push_back(s.at("converged").get<bool>());
      rec.modes.push_back(modes_from(s.at("modes")));
    }
    rec.sensitivity = sensitivity_from(l.at("sensitivity"));
    rec.sensitivity_note = l.at("sensitivity_note").get<std::string>();
    r.loci.push_back(std::move(rec));
  }
  for (const auto& c : j.at("stability")) {
    StabilityRecord rec;
    rec.speed_kt = number_from_json(c.at("speed_kt"));
    rec.valid = c.at("valid").get<bool>();
    rec.message = c.at("message").get<std::string>();
    rec.mode = c.at("mode").get<std::string>();
    rec.on_mode = c.at("on_mode").get<std::string>();
    rec.matched_by = c.at("matched_by").get<std::string>();
    rec.eigenvalue_sign = c.at("eigenvalue_sign").get<std::string>();
    const auto off = vector_from(c.at("off")), on = vector_from(c.at("on"));
    rec.real_off = off.at(0);
    rec.imag_off = off.at(1);
    rec.damping_off = off.at(2);
    rec.real_on = on.at(0);
    rec.imag_on = on.at(1);
    rec.damping_on = on.at(2);
    rec.delta_real_1_s = number_from_json(c.at("delta_real_1_s"));
    rec.mac = number_from_json(c.at("mac"));
    const auto ratios = vector_from(c.at("energy_ratio"));
    for (std::size_t k = 0; k < rec.energy_ratio.size(); ++k) {
      rec.energy_ratio[k] = ratios.at(k);
      rec.axis_sign[k] = c.at("axis_sign").at(k).get<std::string>();
    }
    rec.mean_energy_ratio = number_from_json(c.at("mean_energy_ratio"));
    rec.response_sign = c.at("response_sign").get<std::string>();
    r.stability.push_back(std::move(rec));
  }
  return r;
}

}  // namespace heliwake::reports
