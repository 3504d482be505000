#pragma once
// The worker protocol of `study --jobs N` (docs/scaling.md). Worker processes, not threads:
// MUMPS inside Debian's Ipopt 3.11 is not thread-safe and trim/square_solver.cpp serialises every
// Ipopt solve behind one process-wide lock, so threads would not run trims in parallel. The
// workers are forked once, after the case is loaded; the parent hands out units
// (reports/units.hpp) longest first over a socket pair, a worker computes one, writes it to
// configs/<config>.<unit>.cbor atomically, reports back and gets the next (each worker computes
// the loci's start trims itself on first need: locus_start_trims, bitwise the "off" sweep's);
// the parent hands the worker its next unit before it reads the finished unit's file, and when
// the last unit of a configuration is in it combines them into configs/<config>.json (exactly as
// run_config would) and removes the unit files. The result does not depend on the number of
// workers. On SIGINT/SIGTERM the parent forwards SIGTERM to running workers, each worker
// discards the unit in flight and exits; files already written stay complete. Layer 8 of
// reports/ (docs/architecture.md): includes units.hpp and run_timing.hpp.

#include <filesystem>
#include <string>
#include <vector>

#include "reports/run_timing.hpp"
#include "reports/units.hpp"

namespace heliwake::reports {

/// Runs the units of `configs` on `jobs` forked worker processes, longest first, each worker
/// taking the next unit when it is done with one (units are independent, so which worker computes
/// which does not matter); a configuration's file is written (by the parent, from the unit
/// files) as soon as its last unit is done.
ComputeTimes run_workers(const model::Aircraft& aircraft, const StudySettings& settings,
                         const CaseInfo& info, const std::vector<std::string>& configs,
                         const std::filesystem::path& dir, int jobs, bool quiet);

}  // namespace heliwake::reports
