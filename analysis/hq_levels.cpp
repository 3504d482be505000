#include "analysis/hq_levels.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "model/json_reader.hpp"

namespace heliwake::analysis {

namespace {

using model::JsonReader;
using Json = nlohmann::json;

constexpr std::size_t kMaxCharts = 1000, kMaxPolygons = 100, kMaxVertices = 1000;
/// Largest vertex coordinate: far beyond any bandwidth, delay, damping or frequency, and small
/// enough that the shape checks and the boundary tolerance cannot overflow.
constexpr double kMaxCoordinate = 1e6;
/// "On the boundary": within this fraction of the polygon's bounding-box diagonal.
constexpr double kBoundaryTolerance = 1e-12;

std::string hq_short(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

bool hq_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

/// Twice the signed area of triangle (a, b, c): > 0 counter-clockwise.
double hq_orient(const HqVertex& a, const HqVertex& b, const HqVertex& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// p (collinear with a-b) lies within the bounding box of segment a-b.
bool hq_within(const HqVertex& a, const HqVertex& b, const HqVertex& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) &&
         std::min(a[1], b[1]) <= p[1] && p[1] <= std::max(a[1], b[1]);
}

/// Closed segments a-b and c-d have a point in common (touching counts).
bool segments_meet(const HqVertex& a, const HqVertex& b, const HqVertex& c, const HqVertex& d) {
  const double d1 = hq_orient(c, d, a), d2 = hq_orient(c, d, b), d3 = hq_orient(a, b, c),
               d4 = hq_orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && hq_within(c, d, a)) || (d2 == 0 && hq_within(c, d, b)) ||
         (d3 == 0 && hq_within(a, b, c)) || (d4 == 0 && hq_within(a, b, d));
}

double distance_to_segment(const HqVertex& a, const HqVertex& b, double x, double y) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - (a[0] + t * ex), y - (a[1] + t * ey));
}

std::string vertex_path(const std::string& vertices, std::size_t i) {
  return vertices + "[" + std::to_string(i) + "]";
}

/// Validates a closed polygon's shape; records the first problem. `path` is the vertices' path.
void check_polygon(JsonReader& reader, const std::string& path, const std::vector<HqVertex>& v) {
  const std::size_t n = v.size();
  if (v.front() != v.back()) {
    reader.error(
        path + "[" + std::to_string(n - 1) + "]",
        "[" + model::format_value(v.back()[0]) + "," + model::format_value(v.back()[1]) + "]",
        "the polygon must be closed: the last vertex must repeat the first");
    return;
  }
  for (std::size_t i = 1; i < n; ++i)
    if (v[i] == v[i - 1]) {
      reader.error(vertex_path(path, i), "", "repeats the vertex before it (a zero-length edge)");
      return;
    }
  const std::size_t m = n - 1;  // edges: v[i] -> v[i + 1]
  if (m < 3) {
    reader.error(path, "", "a polygon needs at least 3 distinct vertices (4 with the closing one)");
    return;
  }
  auto edge = [&](std::size_t i) {
    return "edges " + std::to_string(i) + " (vertices " + std::to_string(i) + "-" +
           std::to_string(i + 1) + ")";
  };
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      const bool next = j == i + 1, wrap = i == 0 && j == m - 1;
      if (next || wrap) {
        // Adjacent edges share one vertex s; they must not fold back along each other.
        const HqVertex& s = next ? v[j] : v[0];
        const HqVertex& a = next ? v[i] : v[m - 1];
        const HqVertex& b = next ? v[j + 1] : v[1];
        const double dot = (s[0] - a[0]) * (b[0] - s[0]) + (s[1] - a[1]) * (b[1] - s[1]);
        if (hq_orient(a, s, b) == 0 && dot < 0) {
          reader.error(path, "",
                       "the polygon must be simple: " + edge(i) + " and " + std::to_string(j) +
                           " fold back on each other");
          return;
        }
        continue;
      }
      if (segments_meet(v[i], v[i + 1], v[j], v[j + 1])) {
        reader.error(path, "",
                     "the polygon must be simple: " + edge(i) + " and " + std::to_string(j) +
                         " (vertices " + std::to_string(j) + "-" + std::to_string(j + 1) +
                         ") meet");
        return;
      }
    }
  double area2 = 0;
  for (std::size_t i = 0; i < m; ++i) area2 += v[i][0] * v[i + 1][1] - v[i + 1][0] * v[i][1];
  if (area2 == 0) reader.error(path, "", "the polygon encloses no area");
}

/// The vertices at `path` (an array of [x, y] pairs of finite numbers); empty after an error.
std::vector<HqVertex> read_vertices(JsonReader& reader, const Json* j, const std::string& path) {
  std::vector<HqVertex> out;
  if (j == nullptr) {
    reader.error(path, "", "missing key");
    return out;
  }
  if (!j->is_array() || j->size() < 4 || j->size() > kMaxVertices) {
    reader.error(path, hq_short(*j),
                 "must be an array of 4 to " + std::to_string(kMaxVertices) +
                     " vertices [x, y], the last repeating the first");
    return out;
  }
  bool ok = true;
  for (std::size_t i = 0; i < j->size(); ++i) {
    const Json& e = (*j)[i];
    bool good = e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number();
    if (good)
      good = std::abs(e[0].get<double>()) <= kMaxCoordinate &&
             std::abs(e[1].get<double>()) <= kMaxCoordinate;
    if (!good) {
      reader.error(vertex_path(path, i), hq_short(e),
                   "must be a vertex [x, y] of numbers of magnitude at most 1e6");
      ok = false;
      continue;
    }
    out.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  if (!ok) return {};
  check_polygon(reader, path, out);
  return out;
}

/// `key` of object `j` (nullptr if absent).
const Json* hq_member(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

HqChart read_chart(JsonReader& reader, const Json& cj, const std::string& cpath) {
  HqChart c;
  // The scalar keys through JsonReader (unknown keys reported); polygons by hand.
  Json scalars = cj;
  scalars.erase("polygons");
  const Json* plane_raw = hq_member(cj, "plane");
  const bool midterm = plane_raw != nullptr && plane_raw->is_string() &&
                       plane_raw->get<std::string>() == kHqMidTermPlane;
  const bool bandwidth = plane_raw != nullptr && plane_raw->is_string() &&
                         plane_raw->get<std::string>() == kHqBandwidthPlane;
  if (midterm && scalars.contains("axis")) {
    reader.error(cpath + ".axis", hq_short(scalars["axis"]),
                 "a damping/wn_rad_s chart names its `mode`, not an axis");
    scalars.erase("axis");
  }
  if (bandwidth && scalars.contains("mode")) {
    reader.error(cpath + ".mode", hq_short(scalars["mode"]),
                 "an omega_bw_rad_s/phase_delay_s chart names its `axis`, not a mode");
    scalars.erase("mode");
  }
  {
    JsonReader::Object o(reader, &scalars, cpath);
    c.name = o.string("name");
    if (o.has("name") && scalars["name"].is_string() && !hq_identifier(c.name))
      reader.error(o.path("name"), "\"" + c.name + "\"",
                   "must be 1 to 64 characters of a-z, 0-9 and _ (it names a figure file)");
    c.source = o.note("source");
    const std::string plane =
        o.string("plane", {std::string(kHqBandwidthPlane), std::string(kHqMidTermPlane)});
    c.plane = plane == kHqMidTermPlane ? HqPlane::kMidTerm : HqPlane::kBandwidth;
    if (c.plane == HqPlane::kBandwidth)
      c.subject = o.string("axis", {kHqAxes.begin(), kHqAxes.end()});
    else
      c.subject = o.string("mode", {kHqMidTermModes.begin(), kHqMidTermModes.end()});
    c.task_class = o.string("task_class");
    if (o.has("task_class") && scalars["task_class"].is_string() && !hq_identifier(c.task_class))
      reader.error(o.path("task_class"), "\"" + c.task_class + "\"",
                   "must be 1 to 64 characters of a-z, 0-9 and _");
    c.speed_from_kt = o.number("speed_from_kt", JsonReader::between(0.0, 400.0));
    c.speed_below_kt = o.number("speed_below_kt", JsonReader::positive());
    if (o.has("speed_from_kt") && o.has("speed_below_kt") && scalars["speed_from_kt"].is_number() &&
        scalars["speed_below_kt"].is_number() && c.speed_below_kt > 0 &&
        !(c.speed_below_kt > c.speed_from_kt))
      reader.error(o.path("speed_below_kt"), c.speed_below_kt,
                   "must be > speed_from_kt = " + model::format_value(c.speed_from_kt) +
                       " (the chart applies for speed_from_kt <= V < speed_below_kt)");
    c.outside_level = o.has("outside_level") ? o.integer("outside_level", 1, 3) : 0;
  }
  const std::string ppath = cpath + ".polygons";
  const Json* polygons = hq_member(cj, "polygons");
  if (polygons == nullptr) {
    reader.error(ppath, "", "missing key");
    return c;
  }
  if (!polygons->is_array() || polygons->empty() || polygons->size() > kMaxPolygons) {
    reader.error(ppath, hq_short(*polygons),
                 "must be an array of 1 to " + std::to_string(kMaxPolygons) + " polygons");
    return c;
  }
  for (std::size_t k = 0; k < polygons->size(); ++k) {
    const Json& pj = (*polygons)[k];
    const std::string path = ppath + "[" + std::to_string(k) + "]";
    if (!pj.is_object()) {
      reader.error(path, hq_short(pj), "must be an object {\"level\", \"vertices\"}");
      continue;
    }
    HqPolygon p;
    Json rest = pj;
    rest.erase("vertices");
    {
      JsonReader::Object o(reader, &rest, path);
      p.level = o.integer("level", 1, 3);
    }
    p.vertices = read_vertices(reader, hq_member(pj, "vertices"), path + ".vertices");
    c.polygons.push_back(std::move(p));
  }
  return c;
}

}  // namespace

std::string_view hq_plane_name(HqPlane plane) {
  return plane == HqPlane::kMidTerm ? kHqMidTermPlane : kHqBandwidthPlane;
}

std::vector<std::string> HqBoundaries::task_classes() const {
  std::vector<std::string> out;
  for (const HqChart& c : charts)
    if (std::find(out.begin(), out.end(), c.task_class) == out.end()) out.push_back(c.task_class);
  return out;
}

bool HqBoundaries::names(HqPlane plane, std::string_view subject) const {
  return std::any_of(charts.begin(), charts.end(),
                     [&](const HqChart& c) { return c.plane == plane && c.subject == subject; });
}

HqBoundaries hq_boundaries_from_json(const Json& doc, const std::string& file) {
  std::vector<std::string> errors;
  JsonReader reader(file, errors);
  HqBoundaries b;
  b.file = file;
  if (!doc.is_object()) {
    reader.error("(root)", hq_short(doc), "must be a JSON object");
    throw model::InputError(errors);
  }
  Json scalars = doc;
  scalars.erase("charts");
  {
    JsonReader::Object o(reader, &scalars, "");
    o.string("format", {kHqBoundariesFormat});
    o.integer("format_version", kHqBoundariesFormatVersion, kHqBoundariesFormatVersion);
    b.source = o.note("source");
  }
  const Json* charts = hq_member(doc, "charts");
  if (charts == nullptr) {
    reader.error("charts", "", "missing key");
  } else if (!charts->is_array() || charts->empty() || charts->size() > kMaxCharts) {
    reader.error("charts", hq_short(*charts),
                 "must be an array of 1 to " + std::to_string(kMaxCharts) + " charts");
  } else {
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < charts->size(); ++i) {
      const Json& cj = (*charts)[i];
      const std::string path = "charts[" + std::to_string(i) + "]";
      if (!cj.is_object()) {
        reader.error(path, hq_short(cj), "must be an object (a chart)");
        continue;
      }
      b.charts.push_back(read_chart(reader, cj, path));
      paths.push_back(path);
    }
    // Unique names; no two charts for the same points.
    for (std::size_t j = 0; j < b.charts.size(); ++j)
      for (std::size_t i = 0; i < j; ++i) {
        const HqChart &a = b.charts[i], &c = b.charts[j];
        if (!a.name.empty() && a.name == c.name)
          reader.error(paths[j] + ".name", "\"" + c.name + "\"",
                       "is also the name of " + paths[i] + " (names must be unique)");
        if (a.plane == c.plane && a.subject == c.subject && a.task_class == c.task_class &&
            a.speed_from_kt < c.speed_below_kt && c.speed_from_kt < a.speed_below_kt)
          reader.error(paths[j], "",
                       "applies to the same points as " + paths[i] + " (plane " +
                           std::string(hq_plane_name(c.plane)) + ", " + c.subject +
                           ", task_class " + c.task_class +
                           ", overlapping speeds): a point must have at most one chart");
      }
  }
  if (!errors.empty()) throw model::InputError(errors);
  return b;
}

HqBoundaries load_hq_boundaries(const std::string& path) {
  return hq_boundaries_from_json(model::read_json_file(path), path);
}

bool polygon_contains(const std::vector<HqVertex>& v, double x, double y) {
  if (v.size() < 4 || std::isnan(x) || std::isnan(y)) return false;
  double x0 = v[0][0], x1 = x0, y0 = v[0][1], y1 = y0;
  for (const HqVertex& p : v) {
    x0 = std::min(x0, p[0]);
    x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  }
  const double tol = kBoundaryTolerance * std::hypot(x1 - x0, y1 - y0);
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    if (distance_to_segment(v[i], v[i + 1], x, y) <= tol) return true;
  // Even-odd rule, ray towards +x; an edge counts if it spans y half-open (lower end included).
  bool inside = false;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const HqVertex &a = v[i], &b = v[i + 1];
    if ((a[1] > y) != (b[1] > y)) {
      const double xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x < xc) inside = !inside;
    }
  }
  return inside;
}

int find_hq_chart(const HqBoundaries& b, HqPlane plane, std::string_view subject,
                  std::string_view task_class, double speed_kt) {
  for (std::size_t i = 0; i < b.charts.size(); ++i) {
    const HqChart& c = b.charts[i];
    if (c.plane == plane && c.subject == subject && c.task_class == task_class &&
        c.speed_from_kt <= speed_kt && speed_kt < c.speed_below_kt)
      return static_cast<int>(i);
  }
  return -1;
}

int chart_level(const HqChart& chart, double x, double y) {
  if (std::isnan(x) || std::isnan(y)) return 0;
  int best = 0;
  for (const HqPolygon& p : chart.polygons)
    if ((best == 0 || p.level < best) && polygon_contains(p.vertices, x, y)) best = p.level;
  return best != 0 ? best : chart.outside_level;
}

HqLevel hq_level(const HqBoundaries& b, const HqPoint& point) {
  HqLevel out;
  out.chart = find_hq_chart(b, point.plane, point.subject, point.task_class, point.speed_kt);
  if (out.chart >= 0)
    out.level = chart_level(b.charts[static_cast<std::size_t>(out.chart)], point.x, point.y);
  return out;
}

std::vector<HqLevel> hq_levels(const HqBoundaries& b, const std::vector<HqPoint>& points) {
  std::vector<HqLevel> out;
  out.reserve(points.size());
  for (const HqPoint& p : points) out.push_back(hq_level(b, p));
  return out;
}

}  // namespace heliwake::analysis
