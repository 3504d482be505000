#pragma once
// JSON objects that both linear_models/<speed>kt_<config>.json (reports/writers.cpp) and
// study.json (reports/folder.cpp) contain, defined once (unity builds). Internal to reports/.
// Layer 5 of reports/ (docs/architecture.md), with the tables: includes records.hpp and
// settings.hpp only.

#include <cstddef>
#include <string>

#include "reports/format.hpp"
#include "reports/records.hpp"
#include "reports/settings.hpp"

namespace heliwake::reports {

/// {name: value} of a state vector (`states`) or a control vector, names as in the state table.
Json named(const double* v, std::size_t n, bool states);
/// The scalar diagnostics of a linearization under their file names.
Json linearization_summary(const LinearizationSummary& s);
/// {target: activation} of configuration `config` (config_activation).
Json activation_json(const std::string& config);

}  // namespace heliwake::reports
