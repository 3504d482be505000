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
#include "reports/format.hpp"
#include "reports/linear_record.hpp"
#include "reports/point_documents.hpp"
#include "trim/continuation.hpp"

namespace heliwake::app {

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
    options.amplitudes = reports::load_amplitudes(args.amplitudes_path);
  const model::WakeActivation activation = parse_wake(args.wake);
  const trim::FlightCondition condition = flight_condition_option(
      args.climb_deg, args.sideslip_deg, args.turn_rate_deg_s, args.altitude_m);
  const model::Aircraft aircraft = model::load_case(args.case_path);

  reports::LinearizationRequest request{args.case_path, args.speed_kt, args.wake, args.method, {}};
  const trim::TrimResult trim = trim::trim_by_continuation(
      aircraft, args.speed_kt, activation, args.verbose, request.continuation_kt, condition);
  if (!trim.converged) {
    std::cerr << "trim failed at " << args.speed_kt << " kt (" << trim::to_string(trim.status)
              << "): " << trim.message << "; nothing written\n";
    return 1;
  }
  if (automatic) options.amplitudes = analysis::auto_amplitudes(aircraft, trim);
  const linearize::HelicopterLinearization lin = linearize::linearize_trim(aircraft, trim, options);
  write_atomic(args.out_path,
               reports::dump_json(reports::linearization_document(request, aircraft, trim, lin)));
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
