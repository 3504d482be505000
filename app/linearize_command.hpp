#pragma once
// `heliwake linearize`: trim the aircraft at one speed, linearize about the trim (full model
// without heading/position and the condensed 8-state model) and write one JSON file
// (docs/linearization.md).

#include <CLI/CLI.hpp>
#include <string>

#include "app/commands.hpp"

namespace heliwake::app {

/// Arguments of `heliwake linearize CASE --speed KT [--wake W] [--method M] [--amplitudes FILE]
/// --out FILE.json`.
struct LinearizeArgs {
  std::string case_path;
  double speed_kt = 0.0;
  std::string wake = "off";
  std::string method = "region";
  std::string amplitudes_path;  ///< empty: built-in defaults
  std::string out_path;
  double climb_deg = 0.0, sideslip_deg = 0.0, turn_rate_deg_s = 0.0;  ///< flight condition
  double altitude_m = 0.0;                                            ///< ISA pressure altitude
  bool verbose = false;
};

/// Runs the command: 0 written, 1 trim failed (message on stderr, nothing written). Throws
/// std::invalid_argument or model::InputError for bad input (exit code 2 in main).
int run_linearize(const LinearizeArgs& args);

/// Adds the `linearize` sub-command.
void register_linearize_command(CLI::App& app, Handlers& handlers);

}  // namespace heliwake::app
