#include "reports/units.hpp"

#include <algorithm>

#include "reports/stderr_line.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;

}  // namespace

std::string unit_name(const StudySettings& s, const Unit& u) {
  return u.locus < 0 ? u.config + "/sweep"
                     : u.config + "/locus_" +
                           speed_text(s.detail_speeds_kt[static_cast<std::size_t>(u.locus)]) + "kt";
}

fs::path unit_file(const fs::path& dir, const Unit& u) {
  return dir / "configs" /
         (u.config + (u.locus < 0 ? std::string(".sweep") : ".locus" + std::to_string(u.locus)) +
          ".cbor");
}

std::string unit_bytes(const Json& j) {
  std::string bytes;
  Json::to_cbor(j, bytes);
  return bytes;
}

std::vector<Unit> plan_units(const StudySettings& s, const std::vector<std::string>& configs) {
  std::vector<Unit> units;
  const bool doublets = std::find(s.sweep_speeds_kt.begin(), s.sweep_speeds_kt.end(),
                                  s.doublet_speed_kt) != s.sweep_speeds_kt.end();
  for (const auto& c : configs) {
    const bool on = c != "off";
    const double weight = (c == "tr" || c == "all") ? 1.4 : 1.0;
    const double point = (on ? 0.012 : 0.008) * weight;
    const double doublet = (on ? 0.05 : 0.035) * weight;
    units.push_back({c, -1,
                     point * static_cast<double>(s.sweep_speeds_kt.size()) +
                         (doublets ? doublet * model::kControlCount : 0.0)});
    if (!on) continue;
    for (std::size_t k = 0; k < s.detail_speeds_kt.size(); ++k)
      units.push_back({c, static_cast<int>(k), point * (s.locus_steps + 2)});
  }
  std::stable_sort(units.begin(), units.end(),
                   [](const Unit& a, const Unit& b) { return a.cost > b.cost; });
  return units;
}

Progress progress_of(bool quiet) {
  return quiet ? Progress{} : Progress{[](const std::string& s) { say_line(s); }};
}

ConfigResult compute_unit(const model::Aircraft& aircraft, const StudySettings& settings,
                          const Unit& u, const std::vector<trim::TrimResult>& start,
                          const Progress& progress) {
  if (u.locus < 0) return run_config_sweep(aircraft, settings, u.config, progress);
  ConfigResult r;
  r.config = u.config;
  r.loci.emplace_back();
  r.stability.emplace_back();
  run_config_locus(aircraft, settings, u.config, static_cast<std::size_t>(u.locus), start,
                   r.loci.back(), r.stability.back());
  if (progress) progress(unit_name(settings, u) + " done");
  return r;
}

ConfigResult combine_parts(ConfigResult sweep, std::vector<ConfigResult> loci) {
  for (auto& l : loci) {
    for (auto& x : l.loci) sweep.loci.push_back(std::move(x));
    for (auto& x : l.stability) sweep.stability.push_back(std::move(x));
  }
  return sweep;
}

}  // namespace heliwake::reports
