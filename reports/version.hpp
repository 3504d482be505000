#pragma once
// The heliwake version that study.json and report.md record (the project's version, set by
// reports/CMakeLists.txt; app/commands.hpp kVersion matches). Layer 1 of reports/
// (docs/architecture.md): includes nothing of reports/.

#include <string>

namespace heliwake::reports {

/// The heliwake version recorded in study.json.
std::string heliwake_version();

}  // namespace heliwake::reports
