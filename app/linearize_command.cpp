#include "app/linearize_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "analysis/auto_amplitudes.hpp"
#include "app/cli_util.hpp"
#include "model/case_loader.hpp"
#include "model/json_reader.hpp"

namespace heliwake::app {

namespace {

namespace sx = model::sx;
using nlohmann::ordered_json;

constexpr double kContinuationStepKt = 10.0;

/// JSON number, or "inf"/"-inf"/"nan" (JSON has no non-finite numbers; as in linear_model).
ordered_json num(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

ordered_json vec3(const model::Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

}  // namespace

trim::TrimResult trim_for_linearization(const model::Aircraft& aircraft, double speed_kt,
                                        const model::WakeActivation& activation, bool verbose,
                                        std::vector<double>& continuation_kt,
                                        const trim::FlightCondition& base) {
  continuation_kt.clear();
  for (int k = 0; k * kContinuationStepKt < speed_kt; ++k)
    continuation_kt.push_back(k * kContinuationStepKt);
  continuation_kt.push_back(speed_kt);
  std::vector<double> v_m_s;
  for (double s : continuation_kt) v_m_s.push_back(s * kKt);

  trim::Trimmer trimmer(aircraft);
  trimmer.set_verbose(verbose);
  std::vector<trim::TrimResult> sweep = trimmer.sweep(v_m_s, base, activation);
  trim::TrimResult result = sweep.back();
  if (!result.converged) {
    // Fallback: a direct solve from the momentum guess (the continuation may have wandered).
    trim::FlightCondition c = base;
    c.airspeed_m_s = v_m_s.back();
    trim::TrimResult direct = trimmer.solve(c, activation);
    if (direct.converged) return direct;
  }
  return result;
}

ordered_json linearization_json(const LinearizeArgs& args, const model::Aircraft& aircraft,
                                const trim::TrimResult& trim,
                                const std::vector<double>& continuation_kt,
                                const linearize::HelicopterLinearization& lin) {
  ordered_json j;
  j["format"] = "heliwake-linearization";
  j["format_version"] = 1;
  j["case"] = args.case_path;
  j["aircraft"] = aircraft.name;

  // Operating point: the trim and the frozen environment of the perturbation.
  ordered_json& op = j["operating_point"];
  op["speed_kt"] = args.speed_kt;
  op["airspeed_m_s"] = trim.condition.airspeed_m_s;
  op["flight_path_deg"] = trim.condition.flight_path_rad * kRad2Deg;
  op["sideslip_deg"] = trim.condition.sideslip_rad * kRad2Deg;
  op["turn_rate_deg_s"] = trim.condition.turn_rate_rad_s * kRad2Deg;
  op["altitude_m"] = trim.condition.altitude_m;
  op["wake"] = args.wake;
  ordered_json& act = op["wake_activation"];
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    act[model::kWakeTargetNames[static_cast<std::size_t>(k)]] =
        trim.activation.a[static_cast<std::size_t>(k)];
  op["density_kg_m3"] = lin.environment.density_kg_m3;
  op["wind_body_m_s"] = vec3(lin.environment.wind_B);
  ordered_json& states = op["states"];
  for (int i = 0; i < model::kStateCount; ++i)
    states[std::string(model::kStateTable[static_cast<std::size_t>(i)].name)] = trim.x[i];
  ordered_json& controls = op["controls"];
  for (int k = 0; k < model::kControlCount; ++k)
    controls[std::string(model::kControlTable[static_cast<std::size_t>(k)].name)] = trim.u[k];
  op["trim"] = {
      {"converged", trim.converged},       {"status", std::string(trim::to_string(trim.status))},
      {"iterations", trim.iterations},     {"attempts", trim.attempts},
      {"evaluations", trim.evaluations},   {"scaled_residual", num(trim.scaled_residual)},
      {"continuation_kt", continuation_kt}};

  // How the Jacobians were obtained.
  // `auto` is the region method with amplitudes from the nonlinear doublet responses.
  j["method"] =
      args.method == "auto" ? std::string("auto") : std::string(linearize::to_string(lin.method));
  j["ladder_nodes"] = lin.nodes;
  if (lin.method == linearize::Method::central)
    j["central_step_fraction"] = lin.central_step_fraction;
  j["amplitudes"] = linearize::amplitudes_to_json(lin.amplitudes);
  j["evaluations"] = lin.evaluations;
  j["fit_quality"] = {{"max_nonlinearity_index", num(lin.fit.max_nonlinearity_index)},
                      {"worst_nonlinearity_column", lin.fit.worst_nonlinearity},
                      {"max_slope_spread", num(lin.fit.max_slope_spread)},
                      {"worst_spread_column", lin.fit.worst_spread},
                      {"trim_residual", num(lin.trim_residual)}};
  j["decoupling"] = {{"removed", lin.decoupling.removed},
                     {"max_abs_column_entry", num(lin.decoupling.max_abs_column_entry)},
                     {"relative", num(lin.decoupling.relative)},
                     {"worst_row", lin.decoupling.worst_row},
                     {"worst_column", lin.decoupling.worst_column}};
  const auto& c = lin.condensation;
  j["condensation"] = {{"fast_states", c.fast},
                       {"time_scale_separation", num(c.time_scale_separation)},
                       {"condition_estimate", num(c.condition_estimate)},
                       {"frequency_mismatch",
                        {{"value", num(c.mismatch.value)},
                         {"omega_rad_s", c.mismatch.omega},
                         {"output", c.mismatch_output},
                         {"input", c.mismatch_input},
                         {"omega_max_rad_s", c.omega_max}}},
                       {"frequency_mismatch_peak_normalised",
                        {{"value", num(c.peak_mismatch.value)},
                         {"omega_rad_s", c.peak_mismatch.omega},
                         {"output", c.peak_mismatch_output},
                         {"input", c.peak_mismatch_input}}}};

  // The models and the derivative table.
  j["full_model"] = ordered_json::parse(linearize::to_json(lin.without_heading_position).dump());
  j["reduced_model"] = ordered_json::parse(linearize::to_json(lin.reduced).dump());
  ordered_json& d = j["derivatives"];
  d = ordered_json::array();
  for (const auto& der : lin.derivatives)
    d.push_back({{"name", der.name}, {"value", der.value}, {"unit", der.unit}});
  // The split of every derivative (docs/formats.md, docs/linearization.md).
  const linearize::DerivativeBreakdown& b = lin.breakdown;
  if (!b.empty()) {
    ordered_json& jb = j["derivative_breakdown"];
    jb["parts"] = b.parts;
    jb["max_sum_error"] = num(b.max_sum_error);
    jb["evaluations"] = b.evaluations;
    ordered_json& rows = jb["derivatives"];
    rows = ordered_json::array();
    for (std::size_t i = 0; i < lin.derivatives.size(); ++i) {
      ordered_json parts;
      for (std::size_t k = 0; k < b.parts.size(); ++k) parts[b.parts[k]] = b.values[i][k];
      rows.push_back({{"name", lin.derivatives[i].name},
                      {"unit", lin.derivatives[i].unit},
                      {"total", lin.derivatives[i].value},
                      {"parts", parts}});
    }
  }
  return j;
}

int run_linearize(const LinearizeArgs& args) {
  if (!(std::isfinite(args.speed_kt) && args.speed_kt >= 0.0 && args.speed_kt <= kMaxSpeedKt))
    throw std::invalid_argument("--speed: " + model::format_value(args.speed_kt) +
                                " kt is outside [0, 400]");
  if (args.out_path.empty()) throw std::invalid_argument("--out: an output file is required");
  linearize::LinearizationOptions options;
  options.derivative_breakdown = true;
  const bool automatic = args.method == "auto";
  if (automatic && !args.amplitudes_path.empty())
    throw std::invalid_argument(
        "--amplitudes cannot be combined with --method auto (auto derives them)");
  check_output_file("--out", args.out_path);
  options.method =
      automatic ? linearize::Method::region : linearize::method_from_string(args.method);
  if (!args.amplitudes_path.empty())
    options.amplitudes = linearize::load_amplitudes(args.amplitudes_path);
  const model::WakeActivation activation = parse_wake(args.wake);
  const trim::FlightCondition condition = flight_condition_option(
      args.climb_deg, args.sideslip_deg, args.turn_rate_deg_s, args.altitude_m);
  const model::Aircraft aircraft = model::load_case(args.case_path);

  std::vector<double> continuation;
  const trim::TrimResult trim = trim_for_linearization(aircraft, args.speed_kt, activation,
                                                       args.verbose, continuation, condition);
  if (!trim.converged) {
    std::cerr << "trim failed at " << args.speed_kt << " kt (" << trim::to_string(trim.status)
              << "): " << trim.message << "; nothing written\n";
    return 1;
  }
  if (automatic) options.amplitudes = analysis::auto_amplitudes(aircraft, trim);
  const linearize::HelicopterLinearization lin = linearize::linearize_trim(aircraft, trim, options);
  write_atomic(args.out_path,
               linearization_json(args, aircraft, trim, continuation, lin).dump(2) + "\n");
  std::printf(
      "linearized %s at %g kt%s (%s, wake %s): %ld evaluations, %.1f ms; separation %.3g, "
      "FR mismatch %.3g at %.3g rad/s (%s/%s), %.3g of the peak (%s/%s); written %s\n",
      aircraft.name.c_str(), args.speed_kt, altitude_text(args.altitude_m).c_str(),
      args.method.c_str(), args.wake.c_str(), lin.evaluations, lin.wall_time_s * 1e3,
      lin.condensation.time_scale_separation, lin.condensation.mismatch.value,
      lin.condensation.mismatch.omega, lin.condensation.mismatch_output.c_str(),
      lin.condensation.mismatch_input.c_str(), lin.condensation.peak_mismatch.value,
      lin.condensation.peak_mismatch_output.c_str(), lin.condensation.peak_mismatch_input.c_str(),
      args.out_path.c_str());
  return 0;
}

void register_linearize_command(CLI::App& app, Handlers& handlers) {
  auto* cmd = app.add_subcommand(
      "linearize", "Trim at one speed and linearize (full and 8-state models); writes JSON");
  auto a = std::make_shared<LinearizeArgs>();
  cmd->add_option("case", a->case_path, "Case file (JSON)")->required();
  cmd->add_option("--speed", a->speed_kt, "Airspeed (kt)")->required();
  cmd->add_option("--wake", a->wake, "Wake activation: off, all or a list of ht,vf,tr,tb,cw")
      ->capture_default_str();
  cmd->add_option("--climb-deg", a->climb_deg, "Flight-path angle (deg, climb positive)");
  cmd->add_option("--sideslip-deg", a->sideslip_deg, "Aerodynamic sideslip (deg)");
  cmd->add_option("--turn-rate-deg-s", a->turn_rate_deg_s,
                  "Heading rate of a steady turn (deg/s, right positive)");
  cmd->add_option("--altitude-m", a->altitude_m, kAltitudeHelp);
  cmd->add_option("--method", a->method, "Jacobian method: region (amplitude fit) or central")
      ->check(CLI::IsMember({"region", "central", "auto"}))
      ->capture_default_str();
  cmd->add_option("--amplitudes", a->amplitudes_path,
                  "Amplitude overrides (JSON, docs/linearization.md)");
  cmd->add_option("--out", a->out_path, "Output file (JSON)")->required();
  cmd->add_flag("--verbose", a->verbose, "Print the Ipopt iteration log on stderr");
  cmd->callback([&handlers, a] { handlers.selected = [a] { return run_linearize(*a); }; });
}

}  // namespace heliwake::app
