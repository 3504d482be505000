#pragma once
// Point files: one model::OperatingPoint (state, controls, environment, wake activation) for
// `heliwake eval` and `heliwake wake`. Four formats, told apart by their structure
// (docs/formats.md §5):
//  - a point file (cases/points/*.json): field names carry their unit: angles `_deg` or `_rad`,
//    rates `_deg_s` or `_rad_s`, velocities `_m_s`, positions `_m`, inflow ratios bare; missing
//    states are zero;
//  - trim.json of `heliwake trim` (a `points` array): each point's `state` and `controls` by
//    bare name in SI units and radians, the activation from its `wake_activation` (version 2) or
//    its `config` (version 1); one point is selected;
//  - a study's linear_models/*.json (`format` "heliwake-linear-model"): its `trim_point`;
//  - the document of `heliwake linearize` (`format` "heliwake-linearization"): its
//    `operating_point`.
// trim.json's points, the trim_point and the operating_point are one record (reports::
// trim_point_record) read by one reader.
// The environment of an output point is the default one (ISA at the altitude -z, no wind, no
// temperature offset), which is what `trim` and `study` trim in.

#include <optional>
#include <string>

#include "model/evaluate.hpp"
#include "model/operating_point.hpp"

namespace heliwake::model {

/// Which point of a file holding several (trim.json): by its index, or by its speed (and, when
/// several points share it, its sideslip). Single-point files take no selector.
struct PointSelector {
  std::optional<int> index;
  std::optional<double> speed_kt;
  std::optional<double> sideslip_deg;
  bool empty() const { return !index && !speed_kt && !sideslip_deg; }
};

/// Loads a point file, trim.json or linear model file; throws InputError listing every
/// violation (a missing, ambiguous or out-of-range selection, or a point that did not converge,
/// included).
OperatingPoint load_point(const std::string& path, const PointSelector& select = {});

}  // namespace heliwake::model
