#pragma once
// `heliwake analyse` (modes, frequency and doublet responses of one trimmed point) and
// `heliwake simulate` (a doublet response, nonlinear and linear, as CSV); docs/analysis.md §6.

#include <CLI/CLI.hpp>
#include <string>

#include "analysis/helicopter_analysis.hpp"
#include "app/commands.hpp"

namespace heliwake::app {

/// `heliwake analyse CASE --speed KT [--wake W] [--bode-matrix] [--no-nonlinear] [--out FILE]`.
struct AnalyseArgs {
  std::string case_path;
  double speed_kt = 0.0;
  double altitude_m = 0.0;  ///< ISA pressure altitude
  std::string wake = "off";
  std::string out_path;  ///< empty: table on stdout only
  bool bode_matrix = false;
  bool no_nonlinear = false;
  bool verbose = false;
};

/// `heliwake simulate CASE --speed KT --input col|lat|lon|ped --doublet AMP_DEG,WIDTH_S
/// --duration S [--start S] [--dt S] [--wake W] --out FILE.csv`.
struct SimulateArgs {
  std::string case_path;
  double speed_kt = 0.0;
  double altitude_m = 0.0;  ///< ISA pressure altitude
  std::string input;        ///< col, lat, lon, ped
  std::string doublet;      ///< "AMP_DEG,WIDTH_S"
  double duration_s = 10.0;
  double start_s = 1.0;
  double dt_s = 0.01;
  std::string wake = "off";
  std::string out_path;
  bool verbose = false;
};

/// The control index of an input name: col -> theta0, lon -> theta1s, lat -> theta1c,
/// ped -> theta0_tr.  Throws std::invalid_argument naming the accepted names.
int control_from_input_name(const std::string& name);

/// The MATLAB-`damp`-like table of a modal analysis (one row per eigenvalue, both members of a
/// pair): eigenvalue, damping, natural frequency (rad/s), time to half (or double) amplitude,
/// label (confidence).
std::string damp_table(const analysis::ModalAnalysis& modes);

/// Runs the commands: 0 done, 1 trim (or the nonlinear integration) failed; throws
/// std::invalid_argument / model::InputError for bad input (exit code 2 in main).
int run_analyse(const AnalyseArgs& args);
int run_simulate(const SimulateArgs& args);

/// Adds the `analyse` and `simulate` sub-commands.
void register_analysis_commands(CLI::App& app, Handlers& handlers);

}  // namespace heliwake::app
