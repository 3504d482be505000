#pragma once
// Shards (docs/scaling.md): `study --shard K/N` computes a deterministic subset of the
// configurations into a shard folder with a shard.json, and `merge` assembles shard folders into
// a study folder byte-identical to the single run (timing.json apart). Layer 8 of reports/
// (docs/architecture.md): includes settings and records; its source the folder assembly
// (reports/folder.hpp) and run_timing.hpp, not the driver (reports/runner.hpp).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "reports/format.hpp"
#include "reports/records.hpp"
#include "reports/settings.hpp"

namespace heliwake::reports {

/// The configurations of shard K of N: those whose position in `configs` (canonical order) is
/// congruent to K - 1 modulo N. Throws std::invalid_argument unless 1 <= K <= N.
std::vector<std::string> shard_configs(const std::vector<std::string>& configs, int k, int n);

/// Parses "K/N"; throws std::invalid_argument.
std::pair<int, int> parse_shard(const std::string& text);

/// The contents of a shard folder's shard.json: format tag, K of N, its configurations, the case
/// and the settings.
Json shard_json(const StudySettings& settings, const CaseInfo& info, int k, int n,
                const std::vector<std::string>& configs);

/// Merges shard folders into `out` (configs/*.json copied byte for byte, then assemble_study):
/// the result is byte-identical to the single run (timing.json apart). Throws
/// std::invalid_argument if the shards disagree (case, settings), overlap or miss a
/// configuration. Returns the number of failed points. `hq_boundaries`: as StudyRequest's.
int merge_shards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out,
                 bool figures, bool quiet, const std::string& hq_boundaries = {});

}  // namespace heliwake::reports
