#include "app/cli_util.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model/json_reader.hpp"

namespace heliwake::app {

namespace {

std::string format_bound(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string rule =
      "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, rule](std::string& text) -> std::string {
        // Whole-string decimal integer; no exponent, no fraction, no overflow.
        std::size_t used = 0;
        long long v = 0;
        // Digits with an optional leading '-': no '+', no spaces, no exponent or fraction.
        const std::size_t digits_from = !text.empty() && text[0] == '-' ? 1 : 0;
        bool ok = text.size() > digits_from &&
                  text.find_first_not_of("0123456789", digits_from) == std::string::npos;
        if (ok) {
          try {
            v = std::stoll(text, &used, 10);
          } catch (const std::exception&) {
            ok = false;
          }
        }
        if (!ok || used != text.size() || v < lo || v > hi) return text + ": " + rule;
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator number_in(double lo, double hi) {
  const std::string rule =
      std::isinf(hi) ? "must be a number >= " + format_bound(lo)
                     : "must be a number in [" + format_bound(lo) + ", " + format_bound(hi) + "]";
  return CLI::Validator(
      [lo, hi, rule](std::string& text) -> std::string {
        std::size_t used = 0;
        double v = 0;
        bool ok = !text.empty();
        if (ok) {
          try {
            v = std::stod(text, &used);
          } catch (const std::exception&) {
            ok = false;
          }
        }
        if (!ok || used != text.size() || !std::isfinite(v) || v < lo || v > hi)
          return text + ": " + rule;
        return {};
      },
      std::isinf(hi) ? "NUMBER >= " + format_bound(lo)
                     : "NUMBER in [" + format_bound(lo) + ", " + format_bound(hi) + "]");
}

// Parses "0:140:10" (inclusive range) or "0,20,40" into knots; throws std::invalid_argument.
// At most kMaxSpeeds points: the count of a range is computed (and refused) before any vector
// is filled, so "0:400:1e-300" costs nothing.
std::vector<double> parse_sweep(const std::string& text, const SweepSpec& spec) {
  constexpr double kMaxSpeeds = 1000;
  const std::string opt = spec.option;
  const std::string range =
      "[" + model::format_value(spec.lo) + ", " + model::format_value(spec.hi) + "]";
  std::vector<double> out;
  auto number = [&](const std::string& t) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || !std::isfinite(v))
      throw std::invalid_argument(opt + ": '" + t + "' is not a number");
    if (v < spec.lo || v > spec.hi)
      throw std::invalid_argument(opt + ": " + t + " " + spec.unit + " is outside " + range);
    return v;
  };
  // Fields between separators; a trailing separator gives an empty last field.
  auto split = [](const std::string& t, char sep) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (;;) {
      const std::size_t at = t.find(sep, start);
      fields.push_back(t.substr(start, at == std::string::npos ? std::string::npos : at - start));
      if (at == std::string::npos) break;
      start = at + 1;
    }
    return fields;
  };
  if (text.empty()) throw std::invalid_argument(opt + ": no " + spec.noun + " given");
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> f = split(text, ':');
    if (f.size() != 3 || f[0].empty() || f[1].empty() || f[2].empty())
      throw std::invalid_argument(opt + ": '" + text + "' is not A:B:STEP (three numbers)");
    const double lo = number(f[0]), hi = number(f[1]);
    std::size_t used = 0;
    double step = 0;
    try {
      step = std::stod(f[2], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != f[2].size() || !std::isfinite(step))
      throw std::invalid_argument(opt + ": '" + f[2] + "' is not a number");
    if (!(step > 0)) throw std::invalid_argument(opt + ": step must be > 0 (got " + f[2] + ")");
    if (hi < lo)
      throw std::invalid_argument(opt + ": range " + text + " is reversed (A:B:STEP needs A <= B)");
    const double count = std::floor((hi - lo) / step + 1e-9) + 1;
    if (!(count <= kMaxSpeeds)) {
      char n[32];
      std::snprintf(n, sizeof n, count < 1e15 ? "%.0f" : "%.3g", count);
      throw std::invalid_argument(opt + ": " + text + " gives " + n + " points (at most 1000)");
    }
    for (int i = 0; i < static_cast<int>(count); ++i) out.push_back(lo + i * step);
  } else {
    const std::vector<std::string> f = split(text, ',');
    if (static_cast<double>(f.size()) > kMaxSpeeds)
      throw std::invalid_argument(opt + ": " + std::to_string(f.size()) + " " + spec.noun +
                                  " listed (at most 1000)");
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i].empty())
        throw std::invalid_argument(opt + ": entry " + std::to_string(i + 1) + " of '" + text +
                                    "' is empty");
      out.push_back(number(f[i]));
    }
  }
  for (std::size_t i = 1; i < out.size(); ++i)
    if (!(out[i] > out[i - 1]))
      throw std::invalid_argument(opt + ": " + spec.noun + " must be increasing (" +
                                  model::format_value(out[i]) + " after " +
                                  model::format_value(out[i - 1]) + ")");
  return out;
}

std::vector<double> parse_speeds(const std::string& text) {
  return parse_sweep(text, {"--speeds", "speeds", "kt", 0.0, 400.0});
}

// Parses --wake: "off", "all" or a comma list of ht, vf, tr, tb, cw.
model::WakeActivation parse_wake(const std::string& text) {
  if (text == "off") return model::WakeActivation::off();
  if (text == "all") return model::WakeActivation::all();
  if (text.empty())
    throw std::invalid_argument(
        "--wake: no wake target given (off, all or a list of ht, vf, tr, tb, cw)");
  model::WakeActivation w;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(',', start);
    const std::string t =
        text.substr(start, at == std::string::npos ? std::string::npos : at - start);
    bool found = false;
    for (int k = 0; k < model::kWakeTargetCount; ++k)
      if (t == model::kWakeTargetNames[static_cast<std::size_t>(k)]) {
        if (w.a[static_cast<std::size_t>(k)] != 0.0)
          throw std::invalid_argument("--wake: '" + t + "' is given twice");
        w.a[static_cast<std::size_t>(k)] = 1.0;
        found = true;
      }
    if (!found)
      throw std::invalid_argument("--wake: '" + t + "' is not one of off, all, ht, vf, tr, tb, cw");
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return w;
}

std::string activation_name(const model::WakeActivation& w) {
  std::string name;
  int active = 0;
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    if (w.a[static_cast<std::size_t>(k)] != 0.0) {
      name +=
          (active++ ? "+" : "") + std::string(model::kWakeTargetNames[static_cast<std::size_t>(k)]);
    }
  if (active == 0) return "off";
  if (active == model::kWakeTargetCount) return "all";
  return name;
}

void prepare_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!ec && !std::filesystem::is_directory(dir, ec))
    ec = std::make_error_code(std::errc::not_a_directory);
  if (ec)
    throw std::invalid_argument(dir.string() + ": cannot create the output folder (" +
                                ec.message() + ")");
}

void check_output_file(const std::string& option, const std::filesystem::path& path) {
  const std::filesystem::path folder = path.parent_path();
  if (folder.empty()) return;  // the working folder
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec))
    throw std::invalid_argument(option + ": " + folder.string() +
                                " does not exist (create the folder first)");
  if (!std::filesystem::is_directory(folder, ec))
    throw std::invalid_argument(option + ": " + folder.string() + " is not a folder");
}

// Writes `content` to `path` through a temporary `.partial` file and a rename.
void write_atomic(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::invalid_argument(path.string() + ": cannot write (check the output folder)");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);  // no half file left behind
      throw std::invalid_argument(path.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::invalid_argument(path.string() + ": cannot rename (" + ec.message() + ")");
  }
}

std::string altitude_text(double altitude_m) {
  return altitude_m == 0.0 ? std::string() : ", " + model::format_value(altitude_m) + " m";
}

trim::FlightCondition flight_condition_option(double climb_deg, double sideslip_deg,
                                              double turn_rate_deg_s, double altitude_m) {
  auto check = [](const char* option, double v, double limit, const char* unit) {
    if (!(std::isfinite(v) && std::abs(v) <= limit))
      throw std::invalid_argument(std::string(option) + ": " + model::format_value(v) + " " + unit +
                                  " must be in [-" + model::format_value(limit) + ", " +
                                  model::format_value(limit) + "]");
  };
  check("--climb-deg", climb_deg, 30.0, "deg");
  check("--sideslip-deg", sideslip_deg, 45.0, "deg");
  check("--turn-rate-deg-s", turn_rate_deg_s, 20.0, "deg/s");
  if (!(std::isfinite(altitude_m) && altitude_m >= kMinAltitudeM && altitude_m <= kMaxAltitudeM))
    throw std::invalid_argument("--altitude-m: " + model::format_value(altitude_m) +
                                " m must be in [" + model::format_value(kMinAltitudeM) + ", " +
                                model::format_value(kMaxAltitudeM) +
                                "] (ISA troposphere, the cases' envelope)");
  trim::FlightCondition c;
  c.flight_path_rad = climb_deg / kRad2Deg;
  c.sideslip_rad = sideslip_deg / kRad2Deg;
  c.turn_rate_rad_s = turn_rate_deg_s / kRad2Deg;
  c.altitude_m = altitude_m;
  return c;
}

}  // namespace heliwake::app
