#include "reports/settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"
#include "reports/json_arrays.hpp"

namespace heliwake::reports {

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

}  // namespace heliwake::reports
