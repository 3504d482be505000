#include "app/analysis_commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analysis/chirp.hpp"
#include "app/cli_util.hpp"
#include "app/linearize_command.hpp"
#include "model/case_loader.hpp"
#include "model/json_reader.hpp"
#include "reports/format.hpp"
#include "reports/names.hpp"
#include "reports/point_documents.hpp"
#include "trim/continuation.hpp"

namespace heliwake::app {

namespace {

void check_speed(double speed_kt) {
  if (!(std::isfinite(speed_kt) && speed_kt >= 0.0 && speed_kt <= kMaxSpeedKt))
    throw std::invalid_argument("--speed: " + model::format_value(speed_kt) +
                                " kt is outside [0, 400]");
}

std::string control_name(int k) { return reports::control_name(k); }

/// Trim (continuation from hover, as `linearize`) and linearize with the default options.
struct TrimmedPoint {
  model::Aircraft aircraft;
  trim::TrimResult trim;
  linearize::HelicopterLinearization lin;
};

/// Returns false (message on stderr) if the trim fails.
bool trim_and_linearize(const std::string& case_path, double speed_kt, double altitude_m,
                        const std::string& wake, bool verbose, TrimmedPoint& point) {
  const model::WakeActivation activation = parse_wake(wake);
  const trim::FlightCondition condition = flight_condition_option(0.0, 0.0, 0.0, altitude_m);
  point.aircraft = model::load_case(case_path);
  std::vector<double> continuation;
  point.trim = trim::trim_by_continuation(point.aircraft, speed_kt, activation, verbose,
                                          continuation, condition);
  if (!point.trim.converged) {
    std::cerr << "trim failed at " << speed_kt << " kt (" << trim::to_string(point.trim.status)
              << "): " << point.trim.message << "; nothing written\n";
    return false;
  }
  point.lin = linearize::linearize_trim(point.aircraft, point.trim);
  return true;
}

/// "%.4e" with the sign column kept for positive numbers.
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "% .4e", v);
  return buf;
}

}  // namespace

int control_from_input_name(const std::string& name) {
  if (name == "col") return model::cu::theta0;
  if (name == "lon") return model::cu::theta1s;
  if (name == "lat") return model::cu::theta1c;
  if (name == "ped") return model::cu::theta0_tr;
  throw std::invalid_argument("--input: '" + name + "' is not one of col, lat, lon, ped");
}

std::string damp_table(const analysis::ModalAnalysis& modes) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "  %-28s %11s %14s %22s   %s\n", "Eigenvalue (1/s)", "Damping",
                "Freq. (rad/s)", "t_half/t_double (s)", "Label (confidence)");
  os << line;
  for (const analysis::Mode& m : modes.modes) {
    std::string eig = sci(m.real);
    if (m.is_complex())
      eig += (m.imag >= 0.0 ? " + " : " - ") + sci(std::abs(m.imag)).substr(1) + "i";
    std::string time = "-";
    if (m.real < 0.0)
      time = sci(m.t_half_s) + " (half)";
    else if (m.real > 0.0)
      time = sci(m.t_double_s) + " (double)";
    char label[96];
    std::snprintf(label, sizeof label, "%s (%.2f)", m.label.c_str(), m.label_confidence);
    std::snprintf(line, sizeof line, "  %-28s %11s %14s %22s   %s\n", eig.c_str(),
                  sci(m.zeta).c_str(), sci(m.wn_rad_s).c_str(), time.c_str(), label);
    os << line;
  }
  return os.str();
}

int run_analyse(const AnalyseArgs& args) {
  check_speed(args.speed_kt);
  if (!args.out_path.empty()) check_output_file("--out", args.out_path);
  TrimmedPoint point;
  if (!trim_and_linearize(args.case_path, args.speed_kt, args.altitude_m, args.wake, args.verbose,
                          point))
    return 1;
  analysis::AnalysisOptions options;
  options.frequency_response_matrix = args.bode_matrix;
  options.nonlinear = !args.no_nonlinear;
  const analysis::PointAnalysis a =
      analysis::analyse_point(point.aircraft, point.trim, point.lin, options);

  std::printf("%s at %g kt%s, wake %s (trim %s, %d iterations)\n\n", point.aircraft.name.c_str(),
              args.speed_kt, altitude_text(args.altitude_m).c_str(), args.wake.c_str(),
              std::string(trim::to_string(point.trim.status)).c_str(), point.trim.iterations);
  std::printf("Condensed 8-state model {phi theta p q r u v w}:\n%s\n",
              damp_table(a.reduced_modes).c_str());
  std::printf("18-state model (body, flap, inflow):\n%s", damp_table(a.full_modes).c_str());
  bool nonlinear_ok = true;
  if (!args.no_nonlinear) {
    std::printf(
        "\nDoublets (%g deg, %g s per side): normalised RMS error, nonlinear vs linear, "
        "on-axis output\n",
        options.doublet_amplitude_rad * kRad2Deg, options.doublet_width_s);
    for (const analysis::DoubletResponse& d : a.doublets) {
      const int output = analysis::on_axis_output(d.doublet.input);
      Eigen::Index col = 0;
      for (std::size_t k = 0; k < d.outputs.size(); ++k)
        if (d.outputs[k] == output) col = static_cast<Eigen::Index>(k);
      std::printf("  %-9s -> %-2s %.4f%s\n", control_name(d.doublet.input).c_str(),
                  model::kStateTable[static_cast<std::size_t>(output)].name.data(),
                  d.normalised_rms_error[col], d.nonlinear_ok ? "" : "  (nonlinear run failed)");
      nonlinear_ok = nonlinear_ok && d.nonlinear_ok;
    }
  }
  if (!args.out_path.empty()) {
    write_atomic(args.out_path,
                 reports::dump_json(reports::analysis_document(
                     {args.case_path, args.speed_kt, args.wake}, point.aircraft, point.trim, a)));
    std::printf("\nwritten %s\n", args.out_path.c_str());
  }
  return nonlinear_ok ? 0 : 1;
}

int run_simulate(const SimulateArgs& args) {
  check_speed(args.speed_kt);
  if (args.out_path.empty()) throw std::invalid_argument("--out: an output file is required");
  const int input = control_from_input_name(args.input);
  // Bounds before any allocation: the response has duration / dt rows of every state.
  constexpr double kMaxDuration = 3600.0, kMinDt = 1e-4, kMaxDt = 1.0, kMaxSamples = 1e6;
  if (!(args.duration_s > 0.0 && args.duration_s <= kMaxDuration))
    throw std::invalid_argument("--duration: " + model::format_value(args.duration_s) +
                                " s must be in (0, 3600]");
  if (!(args.dt_s >= kMinDt && args.dt_s <= kMaxDt && args.duration_s / args.dt_s <= kMaxSamples))
    throw std::invalid_argument("--dt: " + model::format_value(args.dt_s) +
                                " s must be in [1e-4, 1] and give at most 1000000 samples");
  // --doublet AMP_DEG,WIDTH_S
  double amplitude_deg = 0.0, width_s = 0.0;
  {
    const std::size_t comma = args.doublet.find(',');
    bool ok = comma != std::string::npos;
    try {
      std::size_t used = 0;
      if (ok) amplitude_deg = std::stod(args.doublet.substr(0, comma), &used);
      ok = ok && used == comma;
      const std::string rest = ok ? args.doublet.substr(comma + 1) : std::string();
      if (ok) width_s = std::stod(rest, &used);
      ok = ok && used == rest.size();
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok || !std::isfinite(amplitude_deg) || std::abs(amplitude_deg) > 20.0 ||
        !(width_s > 0.0 && std::isfinite(width_s)))
      throw std::invalid_argument("--doublet: '" + args.doublet +
                                  "' must be AMP_DEG,WIDTH_S with |AMP_DEG| <= 20 and WIDTH_S > 0");
  }
  if (!(args.start_s >= 0.0 && args.start_s < args.duration_s))
    throw std::invalid_argument("--start: " + model::format_value(args.start_s) +
                                " s must be >= 0 and before --duration");
  check_output_file("--out", args.out_path);
  const analysis::Doublet doublet{input, amplitude_deg / kRad2Deg, width_s, args.start_s};
  if (!(args.dt_s > 0.0) || !doublet.switch_times_on_grid(args.dt_s))
    throw std::invalid_argument("--doublet/--start: the switch times must be multiples of --dt " +
                                model::format_value(args.dt_s) + " s");

  TrimmedPoint point;
  if (!trim_and_linearize(args.case_path, args.speed_kt, args.altitude_m, args.wake, args.verbose,
                          point))
    return 1;
  std::vector<int> states(model::kStateCount);
  for (int i = 0; i < model::kStateCount; ++i) states[static_cast<std::size_t>(i)] = i;
  const analysis::DoubletResponse d =
      analysis::doublet_response(point.aircraft, point.trim, point.lin.without_heading_position,
                                 doublet, args.duration_s, args.dt_s, true, states);

  // Time history: the 22 nonlinear states, the 4 controls, the 18-state linear prediction.
  const Eigen::Index rows = d.nonlinear.rows();
  Eigen::VectorXd signal(rows);
  for (Eigen::Index k = 0; k < rows; ++k)
    signal[k] = doublet.input_vector(d.t[static_cast<std::size_t>(k)], model::kControlCount)[input];
  write_atomic(args.out_path,
               reports::time_history_csv(point.trim, d.t, d.nonlinear, d.linear, input, signal));
  const int output = analysis::on_axis_output(input);
  std::printf(
      "simulated %s at %g kt%s, wake %s: %s doublet %g deg, %g s per side, %g s; "
      "normalised RMS error of %s (nonlinear vs linear) %.4f; written %s\n",
      point.aircraft.name.c_str(), args.speed_kt, altitude_text(args.altitude_m).c_str(),
      args.wake.c_str(), args.input.c_str(), amplitude_deg, width_s, args.duration_s,
      model::kStateTable[static_cast<std::size_t>(output)].name.data(),
      d.normalised_rms_error[output], args.out_path.c_str());
  if (!d.nonlinear_ok) {
    std::cerr << "nonlinear integration failed at t = "
              << (d.t.empty() ? 0.0
                              : d.t[static_cast<std::size_t>(std::max<Eigen::Index>(rows - 1, 0))])
              << " s: " << d.nonlinear_message << " (rows written up to there)\n";
    return 1;
  }
  return 0;
}

namespace {

/// `simulate --chirp`: the sweep's own options (SimulateArgs holds the shared ones).
struct ChirpArgs {
  std::string chirp;  ///< "F0,F1,T": rad/s, rad/s, s
  double amplitude_deg = 0.5;
  double fade_s = 0.0;
  bool fade_given = false;      ///< --fade on the command line (else min(2 s, T / 4))
  std::string bode_out;         ///< empty: --out with "_bode" before the extension
  bool duration_given = false;  ///< --duration on the command line (else start + T + 5 s)
};

/// "sim.csv" -> "sim_bode.csv", "out/run" -> "out/run_bode.csv".
std::string default_bode_path(const std::string& out) {
  std::filesystem::path p(out);
  const std::string ext = p.has_extension() ? p.extension().string() : std::string(".csv");
  p.replace_extension();
  return p.string() + "_bode" + ext;
}

/// Parses "F0,F1,T" (three numbers); throws naming the option and the rule.
analysis::Chirp parse_chirp(const std::string& text) {
  const std::string rule =
      "' must be F0,F1,T (start and end frequency in rad/s, sweep duration in s)";
  std::vector<double> v;
  std::size_t at = 0;
  bool ok = true;
  while (ok && v.size() < 4) {
    const std::size_t comma = text.find(',', at);
    const std::string field =
        text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    try {
      std::size_t used = 0;
      v.push_back(std::stod(field, &used));
      ok = used == field.size() && !field.empty();
    } catch (const std::exception&) {
      ok = false;
    }
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (!ok || v.size() != 3) throw std::invalid_argument("--chirp: '" + text + rule);
  analysis::Chirp c;
  c.omega_start_rad_s = v[0];
  c.omega_end_rad_s = v[1];
  c.duration_s = v[2];
  if (!(std::isfinite(v[0]) && v[0] > 0.0))
    throw std::invalid_argument("--chirp: F0 = " + model::format_value(v[0]) +
                                " rad/s must be > 0");
  if (!(std::isfinite(v[1]) && v[1] > v[0]))
    throw std::invalid_argument("--chirp: F1 = " + model::format_value(v[1]) +
                                " rad/s must be above F0 = " + model::format_value(v[0]) +
                                " rad/s");
  if (!(v[1] <= analysis::Chirp::kMaxOmega_rad_s))
    throw std::invalid_argument("--chirp: F1 = " + model::format_value(v[1]) +
                                " rad/s must be <= 1000 rad/s");
  if (!(std::isfinite(v[2]) && v[2] > 0.0 && v[2] <= analysis::Chirp::kMaxDuration_s))
    throw std::invalid_argument("--chirp: T = " + model::format_value(v[2]) +
                                " s must be in (0, 3600]");
  return c;
}

int run_simulate_chirp(const SimulateArgs& args, const ChirpArgs& c) {
  check_speed(args.speed_kt);
  if (args.out_path.empty()) throw std::invalid_argument("--out: an output file is required");
  const int input = control_from_input_name(args.input);
  analysis::Chirp chirp = parse_chirp(c.chirp);
  chirp.input = input;
  constexpr double kMinDt = 1e-4, kMaxDt = 1.0, kMaxSamples = 1e6;
  if (!(args.dt_s >= kMinDt && args.dt_s <= kMaxDt))
    throw std::invalid_argument("--dt: " + model::format_value(args.dt_s) +
                                " s must be in [1e-4, 1] and give at most 1000000 samples");
  const double w_max = 2.0 * std::numbers::pi / (10.0 * args.dt_s);
  if (chirp.omega_end_rad_s > w_max)
    throw std::invalid_argument("--chirp: F1 = " + model::format_value(chirp.omega_end_rad_s) +
                                " rad/s must be <= 2 pi / (10 dt) = " + model::format_value(w_max) +
                                " rad/s (10 samples per period at --dt " +
                                model::format_value(args.dt_s) + " s)");
  if (!(std::isfinite(c.amplitude_deg) && c.amplitude_deg != 0.0 &&
        std::abs(c.amplitude_deg) <= 20.0))
    throw std::invalid_argument("--amplitude: " + model::format_value(c.amplitude_deg) +
                                " deg must be non-zero with |AMP| <= 20");
  chirp.amplitude = c.amplitude_deg / kRad2Deg;
  chirp.fade_s = c.fade_given ? c.fade_s : std::min(2.0, 0.25 * chirp.duration_s);
  if (!(std::isfinite(chirp.fade_s) && chirp.fade_s >= 0.0 &&
        chirp.fade_s <= 0.5 * chirp.duration_s))
    throw std::invalid_argument(
        "--fade: " + model::format_value(c.fade_s) +
        " s must be in [0, T / 2 = " + model::format_value(0.5 * chirp.duration_s) + "]");
  if (!(std::isfinite(args.start_s) && args.start_s >= 0.0 && args.start_s <= 3600.0))
    throw std::invalid_argument("--start: " + model::format_value(args.start_s) +
                                " s must be in [0, 3600]");
  chirp.start_s = args.start_s;
  analysis::ChirpOptions options;
  options.dt_s = args.dt_s;
  const double sweep_end = chirp.start_s + chirp.duration_s;
  options.duration_s = c.duration_given ? args.duration_s : sweep_end + 5.0;
  if (c.duration_given && !(std::isfinite(args.duration_s) && args.duration_s >= sweep_end - 1e-9 &&
                            args.duration_s <= 7200.0))
    throw std::invalid_argument("--duration: " + model::format_value(args.duration_s) +
                                " s must cover the sweep (>= --start + T = " +
                                model::format_value(sweep_end) + " s) and be <= 7200");
  if (options.duration_s / args.dt_s > kMaxSamples)
    throw std::invalid_argument("--dt: " + model::format_value(args.dt_s) +
                                " s must be in [1e-4, 1] and give at most 1000000 samples");
  {
    // Resolution: segments of half the record hold two periods only above 4 pi / segment.
    const int n = static_cast<int>(std::floor(options.duration_s / args.dt_s + 1e-9)) + 1;
    const int l = n >= 32 ? analysis::welch_segment_samples(n, args.dt_s, options.welch) : 0;
    const double lowest =
        l > 0 ? 4.0 * std::numbers::pi / (l * args.dt_s) : std::numeric_limits<double>::infinity();
    if (!(lowest < chirp.omega_end_rad_s))
      throw std::invalid_argument(
          "--chirp: a record of " + model::format_value(options.duration_s) +
          " s identifies only above " + model::format_value(lowest) +
          " rad/s (two periods in half the record), not below F1 = " +
          model::format_value(chirp.omega_end_rad_s) + " rad/s: lengthen T or --duration");
  }
  chirp.validate();
  const std::string bode_path = c.bode_out.empty() ? default_bode_path(args.out_path) : c.bode_out;
  check_output_file("--out", args.out_path);
  check_output_file("--bode-out", bode_path);

  TrimmedPoint point;
  if (!trim_and_linearize(args.case_path, args.speed_kt, args.altitude_m, args.wake, args.verbose,
                          point))
    return 1;
  const analysis::ChirpResponse r = analysis::chirp_response(
      point.aircraft, point.trim, point.lin.without_heading_position, chirp, options);

  // Time history (as the doublet's) and the identified frequency response.
  const Eigen::Index rows = r.nonlinear.rows();
  write_atomic(args.out_path,
               reports::time_history_csv(point.trim, r.t, r.nonlinear, r.linear, input, r.input));
  write_atomic(bode_path, reports::chirp_bode_csv(r, input));

  const int output = analysis::on_axis_output(input);
  const std::string out_name(model::kStateTable[static_cast<std::size_t>(output)].name);
  for (const analysis::ChirpChannel& ch : r.channels) {
    if (ch.output != output) continue;
    std::printf(
        "simulated %s at %g kt%s, wake %s: %s sweep %g -> %g rad/s in %g s, %g deg; identified "
        "%s/%s on %d frequencies %g-%g rad/s (Hann, %d segments of %g s, overlap >= %g)\n"
        "  nonlinear vs 18-state model where coherence >= %g (%d points): max %.3f dB, %.3f deg\n"
        "  identification alone (18-state run, %d points): max %.3f dB, %.3f deg\n"
        "written %s and %s\n",
        point.aircraft.name.c_str(), args.speed_kt, altitude_text(args.altitude_m).c_str(),
        args.wake.c_str(), args.input.c_str(), chirp.omega_start_rad_s, chirp.omega_end_rad_s,
        chirp.duration_s, c.amplitude_deg, out_name.c_str(), control_name(input).c_str(),
        static_cast<int>(r.omega_rad_s.size()), r.omega_rad_s[0],
        r.omega_rad_s[r.omega_rad_s.size() - 1], ch.linear.segments, ch.linear.segment_s,
        options.welch.overlap, options.coherence_threshold, ch.nonlinear_error.points,
        ch.nonlinear_error.max_magnitude_db, ch.nonlinear_error.max_phase_deg,
        ch.linear_error.points, ch.linear_error.max_magnitude_db, ch.linear_error.max_phase_deg,
        args.out_path.c_str(), bode_path.c_str());
  }
  if (!r.nonlinear_ok) {
    std::cerr << "nonlinear integration failed at t = "
              << (rows > 0 ? r.t[static_cast<std::size_t>(rows - 1)] : 0.0)
              << " s: " << r.nonlinear_message
              << " (rows written up to there; no identification)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void register_analysis_commands(CLI::App& app, Handlers& handlers) {
  {
    auto* cmd =
        app.add_subcommand("analyse",
                           "Trim, linearize and analyse one point: modes table, optional JSON with "
                           "modes, frequency and doublet responses");
    auto a = std::make_shared<AnalyseArgs>();
    cmd->add_option("case", a->case_path, "Case file (JSON)")->required();
    cmd->add_option("--speed", a->speed_kt, "Airspeed (kt), level flight")->required();
    cmd->add_option("--altitude-m", a->altitude_m, kAltitudeHelp);
    cmd->add_option("--wake", a->wake, "Wake activation: off, all or a list of ht,vf,tr,tb,cw")
        ->capture_default_str();
    cmd->add_option("--out", a->out_path, "Output file (JSON)");
    cmd->add_flag("--bode-matrix", a->bode_matrix,
                  "Frequency responses of p, q, r, w to all four controls (default: on-axis)");
    cmd->add_flag("--no-nonlinear", a->no_nonlinear, "Skip the nonlinear doublet simulations");
    cmd->add_flag("--verbose", a->verbose, "Print the Ipopt iteration log on stderr");
    cmd->callback([&handlers, a] { handlers.selected = [a] { return run_analyse(*a); }; });
  }
  {
    auto* cmd = app.add_subcommand(
        "simulate",
        "Doublet or frequency-sweep response from trim: nonlinear (CVODE) and 18-state linear; CSV "
        "(a sweep also: identified frequency response vs the linear Bode)");
    auto a = std::make_shared<SimulateArgs>();
    cmd->add_option("case", a->case_path, "Case file (JSON)")->required();
    cmd->add_option("--speed", a->speed_kt, "Airspeed (kt), level flight")->required();
    cmd->add_option("--altitude-m", a->altitude_m, kAltitudeHelp);
    cmd->add_option("--input", a->input, "Control: col, lat, lon or ped")
        ->required()
        ->check(CLI::IsMember({"col", "lat", "lon", "ped"}));
    auto c = std::make_shared<ChirpArgs>();
    auto* doublet =
        cmd->add_option("--doublet", a->doublet, "AMP_DEG,WIDTH_S (amplitude, width of each half)");
    auto* chirp = cmd->add_option(
        "--chirp", c->chirp,
        "F0,F1,T: logarithmic frequency sweep from F0 to F1 (rad/s) in T s, instead of a doublet; "
        "also writes the identified frequency response (docs/frequency_sweeps.md)");
    chirp->excludes(doublet);
    cmd->add_option("--amplitude", c->amplitude_deg, "Sweep amplitude (deg), with --chirp")
        ->capture_default_str()
        ->needs(chirp);
    auto* fade = cmd->add_option("--fade", c->fade_s,
                                 "Sweep taper at each end (s), with --chirp; default min(2, T/4)")
                     ->needs(chirp);
    cmd->add_option("--bode-out", c->bode_out,
                    "Identified frequency response vs the linear model (CSV), with --chirp; "
                    "default: --out with _bode before the extension")
        ->needs(chirp);
    auto* duration = cmd->add_option(
        "--duration", a->duration_s,
        "Simulated time (s); required with --doublet, default --start + T + 5 with --chirp");
    cmd->add_option("--start", a->start_s, "Doublet start (s)")->capture_default_str();
    cmd->add_option("--dt", a->dt_s, "Output step (s); switch times must be multiples")
        ->capture_default_str();
    cmd->add_option("--wake", a->wake, "Wake activation: off, all or a list of ht,vf,tr,tb,cw")
        ->capture_default_str();
    cmd->add_option("--out", a->out_path, "Output file (CSV)")->required();
    cmd->add_flag("--verbose", a->verbose, "Print the Ipopt iteration log on stderr");
    cmd->callback([&handlers, a, c, doublet, chirp, duration, fade] {
      if (doublet->count() == 0 && chirp->count() == 0)
        throw CLI::RequiredError("--doublet or --chirp");
      if (doublet->count() > 0 && duration->count() == 0) throw CLI::RequiredError("--duration");
      c->duration_given = duration->count() > 0;
      c->fade_given = fade->count() > 0;
      if (chirp->count() > 0)
        handlers.selected = [a, c] { return run_simulate_chirp(*a, *c); };
      else
        handlers.selected = [a] { return run_simulate(*a); };
    });
  }
}

}  // namespace heliwake::app
