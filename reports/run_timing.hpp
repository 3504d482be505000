#pragma once
// The timing of a study run, for timing.json only (docs/formats.md §2.14; never in any other
// file): wall and CPU seconds per configuration and per unit of work, and the host. Layer 8 of
// reports/ (docs/architecture.md): includes units.hpp (and the records it holds).

#include <map>
#include <string>

#include "reports/format.hpp"
#include "reports/records.hpp"
#include "reports/settings.hpp"
#include "reports/units.hpp"

namespace heliwake::reports {

/// Wall and CPU time (user + system) of one configuration (its units summed).
struct ConfigTime {
  double wall_s = 0, cpu_s = 0;
};

struct ComputeTimes {
  std::map<std::string, ConfigTime> configs;
  Json units = Json::object();  ///< unit name -> {wall_s, cpu_s}
  /// Worker mode: each configuration as parsed from its units' files, i.e. exactly what reading
  /// back configs/<config>.json gives (the exchange format round-trips), so the assembly need
  /// not parse the files again.
  std::map<std::string, ConfigResult> results;
};

/// CPU time (user + system) of this process so far, s.
double own_cpu_seconds();

/// Adds a unit's wall and CPU time to its configuration's and records it under unit_name.
void record_time(ComputeTimes& times, const StudySettings& s, const Unit& u, double wall,
                 double cpu);

/// The machine (host name, system, release, machine, hardware threads) for timing.json.
Json host_json();

}  // namespace heliwake::reports
