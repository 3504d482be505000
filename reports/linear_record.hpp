#pragma once
// The one JSON record of a linear model and of a set of perturbation amplitudes (issue 22: one
// schema per record, one number formatter, no JSON below reports/). Every file that holds a
// linear model writes it through linear_model_record: `heliwake linearize --out`, a study's
// configs/<config>.json and its linear_models/<speed>kt_<config>.json, and the Python module;
// every reader goes through linear_model_from_record.
//
// Numbers are json_number (reports/format.hpp): finite values exactly (the files are written by
// dump_json, shortest round-trip text), non-finite ones as the strings "inf", "-inf", "nan".

#include <nlohmann/json.hpp>
#include <string>

#include "linearize/helicopter.hpp"
#include "linearize/linear_model.hpp"
#include "reports/format.hpp"

namespace heliwake::reports {

/// The record of a linear model (docs/formats.md §3):
///   {"dimensions": {"states", "inputs", "outputs"}, "method", "ladder_nodes",
///    "state_names", "state_units", "input_names", "input_units", "output_names", "output_units",
///    "x0", "u0", "A", "B", "C", "D", "state_amplitudes", "input_amplitudes",
///    "state_fits", "input_fits": [{"amplitude", "nonlinearity_index", "slope_spread"}]}
/// Matrices are arrays of rows. An empty layout, amplitude or fit list is written as []. Validates
/// the model first (std::invalid_argument).
Json linear_model_record(const linearize::LinearModel& model);

/// Inverse of linear_model_record, bitwise (dump_json's numbers round-trip). Throws
/// std::invalid_argument naming `what` and the key on a missing key, a wrong type or a shape that
/// contradicts "dimensions"; the layouts are rebuilt from the names (Layout::from_names), so a
/// name of the state or control table gets that row's kind.
linearize::LinearModel linear_model_from_record(const Json& record,
                                                const std::string& what = "linear model");

/// The key of a kind in an amplitudes file, with its unit: "angle_deg", "rate_deg_s",
/// "velocity_m_s", "position_m", "flap_deg", "flap_rate_deg_s", "inflow", "control_deg".
std::string kind_key(model::VariableKind kind);
/// The key of a variable in an amplitudes file: its name with the file unit, angles in degrees:
/// "u_m_s", "p_deg_s", "theta_deg", "x_m", "beta1c_dot_deg_s", "lambda0", "theta0_deg".
std::string amplitude_key(const model::VariableInfo& info);

/// The amplitudes as an amplitudes file gives them, in file units (degrees, m/s, m):
///   {"kinds": {KIND_KEY: value, ...all 8}, "variables": {VAR_KEY: value, ...all 26}}
/// with the keys of linearize::kind_key and linearize::amplitude_key; readable by
/// amplitudes_from_record, which returns the same amplitudes to rounding of the unit factors.
Json amplitudes_record(const linearize::Amplitudes& amplitudes);

/// Reads amplitude overrides {"kinds": {...}, "variables": {...}} (both optional). Precedence:
/// variable > kind > built-in default. Every value must be a finite number in (0, limit] with a
/// per-kind limit that catches unit slips (angle 30 deg, rate 100 deg/s, velocity 20 m/s,
/// position 1000 m, flap 10 deg, flap rate 500 deg/s, inflow 0.05, control 5 deg). Unknown or
/// duplicate keys are errors. Throws model::InputError listing every violation as
/// "<file>: <path> = <value>: <rule>".
linearize::Amplitudes amplitudes_from_record(const nlohmann::json& doc, const std::string& file);
/// The same from a file (model::read_json_file: a missing or malformed file is an InputError).
linearize::Amplitudes load_amplitudes(const std::string& path);

}  // namespace heliwake::reports
