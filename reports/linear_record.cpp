#include "reports/linear_record.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include "model/json_reader.hpp"
#include "model/units.hpp"

namespace heliwake::reports {

using linearize::Amplitudes;
using linearize::ColumnFit;
using linearize::KindAmplitudes;
using linearize::Layout;
using linearize::LinearModel;
using model::VariableInfo;
using model::VariableKind;

// ---- linear model ----------------------------------------------------------------------------

namespace {

Json record_vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(json_number(v(i)));
  return a;
}

Json record_matrix(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(json_number(m(i, k)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json record_fits(const std::vector<ColumnFit>& fits) {
  Json a = Json::array();
  for (const ColumnFit& f : fits)
    a.push_back({{"amplitude", json_number(f.amplitude)},
                 {"nonlinearity_index", json_number(f.nonlinearity_index)},
                 {"slope_spread", json_number(f.slope_spread)}});
  return a;
}

/// Reads one record: every access names the record and the key in its error.
class RecordReader {
 public:
  RecordReader(const Json& j, const std::string& what) : j_(j), what_(what) {
    if (!j_.is_object()) fail("", "is not a JSON object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw std::invalid_argument(what_ + (key.empty() ? "" : ": \"" + key + "\"") + ": " + problem);
  }

  const Json& at(const std::string& key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) fail(key, "missing");
    return *it;
  }

  double number(const Json& e, const std::string& key) const {
    try {
      return number_from_json(e);
    } catch (const std::invalid_argument&) {
      fail(key, "expected a number or \"inf\"/\"-inf\"/\"nan\", got " + e.dump());
    }
  }

  Eigen::Index count(const Json& dims, const std::string& key) const {
    const auto it = dims.find(key);
    if (it == dims.end() || !it->is_number_integer() || it->get<long long>() < 0)
      fail("dimensions." + key, "must be a non-negative integer");
    return static_cast<Eigen::Index>(it->get<long long>());
  }

  std::vector<std::string> strings(const std::string& key) const {
    const Json& a = at(key);
    std::vector<std::string> out;
    if (!a.is_array()) fail(key, "is not an array");
    for (const Json& e : a) {
      if (!e.is_string()) fail(key, "has an entry that is not a string");
      out.push_back(e.get<std::string>());
    }
    return out;
  }

  /// A vector of `n` entries, or of none when `optional_empty`.
  Eigen::VectorXd vector(const std::string& key, Eigen::Index n, bool optional_empty) const {
    const Json& a = at(key);
    if (!a.is_array()) fail(key, "is not an array");
    const auto size = static_cast<Eigen::Index>(a.size());
    if (size != n && !(optional_empty && size == 0))
      fail(key, "has " + std::to_string(size) + " entries, expected " + std::to_string(n));
    Eigen::VectorXd v(size);
    for (Eigen::Index i = 0; i < size; ++i) v(i) = number(a[static_cast<std::size_t>(i)], key);
    return v;
  }

  Eigen::MatrixXd matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols) const {
    const Json& a = at(key);
    if (!a.is_array() || a.size() != static_cast<std::size_t>(rows))
      fail(key, "must be an array of " + std::to_string(rows) + " rows");
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Json& row = a[static_cast<std::size_t>(i)];
      if (!row.is_array() || row.size() != static_cast<std::size_t>(cols))
        fail(key, "row " + std::to_string(i) + " must have " + std::to_string(cols) + " entries");
      for (Eigen::Index k = 0; k < cols; ++k)
        m(i, k) = number(row[static_cast<std::size_t>(k)], key);
    }
    return m;
  }

  std::vector<ColumnFit> fits(const std::string& key) const {
    const Json& a = at(key);
    if (!a.is_array()) fail(key, "is not an array");
    std::vector<ColumnFit> out;
    for (const Json& e : a) {
      if (!e.is_object()) fail(key, "has an entry that is not an object");
      const RecordReader fit(e, what_ + ": \"" + key + "\" entry");
      ColumnFit f;
      f.amplitude = fit.number(fit.at("amplitude"), "amplitude");
      f.nonlinearity_index = fit.number(fit.at("nonlinearity_index"), "nonlinearity_index");
      f.slope_spread = fit.number(fit.at("slope_spread"), "slope_spread");
      out.push_back(f);
    }
    return out;
  }

  /// The layout of "<prefix>_names" and "<prefix>_units", each empty or of `n` entries.
  Layout layout(const std::string& prefix, Eigen::Index n, bool controls) const {
    const std::string names_key = prefix + "_names", units_key = prefix + "_units";
    const std::vector<std::string> names = strings(names_key), units = strings(units_key);
    for (const auto& [key, size] : {std::pair{names_key, names.size()}, {units_key, units.size()}})
      if (size != 0 && size != static_cast<std::size_t>(n))
        fail(key, "has " + std::to_string(size) + " entries, expected " + std::to_string(n) +
                      " (or none)");
    return Layout::from_names(names, units, controls, what_.c_str());
  }

 private:
  const Json& j_;
  std::string what_;
};

}  // namespace

Json linear_model_record(const LinearModel& m) {
  linearize::validate(m);
  Json j;
  j["dimensions"] = {
      {"states", m.state_count()}, {"inputs", m.input_count()}, {"outputs", m.output_count()}};
  j["method"] = m.method;
  j["ladder_nodes"] = m.ladder_nodes;
  j["state_names"] = m.states.names();
  j["state_units"] = m.states.units();
  j["input_names"] = m.inputs.names();
  j["input_units"] = m.inputs.units();
  j["output_names"] = m.outputs.names();
  j["output_units"] = m.outputs.units();
  j["x0"] = record_vector(m.x0);
  j["u0"] = record_vector(m.u0);
  j["A"] = record_matrix(m.A);
  j["B"] = record_matrix(m.B);
  j["C"] = record_matrix(m.C);
  j["D"] = record_matrix(m.D);
  j["state_amplitudes"] = record_vector(m.state_amplitudes);
  j["input_amplitudes"] = record_vector(m.input_amplitudes);
  j["state_fits"] = record_fits(m.state_fits);
  j["input_fits"] = record_fits(m.input_fits);
  return j;
}

LinearModel linear_model_from_record(const Json& j, const std::string& what) {
  const RecordReader r(j, what);
  const Json& dims = r.at("dimensions");
  if (!dims.is_object()) r.fail("dimensions", "is not a JSON object");
  const Eigen::Index nx = r.count(dims, "states"), nu = r.count(dims, "inputs"),
                     ny = r.count(dims, "outputs");
  LinearModel m;
  const Json& method = r.at("method");
  if (!method.is_string()) r.fail("method", "is not a string");
  m.method = method.get<std::string>();
  const Json& nodes = r.at("ladder_nodes");
  if (!nodes.is_number_integer()) r.fail("ladder_nodes", "is not an integer");
  m.ladder_nodes = nodes.get<int>();
  m.states = r.layout("state", nx, /*controls=*/false);
  m.inputs = r.layout("input", nu, /*controls=*/true);
  m.outputs = r.layout("output", ny, /*controls=*/false);
  m.x0 = r.vector("x0", nx, false);
  m.u0 = r.vector("u0", nu, false);
  m.A = r.matrix("A", nx, nx);
  m.B = r.matrix("B", nx, nu);
  m.C = r.matrix("C", ny, nx);
  m.D = r.matrix("D", ny, nu);
  m.state_amplitudes = r.vector("state_amplitudes", nx, true);
  m.input_amplitudes = r.vector("input_amplitudes", nu, true);
  m.state_fits = r.fits("state_fits");
  m.input_fits = r.fits("input_fits");
  try {
    linearize::validate(m);
  } catch (const std::invalid_argument& e) {
    r.fail("", e.what());
  }
  return m;
}

// ---- amplitudes ------------------------------------------------------------------------------

namespace {

/// One kind of variable as it appears in an amplitudes file.
struct KindSpec {
  VariableKind kind;
  const char* key;     ///< file key, with the file unit
  double to_si;        ///< file unit -> SI factor
  double max_in_file;  ///< largest accepted value, file units (catches unit slips)
};
constexpr std::array<KindSpec, 8> kKinds{{
    {VariableKind::angle, "angle_deg", kDeg, 30.0},
    {VariableKind::rate, "rate_deg_s", kDeg, 100.0},
    {VariableKind::velocity, "velocity_m_s", 1.0, 20.0},
    {VariableKind::position, "position_m", 1.0, 1000.0},
    {VariableKind::flap, "flap_deg", kDeg, 10.0},
    {VariableKind::flap_rate, "flap_rate_deg_s", kDeg, 500.0},
    {VariableKind::inflow, "inflow", 1.0, 0.05},
    {VariableKind::control, "control_deg", kDeg, 5.0},
}};

const KindSpec& spec_of(VariableKind kind) {
  for (const KindSpec& k : kKinds)
    if (k.kind == kind) return k;
  throw std::logic_error("amplitudes: variable kind missing from the amplitude table");
}

/// File-unit suffix and SI factor of an internal unit.
struct FileUnit {
  const char* suffix;
  double to_si;
};
FileUnit file_unit(std::string_view unit) {
  if (unit == "rad") return {"_deg", kDeg};
  if (unit == "rad/s") return {"_deg_s", kDeg};
  if (unit == "m/s") return {"_m_s", 1.0};
  if (unit == "m") return {"_m", 1.0};
  if (unit == "-") return {"", 1.0};
  throw std::logic_error("amplitudes: no file unit for internal unit '" + std::string(unit) + "'");
}

/// Every state and control of the model tables, states first.
std::vector<VariableInfo> all_variables() {
  std::vector<VariableInfo> v(model::kStateTable.begin(), model::kStateTable.end());
  v.insert(v.end(), model::kControlTable.begin(), model::kControlTable.end());
  return v;
}

std::string join_keys(const std::vector<std::string>& keys) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? ", " : "") + keys[i];
  return s;
}

/// Rule for an unknown variable key: name the intended key when the name is recognisable.
std::string unknown_variable_rule(const std::string& key) {
  std::optional<VariableInfo> best;
  for (const VariableInfo& info : all_variables()) {
    const std::string name(info.name);
    const bool match = key == name || key.rfind(name + "_", 0) == 0;
    if (match && (!best || name.size() > best->name.size())) best = info;
  }
  if (best)
    return "unknown key: wrong or missing unit, the amplitude of " + std::string(best->name) +
           " is given as \"" + amplitude_key(*best) + "\"";
  return "unknown key: expected <state or control name>_<unit> such as u_m_s, p_deg_s, "
         "theta_deg, beta1c_dot_deg_s, lambda0, theta0_deg";
}

model::JsonReader::Range up_to(double max_in_file) { return {0.0, max_in_file, true, false}; }

}  // namespace

std::string kind_key(VariableKind kind) { return spec_of(kind).key; }

std::string amplitude_key(const VariableInfo& info) {
  return std::string(info.name) + file_unit(info.unit).suffix;
}

Amplitudes amplitudes_from_record(const nlohmann::json& doc, const std::string& file) {
  std::vector<std::string> errors;
  Amplitudes out;
  {
    model::JsonReader reader(file, errors);
    model::JsonReader::Object root = reader.root(doc);
    for (const std::string& key : root.keys())
      if (key != "kinds" && key != "variables")
        reader.error(root.path(key), "", "unknown key: expected \"kinds\" and/or \"variables\"");

    // Kind values first: they are the base of every variable of that kind.
    KindAmplitudes kinds;
    {
      model::JsonReader::Object obj = root.object("kinds", /*optional=*/true);
      std::vector<std::string> known;
      for (const KindSpec& k : kKinds) known.emplace_back(k.key);
      for (const std::string& key : obj.keys()) {
        const auto it = std::find_if(kKinds.begin(), kKinds.end(),
                                     [&](const KindSpec& k) { return key == k.key; });
        if (it == kKinds.end()) {
          reader.error(obj.path(key), "", "unknown key: expected one of " + join_keys(known));
          continue;
        }
        kinds.of(it->kind) = obj.number(key, up_to(it->max_in_file)) * it->to_si;
      }
    }
    out = Amplitudes::from_kinds(kinds);

    // Then single variables.
    {
      model::JsonReader::Object obj = root.object("variables", /*optional=*/true);
      const std::vector<VariableInfo> vars = all_variables();
      for (const std::string& key : obj.keys()) {
        const auto it = std::find_if(vars.begin(), vars.end(), [&](const VariableInfo& v) {
          return key == amplitude_key(v);
        });
        if (it == vars.end()) {
          reader.error(obj.path(key), "", unknown_variable_rule(key));
          continue;
        }
        const KindSpec& k = spec_of(it->kind);
        const double si = obj.number(key, up_to(k.max_in_file)) * file_unit(it->unit).to_si;
        const auto index = static_cast<int>(it - vars.begin());
        if (index < model::kStateCount)
          out.state[index] = si;
        else
          out.controls[index - model::kStateCount] = si;
      }
    }
  }
  if (!errors.empty()) throw model::InputError(errors);
  return out;
}

Amplitudes load_amplitudes(const std::string& path) {
  return amplitudes_from_record(model::read_json_file(path), path);
}

Json amplitudes_record(const Amplitudes& a) {
  Json kinds = Json::object(), variables = Json::object();
  for (const KindSpec& k : kKinds) kinds[k.key] = json_number(a.kinds.of(k.kind) / k.to_si);
  for (int i = 0; i < model::kStateCount; ++i) {
    const VariableInfo& info = model::kStateTable[static_cast<std::size_t>(i)];
    variables[amplitude_key(info)] = json_number(a.state[i] / file_unit(info.unit).to_si);
  }
  for (int k = 0; k < model::kControlCount; ++k) {
    const VariableInfo& info = model::kControlTable[static_cast<std::size_t>(k)];
    variables[amplitude_key(info)] = json_number(a.controls[k] / file_unit(info.unit).to_si);
  }
  Json j;
  j["kinds"] = kinds;
  j["variables"] = variables;
  return j;
}

}  // namespace heliwake::reports
