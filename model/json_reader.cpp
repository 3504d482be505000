#include "model/json_reader.hpp"

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace heliwake::model {

namespace {
std::string join(const std::vector<std::string>& m) {
  std::string s;
  for (std::size_t i = 0; i < m.size(); ++i) s += (i ? "\n" : "") + m[i];
  return s;
}
std::string dump_short(const nlohmann::json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}
}  // namespace

InputError::InputError(const std::vector<std::string>& messages)
    : std::runtime_error(join(messages)), messages_(messages) {}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError({path + ": cannot read file (a directory)"});
  // Only regular files of a bounded size: /dev/zero or a FIFO would be read forever.
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError({path + ": cannot read file (not a regular file)"});
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxInputBytes)
    throw InputError({path + ": file is " + std::to_string(size) + " bytes (at most " +
                      std::to_string(kMaxInputBytes) + " for an input file)"});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path + ": cannot read file"});
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_json_text(ss.str(), path);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& path) {
  if (text.size() > kMaxInputBytes)
    throw InputError({path + ": text is " + std::to_string(text.size()) + " bytes (at most " +
                      std::to_string(kMaxInputBytes) + " for an input file)"});
  // Nesting depth before parsing: the parser is iterative, but printing or destroying a value
  // nested 100 000 deep recurses and exhausts the stack (a fuzz finding).
  {
    int depth = 0;
    bool in_string = false, escaped = false;
    std::size_t line = 1, column = 0;
    for (const char ch : text) {
      ++column;
      if (ch == '\n') {
        ++line;
        column = 0;
      }
      if (in_string) {
        if (escaped)
          escaped = false;
        else if (ch == '\\')
          escaped = true;
        else if (ch == '"')
          in_string = false;
      } else if (ch == '"') {
        in_string = true;
      } else if (ch == '[' || ch == '{') {
        if (++depth > kMaxJsonDepth)
          throw InputError({path + ": invalid JSON at line " + std::to_string(line) + ", column " +
                            std::to_string(column) + ": nested deeper than " +
                            std::to_string(kMaxJsonDepth) + " levels"});
      } else if (ch == ']' || ch == '}') {
        --depth;
      }
    }
  }
  // Duplicate keys: nlohmann keeps the last value silently, so the parser callback tracks the
  // keys of every open object (with the JSON path) and each repetition is an error.
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> seen;
  };
  std::vector<Frame> open;
  std::vector<std::string> duplicates;
  const auto next_element = [&open] {
    if (!open.empty() && open.back().array) ++open.back().index;
  };
  const nlohmann::json::parser_callback_t callback = [&](int, nlohmann::json::parse_event_t event,
                                                         nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      open.push_back({event == E::array_start, 0, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      if (!open.empty()) open.pop_back();
      next_element();
    } else if (event == E::value) {
      next_element();
    } else if (event == E::key && !open.empty()) {
      Frame& f = open.back();
      f.key = parsed.get<std::string>();
      if (!f.seen.insert(f.key).second) {
        std::string p;
        for (const Frame& g : open)
          p += g.array ? "[" + std::to_string(g.index) + "]" : (p.empty() ? "" : ".") + g.key;
        duplicates.push_back(path + ": " + p + ": duplicate key (give each key once)");
      }
    }
    return true;
  };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw InputError({path + ": invalid JSON: " + e.what()});
  }
  if (!duplicates.empty()) throw InputError(duplicates);
  return doc;
}

void JsonReader::error(const std::string& path, const std::string& value, const std::string& rule) {
  errors_.push_back(file_ + ": " + path + (value.empty() ? "" : " = " + value) + ": " + rule);
}
void JsonReader::error(const std::string& path, double value, const std::string& rule) {
  error(path, format_value(value), rule);
}

JsonReader::Object JsonReader::root(const nlohmann::json& doc) {
  if (!doc.is_object()) {
    error("(root)", dump_short(doc), "must be a JSON object");
    return Object(*this, nullptr, "");
  }
  return Object(*this, &doc, "");
}

JsonReader::Object::Object(JsonReader& reader, const nlohmann::json* obj, std::string path)
    : reader_(&reader), obj_(obj), path_(std::move(path)) {}

JsonReader::Object::~Object() {
  if (reader_ == nullptr || obj_ == nullptr) return;
  for (const auto& [key, value] : obj_->items()) {
    if (read_.count(key)) continue;
    // "notes": free documentation text allowed in every object (like "source", but optional).
    if (key == "notes") {
      if (!value.is_string()) reader_->error(path(key), "", "must be a string (documentation)");
      continue;
    }
    reader_->error(path(key), "", "unknown key");
  }
}

std::string JsonReader::Object::path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonReader::Object::has(const std::string& key) const {
  return obj_ != nullptr && obj_->contains(key);
}

std::vector<std::string> JsonReader::Object::keys() {
  std::vector<std::string> k;
  if (obj_ == nullptr) return k;
  for (const auto& [key, value] : obj_->items()) {
    k.push_back(key);
    read_.insert(key);
  }
  return k;
}

const nlohmann::json* JsonReader::Object::find(const std::string& key, bool required) {
  if (obj_ == nullptr) return nullptr;
  read_.insert(key);
  const auto it = obj_->find(key);
  if (it == obj_->end()) {
    if (required) reader_->error(path(key), "", "missing key");
    return nullptr;
  }
  return &*it;
}

double JsonReader::Object::number(const std::string& key, Range range,
                                  std::optional<double> fallback) {
  const nlohmann::json* j = find(key, !fallback.has_value());
  if (j == nullptr) return fallback.value_or(0.0);
  if (!j->is_number()) {
    reader_->error(path(key), dump_short(*j), "must be a number");
    return fallback.value_or(0.0);
  }
  const double v = j->get<double>();
  if (!std::isfinite(v)) {
    reader_->error(path(key), v, "must be finite");
    return 0.0;
  }
  if (range.min && (range.min_open ? !(v > *range.min) : !(v >= *range.min))) {
    reader_->error(
        path(key), v,
        std::string("must be ") + (range.min_open ? "> " : ">= ") + format_value(*range.min));
  } else if (range.max && (range.max_open ? !(v < *range.max) : !(v <= *range.max))) {
    reader_->error(
        path(key), v,
        std::string("must be ") + (range.max_open ? "< " : "<= ") + format_value(*range.max));
  }
  return v;
}

int JsonReader::Object::integer(const std::string& key, int min, int max,
                                std::optional<int> fallback) {
  const nlohmann::json* j = find(key, !fallback.has_value());
  if (j == nullptr) return fallback.value_or(min);
  if (!j->is_number_integer()) {
    reader_->error(path(key), dump_short(*j), "must be an integer");
    return fallback.value_or(min);
  }
  // Integers beyond long long (stored unsigned) must not wrap into the range.
  const bool huge = j->is_number_unsigned() && j->get<std::uint64_t>() > LLONG_MAX;
  const long long v = huge ? LLONG_MAX : j->get<long long>();
  if (v < min || v > max) {
    reader_->error(
        path(key), dump_short(*j),
        "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return min;
  }
  return static_cast<int>(v);
}

std::string JsonReader::Object::string(const std::string& key,
                                       const std::vector<std::string>& allowed,
                                       std::optional<std::string> fallback) {
  const nlohmann::json* j = find(key, !fallback.has_value());
  if (j == nullptr) return fallback.value_or("");
  if (!j->is_string()) {
    reader_->error(path(key), dump_short(*j), "must be a string");
    return fallback.value_or("");
  }
  std::string v = j->get<std::string>();
  if (!allowed.empty()) {
    bool found = false;
    for (const auto& a : allowed) found = found || a == v;
    if (!found) {
      std::string list;
      for (std::size_t i = 0; i < allowed.size(); ++i)
        list += (i ? ", " : "") + ("\"" + allowed[i] + "\"");
      reader_->error(path(key), "\"" + v + "\"", "must be one of " + list);
      return allowed.front();
    }
  }
  return v;
}

std::string JsonReader::Object::note(const std::string& key) {
  std::string v = string(key);
  if (has(key) && obj_->at(key).is_string() && v.empty())
    reader_->error(path(key), "\"\"", "must name the public source or state the assumption");
  return v;
}

std::vector<double> JsonReader::Object::numbers(const std::string& key, std::size_t min_size,
                                                std::size_t max_size, Range range) {
  const nlohmann::json* j = find(key, true);
  std::vector<double> out;
  if (j == nullptr) return out;
  if (!j->is_array()) {
    reader_->error(path(key), dump_short(*j), "must be an array of numbers");
    return out;
  }
  if (j->size() < min_size || j->size() > max_size) {
    reader_->error(path(key), dump_short(*j),
                   min_size == max_size
                       ? "must have exactly " + std::to_string(min_size) + " entries"
                       : "must have " + std::to_string(min_size) + " to " +
                             std::to_string(max_size) + " entries");
    return out;
  }
  for (std::size_t i = 0; i < j->size(); ++i) {
    const auto& e = (*j)[i];
    const std::string p = path(key) + "[" + std::to_string(i) + "]";
    if (!e.is_number()) {
      reader_->error(p, dump_short(e), "must be a number");
      continue;
    }
    const double v = e.get<double>();
    if (!std::isfinite(v))
      reader_->error(p, v, "must be finite");
    else if (range.min && (range.min_open ? !(v > *range.min) : !(v >= *range.min)))
      reader_->error(
          p, v,
          std::string("must be ") + (range.min_open ? "> " : ">= ") + format_value(*range.min));
    else if (range.max && (range.max_open ? !(v < *range.max) : !(v <= *range.max)))
      reader_->error(
          p, v,
          std::string("must be ") + (range.max_open ? "< " : "<= ") + format_value(*range.max));
    out.push_back(v);
  }
  return out;
}

std::vector<std::array<double, 3>> JsonReader::Object::points(const std::string& key,
                                                              std::size_t min_size,
                                                              std::size_t max_size) {
  const nlohmann::json* j = find(key, true);
  std::vector<std::array<double, 3>> out;
  if (j == nullptr) return out;
  if (!j->is_array() || j->size() < min_size || j->size() > max_size) {
    reader_->error(path(key), dump_short(*j),
                   "must be an array of " + std::to_string(min_size) + " to " +
                       std::to_string(max_size) + " points [x, y, z]");
    return out;
  }
  for (std::size_t i = 0; i < j->size(); ++i) {
    const auto& e = (*j)[i];
    const std::string p = path(key) + "[" + std::to_string(i) + "]";
    bool ok = e.is_array() && e.size() == 3;
    for (std::size_t c = 0; ok && c < 3; ++c)
      ok = e[c].is_number() && std::isfinite(e[c].get<double>());
    if (!ok) {
      reader_->error(p, dump_short(e), "must be a point [x, y, z] of finite numbers");
      continue;
    }
    out.push_back({e[0].get<double>(), e[1].get<double>(), e[2].get<double>()});
  }
  return out;
}

JsonReader::Object JsonReader::Object::object(const std::string& key, bool optional) {
  const nlohmann::json* j = find(key, !optional);
  if (j == nullptr) return Object(*reader_, nullptr, path(key));
  if (!j->is_object()) {
    reader_->error(path(key), dump_short(*j), "must be an object");
    return Object(*reader_, nullptr, path(key));
  }
  return Object(*reader_, j, path(key));
}

}  // namespace heliwake::model
