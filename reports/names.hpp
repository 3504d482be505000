#pragma once
// Names of the model's states and controls as std::string (study.cpp, records.cpp, writers.cpp,
// result_json.cpp, folder.cpp).

#include <cstddef>
#include <string>

#include "model/state.hpp"

namespace heliwake::reports {

/// Name of state i (model::sx) in model::kStateTable.
inline std::string state_name(int i) {
  return std::string(model::kStateTable[static_cast<std::size_t>(i)].name);
}
/// Name of control i (model::cu) in model::kControlTable.
inline std::string control_name(int i) {
  return std::string(model::kControlTable[static_cast<std::size_t>(i)].name);
}

}  // namespace heliwake::reports
