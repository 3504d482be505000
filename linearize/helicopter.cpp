#include "linearize/helicopter.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "model/number_text.hpp"

namespace heliwake::linearize {

namespace {

using model::VariableInfo;
using model::VariableKind;
namespace sx = model::sx;

/// Every state and control of the model tables, states first.
std::vector<VariableInfo> all_variables() {
  std::vector<VariableInfo> v(model::kStateTable.begin(), model::kStateTable.end());
  v.insert(v.end(), model::kControlTable.begin(), model::kControlTable.end());
  return v;
}

/// `m` with its states in the order `order` (A rows and columns, B rows, C columns, metadata);
/// the outputs are unchanged.
LinearModel reordered(const LinearModel& m, const std::vector<int>& order) {
  LinearModel r = m;
  r.A = m.A(order, order);
  r.B = m.B(order, Eigen::all);
  r.C = m.C(Eigen::all, order);
  r.x0 = m.x0(order);
  if (m.state_amplitudes.size() > 0) r.state_amplitudes = m.state_amplitudes(order);
  r.states = m.states.select(order);
  r.state_fits.clear();
  for (int oi : order)
    if (!m.state_fits.empty()) r.state_fits.push_back(m.state_fits[static_cast<std::size_t>(oi)]);
  validate(r);
  return r;
}

}  // namespace

namespace {
/// The member of `k` (const or not) that holds the amplitude of `kind`.
template <class K>
auto& member_of(K& k, VariableKind kind) {
  switch (kind) {
    case VariableKind::angle:
      return k.angle;
    case VariableKind::rate:
      return k.rate;
    case VariableKind::velocity:
      return k.velocity;
    case VariableKind::position:
      return k.position;
    case VariableKind::flap:
      return k.flap;
    case VariableKind::flap_rate:
      return k.flap_rate;
    case VariableKind::inflow:
      return k.inflow;
    case VariableKind::control:
      return k.control;
  }
  throw std::logic_error("KindAmplitudes: unknown variable kind");
}
}  // namespace

double KindAmplitudes::of(VariableKind kind) const { return member_of(*this, kind); }
double& KindAmplitudes::of(VariableKind kind) { return member_of(*this, kind); }

Amplitudes Amplitudes::from_kinds(const KindAmplitudes& kinds) {
  Amplitudes a;
  a.kinds = kinds;
  for (int i = 0; i < model::kStateCount; ++i)
    a.state[i] = kinds.of(model::kStateTable[static_cast<std::size_t>(i)].kind);
  for (int k = 0; k < model::kControlCount; ++k)
    a.controls[k] = kinds.of(model::kControlTable[static_cast<std::size_t>(k)].kind);
  return a;
}

model::Environment frozen_environment(const model::OperatingPoint& point) {
  model::Environment env = point.environment;
  env.density_from_altitude = false;
  env.density_kg_m3 = model::air_density(point);
  if (!point.environment.wind_in_body) {
    env.wind_in_body = true;
    env.wind_B = model::earth_to_body(point.x[sx::phi], point.x[sx::theta], point.x[sx::psi]) *
                 point.environment.wind_E;
  }
  return env;
}

namespace {

// The wake transport delay terms (WakeDelayTerms): a second perturbation of the model with the
// inflow each active target sees as extra inputs, held at trim while the states move.
WakeDelayTerms wake_delay_terms(const model::Aircraft& aircraft, const model::OperatingPoint& point,
                                const model::Environment& env, const PerturbOptions& po,
                                const LinearModel& full, const Layout& kept) {
  WakeDelayTerms d;
  if (!aircraft.wake.interference.transport_delay) return d;
  std::vector<int> active;
  for (int t = 0; t < model::kWakeTargetCount; ++t) {
    const auto ts = static_cast<std::size_t>(t);
    if (point.activation.a[ts] > 0.0 &&
        aircraft.wake_affected[static_cast<std::size_t>(model::kWakeTargetComponent[ts])])
      active.push_back(t);
  }
  if (active.empty()) return d;
  const double lambda0 = point.x[sx::lambda0];
  const model::WakeActivation base = point.activation;
  const int nc = model::kControlCount;
  model::EvaluationScratch scratch;
  const Dynamics f = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                         Eigen::VectorXd& xdot) {
    model::WakeActivation a = base;
    std::array<double, model::kWakeTargetCount> seen{};
    seen.fill(lambda0);
    for (std::size_t k = 0; k < active.size(); ++k)
      seen[static_cast<std::size_t>(active[k])] = v[nc + static_cast<Eigen::Index>(k)];
    a.wake_lambda0 = seen;
    xdot = model::evaluate(aircraft, model::State(x), model::Controls(v.head(nc)), env, a, scratch)
               .x_dot;
  };
  const auto m = static_cast<Eigen::Index>(active.size());
  PerturbOptions pd = po;
  pd.input_amplitudes.conservativeResize(nc + m);
  pd.input_amplitudes.tail(m).setConstant(po.state_amplitudes[sx::lambda0]);
  Eigen::VectorXd v0(nc + m);
  v0.head(nc) = point.u;
  v0.tail(m).setConstant(lambda0);
  const PerturbResult pr = perturb(f, Eigen::VectorXd(point.x), v0, pd);
  d.evaluations = pr.evaluations;

  const auto tau = model::wake_transport_delays(aircraft, point.x, env);
  d.lambda0_index = kept.state_position(sx::lambda0, "linearize");
  d.columns.resize(static_cast<Eigen::Index>(kept.size()), m);
  Eigen::VectorXd held_plus_wake = pr.A.col(sx::lambda0);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int t = active[static_cast<std::size_t>(k)];
    d.targets.emplace_back(model::kWakeTargetNames[static_cast<std::size_t>(t)]);
    d.tau_s.push_back(tau[static_cast<std::size_t>(t)]);
    held_plus_wake += pr.B.col(nc + k);
    for (std::size_t i = 0; i < kept.size(); ++i)
      d.columns(static_cast<Eigen::Index>(i), k) = pr.B(kept[i].table_index, nc + k);
  }
  const double scale = full.A.col(sx::lambda0).cwiseAbs().maxCoeff();
  const double diff = (held_plus_wake - full.A.col(sx::lambda0)).cwiseAbs().maxCoeff();
  d.additivity = scale > 0.0 ? diff / scale : diff;
  return d;
}

}  // namespace

std::vector<std::string> breakdown_part_names() {
  std::vector<std::string> names(model::kComponentNames.begin(), model::kComponentNames.end());
  for (const char* n :
       {"kinematic", "condensation_flapping", "condensation_mr_inflow", "condensation_tr_inflow"})
    names.emplace_back(n);
  return names;
}

namespace {

/// Condensation group of a fast state: 0 flapping, 1 main-rotor inflow, 2 tail-rotor inflow.
int fast_group(Kind kind) {
  if (kind == Kind::inflow_tail) return 2;
  if (kind == Kind::inflow_main) return 1;
  return 0;
}

// The derivative breakdown (DerivativeBreakdown): the per-part columns of the body rows by the
// perturbation of A, then the condensation term split by fast-state group, from the
// condensation's own residualisation `q` (slow rows and columns in the order of q.slow;
// `paper[j]` is the position in q.slow of the j-th state of the paper order).
DerivativeBreakdown derivative_breakdown(const model::Aircraft& aircraft,
                                         const model::OperatingPoint& point,
                                         const model::Environment& env, const PerturbOptions& po,
                                         const Layout& mid_states, const Residualisation& q,
                                         const std::vector<int>& paper, const LinearModel& reduced,
                                         const std::vector<Derivative>& derivatives) {
  constexpr int n_parts_load = model::kAccelerationPartCount;
  constexpr auto n_body = static_cast<Eigen::Index>(model::kFlightMechanicsStates.size());
  const model::WakeActivation& activation = point.activation;
  model::EvaluationScratch scratch;
  // Outputs: per load part, its share of the 8 body rows (paper order).
  const Dynamics g = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& y) {
    const model::State xs = x;
    const model::Evaluation ev =
        model::evaluate(aircraft, xs, model::Controls(u), env, activation, scratch);
    const auto parts = model::acceleration_parts(aircraft, xs, ev);
    for (int k = 0; k < n_parts_load; ++k)
      for (Eigen::Index i = 0; i < n_body; ++i)
        y(k * n_body + i) = parts[static_cast<std::size_t>(k)][model::kFlightMechanicsStates[i]];
  };
  const std::vector<int> state_cols(model::kFlightMechanicsStates.begin(),
                                    model::kFlightMechanicsStates.end());
  std::vector<int> input_cols;
  for (int k = 0; k < model::kControlCount; ++k) input_cols.push_back(k);
  const OutputJacobian oj = perturb_outputs(g, n_parts_load * n_body, Eigen::VectorXd(point.x),
                                            Eigen::VectorXd(point.u), po, state_cols, input_cols);

  DerivativeBreakdown b;
  b.parts = breakdown_part_names();
  b.evaluations = oj.evaluations;
  const Eigen::Index nu = reduced.input_count();
  for (int k = 0; k < n_parts_load; ++k) {
    b.A.push_back(oj.A(Eigen::seqN(k * n_body, n_body), state_cols));
    b.B.push_back(oj.B.middleRows(k * n_body, n_body));
  }

  // Condensation term by group: -A_sf[:, k] (A_ff^-1 A_fs)[k, :] over the group's fast states k
  // (and the same with B_f), the pieces of condense()'s residualisation in the paper order.
  const Eigen::MatrixXd a_sf = q.a_sf(paper, Eigen::all);
  const Eigen::MatrixXd x_a = q.x_a(Eigen::all, paper);
  const Eigen::MatrixXd& x_b = q.x_b;
  const auto nf = static_cast<Eigen::Index>(q.fast.size());
  for (int grp = 0; grp < 3; ++grp) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_body, n_body);
    Eigen::MatrixXd bb = Eigen::MatrixXd::Zero(n_body, nu);
    for (Eigen::Index k = 0; k < nf; ++k) {
      if (fast_group(
              mid_states[static_cast<std::size_t>(q.fast[static_cast<std::size_t>(k)])].kind) !=
          grp)
        continue;
      a -= a_sf.col(k) * x_a.row(k);
      bb -= a_sf.col(k) * x_b.row(k);
    }
    b.A.push_back(a);
    b.B.push_back(bb);
  }

  // Per derivative, through the same table as the totals.
  std::vector<std::vector<Derivative>> per_part;
  for (std::size_t k = 0; k < b.parts.size(); ++k) {
    LinearModel m = reduced;
    m.A = b.A[k];
    m.B = b.B[k];
    per_part.push_back(padfield_derivatives(m));
  }
  b.values.assign(derivatives.size(), std::vector<double>(b.parts.size(), 0.0));
  for (std::size_t i = 0; i < derivatives.size(); ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < b.parts.size(); ++k) {
      b.values[i][k] = per_part[k][i].value;
      sum += per_part[k][i].value;
    }
    const double total = derivatives[i].value;
    b.max_sum_error =
        std::max(b.max_sum_error, std::abs(sum - total) / std::max(1.0, std::abs(total)));
  }
  return b;
}

}  // namespace

HelicopterLinearization linearize_point(const model::Aircraft& aircraft,
                                        const model::OperatingPoint& point,
                                        const LinearizationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.method == Method::central &&
      !(options.central_step_fraction > 0.0 && options.central_step_fraction <= 1.0)) {
    throw std::invalid_argument("linearize_point: central_step_fraction = " +
                                model::format_value(options.central_step_fraction) +
                                ": must be in (0, 1]");
  }
  // Amplitudes: checked here so that the message names the variable.
  const Amplitudes& amp = options.amplitudes;
  for (int i = 0; i < model::kStateCount + model::kControlCount; ++i) {
    const bool is_state = i < model::kStateCount;
    const double a = is_state ? amp.state[i] : amp.controls[i - model::kStateCount];
    const VariableInfo& info =
        is_state ? model::kStateTable[static_cast<std::size_t>(i)]
                 : model::kControlTable[static_cast<std::size_t>(i - model::kStateCount)];
    if (!(std::isfinite(a) && a > 0.0))
      throw std::invalid_argument("linearize_point: amplitude of " + std::string(info.name) +
                                  " = " + model::format_value(a) + " " + std::string(info.unit) +
                                  ": must be finite and > 0");
  }

  HelicopterLinearization out;
  out.amplitudes = amp;
  out.method = options.method;
  out.central_step_fraction =
      options.method == Method::central ? options.central_step_fraction : 0.0;
  out.environment = frozen_environment(point);

  // 1. Full model: f(x, u) = evaluate(...).x_dot in the frozen environment.
  const model::Environment& env = out.environment;
  const model::WakeActivation& activation = point.activation;
  model::EvaluationScratch scratch;
  const Dynamics f = [&aircraft, &env, &activation, &scratch](const Eigen::VectorXd& x,
                                                              const Eigen::VectorXd& u,
                                                              Eigen::VectorXd& xdot) {
    const model::State xs = x;
    const model::Controls us = u;
    xdot = model::evaluate(aircraft, xs, us, env, activation, scratch).x_dot;
  };
  PerturbOptions po;
  po.method = options.method;
  po.nodes = options.nodes;
  const double scale = options.method == Method::central ? options.central_step_fraction : 1.0;
  po.state_amplitudes = scale * Eigen::VectorXd(amp.state);
  po.input_amplitudes = scale * Eigen::VectorXd(amp.controls);
  const PerturbResult pr = perturb(f, Eigen::VectorXd(point.x), Eigen::VectorXd(point.u), po);
  out.nodes = pr.nodes;
  out.evaluations = pr.evaluations;
  out.f0 = pr.f0;

  out.full = make_linear_model(pr, Layout::all_states(), Layout::all_controls());
  const Layout& full_states = out.full.states;

  // Fit summary over the 26 columns of the full Jacobian.
  {
    const std::vector<VariableInfo> vars = all_variables();
    for (std::size_t j = 0; j < vars.size(); ++j) {
      const ColumnFit& fit =
          j < pr.state_fits.size() ? pr.state_fits[j] : pr.input_fits[j - pr.state_fits.size()];
      if (j == 0 || fit.nonlinearity_index > out.fit.max_nonlinearity_index) {
        out.fit.max_nonlinearity_index = fit.nonlinearity_index;
        out.fit.worst_nonlinearity = std::string(vars[j].name);
      }
      if (j == 0 || fit.slope_spread > out.fit.max_slope_spread) {
        out.fit.max_slope_spread = fit.slope_spread;
        out.fit.worst_spread = std::string(vars[j].name);
      }
    }
  }

  // 2. Heading and position removed; measure how much the rest depends on them.
  const std::vector<int> removed{sx::psi, sx::x, sx::y, sx::z};
  const RemovalResult rr = remove_states(out.full, removed);
  out.without_heading_position = rr.model;
  DecouplingCheck& dc = out.decoupling;
  for (int i : removed) dc.removed.push_back(full_states[static_cast<std::size_t>(i)].name);
  dc.max_abs_column_entry = rr.max_abs_column_entry;
  double kept_scale = 0.0;
  for (int i : rr.kept)
    for (int j : rr.kept) kept_scale = std::max(kept_scale, std::abs(out.full.A(i, j)));
  dc.relative = kept_scale > 0.0 ? rr.max_abs_column_entry / kept_scale : rr.max_abs_column_entry;
  if (rr.max_abs_column_entry > 0.0) {
    dc.worst_row = full_states[static_cast<std::size_t>(rr.worst_row)].name;
    dc.worst_column = full_states[static_cast<std::size_t>(rr.worst_column)].name;
  }
  for (int i : rr.kept) out.trim_residual = std::max(out.trim_residual, std::abs(out.f0[i]));

  // 3. Condensation. Outputs: the 8 body states in the paper's order (C = selection, D = 0), so
  // that the reduced model has C = I and the mismatch compares body responses only.
  const LinearModel& mid = out.without_heading_position;
  LinearModel body = mid;
  const auto n_body = static_cast<Eigen::Index>(model::kFlightMechanicsStates.size());
  body.C = Eigen::MatrixXd::Zero(n_body, mid.state_count());
  body.D = Eigen::MatrixXd::Zero(n_body, mid.input_count());
  const std::vector<int> body_states(model::kFlightMechanicsStates.begin(),
                                     model::kFlightMechanicsStates.end());
  body.outputs = Layout::of_states(body_states);
  // Paper order and the fast states, as positions in `mid`.
  const std::vector<int> order = mid.states.state_positions(body_states, "linearize");
  const std::vector<int> fast = mid.states.state_positions(
      {model::kRotorStates.begin(), model::kRotorStates.end()}, "linearize");
  for (Eigen::Index k = 0; k < n_body; ++k) body.C(k, order[static_cast<std::size_t>(k)]) = 1.0;
  const CondenseResult cr = condense(body, fast, options.condense);

  // 4. The reduced model in the paper's order (condense keeps the 18-state order).
  std::vector<int> reduced_order;
  for (int i : order) {
    const auto it = std::find(cr.kept.begin(), cr.kept.end(), i);
    reduced_order.push_back(static_cast<int>(it - cr.kept.begin()));
  }
  out.reduced = reordered(cr.model, reduced_order);
  out.derivatives = padfield_derivatives(out.reduced);

  CondensationReport& rep = out.condensation;
  for (int i : cr.fast) rep.fast.push_back(mid.states[static_cast<std::size_t>(i)].name);
  rep.time_scale_separation = cr.time_scale_separation;
  rep.condition_estimate = cr.condition_estimate;
  rep.mismatch = cr.mismatch;
  rep.omega_max = options.condense.omega_max;
  if (cr.mismatch.output >= 0) {
    rep.mismatch_output = body.outputs[static_cast<std::size_t>(cr.mismatch.output)].name;
    rep.mismatch_input = body.inputs[static_cast<std::size_t>(cr.mismatch.input)].name;
  }
  rep.peak_mismatch = cr.peak_mismatch;
  if (rep.peak_mismatch.output >= 0) {
    rep.peak_mismatch_output =
        body.outputs[static_cast<std::size_t>(rep.peak_mismatch.output)].name;
    rep.peak_mismatch_input = body.inputs[static_cast<std::size_t>(rep.peak_mismatch.input)].name;
  }

  out.wake_delay = wake_delay_terms(aircraft, point, env, po, out.full, mid.states);
  if (options.derivative_breakdown)
    out.breakdown = derivative_breakdown(aircraft, point, env, po, mid.states, cr.residualisation,
                                         reduced_order, out.reduced, out.derivatives);

  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace heliwake::linearize
