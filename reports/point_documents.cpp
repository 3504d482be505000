#include "reports/point_documents.hpp"

#include "model/units.hpp"
#include "reports/linear_record.hpp"

namespace heliwake::reports {

namespace {

Json body_vector(const model::Vec3& v) {
  return Json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

Json number_list(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}

}  // namespace

Json linearization_document(const LinearizationRequest& request, const model::Aircraft& aircraft,
                            const trim::TrimResult& trim,
                            const linearize::HelicopterLinearization& lin) {
  Json j;
  j["format"] = "heliwake-linearization";
  j["format_version"] = 1;
  j["case"] = request.case_path;
  j["aircraft"] = aircraft.name;

  // Operating point: the trim and the frozen environment of the perturbation.
  Json& op = j["operating_point"];
  op["speed_kt"] = json_number(request.speed_kt);
  op["airspeed_m_s"] = json_number(trim.condition.airspeed_m_s);
  op["flight_path_deg"] = json_number(trim.condition.flight_path_rad * kRad2Deg);
  op["sideslip_deg"] = json_number(trim.condition.sideslip_rad * kRad2Deg);
  op["turn_rate_deg_s"] = json_number(trim.condition.turn_rate_rad_s * kRad2Deg);
  op["altitude_m"] = json_number(trim.condition.altitude_m);
  op["wake"] = request.wake;
  Json& act = op["wake_activation"];
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    act[model::kWakeTargetNames[static_cast<std::size_t>(k)]] =
        json_number(trim.activation.a[static_cast<std::size_t>(k)]);
  op["density_kg_m3"] = json_number(lin.environment.density_kg_m3);
  op["wind_body_m_s"] = body_vector(lin.environment.wind_B);
  Json& states = op["states"];
  for (int i = 0; i < model::kStateCount; ++i)
    states[std::string(model::kStateTable[static_cast<std::size_t>(i)].name)] =
        json_number(trim.x[i]);
  Json& controls = op["controls"];
  for (int k = 0; k < model::kControlCount; ++k)
    controls[std::string(model::kControlTable[static_cast<std::size_t>(k)].name)] =
        json_number(trim.u[k]);
  op["trim"] = {{"converged", trim.converged},
                {"status", std::string(trim::to_string(trim.status))},
                {"iterations", trim.iterations},
                {"attempts", trim.attempts},
                {"evaluations", trim.evaluations},
                {"scaled_residual", json_number(trim.scaled_residual)},
                {"continuation_kt", number_list(request.continuation_kt)}};

  // How the Jacobians were obtained.
  // `auto` is the region method with amplitudes from the nonlinear doublet responses.
  j["method"] = request.method == "auto" ? std::string("auto")
                                         : std::string(linearize::to_string(lin.method));
  j["ladder_nodes"] = lin.nodes;
  if (lin.method == linearize::Method::central)
    j["central_step_fraction"] = json_number(lin.central_step_fraction);
  j["amplitudes"] = amplitudes_record(lin.amplitudes);
  j["evaluations"] = lin.evaluations;
  j["fit_quality"] = {{"max_nonlinearity_index", json_number(lin.fit.max_nonlinearity_index)},
                      {"worst_nonlinearity_column", lin.fit.worst_nonlinearity},
                      {"max_slope_spread", json_number(lin.fit.max_slope_spread)},
                      {"worst_spread_column", lin.fit.worst_spread},
                      {"trim_residual", json_number(lin.trim_residual)}};
  j["decoupling"] = {{"removed", lin.decoupling.removed},
                     {"max_abs_column_entry", json_number(lin.decoupling.max_abs_column_entry)},
                     {"relative", json_number(lin.decoupling.relative)},
                     {"worst_row", lin.decoupling.worst_row},
                     {"worst_column", lin.decoupling.worst_column}};
  const auto& c = lin.condensation;
  j["condensation"] = {{"fast_states", c.fast},
                       {"time_scale_separation", json_number(c.time_scale_separation)},
                       {"condition_estimate", json_number(c.condition_estimate)},
                       {"frequency_mismatch",
                        {{"value", json_number(c.mismatch.value)},
                         {"omega_rad_s", json_number(c.mismatch.omega)},
                         {"output", c.mismatch_output},
                         {"input", c.mismatch_input},
                         {"omega_max_rad_s", json_number(c.omega_max)}}},
                       {"frequency_mismatch_peak_normalised",
                        {{"value", json_number(c.peak_mismatch.value)},
                         {"omega_rad_s", json_number(c.peak_mismatch.omega)},
                         {"output", c.peak_mismatch_output},
                         {"input", c.peak_mismatch_input}}}};

  // The models and the derivative table.
  j["full_model"] = linear_model_record(lin.without_heading_position);
  j["reduced_model"] = linear_model_record(lin.reduced);
  Json& d = j["derivatives"];
  d = Json::array();
  for (const auto& der : lin.derivatives)
    d.push_back({{"name", der.name}, {"value", json_number(der.value)}, {"unit", der.unit}});
  // The split of every derivative (docs/formats.md, docs/linearization.md).
  const linearize::DerivativeBreakdown& b = lin.breakdown;
  if (!b.empty()) {
    Json& jb = j["derivative_breakdown"];
    jb["parts"] = b.parts;
    jb["max_sum_error"] = json_number(b.max_sum_error);
    jb["evaluations"] = b.evaluations;
    Json& rows = jb["derivatives"];
    rows = Json::array();
    for (std::size_t i = 0; i < lin.derivatives.size(); ++i) {
      Json parts = Json::object();
      for (std::size_t k = 0; k < b.parts.size(); ++k)
        parts[b.parts[k]] = json_number(b.values[i][k]);
      rows.push_back({{"name", lin.derivatives[i].name},
                      {"unit", lin.derivatives[i].unit},
                      {"total", json_number(lin.derivatives[i].value)},
                      {"parts", parts}});
    }
  }
  return j;
}

Json evaluation_record(const model::State& x, const model::WakeActivation& activation,
                       const model::Evaluation& ev, const model::EvaluationDetail& detail) {
  Json out;
  Json& xd = out["state_derivative"];
  for (int i = 0; i < model::kStateCount; ++i) {
    const auto& info = model::kStateTable[static_cast<std::size_t>(i)];
    xd[std::string(info.name) + "_dot"] = json_number(ev.x_dot[i]);
  }
  Json& comps = out["components"];
  for (int c = 0; c < model::kComponentCount; ++c) {
    const auto& r = ev.components[static_cast<std::size_t>(c)];
    comps[model::kComponentNames[static_cast<std::size_t>(c)]] = {
        {"force_n", body_vector(r.loads.force_B)},
        {"moment_n_m", body_vector(r.loads.moment_B)},
        {"factor", json_number(r.factor)},
        {"induced_velocity_m_s", body_vector(r.induced_B)}};
  }
  out["gravity_force_n"] = body_vector(ev.gravity.force_B);
  out["total_force_n"] = body_vector(ev.total.force_B);
  out["total_moment_n_m"] = body_vector(ev.total.moment_B);
  const auto rotor = [](const model::RotorSummary& s) {
    return Json{{"thrust_n", json_number(s.thrust_n)},
                {"torque_n_m", json_number(s.torque_nm)},
                {"power_w", json_number(s.power_w)},
                {"ct", json_number(s.ct)},
                {"mu", json_number(s.mu)},
                {"mu_z", json_number(s.mu_z)},
                {"skew_deg", json_number(s.skew_rad * kRad2Deg)},
                {"tpp_normal_body", body_vector(s.tpp_normal_B)}};
  };
  out["main_rotor"] = rotor(ev.main_rotor);
  out["tail_rotor"] = rotor(ev.tail_rotor);
  out["total_power_w"] = json_number(ev.total_power_w);
  namespace sx = model::sx;
  out["inflow"] = {{"lambda0", json_number(x[sx::lambda0])},
                   {"lambda1c", json_number(x[sx::lambda1c])},
                   {"lambda1s", json_number(x[sx::lambda1s])},
                   {"lambda0_tr", json_number(x[sx::lambda0_tr])},
                   {"v_total", json_number(ev.main_rotor.v_total)},
                   {"v_mass", json_number(ev.main_rotor.v_mass)}};
  out["density_kg_m3"] = json_number(ev.density);
  // Wake geometry (TPP axes: x aft, y right, z up) and the geometric factors of every target,
  // whatever the activation (the loads above use the activation).
  Json& wake = out["wake"];
  Json& stations = wake["stations"];
  stations = Json::array();
  for (int i = 0; i < detail.wake.count; ++i) {
    const auto& st = detail.wake.stations[static_cast<std::size_t>(i)];
    stations.push_back({{"depth_m", json_number(st.depth)},
                        {"x_mid_m", json_number(st.x_mid)},
                        {"y_mid_m", json_number(st.y_mid)},
                        {"radius_m", json_number(st.radius)},
                        {"vi_m_s", json_number(st.v_i)},
                        {"chi_deg", json_number(st.chi * kRad2Deg)}});
  }
  for (int k = 0; k < model::kWakeTargetCount; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    wake["targets"][model::kWakeTargetNames[ks]] = {
        {"factor", json_number(detail.factor[ks])},
        {"activation", json_number(activation.a[ks])},
        {"triangles", detail.triangles[ks].size()},
        {"induced_velocity_m_s", body_vector(detail.induced_B[ks])}};
  }
  return out;
}

}  // namespace heliwake::reports
