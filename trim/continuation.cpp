#include "trim/continuation.hpp"

#include "model/units.hpp"

namespace heliwake::trim {

TrimResult trim_by_continuation(const model::Aircraft& aircraft, double speed_kt,
                                const model::WakeActivation& activation, bool verbose,
                                std::vector<double>& continuation_kt, const FlightCondition& base) {
  continuation_kt.clear();
  for (int k = 0; k * kContinuationStepKt < speed_kt; ++k)
    continuation_kt.push_back(k * kContinuationStepKt);
  continuation_kt.push_back(speed_kt);
  std::vector<double> v_m_s;
  for (double s : continuation_kt) v_m_s.push_back(s * kKnot);

  Trimmer trimmer(aircraft);
  trimmer.set_verbose(verbose);
  std::vector<TrimResult> sweep = trimmer.sweep(v_m_s, base, activation);
  TrimResult result = sweep.back();
  if (!result.converged) {
    // Fallback: a direct solve from the momentum guess (the continuation may have wandered).
    FlightCondition c = base;
    c.airspeed_m_s = v_m_s.back();
    TrimResult direct = trimmer.solve(c, activation);
    if (direct.converged) return direct;
  }
  return result;
}

}  // namespace heliwake::trim
