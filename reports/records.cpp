#include "reports/records.hpp"

#include <limits>

#include "reports/names.hpp"

namespace heliwake::reports {

double ResponseRecord::on_axis_error() const {
  for (std::size_t j = 0; j < model::kFlightMechanicsStates.size() && j < errors.size(); ++j)
    if (state_name(model::kFlightMechanicsStates[j]) == on_axis) return errors[j];
  return std::numeric_limits<double>::quiet_NaN();
}

int ConfigResult::failed_points() const {
  int n = 0;
  for (const auto& p : points) n += p.converged ? 0 : 1;
  return n;
}

}  // namespace heliwake::reports
