#include "model/tables.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace heliwake::model {

double wrap_pi_slow(double a) noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (a >= -std::numbers::pi && a < std::numbers::pi) return a;
  double w = std::fmod(a + std::numbers::pi, two_pi);
  if (w < 0.0) w += two_pi;
  return w - std::numbers::pi;
}

template <int N>
PeriodicTable<N>::PeriodicTable(std::vector<std::array<double, N>> samples)
    : samples_(std::move(samples)) {
  if (samples_.size() < 3) throw std::invalid_argument("periodic table needs at least 3 samples");
  inv_step_ = static_cast<double>(samples_.size() - 1) / (2.0 * std::numbers::pi);
}

template class PeriodicTable<2>;

}  // namespace heliwake::model
