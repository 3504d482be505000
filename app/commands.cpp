#include "app/commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "app/analysis_commands.hpp"
#include "app/cli_util.hpp"
#include "app/linearize_command.hpp"
#include "app/study_commands.hpp"
#include "model/case_loader.hpp"
#include "model/evaluate.hpp"
#include "model/json_reader.hpp"
#include "model/point_loader.hpp"
#include "reports/point_documents.hpp"
#include "reports/study.hpp"
#include "reports/writers.hpp"
#include "trim/continuation.hpp"
#include "trim/trim.hpp"

namespace heliwake::app {

namespace {

using model::Aircraft;

void print_line(const char* name, double value, const char* unit) {
  std::printf("%s: %.6g %s\n", name, value, unit);
}

int run_check(const std::string& case_path) {
  const Aircraft ac = model::load_case(case_path);
  const auto& mr = ac.main_rotor;
  const double weight = ac.mass * ac.gravity;
  const double disc_loading = weight / mr.disc_area;
  const double vh = std::sqrt(weight / (2.0 * 1.225 * mr.disc_area));
  std::printf("case: %s (%s)\n", ac.name.c_str(), case_path.c_str());
  print_line("mass", ac.mass, "kg");
  print_line("solidity", mr.solidity, "-");
  print_line("lock_number", mr.lock_number, "-");
  print_line("lambda_beta_sq", mr.lambda_beta_sq, "-");
  print_line("stiffness_number", 8.0 * (mr.lambda_beta_sq - 1.0) / mr.lock_number, "-");
  print_line("disc_loading_n_m2", disc_loading, "N/m^2");
  print_line("hover_induced_velocity_m_s", vh, "m/s");
  print_line("tip_speed_m_s", mr.tip_speed, "m/s");
  print_line("tail_rotor_solidity", ac.tail_rotor.solidity, "-");
  print_line("tail_rotor_tip_speed_m_s", ac.tail_rotor.tip_speed, "m/s");
  return 0;
}

int run_eval(const std::string& case_path, const std::string& point_path,
             const model::PointSelector& select) {
  const Aircraft ac = model::load_case(case_path);
  const model::OperatingPoint pt = model::load_point(point_path, select);
  model::EvaluationDetail detail;
  const model::Evaluation ev =
      model::evaluate_detail(ac, pt.x, pt.u, pt.environment, pt.activation, detail);
  reports::Json out;
  out["case"] = case_path;
  out["point"] = point_path;
  out.update(reports::evaluation_record(pt.x, pt.activation, ev, detail));
  std::cout << reports::dump_json(out);
  return 0;
}

int run_trim(const std::string& case_path, const std::string& speeds_text,
             const std::string& wake_text, double climb_deg, const std::string& sideslip_text,
             double turn_rate_deg_s, double altitude_m, const std::string& out_dir, bool verbose) {
  const Aircraft ac = model::load_case(case_path);
  const std::vector<double> sweep_speeds = parse_speeds(speeds_text);
  const model::WakeActivation wake = parse_wake(wake_text);
  // Climb and turn rate checked as for linearize and study; the sideslip may be a sweep.
  const trim::FlightCondition condition =
      flight_condition_option(climb_deg, 0.0, turn_rate_deg_s, altitude_m);
  const std::vector<double> sideslips =
      parse_sweep(sideslip_text, {"--sideslip-deg", "sideslip angles", "deg", -45.0, 45.0});
  if (sweep_speeds.size() * sideslips.size() > 1000)
    throw std::invalid_argument(
        "--speeds x --sideslip-deg: " + std::to_string(sweep_speeds.size()) + " x " +
        std::to_string(sideslips.size()) + " points (at most 1000)");
  if (!out_dir.empty()) prepare_output_folder(out_dir);
  trim::Trimmer trimmer(ac);
  trimmer.set_verbose(verbose);
  // One speed sweep (with continuation along speed) per sideslip angle.
  std::vector<double> speeds, betas;
  std::vector<trim::TrimResult> results;
  for (double beta : sideslips) {
    trim::FlightCondition base = condition;
    base.sideslip_rad = beta / kRad2Deg;
    std::vector<double> v_m_s;
    for (double s : sweep_speeds) v_m_s.push_back(s * kKt);
    for (auto& r : trimmer.sweep(v_m_s, base, wake)) results.push_back(std::move(r));
    speeds.insert(speeds.end(), sweep_speeds.begin(), sweep_speeds.end());
    betas.insert(betas.end(), sweep_speeds.size(), beta);
  }

  // trim.csv and trim.json through the study's writers (one writer per file): the same
  // columns, the geometric factors and the same number format as a study's trim.csv.
  const std::string config = activation_name(wake);
  std::vector<reports::PointRecord> records;
  records.reserve(results.size());
  for (std::size_t i = 0; i < results.size(); ++i)
    records.push_back(reports::point_from_trim(ac, speeds[i], results[i]));
  std::vector<reports::TrimRow> rows;
  int failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    rows.push_back({&records[i], config, climb_deg, betas[i], turn_rate_deg_s, altitude_m});
    if (verbose)
      std::cerr << "trim " << speeds[i] << " kt"
                << (sideslips.size() > 1 ? ", sideslip " + model::format_value(betas[i]) + " deg"
                                         : std::string())
                << ": " << r.brief() << "\n";
    if (!r.converged) {
      ++failed;
      std::cerr << "trim failed at " << speeds[i] << " kt"
                << (sideslips.size() > 1 ? ", sideslip " + model::format_value(betas[i]) + " deg"
                                         : std::string())
                << " (" << trim::to_string(r.status) << "): " << r.message << "\n";
    }
  }
  const std::string csv = reports::trim_csv(rows);
  if (out_dir.empty()) {
    std::cout << csv;
  } else {
    write_atomic(std::filesystem::path(out_dir) / "trim.csv", csv);
    write_atomic(std::filesystem::path(out_dir) / "trim.json", reports::trim_json(case_path, rows));
  }
  return failed > 0 ? 1 : 0;
}

// Writes the wake geometry, per-triangle data and per-component factors of one evaluation.
int run_wake(const std::string& case_path, const std::string& point_path,
             const model::PointSelector& select, double speed_kt, bool have_speed,
             const std::string& activation_text, const std::string& out_dir) {
  const Aircraft ac = model::load_case(case_path);
  const model::WakeActivation activation = parse_wake(activation_text);
  // The point file is read (and refused) before the output folder is made.
  std::optional<model::OperatingPoint> point;
  if (!have_speed) point = model::load_point(point_path, select);
  prepare_output_folder(out_dir);
  model::State x;
  model::Controls u;
  model::Environment env;
  if (have_speed) {
    std::vector<double> continuation;
    const trim::TrimResult r =
        trim::trim_by_continuation(ac, speed_kt, activation, false, continuation);
    if (!r.converged) {
      std::cerr << "trim failed at " << speed_kt << " kt (" << trim::to_string(r.status)
                << "): " << r.message << "\n";
      return 1;
    }
    x = r.x;
    u = r.u;
    env = r.environment;
  } else {
    x = point->x;
    u = point->u;
    env = point->environment;
  }
  model::EvaluationDetail detail;
  (void)model::evaluate_detail(ac, x, u, env, activation, detail);
  const reports::WakeTables tables = reports::wake_tables(detail);
  const std::filesystem::path dir(out_dir);
  write_atomic(dir / "wake_geometry.csv", tables.geometry);
  write_atomic(dir / "wake_triangles.csv", tables.triangles);
  write_atomic(dir / "wake_components.csv", tables.components);
  return 0;
}

/// The point selector options of `eval` and `wake` (model::PointSelector).
struct PointSelectOptions {
  int index = 0;
  double speed_kt = 0, sideslip_deg = 0;
  CLI::Option *index_opt = nullptr, *speed_opt = nullptr, *sideslip_opt = nullptr;
  std::optional<double> speed_from_wake;
  bool given() const { return index_opt->count() > 0 || sideslip_opt->count() > 0; }
  model::PointSelector selector() const {
    model::PointSelector s;
    if (index_opt->count() > 0) s.index = index;
    if (speed_opt != nullptr && speed_opt->count() > 0) s.speed_kt = speed_kt;
    if (speed_from_wake) s.speed_kt = speed_from_wake;
    if (sideslip_opt->count() > 0) s.sideslip_deg = sideslip_deg;
    return s;
  }
};

void add_point_selector(CLI::App* cmd, PointSelectOptions& o, bool with_speed) {
  o.index_opt =
      cmd->add_option("--index", o.index, "The point of a trim.json to use, by index (0 = first)");
  if (with_speed)
    o.speed_opt = cmd->add_option("--speed", o.speed_kt, "The trim.json point of this speed (kt)");
  o.sideslip_opt = cmd->add_option(
      "--sideslip-deg", o.sideslip_deg,
      "With --speed: the trim.json point of this sideslip (deg), where several share the speed");
}

}  // namespace

void register_commands(CLI::App& app, Handlers& handlers) {
  register_linearize_command(app, handlers);
  register_analysis_commands(app, handlers);
  register_study_commands(app, handlers);
  {
    auto* cmd = app.add_subcommand("check", "Validate a case file and print derived constants");
    auto path = std::make_shared<std::string>();
    cmd->add_option("case", *path, "Case file (JSON)")->required();
    cmd->callback([&handlers, path] { handlers.selected = [path] { return run_check(*path); }; });
  }
  {
    auto* cmd = app.add_subcommand("eval", "Evaluate the model once at a point; JSON on stdout");
    auto path = std::make_shared<std::string>();
    auto point = std::make_shared<std::string>();
    auto select = std::make_shared<PointSelectOptions>();
    cmd->add_option("case", *path, "Case file (JSON)")->required();
    cmd->add_option("--point", *point,
                    "Point file (JSON): a point file, trim.json or linear_models/*.json")
        ->required();
    add_point_selector(cmd, *select, true);
    cmd->callback([&handlers, path, point, select] {
      handlers.selected = [path, point, select] {
        return run_eval(*path, *point, select->selector());
      };
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "wake", "Wake geometry and influence factors at a point or a trimmed speed");
    struct Args {
      std::string path, point, activation = "all", out;
      double speed = 0;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("case", a->path, "Case file (JSON)")->required();
    auto* point = cmd->add_option(
        "--point", a->point, "Point file (JSON): a point file, trim.json or linear_models/*.json");
    auto* speed = cmd->add_option("--speed", a->speed,
                                  "Trim at this speed (kt) first; with --point: select the "
                                  "trim.json point of this speed")
                      ->check(number_in(0.0, 400.0));
    auto select = std::make_shared<PointSelectOptions>();
    add_point_selector(cmd, *select, false);
    cmd->add_option("--activation", a->activation, "Wake activation: all, off or ht,vf,tr,tb,cw")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "Output folder")->required();
    cmd->callback([&handlers, a, speed, point, select] {
      if (speed->count() == 0 && point->count() == 0)
        throw CLI::RequiredError("--point or --speed");
      if (point->count() == 0 && select->given())
        throw CLI::ValidationError("--index, --sideslip-deg", "select a point of --point");
      const bool trim_first = point->count() == 0;
      if (!trim_first && speed->count() > 0) select->speed_from_wake = a->speed;
      handlers.selected = [a, trim_first, select] {
        return run_wake(a->path, a->point, select->selector(), a->speed, trim_first, a->activation,
                        a->out);
      };
    });
  }
  {
    auto* cmd = app.add_subcommand("trim", "Trim over a speed sweep (Ipopt); writes trim.csv");
    struct Args {
      std::string path, speeds = "0:140:10", wake = "off", out, sideslip = "0";
      double climb = 0, turn_rate = 0, altitude = 0;
      bool verbose = false;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("case", a->path, "Case file (JSON)")->required();
    cmd->add_option("--speeds", a->speeds, "Speeds in kt: A:B:STEP or a comma list")
        ->capture_default_str();
    cmd->add_option("--wake", a->wake, "Wake activation: off, all or a list of ht,vf,tr,tb,cw")
        ->capture_default_str();
    cmd->add_option("--climb-deg", a->climb, "Flight-path angle (deg, climb positive)");
    cmd->add_option("--sideslip-deg", a->sideslip,
                    "Sideslip angle (deg), or a sweep A:B:STEP / comma list: one speed sweep each")
        ->capture_default_str();
    cmd->add_option("--turn-rate-deg-s", a->turn_rate,
                    "Heading rate of a steady turn (deg/s, right positive)");
    cmd->add_option("--altitude-m", a->altitude, kAltitudeHelp);
    cmd->add_option("--out", a->out, "Output folder (default: CSV on stdout)");
    cmd->add_flag("--verbose", a->verbose,
                  "Print the Ipopt iteration log and a one-line summary per point on stderr");
    cmd->callback([&handlers, a] {
      handlers.selected = [a] {
        return run_trim(a->path, a->speeds, a->wake, a->climb, a->sideslip, a->turn_rate,
                        a->altitude, a->out, a->verbose);
      };
    });
  }
}

}  // namespace heliwake::app
