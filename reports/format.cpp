#include "reports/format.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "model/number_text.hpp"

namespace heliwake::reports {

namespace {

/// Appends the text of an integer (std::to_chars); doubles go through format_number.
template <class Number>
void append_number(Number v, std::string& out) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  if (res.ec != std::errc()) throw std::logic_error("format_number: to_chars failed");
  out.append(buf, res.ptr);
}

}  // namespace

std::string format_number(double v) { return model::format_value(v); }

Json json_number(double v) {
  if (std::isfinite(v)) return v;
  return format_number(v);
}

double number_from_json(const Json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw std::invalid_argument("expected a number or \"inf\"/\"-inf\"/\"nan\", got " + j.dump());
}

namespace {

bool is_scalar(const Json& j) { return !j.is_array() && !j.is_object(); }

/// A string exactly as nlohmann's dump() writes it: printable ASCII other than '"' and '\\' is
/// copied as is, anything else goes through nlohmann's escaping (and UTF-8 check).
void append_string(const std::string& s, std::string& out) {
  for (const char c : s) {
    const auto ch = static_cast<unsigned char>(c);
    if (ch < 0x20 || ch >= 0x7f || ch == '"' || ch == '\\') {
      out += Json(s).dump();
      return;
    }
  }
  out += '"';
  out += s;
  out += '"';
}

void dump_scalar(const Json& j, std::string& out) {
  switch (j.type()) {
    case Json::value_t::number_float: {
      const double v = j.get<double>();
      if (v == 0.0 && std::signbit(v)) {
        out += "-0.0";  // "-0" would parse back as the integer 0 and lose the sign
      } else if (std::isfinite(v)) {
        out += format_number(v);  // the one number formatter (model::format_value)
      } else {
        out += '"';
        out += format_number(v);
        out += '"';
      }
      break;
    }
    case Json::value_t::number_integer:
      append_number(j.get<Json::number_integer_t>(), out);
      break;
    case Json::value_t::number_unsigned:
      append_number(j.get<Json::number_unsigned_t>(), out);
      break;
    case Json::value_t::string:
      append_string(j.get_ref<const std::string&>(), out);
      break;
    default:
      out += j.dump();  // null, bool (and binary, which nothing writes)
  }
}

// Objects and arrays of containers one entry per line, indented two spaces per level; arrays
// of scalars on one line. Written straight into `out` (no per-value strings: a configuration
// file holds ~10^5 numbers).
void dump_value(const Json& j, int level, std::string& out) {
  const auto pad = static_cast<std::size_t>(2 * (level + 1));
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out.append(pad, ' ');
      append_string(it.key(), out);
      out += ": ";
      dump_value(it.value(), level + 1, out);
    }
    out += '\n';
    out.append(pad - 2, ' ');
    out += '}';
  } else if (j.is_array()) {
    bool scalars = true;
    for (const auto& e : j) scalars = scalars && is_scalar(e);
    if (j.empty()) {
      out += "[]";
    } else if (scalars) {
      out += '[';
      bool first = true;
      for (const auto& e : j) {
        if (!first) out += ", ";
        first = false;
        dump_scalar(e, out);
      }
      out += ']';
    } else {
      out += "[\n";
      bool first = true;
      for (const auto& e : j) {
        if (!first) out += ",\n";
        first = false;
        out.append(pad, ' ');
        dump_value(e, level + 1, out);
      }
      out += '\n';
      out.append(pad - 2, ' ');
      out += ']';
    }
  } else {
    dump_scalar(j, out);
  }
}

}  // namespace

std::string dump_json(const Json& j) {
  std::string out;
  dump_value(j, 0, out);
  out += '\n';
  return out;
}

CsvText::CsvText(std::initializer_list<std::string_view> header) {
  for (auto h : header) text(h);
  columns_ = fields_in_row_;
  end_row();
}

CsvText::CsvText(const std::vector<std::string>& header) {
  for (const auto& h : header) text(h);
  columns_ = fields_in_row_;
  end_row();
}

void CsvText::separator() {
  if (fields_in_row_ > 0) out_ += ',';
  ++fields_in_row_;
}

CsvText& CsvText::text(std::string_view field) {
  if (field.find_first_of(",\"\n\r") != std::string_view::npos)
    throw std::logic_error("CSV field with a separator or quote: " + std::string(field));
  separator();
  out_ += field;
  return *this;
}

CsvText& CsvText::number(double v) {
  separator();
  out_ += format_number(v);
  return *this;
}

CsvText& CsvText::free_text(std::string_view field) {
  std::string clean(field);
  for (char& ch : clean) {
    if (ch == ',' || ch == '"') ch = ';';
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return text(clean);
}

CsvText& CsvText::integer(long long v) {
  separator();
  out_ += std::to_string(v);
  return *this;
}

CsvText& CsvText::empty() {
  separator();
  return *this;
}

void CsvText::end_row() {
  if (columns_ != 0 && fields_in_row_ != columns_)
    throw std::logic_error("CSV row with " + std::to_string(fields_in_row_) +
                           " fields, header has " + std::to_string(columns_));
  out_ += '\n';
  fields_in_row_ = 0;
}

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.emplace_back(line.substr(start));
      break;
    }
    fields.emplace_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  return fields;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::invalid_argument(file + ": no column '" + std::string(name) + "'");
}

CsvTable parse_csv(const std::string& text, const std::string& file) {
  CsvTable t;
  t.file = file;
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    ++line_no;
    start = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    auto fields = split_csv_line(line);
    if (t.header.empty()) {
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size())
      throw std::invalid_argument(file + ":" + std::to_string(line_no) + ": " +
                                  std::to_string(fields.size()) + " fields, header has " +
                                  std::to_string(t.header.size()));
    t.rows.push_back(std::move(fields));
  }
  if (t.header.empty()) throw std::invalid_argument(file + ": empty CSV file (no header)");
  return t;
}

double parse_number(std::string_view field) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (field == "inf") return std::numeric_limits<double>::infinity();
  if (field == "-inf") return -std::numeric_limits<double>::infinity();
  if (field == "nan") return std::numeric_limits<double>::quiet_NaN();
  double v = 0;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), v);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size())
    throw std::invalid_argument("'" + std::string(field) + "' is not a number");
  return v;
}

}  // namespace heliwake::reports
