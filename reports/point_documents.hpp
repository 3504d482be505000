#pragma once
// The JSON documents of the single-point commands, built here once for the CLI and the Python
// module alike (issue 22: one result model, app/ only parses, calls and prints):
//   - the linearization document of `heliwake linearize --out` (docs/linearization.md §7) and
//     of heliwake.Linearization.to_json() in Python;
//   - the evaluation document of `heliwake eval` and of heliwake.evaluate() in Python;
//   - the analysis document of `heliwake analyse --out`, with the one record of a mode.
// Numbers are json_number (non-finite values as the strings "inf", "-inf", "nan"); the text is
// dump_json's (reports/format.hpp), shortest round-trip numbers, deterministic.

#include <string>
#include <vector>

#include "analysis/chirp.hpp"
#include "analysis/helicopter_analysis.hpp"
#include "analysis/modes.hpp"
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

/// The three tables of `heliwake wake --out DIR` for one evaluation (docs/wake.md §4): the wake
/// stations (xz view), every target's triangles or chords (xy view) and every target's factor and
/// induced velocity. Numbers in the shortest round-trip form (CsvText).
struct WakeTables {
  std::string geometry;    ///< wake_geometry.csv
  std::string triangles;   ///< wake_triangles.csv
  std::string components;  ///< wake_components.csv
};
WakeTables wake_tables(const model::EvaluationDetail& detail);

/// The time history of `heliwake simulate` (docs/analysis.md §6, docs/formats.md §6): `time_s`,
/// the 22 nonlinear states, the 4 controls (deg; control `input` carries `input_signal`, rad,
/// deviation from trim, one value per sample) and the linear prediction of every state the
/// linear run has (`*_linear`); absolute values (trim + deviation) in display units. Rows are the
/// nonlinear run's (fewer than `t` if it failed).
std::string time_history_csv(const trim::TrimResult& trim, const std::vector<double>& t,
                             const Eigen::MatrixXd& nonlinear, const Eigen::MatrixXd& linear,
                             int input, const Eigen::VectorXd& input_signal);

/// `*_bode.csv` of `heliwake simulate --chirp` (docs/formats.md §6): per output and frequency
/// the model's Bode, the identified nonlinear and linear responses (phase on the branch nearest
/// the model's), their errors and whether the point is well excited.
std::string chirp_bode_csv(const analysis::ChirpResponse& response, int input);

/// A state's column name with its display unit (analysis::display_unit): "p" -> "p_deg_s",
/// "u" -> "u_m_s", "theta" -> "theta_deg", "lambda0" -> "lambda0".
std::string display_column_name(int state);

/// What an analysis document says of how it was asked for.
struct AnalysisRequest {
  std::string case_path;
  double speed_kt = 0.0;
  std::string wake = "off";
};

/// The document of `heliwake analyse --out` (docs/analysis.md §6): operating point, modal
/// scaling, the modes of both models, the frequency responses and the doublets.
Json analysis_document(const AnalysisRequest& request, const model::Aircraft& aircraft,
                       const trim::TrimResult& trim, const analysis::PointAnalysis& analysis);

}  // namespace heliwake::reports
