#include "reports/point_record.hpp"

#include <cstddef>
#include <stdexcept>

#include "reports/names.hpp"

namespace heliwake::reports {

namespace {

Json body_triple(const model::Vec3& v) {
  return Json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

/// The keys every mode record starts with.
Json mode_start(double real, double imag, double wn_rad_s, double damping,
                const std::string& label) {
  return {{"real", json_number(real)},
          {"imag", json_number(imag)},
          {"wn_rad_s", json_number(wn_rad_s)},
          {"damping", json_number(damping)},
          {"label", label}};
}

}  // namespace

Json trim_point_record(const PointRecord& p, const TrimPointContext& c) {
  Json j;
  j["speed_kt"] = json_number(p.speed_kt);
  j["config"] = c.config;
  j["condition"] = {{"climb_deg", json_number(c.climb_deg)},
                    {"sideslip_deg", json_number(c.sideslip_deg)},
                    {"turn_rate_deg_s", json_number(c.turn_rate_deg_s)},
                    {"altitude_m", json_number(c.altitude_m)}};
  Json& act = j["wake_activation"];
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    act[model::kWakeTargetNames[static_cast<std::size_t>(k)]] =
        json_number(p.activation[static_cast<std::size_t>(k)]);
  j["converged"] = p.converged;
  j["status"] = p.status;
  j["message"] = p.message;
  j["iterations"] = p.iterations;
  j["attempts"] = p.attempts;
  j["model_evaluations"] = p.evaluations;
  j["scaled_residual"] = json_number(p.scaled_residual);
  Json& res = j["residuals"];
  res = Json::object();
  for (std::size_t k = 0; k < p.residual_names.size(); ++k)
    res[p.residual_names[k]] = json_number(k < p.residuals.size() ? p.residuals[k] : 0.0);
  j["airspeed_m_s"] = json_number(p.airspeed_m_s);
  j["density_kg_m3"] = json_number(p.density_kg_m3);
  Json& st = j["state"];
  for (int k = 0; k < model::kStateCount; ++k) st[state_name(k)] = json_number(p.x[k]);
  Json& ct = j["controls"];
  for (int k = 0; k < model::kControlCount; ++k) ct[control_name(k)] = json_number(p.u[k]);
  j["main_rotor"] = {{"thrust_n", json_number(p.main_rotor_thrust_n)},
                     {"power_w", json_number(p.main_rotor_power_w)}};
  j["tail_rotor"] = {{"thrust_n", json_number(p.tail_rotor_thrust_n)},
                     {"power_w", json_number(p.tail_rotor_power_w)}};
  j["total_power_w"] = json_number(p.total_power_w);
  Json& comps = j["components"];
  for (int k = 0; k < model::kComponentCount; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    comps[model::kComponentNames[ks]] = {{"force_n", body_triple(p.loads[ks].force_B)},
                                         {"moment_n_m", body_triple(p.loads[ks].moment_B)},
                                         {"factor", json_number(p.component_factor[ks])}};
  }
  return j;
}

Json mode_record(const ModeRecord& m) {
  Json j = mode_start(m.real, m.imag, m.wn_rad_s, m.damping, m.label);
  j["step_label"] = m.step_label;
  j["branch"] = m.branch;
  return j;
}

ModeRecord mode_from_record(const Json& j) {
  ModeRecord m;
  m.real = number_from_json(j.at("real"));
  m.imag = number_from_json(j.at("imag"));
  m.wn_rad_s = number_from_json(j.at("wn_rad_s"));
  m.damping = number_from_json(j.at("damping"));
  m.label = j.at("label").get<std::string>();
  m.step_label = j.at("step_label").get<std::string>();
  m.branch = j.at("branch").get<int>();
  return m;
}

Json mode_record(const analysis::Mode& m, const std::vector<std::string>& names) {
  Json j = mode_start(m.real, m.imag, m.wn_rad_s, m.zeta, m.label);
  Json participation = Json::object();
  for (std::size_t i = 0; i < names.size(); ++i)
    participation[names[i]] = json_number(m.participation[static_cast<Eigen::Index>(i)]);
  j["label_confidence"] = json_number(m.label_confidence);
  j["period_s"] = json_number(m.period_s);
  j["t_half_s"] = json_number(m.t_half_s);
  j["t_double_s"] = json_number(m.t_double_s);
  j["longitudinal_share"] = json_number(m.longitudinal_share);
  j["lateral_share"] = json_number(m.lateral_share);
  j["rotor_share"] = json_number(m.rotor_share);
  j["participation"] = participation;
  return j;
}

}  // namespace heliwake::reports
