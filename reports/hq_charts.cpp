#include "reports/hq_charts.hpp"

#include <cmath>

#include "reports/sha256.hpp"

namespace heliwake::reports {

using analysis::HqPlane;

std::shared_ptr<const HqInput> load_hq_input(const std::string& path) {
  auto in = std::make_shared<HqInput>();
  in->boundaries = analysis::load_hq_boundaries(path);  // validates (throws InputError)
  in->path = path;
  in->sha256 = sha256_file_hex(path);
  return in;
}

std::vector<HqMeasured> hq_measured(const ConfigResult& c, const analysis::HqBoundaries& b) {
  std::vector<HqMeasured> out;
  for (std::size_t i = 0; i < c.handling.size(); ++i) {
    const HandlingRecord& h = c.handling[i];
    HqMeasured m;
    m.speed_kt = h.speed_kt;
    m.plane = HqPlane::kBandwidth;
    m.handling = &h;
    m.subject = h.axis;
    m.x = h.omega_bw_rad_s;
    m.y = h.phase_delay_s;
    out.push_back(std::move(m));
    // After the last axis of a speed: the mid-term modes of the 8-state model there.
    if (i + 1 < c.handling.size() && c.handling[i + 1].speed_kt == h.speed_kt) continue;
    for (const PointRecord& p : c.points) {
      if (p.speed_kt != h.speed_kt || !p.linearized) continue;
      for (const ModeRecord& mode : p.reduced_modes) {
        if (!(mode.imag > 0) || !b.names(HqPlane::kMidTerm, mode.label)) continue;
        HqMeasured q;
        q.speed_kt = p.speed_kt;
        q.plane = HqPlane::kMidTerm;
        q.mode = &mode;
        q.subject = mode.label;
        q.x = mode.damping;
        q.y = mode.wn_rad_s;
        out.push_back(std::move(q));
      }
      break;
    }
  }
  return out;
}

std::vector<std::string> handling_qualities_columns() {
  return {"speed_kt",
          "config",
          "axis",
          "omega_180_rad_s",
          "omega_bw_phase_rad_s",
          "omega_bw_gain_rad_s",
          "omega_bw_rad_s",
          "phase_delay_s",
          "sign",
          "note"};
}

void handling_fields(CsvText& csv, const HandlingRecord& h) {
  csv.text(h.axis).number(h.omega_180_rad_s);
  csv.number(h.omega_bw_phase_rad_s).number(h.omega_bw_gain_rad_s).number(h.omega_bw_rad_s);
  csv.number(h.phase_delay_s).number(h.sign).free_text(h.note);
}

std::string handling_qualities_levels_csv(const std::vector<ConfigResult>& configs,
                                          const HqInput& hq) {
  const analysis::HqBoundaries& b = hq.boundaries;
  std::vector<std::string> columns = handling_qualities_columns();
  for (const char* c : {"criterion", "mode", "damping", "wn_rad_s", "task_class", "chart", "level"})
    columns.emplace_back(c);
  CsvText csv(columns);
  const std::vector<std::string> classes = b.task_classes();
  for (const ConfigResult& c : configs)
    for (const HqMeasured& m : hq_measured(c, b))
      for (const std::string& task_class : classes) {
        csv.number(m.speed_kt).text(c.config);
        if (const HandlingRecord* h = m.handling) {
          handling_fields(csv, *h);
          csv.text("bandwidth").empty().empty().empty();
        } else {
          for (int k = 0; k < 8; ++k) csv.empty();  // axis .. note
          csv.text("mid_term").text(m.mode->label).number(m.mode->damping);
          csv.number(m.mode->wn_rad_s);
        }
        const analysis::HqLevel level =
            analysis::hq_level(b, {m.plane, m.subject, task_class, m.speed_kt, m.x, m.y});
        csv.text(task_class);
        if (level.chart >= 0)
          csv.text(b.charts[static_cast<std::size_t>(level.chart)].name);
        else
          csv.empty();
        if (level.level > 0)
          csv.integer(level.level);
        else
          csv.empty();
        csv.end_row();
      }
  return csv.str();
}

Json hq_json(const HqInput& hq) {
  Json charts = Json::array();
  for (const analysis::HqChart& c : hq.boundaries.charts)
    charts.push_back({{"name", c.name},
                      {"source", c.source},
                      {"plane", std::string(analysis::hq_plane_name(c.plane))},
                      {c.plane == HqPlane::kBandwidth ? "axis" : "mode", c.subject},
                      {"task_class", c.task_class},
                      {"speed_from_kt", json_number(c.speed_from_kt)},
                      {"speed_below_kt", json_number(c.speed_below_kt)},
                      {"polygons", static_cast<int>(c.polygons.size())}});
  return {{"path", hq.path},
          {"sha256", hq.sha256},
          {"source", hq.boundaries.source},
          {"charts", charts}};
}

}  // namespace heliwake::reports
