#pragma once
// Trim at one speed by continuation from hover: the way `heliwake linearize`, `analyse`,
// `simulate`, `load` and the Python module's `trim` reach a single high-speed point.

#include <vector>

#include "trim/trim.hpp"

namespace heliwake::trim {

/// Speed step (kt) of the continuation.
inline constexpr double kContinuationStepKt = 10.0;

/// Trim at `speed_kt` in the flight condition `base` (its angles, turn rate and altitude; level
/// straight flight at sea level by default): continuation from hover in 10 kt steps (0, 10, ...,
/// speed), each point starting from the last converged one; if the target still fails, one direct
/// solve from the momentum-theory guess. `continuation_kt` receives the speeds trimmed on the way.
TrimResult trim_by_continuation(const model::Aircraft& aircraft, double speed_kt,
                                const model::WakeActivation& activation, bool verbose,
                                std::vector<double>& continuation_kt,
                                const FlightCondition& base = {});

}  // namespace heliwake::trim
