#include "reports/result_json.hpp"

#include "reports/names.hpp"

namespace heliwake::reports {

Json named(const double* v, std::size_t n, bool states) {
  Json j = Json::object();
  for (std::size_t i = 0; i < n; ++i)
    j[states ? state_name(static_cast<int>(i)) : control_name(static_cast<int>(i))] =
        json_number(v[i]);
  return j;
}

Json linearization_summary(const LinearizationSummary& s) {
  return {{"time_scale_separation", json_number(s.time_scale_separation)},
          {"condition_estimate", json_number(s.condition_estimate)},
          {"frequency_mismatch", json_number(s.mismatch)},
          {"frequency_mismatch_omega_rad_s", json_number(s.mismatch_omega_rad_s)},
          {"frequency_mismatch_output", s.mismatch_output},
          {"frequency_mismatch_input", s.mismatch_input},
          {"frequency_mismatch_peak_normalised", json_number(s.peak_mismatch)},
          {"max_nonlinearity_index", json_number(s.max_nonlinearity_index)},
          {"worst_nonlinearity_column", s.worst_nonlinearity},
          {"max_slope_spread", json_number(s.max_slope_spread)},
          {"worst_spread_column", s.worst_spread},
          {"trim_residual", json_number(s.trim_residual)},
          {"decoupling_relative", json_number(s.decoupling_relative)},
          {"evaluations", s.evaluations}};
}

Json activation_json(const std::string& config) {
  const model::WakeActivation a = config_activation(config);
  Json j = Json::object();
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    j[model::kWakeTargetNames[static_cast<std::size_t>(k)]] =
        json_number(a.a[static_cast<std::size_t>(k)]);
  return j;
}

}  // namespace heliwake::reports
