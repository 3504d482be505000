#include "model/point_loader.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/json_reader.hpp"
#include "model/units.hpp"

namespace heliwake::model {

namespace {

// Accepted unit suffixes and their factor to SI for a variable kind.
std::vector<std::pair<std::string, double>> suffixes(VariableKind kind) {
  switch (kind) {
    case VariableKind::angle:
    case VariableKind::flap:
    case VariableKind::control:
      return {{"_deg", kDeg}, {"_rad", 1.0}};
    case VariableKind::rate:
    case VariableKind::flap_rate:
      return {{"_deg_s", kDeg}, {"_rad_s", 1.0}};
    case VariableKind::velocity:
      return {{"_m_s", 1.0}};
    case VariableKind::position:
      return {{"_m", 1.0}};
    case VariableKind::inflow:
      return {{"", 1.0}};
  }
  return {};
}

std::string alternatives(const VariableInfo& v) {
  std::string allowed;
  for (const auto& [suffix, f] : suffixes(v.kind))
    allowed += (allowed.empty() ? "" : " or ") + ("\"" + std::string(v.name) + suffix + "\"");
  return allowed;
}

// Reads the named variables of `obj` into `out`; returns the key that gave each one ("" if none).
template <std::size_t N>
std::array<std::string, N> read_named(JsonReader& reader, JsonReader::Object& obj,
                                      const std::array<VariableInfo, N>& table, double* out) {
  std::array<std::string, N> given;
  for (const std::string& key : obj.keys()) {
    bool matched = false;
    for (std::size_t i = 0; i < N && !matched; ++i) {
      for (const auto& [suffix, factor] : suffixes(table[i].kind)) {
        if (key == std::string(table[i].name) + suffix) {
          out[i] = obj.number(key) * factor;
          matched = true;
          if (!given[i].empty())
            reader.error(obj.path(key), "",
                         "gives " + std::string(table[i].name) + " again (already given as \"" +
                             given[i] + "\")");
          given[i] = key;
          break;
        }
      }
    }
    if (!matched) {
      // Say what was probably meant: a known name without (or with a wrong) unit suffix. The
      // longest name that is the whole key or its prefix before '_' ("phi", not "p").
      std::string hint = "unknown key";
      std::size_t best = 0;
      for (std::size_t i = 0; i < N; ++i) {
        const std::string name(table[i].name);
        if ((key == name || key.rfind(name + "_", 0) == 0) && name.size() > best) {
          best = name.size();
          hint = "unknown key (did you mean " + alternatives(table[i]) + "?)";
        }
      }
      reader.error(obj.path(key), "", hint);
    }
  }
  return given;
}

// Reads every variable of `table` from `obj` by its bare name (SI units, radians), as the
// writers of trim.json and linear_models/*.json name them: all required, nothing else allowed.
template <std::size_t N>
void read_si(JsonReader& reader, JsonReader::Object& obj, const std::array<VariableInfo, N>& table,
             double* out) {
  if (!obj.valid()) return;
  std::array<bool, N> given{};
  for (const std::string& key : obj.keys()) {
    bool matched = false;
    for (std::size_t i = 0; i < N && !matched; ++i)
      if (key == table[i].name) {
        out[i] = obj.number(key);
        given[i] = matched = true;
      }
    if (!matched) reader.error(obj.path(key), "", "unknown key");
  }
  for (std::size_t i = 0; i < N; ++i)
    if (!given[i]) reader.error(obj.path(std::string(table[i].name)), "", "missing key");
}

// Activation of a configuration name: "off", "all", or targets joined by '+' (or ',').
WakeActivation config_activation(JsonReader& reader, const std::string& path,
                                 const std::string& config) {
  WakeActivation w;
  if (config == "off") return w;
  if (config == "all") return WakeActivation::all();
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = config.find_first_of("+,", start);
    const std::string t = config.substr(start, at == std::string::npos ? at : at - start);
    bool found = false;
    for (int k = 0; k < kWakeTargetCount; ++k)
      if (t == kWakeTargetNames[static_cast<std::size_t>(k)]) {
        w.a[static_cast<std::size_t>(k)] = 1.0;
        found = true;
      }
    if (!found) {
      reader.error(path, "\"" + config + "\"",
                   "not a configuration (off, all, or ht, vf, tr, tb, cw joined by '+')");
      return w;
    }
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return w;
}

std::string number_list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_value(v[i]);
  return s;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

std::string selector_text(const PointSelector& s) {
  std::string t;
  if (s.index) t += "--index " + std::to_string(*s.index);
  if (s.speed_kt) t += (t.empty() ? "" : " ") + ("--speed " + format_value(*s.speed_kt));
  if (s.sideslip_deg)
    t += (t.empty() ? "" : " ") + ("--sideslip-deg " + format_value(*s.sideslip_deg));
  return t;
}

// One trim point record (reports::trim_point_record: a point of trim.json, the trim_point of a
// linear model file; docs/formats.md §5): a point that did not converge is refused; its state and
// controls by bare name (SI, radians); the activation from "wake_activation" when the record has
// it (exact fractions), else from "config". `at` says which trim in the message (" at 40 kt").
void read_trim_point(JsonReader& reader, JsonReader::Object& p, const nlohmann::json& raw,
                     const std::string& at, OperatingPoint& pt) {
  if (p.has("converged") && raw["converged"] == false) {
    (void)p.keys();
    const std::string status = raw.value("status", std::string("unknown status"));
    reader.error(p.path("converged"), "false",
                 "the trim" + at + " did not converge (" + status + "): no trim point to load");
    return;
  }
  {
    auto st = p.object("state");
    read_si(reader, st, kStateTable, pt.x.data());
  }
  {
    auto ct = p.object("controls");
    read_si(reader, ct, kControlTable, pt.u.data());
  }
  if (p.has("wake_activation")) {
    auto w = p.object("wake_activation");
    for (int k = 0; k < kWakeTargetCount; ++k)
      pt.activation.a[static_cast<std::size_t>(k)] =
          w.number(kWakeTargetNames[static_cast<std::size_t>(k)], JsonReader::between(0, 1));
    (void)p.string("config");
  } else {
    const std::string config = p.string("config");
    pt.activation = config_activation(reader, p.path("config"), config);
  }
  (void)p.keys();  // the trim's diagnostics (residuals, loads, ...) are not part of a point
}

// trim.json of `heliwake trim`: the selected point (docs/formats.md §5).
void load_trim_points(JsonReader& reader, const nlohmann::json& doc, const PointSelector& select,
                      OperatingPoint& pt) {
  auto root = reader.root(doc);
  root.string("format", {"heliwake-trim"}, std::string("heliwake-trim"));
  (void)root.integer("format_version", 1, 2, 1);  // absent in version 1
  root.string("case", {}, std::string());
  root.string("units", {}, std::string());
  const nlohmann::json& points = doc.at("points");
  if (!points.is_array() || points.empty()) {
    (void)root.keys();
    reader.error("points", "", "must be a non-empty array of trim points");
    return;
  }
  (void)root.keys();  // the other keys of trim.json are not part of a point
  // What identifies each point: its speed and sideslip (read leniently; checked when selected).
  const std::size_t n = points.size();
  std::vector<double> speeds(n, std::nan("")), sideslips(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& p = points[k];
    if (!p.is_object()) continue;
    if (p.contains("speed_kt") && p["speed_kt"].is_number()) speeds[k] = p["speed_kt"];
    if (p.contains("condition") && p["condition"].is_object() &&
        p["condition"].contains("sideslip_deg") && p["condition"]["sideslip_deg"].is_number())
      sideslips[k] = p["condition"]["sideslip_deg"];
  }
  const std::string how = "select one with --index (0 to " + std::to_string(n - 1) +
                          ") or --speed (kt: " + number_list(speeds) + ")";
  std::size_t chosen = 0;
  if (select.index) {
    if (select.speed_kt || select.sideslip_deg) {
      reader.error("points", "", selector_text(select) + ": give --index or --speed, not both");
      return;
    }
    if (*select.index < 0 || static_cast<std::size_t>(*select.index) >= n) {
      reader.error("points", "",
                   "--index " + std::to_string(*select.index) +
                       " is out of range: the file holds " + std::to_string(n) +
                       (n == 1 ? " point" : " points") + " (0 to " + std::to_string(n - 1) + ")");
      return;
    }
    chosen = static_cast<std::size_t>(*select.index);
  } else {
    std::vector<std::size_t> match;
    for (std::size_t k = 0; k < n; ++k)
      if ((!select.speed_kt || same(speeds[k], *select.speed_kt)) &&
          (!select.sideslip_deg || same(sideslips[k], *select.sideslip_deg)))
        match.push_back(k);
    if (match.empty()) {
      reader.error("points", "",
                   "no point at " + selector_text(select) + " (speeds " + number_list(speeds) +
                       " kt, sideslips " + number_list(sideslips) + " deg)");
      return;
    }
    if (match.size() > 1) {
      std::vector<double> ms, mb;
      for (std::size_t k : match) ms.push_back(speeds[k]), mb.push_back(sideslips[k]);
      if (select.empty())
        reader.error("points", "", "the file holds " + std::to_string(n) + " points: " + how);
      else
        reader.error("points", "",
                     selector_text(select) + " is ambiguous: " + std::to_string(match.size()) +
                         " points match (speeds " + number_list(ms) + " kt, sideslips " +
                         number_list(mb) + " deg); add --speed or --sideslip-deg, or use --index");
      return;
    }
    chosen = match.front();
  }
  const std::string base = "points[" + std::to_string(chosen) + "]";
  if (!points[chosen].is_object()) {
    reader.error(base, "", "must be an object");
    return;
  }
  JsonReader::Object p(reader, &points[chosen], base);
  read_trim_point(reader, p, points[chosen], " at " + format_value(speeds[chosen]) + " kt", pt);
}

// linear_models/*.json of a study: its trim point (docs/formats.md §2.10).
void load_linear_model_point(JsonReader& reader, const nlohmann::json& doc,
                             const PointSelector& select, OperatingPoint& pt) {
  auto root = reader.root(doc);
  const int version = root.integer("format_version", 1, 2);
  if (!select.empty()) {
    (void)root.keys();
    reader.error("(root)", "",
                 selector_text(select) + ": a linear model holds one point; give no selector");
    return;
  }
  auto t = root.object("trim_point");
  (void)root.keys();
  if (!t.valid()) return;
  if (version >= 2) {  // the trim point record, as in trim.json
    read_trim_point(reader, t, doc["trim_point"], "", pt);
    return;
  }
  // Version 1 (heliwake before the one trim-point record): "states", the activation by target.
  if (t.has("converged") && doc["trim_point"]["converged"] == false) {
    (void)t.keys();
    reader.error(t.path("converged"), "false", "the trim did not converge: no trim point to load");
    return;
  }
  {
    auto st = t.object("states");
    read_si(reader, st, kStateTable, pt.x.data());
  }
  {
    auto ct = t.object("controls");
    read_si(reader, ct, kControlTable, pt.u.data());
  }
  {
    auto w = t.object("wake_activation");
    for (int k = 0; k < kWakeTargetCount; ++k)
      pt.activation.a[static_cast<std::size_t>(k)] =
          w.number(kWakeTargetNames[static_cast<std::size_t>(k)], JsonReader::between(0, 1));
  }
  (void)t.keys();  // units, airspeed, density: implied by the state
}
// The document of `heliwake linearize` (format_version 2): its operating_point, a trim point
// record (docs/linearization.md §7).
void load_linearization_point(JsonReader& reader, const nlohmann::json& doc,
                              const PointSelector& select, OperatingPoint& pt) {
  auto root = reader.root(doc);
  root.integer("format_version", 2, 2);
  if (!select.empty()) {
    (void)root.keys();
    reader.error("(root)", "",
                 selector_text(select) + ": a linearization holds one point; give no selector");
    return;
  }
  auto op = root.object("operating_point");
  (void)root.keys();
  if (op.valid()) read_trim_point(reader, op, doc["operating_point"], "", pt);
}
}  // namespace

OperatingPoint load_point(const std::string& path, const PointSelector& select) {
  const nlohmann::json doc = read_json_file(path);
  std::vector<std::string> errors;
  JsonReader reader(path, errors);
  OperatingPoint pt;
  if (doc.is_object() && doc.contains("format") && doc["format"] == "heliwake-linear-model") {
    load_linear_model_point(reader, doc, select, pt);
    if (!errors.empty()) throw InputError(errors);
    return pt;
  }
  if (doc.is_object() && doc.contains("format") && doc["format"] == "heliwake-linearization") {
    load_linearization_point(reader, doc, select, pt);
    if (!errors.empty()) throw InputError(errors);
    return pt;
  }
  if (doc.is_object() && doc.contains("points")) {
    load_trim_points(reader, doc, select, pt);
    if (!errors.empty()) throw InputError(errors);
    return pt;
  }
  if (!select.empty())
    reader.error("(root)", "",
                 selector_text(select) + ": a point file holds one point; give no selector");
  // ISA troposphere only (model/evaluate.cpp isa_density): the tropopause is at 11 km.
  constexpr double kMinAltitude = -500, kMaxAltitude = 11000;
  std::string z_key;  // state key that gave z, if any
  {
    auto root = reader.root(doc);
    root.string("description", {}, std::string());
    {
      auto s = root.object("state", true);
      z_key = read_named(reader, s, kStateTable, pt.x.data())[sx::z];
      if (!z_key.empty() && !(-pt.x[sx::z] >= kMinAltitude && -pt.x[sx::z] <= kMaxAltitude))
        reader.error(s.path(z_key), pt.x[sx::z],
                     "altitude -z must be in [" + format_value(kMinAltitude) + ", " +
                         format_value(kMaxAltitude) + "] m");
    }
    {
      auto c = root.object("controls");
      const auto given = read_named(reader, c, kControlTable, pt.u.data());
      // A forgotten control would silently be zero pitch: every control is required.
      for (std::size_t k = 0; k < given.size() && c.valid(); ++k)
        if (given[k].empty())
          reader.error(c.path(std::string(kControlTable[k].name)), "",
                       "missing key (give " + alternatives(kControlTable[k]) + ")");
    }
    {
      auto e = root.object("environment", true);
      if (e.has("altitude_m")) {
        const double alt = e.number("altitude_m", JsonReader::between(kMinAltitude, kMaxAltitude));
        if (!z_key.empty())
          reader.error(e.path("altitude_m"), alt,
                       "altitude already given by state." + z_key + " (give it once)");
        else
          pt.x[sx::z] = -alt;
      }
      pt.environment.temperature_offset_k =
          e.number("temperature_offset_k", JsonReader::between(-80, 80), 0.0);
      if (e.has("wind_ned_m_s")) {
        const auto w = e.numbers("wind_ned_m_s", 3, 3);
        if (w.size() == 3) pt.environment.wind_E = Vec3(w[0], w[1], w[2]);
      }
    }
    {
      auto w = root.object("wake", true);
      for (int t = 0; t < kWakeTargetCount; ++t)
        pt.activation.a[static_cast<std::size_t>(t)] =
            w.number(kWakeTargetNames[static_cast<std::size_t>(t)], JsonReader::between(0, 1), 0.0);
    }
  }
  if (!errors.empty()) throw InputError(errors);
  return pt;
}

}  // namespace heliwake::model
