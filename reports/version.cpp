#include "reports/version.hpp"

#ifndef HELIWAKE_VERSION
#define HELIWAKE_VERSION "unknown"
#endif

namespace heliwake::reports {

std::string heliwake_version() { return HELIWAKE_VERSION; }

}  // namespace heliwake::reports
