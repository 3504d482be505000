#pragma once
// The JSON documents of the single-point commands, built here once for the CLI and the Python
// module alike (issue 22: one result model, app/ only parses, calls and prints):
//   - the linearization document of `heliwake linearize --out` (docs/linearization.md §7) and
//     of heliwake.Linearization.to_json() in Python;
//   - the evaluation document of `heliwake eval` and of heliwake.evaluate() in Python.
// Numbers are json_number (non-finite values as the strings "inf", "-inf", "nan"); the text is
// dump_json's (reports/format.hpp), shortest round-trip numbers, deterministic.

#include <string>
#include <vector>

#include "linearize/helicopter.hpp"
#include "model/evaluate.hpp"
#include "reports/format.hpp"
#include "trim/trim.hpp"

namespace heliwake::reports {

/// What a linearization document says of how it was asked for, besides the trim and the result.
struct LinearizationRequest {
  std::string case_path;  ///< as given
  double speed_kt = 0.0;
  std::string wake = "off";             ///< the --wake text
  std::string method = "region";        ///< as requested: "region", "central" or "auto"
  std::vector<double> continuation_kt;  ///< the speeds trimmed on the way (trim_by_continuation)
};

/// The document of `heliwake linearize`: format tag, the operating point (trim, frozen
/// environment, activation), how the Jacobians were obtained (method, amplitudes, fit quality,
/// decoupling, condensation diagnostics), the full and reduced models (linear_model_record), the
/// Padfield derivatives and their breakdown.
Json linearization_document(const LinearizationRequest& request, const model::Aircraft& aircraft,
                            const trim::TrimResult& trim,
                            const linearize::HelicopterLinearization& lin);

/// The document of `heliwake eval` without its "case" and "point" keys: state derivative, loads
/// of every component, rotor summaries, inflow, density and the wake geometry with every target's
/// geometric factor (`x` and `activation` are the evaluated state and wake activation).
Json evaluation_record(const model::State& x, const model::WakeActivation& activation,
                       const model::Evaluation& ev, const model::EvaluationDetail& detail);

}  // namespace heliwake::reports
