#pragma once
// Strict JSON reading with error collection (STYLE.md 3-4): every problem is reported as
// "<file>: <json.path> = <value>: <rule>", all of them at once, and unknown or missing keys are
// errors. Used only by the case and point loaders.

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/number_text.hpp"

namespace heliwake::model {

/// Thrown when an input file is invalid; `what()` lists every violation, one per line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::vector<std::string>& messages);
  const std::vector<std::string>& messages() const noexcept { return messages_; }

 private:
  std::vector<std::string> messages_;
};

/// Limits of an input file, checked before parsing.
inline constexpr std::uintmax_t kMaxInputBytes = 16u << 20;  ///< 16 MiB
inline constexpr int kMaxJsonDepth = 64;                     ///< nested arrays and objects

/// Reads a JSON file (a regular file, at most kMaxInputBytes, nested at most kMaxJsonDepth),
/// throwing InputError("<file>: cannot read ..." / "invalid JSON ...").
nlohmann::json read_json_file(const std::string& path);
/// The same checks and parse for JSON text already in memory; `path` names it in the messages.
nlohmann::json parse_json_text(const std::string& text, const std::string& path);

/// Walks one JSON object, recording which keys were read so that unknown keys can be reported.
class JsonReader {
 public:
  JsonReader(const std::string& file, std::vector<std::string>& errors)
      : file_(file), errors_(errors) {}

  /// A numeric range rule: lower/upper bounds, open or closed.
  struct Range {
    std::optional<double> min, max;
    bool min_open = false, max_open = false;
  };
  static Range positive() { return {0.0, std::nullopt, true, false}; }
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  static Range any() { return {}; }

  /// Object view: `path` is the dotted JSON path of `obj` ("" for the root).
  class Object {
   public:
    Object(JsonReader& reader, const nlohmann::json* obj, std::string path);
    ~Object();
    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;
    Object(Object&& o) noexcept
        : reader_(o.reader_), obj_(o.obj_), path_(std::move(o.path_)), read_(std::move(o.read_)) {
      o.obj_ = nullptr;
    }
    Object& operator=(Object&&) = delete;

    double number(const std::string& key, Range range = any(), std::optional<double> fallback = {});
    int integer(const std::string& key, int min, int max, std::optional<int> fallback = {});
    std::string string(const std::string& key, const std::vector<std::string>& allowed = {},
                       std::optional<std::string> fallback = {});
    /// A string used as documentation (e.g. "source"): required, non-empty.
    std::string note(const std::string& key);
    std::vector<double> numbers(const std::string& key, std::size_t min_size, std::size_t max_size,
                                Range range = any());
    /// An array of 3-vectors ([[x, y, z], ...]) with min..max entries; all finite.
    std::vector<std::array<double, 3>> points(const std::string& key, std::size_t min_size,
                                              std::size_t max_size);
    /// Nested object; if absent and `optional`, returns a view of an empty object.
    Object object(const std::string& key, bool optional = false);
    bool has(const std::string& key) const;
    /// Keys of the object (sorted), marking them as read.
    std::vector<std::string> keys();
    std::string path(const std::string& key) const;
    bool valid() const { return obj_ != nullptr; }

   private:
    const nlohmann::json* find(const std::string& key, bool required);
    JsonReader* reader_;
    const nlohmann::json* obj_;
    std::string path_;
    std::set<std::string> read_;
  };

  Object root(const nlohmann::json& doc);
  void error(const std::string& path, const std::string& value, const std::string& rule);
  void error(const std::string& path, double value, const std::string& rule);
  const std::string& file() const { return file_; }
  bool ok() const { return errors_.empty(); }

 private:
  std::string file_;
  std::vector<std::string>& errors_;
};

}  // namespace heliwake::model
