#pragma once
// configs/<config>.json, the exchange format of a study (docs/formats.md §2.12): one
// configuration's records (reports/records.hpp) with the settings and the case they were computed
// from, numbers in shortest round-trip form so that reading a file back gives the records bitwise.
// Every table, figure and the report are assembled from these files (reports/folder.hpp), in a
// single run, with worker processes and in a merge of shards alike. Layer 4 of reports/
// (docs/architecture.md): includes records.hpp and settings.hpp only.

#include <filesystem>
#include <string>

#include "reports/format.hpp"
#include "reports/records.hpp"
#include "reports/settings.hpp"

namespace heliwake::reports {

/// The contents of `configs/<config>.json`: format tag, settings, case, the result.
Json config_to_json(const ConfigResult& r, const StudySettings& settings, const CaseInfo& info);
/// Inverse of config_to_json (throws std::invalid_argument / nlohmann exceptions on bad input).
ConfigResult config_from_json(const Json& j);

/// configs/<config>.json in the study folder `dir`.
std::filesystem::path config_file(const std::filesystem::path& dir, const std::string& config);

}  // namespace heliwake::reports
