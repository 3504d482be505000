// User-supplied handling-qualities charts (analysis/hq_levels.hpp): the loader's messages for
// every field, its robustness on arbitrary JSON, point-in-polygon on edges, vertices and a
// concave polygon, the best-Level rule, and chart selection by plane, subject, class and speed.
// Every polygon here is synthetic (no ADS-33 boundaries).

#include "analysis/hq_levels.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/json_reader.hpp"

namespace {

using namespace heliwake::analysis;
using heliwake::model::InputError;
using Json = nlohmann::json;
namespace fs = std::filesystem;

const std::string kSynthetic =
    std::string(HELIWAKE_SOURCE_DIR) + "/tests/reports/hq_boundaries_synthetic.json";
constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();

/// The unit square [0, 1]^2, closed.
std::vector<HqVertex> square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
}

/// A minimal valid file: one bandwidth chart and one mid-term chart.
Json minimal() {
  return Json::parse(R"json({
    "format": "heliwake-hq-boundaries", "format_version": 1,
    "source": "SYNTHETIC test boundaries (not ADS-33)",
    "charts": [
      {"name": "a", "source": "SYNTHETIC", "plane": "omega_bw_rad_s/phase_delay_s",
       "axis": "pitch", "task_class": "t", "speed_from_kt": 0, "speed_below_kt": 45,
       "polygons": [{"level": 1, "vertices": [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]}]},
      {"name": "b", "source": "SYNTHETIC", "plane": "damping/wn_rad_s",
       "mode": "phugoid", "task_class": "t", "speed_from_kt": 0, "speed_below_kt": 45,
       "outside_level": 3,
       "polygons": [{"level": 2, "vertices": [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]}]}
    ]})json");
}

/// The messages of loading `doc` (empty if it loads).
std::vector<std::string> errors_of(const Json& doc) {
  try {
    (void)hq_boundaries_from_json(doc, "f.json");
  } catch (const InputError& e) {
    return e.messages();
  }
  return {};
}

/// `doc` with the value at JSON pointer `where` replaced (or removed if `value` is discarded).
Json with(Json doc, const std::string& where, const Json& value) {
  doc[Json::json_pointer(where)] = value;
  return doc;
}
Json without(Json doc, const std::string& parent, const std::string& key) {
  doc[Json::json_pointer(parent)].erase(key);
  return doc;
}

/// Exactly one message, naming the file and `path`, containing `rule`.
void expect_error(const Json& doc, const std::string& path, const std::string& rule) {
  const std::vector<std::string> e = errors_of(doc);
  ASSERT_EQ(e.size(), 1u) << path << ": " << ::testing::PrintToString(e);
  EXPECT_EQ(e[0].rfind("f.json: " + path, 0), 0u) << e[0];
  EXPECT_NE(e[0].find(rule), std::string::npos) << e[0];
}

TEST(HqBoundaries, SyntheticTestFileLoadsAndIsMarkedSynthetic) {
  const HqBoundaries b = load_hq_boundaries(kSynthetic);
  ASSERT_EQ(b.charts.size(), 7u);
  EXPECT_EQ(b.source.rfind("SYNTHETIC", 0), 0u);
  for (const HqChart& c : b.charts) EXPECT_EQ(c.source.rfind("SYNTHETIC", 0), 0u) << c.name;
  EXPECT_EQ(b.task_classes(), (std::vector<std::string>{"synthetic_tracking", "synthetic_other"}));
  EXPECT_TRUE(b.names(HqPlane::kMidTerm, "dutch_roll"));
  EXPECT_FALSE(b.names(HqPlane::kMidTerm, "short_period"));
  EXPECT_FALSE(b.names(HqPlane::kBandwidth, "heading"));
  EXPECT_EQ(b.charts[0].polygons[0].vertices.size(), 7u);
  EXPECT_EQ(b.charts[0].outside_level, 3);
  EXPECT_EQ(b.charts[1].outside_level, 0);
  EXPECT_TRUE(errors_of(minimal()).empty());
}

TEST(HqBoundaries, EachFieldHasItsMessage) {
  const Json m = minimal();
  expect_error(Json::array(), "(root)", "must be a JSON object");
  expect_error(with(m, "/format", "heliwake-case"), "format", "must be one of");
  expect_error(without(m, "", "format"), "format", "missing key");
  expect_error(with(m, "/format_version", 2), "format_version", "must be an integer in [1, 1]");
  expect_error(with(m, "/source", ""), "source", "must name the public source");
  expect_error(with(m, "/extra", 1), "extra", "unknown key");
  expect_error(with(m, "/charts", Json::array()), "charts", "must be an array of 1 to");
  expect_error(with(m, "/charts", Json::object()), "charts", "must be an array of 1 to");
  expect_error(without(m, "", "charts"), "charts", "missing key");
  expect_error(with(m, "/charts/1", 3), "charts[1]", "must be an object");
  expect_error(with(m, "/charts/0/name", "Pitch low"), "charts[0].name", "a-z, 0-9 and _");
  expect_error(with(m, "/charts/1/name", "a"), "charts[1].name", "also the name of charts[0]");
  expect_error(without(m, "/charts/0", "source"), "charts[0].source", "missing key");
  expect_error(with(m, "/charts/0/plane", "s_plane"), "charts[0].plane", "must be one of");
  expect_error(with(m, "/charts/0/axis", "yaw"), "charts[0].axis", "must be one of");
  expect_error(without(m, "/charts/0", "axis"), "charts[0].axis", "missing key");
  expect_error(with(m, "/charts/0/mode", "phugoid"), "charts[0].mode", "names its `axis`");
  expect_error(with(m, "/charts/1/axis", "pitch"), "charts[1].axis", "names its `mode`");
  expect_error(with(m, "/charts/1/mode", "spiral"), "charts[1].mode", "must be one of");
  expect_error(with(m, "/charts/0/task_class", "A B"), "charts[0].task_class", "a-z, 0-9");
  expect_error(with(m, "/charts/0/task_class", 7), "charts[0].task_class", "must be a string");
  expect_error(with(m, "/charts/0/speed_from_kt", -5), "charts[0].speed_from_kt", ">= 0");
  expect_error(with(m, "/charts/0/speed_from_kt", "0"), "charts[0].speed_from_kt",
               "must be a number");
  expect_error(with(m, "/charts/0/speed_below_kt", 0), "charts[0].speed_below_kt", "> 0");
  expect_error(with(m, "/charts/0/speed_from_kt", 60), "charts[0].speed_below_kt",
               "must be > speed_from_kt = 60");
  expect_error(with(m, "/charts/1/outside_level", 4), "charts[1].outside_level", "[1, 3]");
  expect_error(with(m, "/charts/0/colour", "red"), "charts[0].colour", "unknown key");
  expect_error(without(m, "/charts/0", "polygons"), "charts[0].polygons", "missing key");
  expect_error(with(m, "/charts/0/polygons", Json::array()), "charts[0].polygons",
               "1 to 100 polygons");
  expect_error(with(m, "/charts/0/polygons/0", "square"), "charts[0].polygons[0]",
               "must be an object");
  expect_error(with(m, "/charts/0/polygons/0/level", 0), "charts[0].polygons[0].level", "[1, 3]");
  expect_error(with(m, "/charts/0/polygons/0/fill", true), "charts[0].polygons[0].fill",
               "unknown key");
  expect_error(without(m, "/charts/0/polygons/0", "vertices"), "charts[0].polygons[0].vertices",
               "missing key");
  expect_error(with(m, "/charts/0/polygons/0/vertices", Json::parse("[[0,0],[1,0],[0,0]]")),
               "charts[0].polygons[0].vertices", "4 to 1000 vertices");
  expect_error(with(m, "/charts/0/polygons/0/vertices/2", Json::parse("[1, 1, 1]")),
               "charts[0].polygons[0].vertices[2]", "must be a vertex [x, y]");
  expect_error(with(m, "/charts/0/polygons/0/vertices/2/0", "1"),
               "charts[0].polygons[0].vertices[2]", "numbers of magnitude at most 1e6");
  expect_error(with(m, "/charts/0/polygons/0/vertices/2/1", 2e6),
               "charts[0].polygons[0].vertices[2]", "numbers of magnitude at most 1e6");
  // Shape: closed, no zero-length edge, simple.
  expect_error(with(m, "/charts/0/polygons/0/vertices/4", Json::parse("[0, 0.5]")),
               "charts[0].polygons[0].vertices[4]", "must be closed");
  expect_error(with(m, "/charts/0/polygons/0/vertices",
                    Json::parse("[[0,0],[1,0],[1,0],[1,1],[0,1],[0,0]]")),
               "charts[0].polygons[0].vertices[2]", "zero-length edge");
  expect_error(with(m, "/charts/0/polygons/0/vertices",
                    Json::parse("[[0,0],[1,1],[1,0],[0,1],[0,0]]")),  // a bow tie
               "charts[0].polygons[0].vertices", "must be simple");
  expect_error(with(m, "/charts/0/polygons/0/vertices",
                    Json::parse("[[0,0],[2,0],[1,0],[1,1],[0,0]]")),  // folds back on itself
               "charts[0].polygons[0].vertices", "fold back");
  expect_error(with(m, "/charts/0/polygons/0/vertices",  // touches itself at a vertex
                    Json::parse("[[0,0],[2,0],[2,2],[1,0],[0,2],[0,0]]")),
               "charts[0].polygons[0].vertices", "must be simple");
  // Two charts for the same points.
  Json twice = m;
  twice["charts"].push_back(m["charts"][0]);
  twice["charts"][2]["name"] = "c";
  twice["charts"][2]["speed_from_kt"] = 44;
  twice["charts"][2]["speed_below_kt"] = 100;
  expect_error(twice, "charts[2]", "applies to the same points as charts[0]");
  // Adjacent speed ranges (from <= V < below) do not overlap; another class does not either.
  twice["charts"][2]["speed_from_kt"] = 45;
  EXPECT_TRUE(errors_of(twice).empty());
  twice["charts"][2]["speed_from_kt"] = 0;
  twice["charts"][2]["task_class"] = "other";
  EXPECT_TRUE(errors_of(twice).empty());
}

TEST(HqBoundaries, EveryViolationIsListedAtOnce) {
  Json m = minimal();
  m["format_version"] = 3;
  m["charts"][0]["axis"] = "yaw";
  m["charts"][1]["polygons"][0]["level"] = 7;
  EXPECT_EQ(errors_of(m).size(), 3u);
}

TEST(HqBoundaries, FileErrorsNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("heliwake_hq_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << "{\"format\": ";
  try {
    (void)load_hq_boundaries(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ": invalid JSON", 0), 0u) << e.what();
  }
  try {
    (void)load_hq_boundaries((dir / "missing.json").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json: cannot read file"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(HqBoundaries, AnyJsonInAnyPlaceIsAnInputErrorNeverACrash) {
  // Every value of the minimal file (recursively) replaced by each of a set of odd values: the
  // loader either accepts the document or throws InputError (a structured fuzz; the fuzz target
  // of the case loader covers the JSON parser itself).
  const std::vector<Json> odd{nullptr,
                              true,
                              "x",
                              -1,
                              0,
                              1e308,
                              18446744073709551615ull,
                              Json::array(),
                              Json::object(),
                              Json::parse("[[]]"),
                              Json::parse("[{}]"),
                              Json::parse("[[1e308, -1e308]]")};
  const Json m = minimal();
  std::vector<std::string> pointers;
  std::function<void(const Json&, const std::string&)> walk = [&](const Json& j,
                                                                  const std::string& at) {
    pointers.push_back(at);
    if (j.is_object())
      for (const auto& [k, v] : j.items()) walk(v, at + "/" + k);
    else if (j.is_array())
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], at + "/" + std::to_string(i));
  };
  walk(m, "");
  int rejected = 0;
  for (const std::string& p : pointers)
    for (const Json& v : odd) {
      const Json doc = p.empty() ? v : with(m, p, v);
      try {
        (void)hq_boundaries_from_json(doc, "f.json");
      } catch (const InputError& e) {
        ++rejected;
        for (const std::string& msg : e.messages()) EXPECT_EQ(msg.rfind("f.json: ", 0), 0u) << msg;
      }
    }
  EXPECT_GT(rejected, static_cast<int>(pointers.size()));
}

TEST(HqPolygon, SquareInsideOutsideEdgesAndVertices) {
  const auto s = square(0, 0, 1, 1);
  EXPECT_TRUE(polygon_contains(s, 0.5, 0.5));
  EXPECT_FALSE(polygon_contains(s, 1.5, 0.5));
  EXPECT_FALSE(polygon_contains(s, -0.5, 0.5));
  EXPECT_FALSE(polygon_contains(s, 0.5, 1.0 + 1e-9));
  // The boundary belongs to the polygon: every edge, every vertex.
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {0, 0.5}, {1, 0.5}, {0.5, 0}, {0.5, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 1}})
    EXPECT_TRUE(polygon_contains(s, x, y)) << x << "," << y;
  EXPECT_FALSE(polygon_contains(s, kNotANumber, 0.5));
  EXPECT_FALSE(polygon_contains(s, 0.5, kNotANumber));
}

TEST(HqPolygon, ConcavePolygonExcludesItsNotch) {
  // The L of the synthetic file: [3, 10] x [0, 0.1] and [3, 5] x [0.1, 0.3]; notch (5, 10] x
  // (0.1, 0.3] outside. Clockwise order as well as counter-clockwise.
  std::vector<HqVertex> l{{3, 0}, {10, 0}, {10, 0.1}, {5, 0.1}, {5, 0.3}, {3, 0.3}, {3, 0}};
  for (int pass = 0; pass < 2; ++pass) {
    EXPECT_TRUE(polygon_contains(l, 4, 0.2));      // in the upright
    EXPECT_TRUE(polygon_contains(l, 8, 0.05));     // in the foot
    EXPECT_FALSE(polygon_contains(l, 8, 0.2));     // in the notch
    EXPECT_TRUE(polygon_contains(l, 5, 0.1));      // the inner corner
    EXPECT_TRUE(polygon_contains(l, 7, 0.1));      // the notch's lower edge
    EXPECT_TRUE(polygon_contains(l, 5, 0.2));      // the notch's left edge
    EXPECT_FALSE(polygon_contains(l, 5.01, 0.2));  // just inside the notch
    EXPECT_FALSE(polygon_contains(l, 2, 0.1));     // left, at a vertex's height (ray through it)
    EXPECT_FALSE(polygon_contains(l, 11, 0.1));
    std::reverse(l.begin(), l.end());
  }
}

TEST(HqPolygon, RayThroughVerticesAndSlantedEdges) {
  // A diamond: the ray from a point level with its side vertices passes through both.
  const std::vector<HqVertex> d{{0, -1}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  EXPECT_TRUE(polygon_contains(d, 0, 0));
  EXPECT_FALSE(polygon_contains(d, -2, 0));
  EXPECT_FALSE(polygon_contains(d, -2, 1));  // level with the top vertex
  EXPECT_FALSE(polygon_contains(d, 0.6, 0.6));
  // A point computed on a slanted edge (rounded) is on the boundary; 1e-9 off it is not.
  const double t = 0.3;
  EXPECT_TRUE(polygon_contains(d, 1 - t, t));
  EXPECT_TRUE(polygon_contains(d, std::cos(0.7) / (std::cos(0.7) + std::sin(0.7)),
                               std::sin(0.7) / (std::cos(0.7) + std::sin(0.7))));
  EXPECT_FALSE(polygon_contains(d, 1 - t + 1e-9, t + 1e-9));
}

TEST(HqLevels, BestLevelOfTheContainingPolygonsAndTheOutsideLevel) {
  HqChart c;
  c.polygons = {{2, square(0, 0, 2, 2)}, {1, square(0, 0, 1, 1)}, {3, square(-5, -5, 5, 5)}};
  EXPECT_EQ(chart_level(c, 0.5, 0.5), 1);
  EXPECT_EQ(chart_level(c, 1.0, 0.5), 1);  // the shared boundary: the better Level
  EXPECT_EQ(chart_level(c, 1.5, 0.5), 2);
  EXPECT_EQ(chart_level(c, 2.0, 2.0), 2);
  EXPECT_EQ(chart_level(c, 4.0, 0.5), 3);
  EXPECT_EQ(chart_level(c, 6.0, 0.5), 0);  // in no polygon, no outside Level
  c.outside_level = 3;
  EXPECT_EQ(chart_level(c, 6.0, 0.5), 3);
  EXPECT_EQ(chart_level(c, kNotANumber, 0.5), 0);  // an undefined measure has no Level
}

TEST(HqLevels, ChartSelectionByPlaneSubjectClassAndSpeed) {
  const HqBoundaries b = load_hq_boundaries(kSynthetic);
  auto chart_name = [&](HqPlane plane, const char* subject, const char* task_class, double v) {
    const int i = find_hq_chart(b, plane, subject, task_class, v);
    return i < 0 ? std::string() : b.charts[static_cast<std::size_t>(i)].name;
  };
  const HqPlane bw = HqPlane::kBandwidth, mt = HqPlane::kMidTerm;
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_tracking", 0), "synthetic_pitch_low_speed");
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_tracking", 29.999), "synthetic_pitch_low_speed");
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_tracking", 30), "synthetic_pitch_forward");
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_tracking", 200), "");  // speed_below excluded
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_other", 40), "synthetic_pitch_other");
  EXPECT_EQ(chart_name(bw, "roll", "synthetic_other", 40), "");
  EXPECT_EQ(chart_name(bw, "heading", "synthetic_tracking", 40), "");
  EXPECT_EQ(chart_name(mt, "pitch", "synthetic_tracking", 40), "");  // axis is not a mode
  EXPECT_EQ(chart_name(mt, "dutch_roll", "synthetic_tracking", 40), "synthetic_dutch_roll_forward");
  EXPECT_EQ(chart_name(mt, "dutch_roll", "synthetic_tracking", 20), "");
  EXPECT_EQ(chart_name(bw, "pitch", "synthetic_tracking", kNotANumber), "");

  // hq_levels: the function the Python binding calls.
  const std::vector<HqPoint> points{
      {bw, "pitch", "synthetic_tracking", 0, 4.0, 0.2},    // the L's upright: Level 1
      {bw, "pitch", "synthetic_tracking", 0, 8.0, 0.2},    // the notch: Level 2
      {bw, "pitch", "synthetic_tracking", 0, 20.0, 0.2},   // outside: outside_level 3
      {bw, "pitch", "synthetic_tracking", 40, 20.0, 0.2},  // forward chart: no outside Level
      {bw, "pitch", "synthetic_tracking", 40, 3.0, 0.3},   // top edge of the forward Level 2 box
      {bw, "heading", "synthetic_tracking", 0, 1.0, 0.1},  // no chart
      {mt, "dutch_roll", "synthetic_tracking", 40, 0.1, 1.0},
      {mt, "dutch_roll", "synthetic_tracking", 40, 0.19, 1.0}};
  const std::vector<HqLevel> levels = hq_levels(b, points);
  ASSERT_EQ(levels.size(), points.size());
  const std::vector<int> expected{1, 2, 3, 0, 2, 0, 3, 1};
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(levels[i].level, expected[i]) << i;
  EXPECT_EQ(levels[3].chart, 1);
  EXPECT_EQ(levels[5].chart, -1);
}

}  // namespace

namespace {

TEST(HqBoundaries, ShippedSchemaNamesTheLoadersValues) {
  // docs/hq_boundaries.schema.json must not drift from the loader's lists.
  std::ifstream in(std::string(HELIWAKE_SOURCE_DIR) + "/docs/hq_boundaries.schema.json");
  const Json s = Json::parse(in);
  const Json& chart = s.at("$defs").at("chart").at("properties");
  std::vector<std::string> axes, modes;
  for (const auto& a : kHqAxes) axes.emplace_back(a);
  for (const auto& m : kHqMidTermModes) modes.emplace_back(m);
  EXPECT_EQ(chart.at("axis").at("enum").get<std::vector<std::string>>(), axes);
  EXPECT_EQ(chart.at("mode").at("enum").get<std::vector<std::string>>(), modes);
  EXPECT_EQ(
      chart.at("plane").at("enum").get<std::vector<std::string>>(),
      (std::vector<std::string>{std::string(kHqBandwidthPlane), std::string(kHqMidTermPlane)}));
  EXPECT_EQ(s.at("properties").at("format").at("const"), kHqBoundariesFormat);
  EXPECT_EQ(s.at("properties").at("format_version").at("const"), kHqBoundariesFormatVersion);
}

}  // namespace
