#include "reports/interference_compare.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "model/case_loader.hpp"
#include "model/units.hpp"
#include "reports/config_json.hpp"
#include "reports/figures.hpp"
#include "reports/files.hpp"
#include "reports/interrupt.hpp"
#include "reports/stderr_line.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;
namespace sx = model::sx;

constexpr const char* kCsvFile = "interference_comparison.csv";
constexpr const char* kMdFile = "interference_comparison.md";
constexpr const char* kFigure = "interference_loads";

using Values = std::array<double, 3>;  ///< per model, kInterferenceModels order

const PointRecord* point_at(const ConfigResult* c, double speed_kt) {
  if (c == nullptr) return nullptr;
  for (const auto& p : c->points)
    if (p.speed_kt == speed_kt) return &p;
  return nullptr;
}

/// A quantity of a trimmed point (display units), NaN if the trim failed.
struct TrimQuantity {
  const char* name;
  const char* unit;
  std::function<double(const PointRecord&)> value;
};

const std::vector<TrimQuantity>& trim_quantities() {
  static const std::vector<TrimQuantity> q = [] {
    std::vector<TrimQuantity> v;
    v.push_back({"converged", "", [](const PointRecord& p) { return p.converged ? 1.0 : 0.0; }});
    const std::array<const char*, model::kControlCount> controls{"theta0_deg", "theta1s_deg",
                                                                 "theta1c_deg", "theta0_tr_deg"};
    for (int k = 0; k < model::kControlCount; ++k)
      v.push_back({controls[static_cast<std::size_t>(k)], "deg",
                   [k](const PointRecord& p) { return p.u[k] * kRad2Deg; }});
    auto state = [&v](const char* name, const char* unit, int index, double factor) {
      v.push_back(
          {name, unit, [index, factor](const PointRecord& p) { return p.x[index] * factor; }});
    };
    state("phi_deg", "deg", sx::phi, kRad2Deg);
    state("theta_deg", "deg", sx::theta, kRad2Deg);
    state("u_m_s", "m/s", sx::u, 1.0);
    state("v_m_s", "m/s", sx::v, 1.0);
    state("w_m_s", "m/s", sx::w, 1.0);
    state("beta0_deg", "deg", sx::beta0, kRad2Deg);
    state("beta1c_deg", "deg", sx::beta1c, kRad2Deg);
    state("beta1s_deg", "deg", sx::beta1s, kRad2Deg);
    state("lambda0", "", sx::lambda0, 1.0);
    v.push_back(
        {"power_kw", "kW", [](const PointRecord& p) { return p.main_rotor_power_w / 1000.0; }});
    for (int k = 0; k < model::kWakeTargetCount; ++k) {
      static const std::array<const char*, model::kWakeTargetCount> names{"f_ht", "f_vf", "f_tr",
                                                                          "f_tb", "f_cw"};
      v.push_back({names[static_cast<std::size_t>(k)], "",
                   [k](const PointRecord& p) { return p.factor[static_cast<std::size_t>(k)]; }});
    }
    return v;
  }();
  return q;
}

constexpr std::array<const char*, 6> kLoadNames{"fx_n", "fy_n", "fz_n", "l_nm", "m_nm", "n_nm"};
constexpr std::array<const char*, 6> kLoadUnits{"N", "N", "N", "N m", "N m", "N m"};

double load_value(const model::Loads& l, std::size_t k) {
  return k < 3 ? l.force_B[static_cast<Eigen::Index>(k)]
               : l.moment_B[static_cast<Eigen::Index>(k - 3)];
}

/// The 8-state modes of a linearized point, a conjugate pair once (its upper member), in the
/// point's order (ascending wn).
std::vector<const ModeRecord*> upper_modes(const PointRecord* p) {
  std::vector<const ModeRecord*> out;
  if (p == nullptr || !p->linearized) return out;
  for (const auto& m : p->reduced_modes)
    if (m.imag >= 0) out.push_back(&m);
  return out;
}

/// Relative distance of two eigenvalues, |la - lb| / (|la| + |lb| + 0.1 rad/s) (as `compare`).
double mode_distance(const ModeRecord& a, const ModeRecord& b) {
  return std::hypot(a.real - b.real, a.imag - b.imag) /
         (std::hypot(a.real, a.imag) + std::hypot(b.real, b.imag) + 0.1);
}
// Matching thresholds on mode_distance: a mode of the same tracked label is the same mode unless
// it moved by more than half its size; across labels (a mode whose tracked label changed under
// another model, e.g. a spiral pole tracked as coupled_oscillation) only if it moved by less than
// a quarter, well below the spacing of the Bo105's 8-state poles.
constexpr double kSameLabelMatch = 0.5, kOtherLabelMatch = 0.25;

/// One compared mode: its item name and each model's matched eigenvalue (nullptr: none).
struct ModeItem {
  std::string item;
  std::string label;  ///< the label of the mode that founded the item
  std::array<const ModeRecord*, 3> m{};
};

/// The modes of three models at one point matched into items: the paper's modes first (item =
/// label, the n-th of a label `<label>_<n>`); then each other model's modes are assigned to the
/// items still without one of that model, first among equal labels (distance <= kSameLabelMatch)
/// then across labels (<= kOtherLabelMatch), closest pairs first; a mode left over founds a new
/// item. Deterministic: ties keep the order of items and modes.
std::vector<ModeItem> match_modes(const std::array<const PointRecord*, 3>& p) {
  std::vector<ModeItem> items;
  std::map<std::string, int> count;
  auto found = [&](std::size_t k, const ModeRecord* m) {
    const int n = ++count[m->label];
    ModeItem it{n == 1 ? m->label : m->label + "_" + std::to_string(n), m->label, {}};
    it.m[k] = m;
    items.push_back(it);
  };
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<const ModeRecord*> modes = upper_modes(p[k]);
    std::vector<bool> used(modes.size(), false);
    for (const bool same_label : {true, false}) {
      struct Pair {
        double distance;
        std::size_t item, mode;
      };
      std::vector<Pair> pairs;
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (items[i].m[k] != nullptr) continue;
        const ModeRecord* ref = nullptr;  // the item's first model's eigenvalue
        for (const ModeRecord* r : items[i].m)
          if (ref == nullptr && r != nullptr) ref = r;
        for (std::size_t j = 0; j < modes.size(); ++j) {
          if (used[j] || (same_label != (modes[j]->label == items[i].label))) continue;
          const double dist = mode_distance(*ref, *modes[j]);
          if (dist <= (same_label ? kSameLabelMatch : kOtherLabelMatch))
            pairs.push_back({dist, i, j});
        }
      }
      std::stable_sort(pairs.begin(), pairs.end(),
                       [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
      for (const Pair& q : pairs)
        if (!used[q.mode] && items[q.item].m[k] == nullptr) {
          items[q.item].m[k] = modes[q.mode];
          used[q.mode] = true;
        }
    }
    for (std::size_t j = 0; j < modes.size(); ++j)
      if (!used[j]) found(k, modes[j]);
  }
  return items;
}

/// Derivative `name` of a linearized point, NaN otherwise.
double derivative_of(const PointRecord* p, const std::string& name) {
  if (p == nullptr || !p->linearized) return kNaN;
  for (const auto& d : p->derivatives)
    if (d.name == name) return d.value;
  return kNaN;
}

/// The names and units of the derivative table (the first linearized point's), in its order.
std::vector<std::pair<std::string, std::string>> derivative_names(const InterferenceSet& set) {
  for (const auto& m : set.models)
    for (const auto& c : m.configs)
      for (const auto& p : c.points)
        if (p.linearized && !p.derivatives.empty()) {
          std::vector<std::pair<std::string, std::string>> out;
          for (const auto& d : p.derivatives) out.emplace_back(d.name, d.unit);
          return out;
        }
  return {};
}

/// One row of the comparison (the CSV's fields).
struct Row {
  double speed_kt = 0;
  std::string config, group, item, quantity, unit;
  Values v{};
};

/// A geometric influence factor: the model's own (immersed: 1), whatever the activation.
bool is_factor(const Row& r) { return r.group == "trim" && r.quantity.starts_with("f_"); }

/// Every row, in the CSV's order (docs/formats.md §8.1): configuration, speed, group (trim,
/// derivative, mode, load, load_delta), then item and quantity in their fixed orders.
std::vector<Row> comparison_rows(const InterferenceSet& set) {
  set.check_consistent();
  std::vector<Row> rows;
  const StudySettings& s = set.models[0].settings;
  const auto derivatives = derivative_names(set);
  const bool have_off = std::find(s.configs.begin(), s.configs.end(), "off") != s.configs.end();
  for (const auto& config : s.configs)
    for (double speed : s.sweep_speeds_kt) {
      std::array<const PointRecord*, 3> p{}, off{};
      for (std::size_t k = 0; k < 3; ++k) {
        p[k] = point_at(set.models[k].find(config), speed);
        off[k] = point_at(set.models[k].find("off"), speed);
      }
      auto add = [&](const std::string& group, const std::string& item, const std::string& quantity,
                     const std::string& unit, const std::function<double(std::size_t)>& value) {
        Row r{speed, config, group, item, quantity, unit, {}};
        for (std::size_t k = 0; k < 3; ++k) r.v[k] = value(k);
        rows.push_back(std::move(r));
      };
      // Trim.
      for (const auto& q : trim_quantities())
        add("trim", "", q.name, q.unit, [&](std::size_t k) {
          if (p[k] == nullptr) return kNaN;
          if (std::string_view(q.name) == "converged") return q.value(*p[k]);
          return p[k]->converged ? q.value(*p[k]) : kNaN;
        });
      // Padfield derivatives of the 8-state model.
      for (const auto& [name, unit] : derivatives)
        add("derivative", "", name, unit, [&](std::size_t k) { return derivative_of(p[k], name); });
      // 8-state modes matched by label and eigenvalue (match_modes).
      for (const ModeItem& it : match_modes(p)) {
        auto field = [&it](double ModeRecord::*member) {
          return
              [&it, member](std::size_t k) { return it.m[k] == nullptr ? kNaN : it.m[k]->*member; };
        };
        add("mode", it.item, "real_1_s", "1/s", field(&ModeRecord::real));
        add("mode", it.item, "imag_rad_s", "rad/s", field(&ModeRecord::imag));
        add("mode", it.item, "wn_rad_s", "rad/s", field(&ModeRecord::wn_rad_s));
        add("mode", it.item, "damping", "", field(&ModeRecord::damping));
      }
      // Component loads at the configuration's own trim, then their change from wake off.
      for (const bool delta : {false, true}) {
        if (delta && (!have_off || config == "off")) continue;
        for (int comp = 0; comp < model::kComponentCount; ++comp)
          for (std::size_t q = 0; q < kLoadNames.size(); ++q)
            add(delta ? "load_delta" : "load",
                model::kComponentNames[static_cast<std::size_t>(comp)], kLoadNames[q],
                kLoadUnits[q], [&](std::size_t k) {
                  const auto ci = static_cast<std::size_t>(comp);
                  if (p[k] == nullptr || !p[k]->converged) return kNaN;
                  if (!delta) return load_value(p[k]->loads[ci], q);
                  if (off[k] == nullptr || !off[k]->converged) return kNaN;
                  return load_value(p[k]->loads[ci], q) - load_value(off[k]->loads[ci], q);
                });
      }
    }
  return rows;
}

/// Fixed-precision text for the tables meant to be read ("-" for NaN), optionally signed; a
/// value that rounds to zero has no minus sign.
std::string compare_fixed(double v, int decimals, bool sign = false) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, sign ? "%+.*f" : "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && std::strtod(buf, nullptr) == 0.0) s = (sign ? "+" : "") + s.substr(1);
  return s;
}

/// "paper (helisim - paper, immersed - paper)".
std::string cell(const Values& v, int decimals) {
  return compare_fixed(v[0], decimals) + " (" + compare_fixed(v[1] - v[0], decimals, true) + ", " +
         compare_fixed(v[2] - v[0], decimals, true) + ")";
}

/// The figure: horizontal-tail Z-force change and theta1s of configuration `config` vs speed,
/// one series per model (the paper's Figures 12-15 side by side with a reference model).
Figure loads_figure(const InterferenceSet& set, const std::string& config) {
  const StudyData& d0 = set.models[0];
  const std::string title =
      "interference models: horizontal-tail Z-force change and theta1s (config " + config + ")";
  Figure f{kFigure, title, "", ""};
  const std::array<const char*, 3> colours{"#000000", "#1f77b4", "#d62728"};
  std::string s =
      "# heliwake figure: " + title + "\n# Data: " + f.name +
      ".dat (speed_kt, delta_fz_n, theta1s_deg per model; docs/formats.md §8). Render: cd "
      "figures && gnuplot " +
      f.name + ".gp\n";
  s += "if (!exists(\"outfile\")) outfile = '" + f.name + ".svg'\n";
  s += "set terminal svg size 1100,450 noenhanced font 'Arial,11' background rgb 'white'\n";
  s += "set output outfile\nset datafile separator ','\nset grid\nset key outside right top\n";
  s += "set multiplot layout 1,2 title '" + d0.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'airspeed (kt)'\n";
  const std::size_t ht = static_cast<std::size_t>(model::Component::horizontal_tail);
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<double> speed, fz, theta1s;
    const ConfigResult* c = set.models[k].find(config);
    const ConfigResult* off = set.models[k].find("off");
    for (double v : d0.settings.sweep_speeds_kt) {
      const PointRecord* p = point_at(c, v);
      const PointRecord* p0 = point_at(off, v);
      speed.push_back(v);
      const bool ok = p != nullptr && p->converged && p0 != nullptr && p0->converged;
      fz.push_back(ok ? p->loads[ht].force_B.z() - p0->loads[ht].force_B.z() : kNaN);
      theta1s.push_back(p != nullptr && p->converged ? p->u[1] * kRad2Deg : kNaN);
    }
    f.data += "# index " + std::to_string(k) + ": " + std::string(kInterferenceModels[k]) +
              " (speed_kt, delta_fz_n, theta1s_deg)\n";
    for (std::size_t i = 0; i < speed.size(); ++i)
      f.data += format_number(speed[i]) + "," + format_number(fz[i]) + "," +
                format_number(theta1s[i]) + "\n";
    f.data += "\n\n";
  }
  for (const auto& [column, label] :
       {std::pair<int, std::string>{2, "HT Z-force change, config - off (N, body z down)"},
        std::pair<int, std::string>{3, "theta1s (deg)"}}) {
    s += "set ylabel '" + label + "'\nplot ";
    for (std::size_t k = 0; k < 3; ++k)
      s += std::string(k ? ", \\\n     " : "") + "'" + f.name + ".dat' index " + std::to_string(k) +
           " using 1:" + std::to_string(column) + " with linespoints pt 7 ps 0.5 lc rgb '" +
           colours[k] + "' title '" + std::string(kInterferenceModels[k]) + "'";
    s += "\n";
  }
  s += "unset multiplot\n";
  f.script = s;
  return f;
}

/// The configuration the figure shows: `ht` if studied, else `all`; "" if neither or no `off`.
std::string figure_config(const StudySettings& s) {
  auto has = [&s](const char* c) {
    return std::find(s.configs.begin(), s.configs.end(), c) != s.configs.end();
  };
  if (!has("off")) return "";
  return has("ht") ? "ht" : has("all") ? "all" : "";
}

}  // namespace

StudyData read_study_results(const fs::path& dir) {
  const fs::path file = dir / "study.json";
  Json j;
  try {
    j = Json::parse(read_text(file));
  } catch (const Json::exception& e) {
    throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  StudyData d;
  d.settings = settings_from_json(j.at("settings"));
  d.case_info = {j.at("case").at("path").get<std::string>(),
                 j.at("case").at("name").get<std::string>(),
                 j.at("case").at("sha256").get<std::string>()};
  for (const auto& config : d.settings.configs) {
    const fs::path cf = dir / "configs" / (config + ".json");
    try {
      d.configs.push_back(config_from_json(Json::parse(read_text(cf))));
    } catch (const Json::exception& e) {
      throw std::invalid_argument(cf.string() + ": not a study configuration (" + e.what() + ")");
    }
    if (d.configs.back().config != config)
      throw std::invalid_argument(cf.string() + ": holds configuration '" +
                                  d.configs.back().config + "'");
  }
  return d;
}

void InterferenceSet::check_consistent() const {
  auto without_model = [](StudySettings s) {
    s.interference.clear();
    return dump_json(settings_to_json(s));
  };
  const std::string settings = without_model(models[0].settings);
  for (std::size_t k = 0; k < models.size(); ++k) {
    if (models[k].case_info.sha256 != models[0].case_info.sha256)
      throw std::invalid_argument(std::string("interference comparison: the ") +
                                  std::string(kInterferenceModels[k]) +
                                  " study is of another case file");
    if (without_model(models[k].settings) != settings)
      throw std::invalid_argument(std::string("interference comparison: the ") +
                                  std::string(kInterferenceModels[k]) +
                                  " study has other settings");
  }
}

std::string interference_comparison_csv(const InterferenceSet& set) {
  CsvText csv{"speed_kt",
              "config",
              "group",
              "item",
              "quantity",
              "unit",
              "paper",
              "helisim",
              "immersed",
              "helisim_minus_paper",
              "immersed_minus_paper"};
  for (const Row& r : comparison_rows(set)) {
    csv.number(r.speed_kt).text(r.config).text(r.group).text(r.item).text(r.quantity).text(r.unit);
    csv.number(r.v[0])
        .number(r.v[1])
        .number(r.v[2])
        .number(r.v[1] - r.v[0])
        .number(r.v[2] - r.v[0]);
    csv.end_row();
  }
  return csv.str();
}

std::string interference_comparison_md(const InterferenceSet& set, const std::string& figure_note) {
  const std::vector<Row> rows = comparison_rows(set);
  const StudyData& d0 = set.models[0];
  const StudySettings& s = d0.settings;
  auto find = [&rows](const std::string& config, double speed, const std::string& group,
                      const std::string& item, const std::string& quantity) -> const Row* {
    for (const auto& r : rows)
      if (r.speed_kt == speed && r.config == config && r.group == group && r.item == item &&
          r.quantity == quantity)
        return &r;
    return nullptr;
  };
  std::vector<std::string> wake_on;
  for (const auto& c : s.configs)
    if (c != "off") wake_on.push_back(c);

  std::string o = "# Interference models compared: " + d0.case_info.name + "\n\n";
  o += "Case file `" + d0.case_info.path + "` (SHA-256 `" + d0.case_info.sha256 +
       "`). The same study run once per interference model (docs/wake.md §6): `paper/`, "
       "`helisim/`, `immersed/` (each a complete study folder: `paper/report.md`, ...). Every "
       "value at every sweep speed: `" +
       std::string(kCsvFile) +
       "` (docs/formats.md §8). Below, at the detail speeds, each cell is `paper (helisim - "
       "paper, immersed - paper)`, each model at its own trim.\n\n";
  // The wake-off configuration sees no interference model: its rows must agree exactly.
  double off_worst = 0;
  bool off_rows = false;
  for (const auto& r : rows)
    if (r.config == "off" && !is_factor(r)) {
      off_rows = true;
      for (std::size_t k = 1; k < 3; ++k) {
        const double d = r.v[k] - r.v[0];
        if (std::isnan(r.v[0]) && std::isnan(r.v[k])) continue;  // a gap in both
        off_worst = std::isnan(d) ? std::numeric_limits<double>::infinity()
                                  : std::max(off_worst, std::abs(d));
      }
    }
  if (off_rows)
    o += "Check: the `off` configuration has no wake, so its trim, derivatives, modes and loads "
         "cannot depend on the model; the largest difference of those rows is " +
         format_number(off_worst) + ".\n\n";
  if (wake_on.empty()) return o + "No configuration with the wake on was studied.\n";

  // Trim.
  o += "## Trim (deg)\n\n| config | speed (kt) | theta0 | theta1s | theta1c | theta0_tr | theta | "
       "phi |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : wake_on)
    for (double v : s.detail_speeds_kt) {
      o += "| " + c + " | " + format_number(v) + " |";
      for (const char* q :
           {"theta0_deg", "theta1s_deg", "theta1c_deg", "theta0_tr_deg", "theta_deg", "phi_deg"}) {
        const Row* r = find(c, v, "trim", "", q);
        o += " " + (r ? cell(r->v, 3) : std::string("-")) + " |";
      }
      o += "\n";
    }
  // Load changes of each configuration's own components.
  if (std::find(s.configs.begin(), s.configs.end(), "off") != s.configs.end()) {
    o += "\n## Load change with the wake (configuration minus off, each at its own trim; N, body "
         "axes)\n\n"
         "The force of each wake target across its surface: Z (down) for the horizontal tail, "
         "tail boom and cowlings, Y for the fin and the tail rotor.\n\n"
         "| config | speed (kt) | component | force | paper | helisim | immersed | helisim - paper "
         "| "
         "immersed - paper |\n|---|---|---|---|---|---|---|---|---|\n";
    const std::array<std::pair<const char*, const char*>, 5> targets{{{"horizontal_tail", "fz_n"},
                                                                      {"vertical_fin", "fy_n"},
                                                                      {"tail_rotor", "fy_n"},
                                                                      {"tail_boom", "fz_n"},
                                                                      {"cowlings", "fz_n"}}};
    for (const auto& c : wake_on)
      for (double v : s.detail_speeds_kt)
        for (std::size_t k = 0; k < targets.size(); ++k) {
          if (c != "all" && c != model::kWakeTargetNames[k]) continue;
          const Row* r = find(c, v, "load_delta", targets[k].first, targets[k].second);
          if (r == nullptr) continue;
          o += "| " + c + " | " + format_number(v) + " | " + targets[k].first + " | " +
               targets[k].second + " | " + compare_fixed(r->v[0], 1) + " | " +
               compare_fixed(r->v[1], 1) + " | " + compare_fixed(r->v[2], 1) + " | " +
               compare_fixed(r->v[1] - r->v[0], 1, true) + " | " +
               compare_fixed(r->v[2] - r->v[0], 1, true) + " |\n";
        }
  }
  // Modes.
  o += "\n## Modes of the 8-state model, matched by label\n\n"
       "Each row is a paper mode by its tracked label (the n-th of a label `<label>_<n>`); the "
       "other models' modes are matched to it by label and eigenvalue, or by eigenvalue alone "
       "when their tracked label differs (docs/formats.md §8.1). `-`: no mode of that model "
       "within the matching distance.\n\n"
       "| config | speed (kt) | mode | wn (rad/s) | damping |\n|---|---|---|---|---|\n";
  for (const auto& c : wake_on)
    for (double v : s.detail_speeds_kt)
      for (const auto& r : rows)
        if (r.config == c && r.speed_kt == v && r.group == "mode" && r.quantity == "wn_rad_s") {
          const Row* z = find(c, v, "mode", r.item, "damping");
          o += "| " + c + " | " + format_number(v) + " | " + r.item + " | " + cell(r.v, 3) + " | " +
               (z ? cell(z->v, 3) : std::string("-")) + " |\n";
        }
  // Derivatives: the five that move most, relative to each derivative's scale over the study.
  std::map<std::string, double> scale;
  for (const auto& r : rows)
    if (r.group == "derivative" && !std::isnan(r.v[0]))
      scale[r.quantity] = std::max(scale[r.quantity], std::abs(r.v[0]));
  o += "\n## Derivatives that differ most\n\n"
       "Per point, the five Padfield derivatives with the largest max(|helisim - paper|, "
       "|immersed - paper|) over the derivative's largest |paper value| in the study (SI units "
       "of derivatives.csv).\n\n| config | speed (kt) | derivative: paper (helisim - paper, "
       "immersed - paper) |\n|---|---|---|\n";
  for (const auto& c : wake_on)
    for (double v : s.detail_speeds_kt) {
      std::vector<std::pair<double, const Row*>> ranked;
      for (const auto& r : rows)
        if (r.config == c && r.speed_kt == v && r.group == "derivative") {
          const double sc = scale.count(r.quantity) ? scale[r.quantity] : 0.0;
          const double dmax = std::max(std::abs(r.v[1] - r.v[0]), std::abs(r.v[2] - r.v[0]));
          if (sc > 0 && std::isfinite(dmax)) ranked.emplace_back(dmax / sc, &r);
        }
      std::stable_sort(ranked.begin(), ranked.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      std::string text;
      for (std::size_t k = 0; k < ranked.size() && k < 5; ++k) {
        const Row& r = *ranked[k].second;
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: %.4g (%+.3g, %+.3g) %s", r.quantity.c_str(), r.v[0],
                      r.v[1] - r.v[0], r.v[2] - r.v[0], r.unit.c_str());
        text += (k ? "; " : "") + std::string(buf);
      }
      o += "| " + c + " | " + format_number(v) + " | " + (text.empty() ? "-" : text) + " |\n";
    }
  o += "\n## Figure\n\n";
  if (figure_note.empty())
    o += "No figure: it needs the `off` configuration and `ht` or `all`.\n";
  else
    o += "![HT Z-force change and theta1s per model](figures/" + std::string(kFigure) + ".svg) (" +
         figure_note + ")\n";
  return o;
}

int InterferenceOutcome::exit_code() const {
  int code = 0;
  for (const auto& s : studies) code = std::max(code, s.exit_code());
  return code;
}

InterferenceOutcome run_interference_comparison(const StudyRequest& base) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (!base.settings.interference.empty())
    throw std::invalid_argument(
        "--compare-interference excludes --interference (it runs paper, "
        "helisim and immersed)");
  if (base.shard_count > 0) throw std::invalid_argument("--compare-interference excludes --shard");
  install_interrupt_handlers();
  // The case first (a bad case leaves no folder behind), for its name too.
  const std::string name = model::load_case(base.case_path).name;
  InterferenceOutcome outcome;
  fs::path dir = base.out_dir;
  if (dir.empty()) dir = fs::path("reports") / (name + "_interference");
  outcome.out_dir = dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(dir.string() + ": cannot create (" + ec.message() + ")");
  // What an earlier comparison left at the top (each model's folder is cleaned by its study).
  for (const auto& f :
       {std::string(kCsvFile), std::string(kMdFile), std::string("timing.json"),
        "figures/" + std::string(kFigure) + ".gp", "figures/" + std::string(kFigure) + ".dat",
        "figures/" + std::string(kFigure) + ".svg"}) {
    fs::remove(dir / f, ec);
    fs::remove(dir / (f + kPartialSuffix), ec);
  }

  // One complete study per model: run_study exactly as `study --interference M --out DIR/M`.
  Json timing;
  timing["format"] = "heliwake-timing";
  timing["command"] = "study --compare-interference";
  timing["jobs"] = base.jobs;
  for (std::size_t k = 0; k < kInterferenceModels.size(); ++k) {
    StudyRequest r = base;
    r.settings.interference = std::string(kInterferenceModels[k]);
    r.out_dir = dir / r.settings.interference;
    if (!base.quiet)
      say_line("interference model " + r.settings.interference + " (" + std::to_string(k + 1) +
               "/3)");
    outcome.studies[k] = run_study(r);
    timing["model_wall_time_s"][r.settings.interference] = outcome.studies[k].wall_time_s;
  }

  // The comparison, from the three folders' files alone.
  const auto tc = Clock::now();
  InterferenceSet set;
  for (std::size_t k = 0; k < kInterferenceModels.size(); ++k)
    set.models[k] = read_study_results(dir / std::string(kInterferenceModels[k]));
  set.check_consistent();
  write_atomic(dir / kCsvFile, interference_comparison_csv(set));
  outcome.files.push_back(kCsvFile);
  std::string note;
  if (const std::string config = figure_config(set.models[0].settings); !config.empty()) {
    const Figure f = loads_figure(set, config);
    for (const auto& file : write_figure_sources(dir, {f})) outcome.files.push_back(file);
    if (base.figures) {
      const fs::path partial = dir / "figures" / (f.name + ".svg" + kPartialSuffix);
      const int status =
          run_gnuplot(dir / "figures", f.name + ".gp", f.name + ".svg" + kPartialSuffix);
      if (status == 0 && fs::exists(partial, ec)) {
        fs::rename(partial, dir / "figures" / (f.name + ".svg"), ec);
        outcome.files.push_back("figures/" + f.name + ".svg");
        note = "rendered with gnuplot";
      } else {
        fs::remove(partial, ec);
        note = status == 127 ? "gnuplot was not found: apt-get install gnuplot-nox, then cd "
                               "figures && gnuplot " +
                                   f.name + ".gp"
                             : "gnuplot failed (exit " + std::to_string(status) + ")";
      }
    } else {
      note = "not rendered (--no-figures): cd figures && gnuplot " + f.name + ".gp";
    }
    if (!base.quiet) say_line("figures: " + note);
  }
  throw_if_interrupted();
  // The .md last: a folder with interference_comparison.md is complete.
  write_atomic(dir / kMdFile, interference_comparison_md(set, note));
  outcome.files.push_back(kMdFile);
  std::sort(outcome.files.begin(), outcome.files.end());
  outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  timing["comparison_s"] = std::chrono::duration<double>(Clock::now() - tc).count();
  timing["wall_time_s"] = outcome.wall_time_s;
  write_atomic(dir / "timing.json", dump_json(timing));
  if (!base.quiet)
    say_line("interference comparison written to " + (dir / kMdFile).string() + " (" +
             format_number(std::round(outcome.wall_time_s * 100) / 100) + " s)");
  return outcome;
}

}  // namespace heliwake::reports
