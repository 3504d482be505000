#pragma once
// One operating point of the full model: everything evaluate() takes besides the aircraft.
//
// The one type for "where the model is evaluated": a point file loads as one
// (model/point_loader.hpp), a trim converts to one (trim::TrimResult::operating_point()) and the
// linearizer takes one (linearize::linearize_point). The solver's account of how a trim was found
// (status, iterations, residuals) stays in trim::TrimResult.

#include "model/evaluate.hpp"
#include "model/state.hpp"

namespace heliwake::model {

struct OperatingPoint {
  State x = State::Zero();
  Controls u = Controls::Zero();
  Environment environment;
  WakeActivation activation;
};

/// The density evaluate() uses at `point` (kg/m^3): ISA at the altitude -z of its state when its
/// environment takes the density from the altitude, else the environment's fixed density.
inline double air_density(const OperatingPoint& point) noexcept {
  return air_density(point.environment, point.x);
}

}  // namespace heliwake::model
