#pragma once
// Handling-qualities Levels from boundary charts the user supplies (docs/handling_qualities.md).
//
// heliwake ships no Level boundaries: the ADS-33E-PRF charts are not in a public source the
// project can cite, so the user gives them in a boundaries file (format "heliwake-hq-boundaries",
// schema docs/hq_boundaries.schema.json), each chart with the `source` the user took it from.
// A chart applies to one plane, one subject, one mission-task class and one speed range:
//   plane "omega_bw_rad_s/phase_delay_s"  points (omega_BW, tau_p) of an attitude response
//                                         (analysis/handling_qualities.hpp); subject = its axis,
//                                         "pitch", "roll" or "heading";
//   plane "damping/wn_rad_s"              points (zeta, omega_n) of a mid-term oscillatory mode;
//                                         subject = the mode's label (analysis/modes.hpp:
//                                         "phugoid", "short_period", "dutch_roll",
//                                         "coupled_oscillation");
//   task_class                            a name of the user's choosing ("tracking", ...);
//   speeds                                speed_from_kt <= V < speed_below_kt.
// The loader rejects two charts of the same plane, subject and class whose speed ranges overlap,
// so at most one chart applies to a point.
//
// Level of a point on its chart: each polygon is a closed set (its boundary belongs to it) with a
// Level 1, 2 or 3; the point's Level is the best (smallest) Level among the polygons containing
// it, so a point on the boundary shared by a Level 1 and a Level 2 polygon is Level 1. A point in
// no polygon gets the chart's `outside_level` if it has one, else no Level. "On the boundary" is
// within 1e-12 of the polygon's bounding-box diagonal (rounding of a point computed on an edge).
// Polygons are straight-edged in the plane's linear coordinates, closed (last vertex = first)
// and simple (no edge meets another except adjacent ones at their common vertex); the loader
// checks both. A measured point with a NaN coordinate (an undefined bandwidth or phase delay)
// has no Level.

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace heliwake::analysis {

inline constexpr const char* kHqBoundariesFormat = "heliwake-hq-boundaries";
inline constexpr int kHqBoundariesFormatVersion = 1;

enum class HqPlane {
  kBandwidth,  ///< x = omega_BW (rad/s), y = tau_p (s)
  kMidTerm,    ///< x = damping ratio (-), y = undamped natural frequency (rad/s)
};
/// The `plane` strings of the file (units spelled: x/y).
inline constexpr std::string_view kHqBandwidthPlane = "omega_bw_rad_s/phase_delay_s";
inline constexpr std::string_view kHqMidTermPlane = "damping/wn_rad_s";
std::string_view hq_plane_name(HqPlane plane);

/// The subjects a chart may name: axes of the bandwidth plane, mode labels of the mid-term plane.
inline constexpr std::array<std::string_view, 3> kHqAxes{"pitch", "roll", "heading"};
inline constexpr std::array<std::string_view, 4> kHqMidTermModes{
    "phugoid", "short_period", "dutch_roll", "coupled_oscillation"};

using HqVertex = std::array<double, 2>;  ///< (x, y) in the chart's plane

struct HqPolygon {
  int level = 0;                   ///< 1, 2 or 3
  std::vector<HqVertex> vertices;  ///< closed: back() == front(); simple
};

struct HqChart {
  std::string name;    ///< unique in the file, [a-z0-9_], at most 64 characters
  std::string source;  ///< where the user took the boundaries from (non-empty)
  HqPlane plane = HqPlane::kBandwidth;
  std::string subject;  ///< axis (bandwidth plane) or mode label (mid-term plane)
  std::string task_class;
  double speed_from_kt = 0, speed_below_kt = 0;  ///< applies for from <= V < below
  int outside_level = 0;                         ///< Level outside every polygon (0: none)
  std::vector<HqPolygon> polygons;
};

struct HqBoundaries {
  std::string file;    ///< as given to the loader (for messages)
  std::string source;  ///< the file's own `source`
  std::vector<HqChart> charts;
  /// The task classes of the charts, in order of first appearance.
  std::vector<std::string> task_classes() const;
  /// Whether some chart of `plane` names `subject`.
  bool names(HqPlane plane, std::string_view subject) const;
};

/// Reads and validates a boundaries file. Throws model::InputError listing every violation as
/// "<file>: <json.path> = <value>: <rule>" (model/json_reader.hpp), also for unreadable files
/// and invalid JSON; never crashes on any JSON.
HqBoundaries load_hq_boundaries(const std::string& path);
/// The same from a parsed document; `file` names it in messages.
HqBoundaries hq_boundaries_from_json(const nlohmann::json& doc, const std::string& file);

/// Whether (x, y) lies in the closed polygon (inside or on its boundary, see the file comment).
/// The polygon must be closed (back() == front()) with at least 4 vertices.
bool polygon_contains(const std::vector<HqVertex>& vertices, double x, double y);

/// One measured point to classify.
struct HqPoint {
  HqPlane plane = HqPlane::kBandwidth;
  std::string subject;     ///< axis or mode label
  std::string task_class;  ///< the class whose charts apply
  double speed_kt = 0;
  double x = 0, y = 0;  ///< (omega_bw_rad_s, phase_delay_s) or (damping, wn_rad_s)
};

struct HqLevel {
  int chart = -1;  ///< index into HqBoundaries::charts of the chart that applies; -1: none
  int level = 0;   ///< 1, 2, 3; 0: no Level (no chart, NaN coordinate, outside with no default)
};

/// The chart that applies to (plane, subject, task_class, speed_kt), or -1.
int find_hq_chart(const HqBoundaries& b, HqPlane plane, std::string_view subject,
                  std::string_view task_class, double speed_kt);
/// The Level of (x, y) on chart `chart` (see the file comment); 0 if none.
int chart_level(const HqChart& chart, double x, double y);
/// The chart and Level of each point.
HqLevel hq_level(const HqBoundaries& b, const HqPoint& point);
std::vector<HqLevel> hq_levels(const HqBoundaries& b, const std::vector<HqPoint>& points);

}  // namespace heliwake::analysis
