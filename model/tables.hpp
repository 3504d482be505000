#pragma once
// Interpolation tables: a uniform 1-D table with several channels (airfoils, surfaces).
//
// Edge behaviour (documented in docs/model.md): the airfoil tables span the full circle
// [-pi, pi] and are evaluated periodically, so they have no edge. (The fuselage fits are
// evaluated in closed form: model/airframe.cpp.)

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

namespace heliwake::model {

/// Uniformly spaced periodic 1-D table over [-pi, pi] with N channels, linear interpolation.
template <int N>
class PeriodicTable {
 public:
  PeriodicTable() = default;
  /// `samples[i]` holds the channels at angle -pi + i*2pi/(n-1); the last sample must equal the
  /// first (periodicity), which the builder guarantees.
  explicit PeriodicTable(std::vector<std::array<double, N>> samples);

  /// Channels at angle `a` (rad, any value: wrapped into [-pi, pi)).
  std::array<double, N> operator()(double a) const noexcept;

  int size() const noexcept { return static_cast<int>(samples_.size()); }
  const std::vector<std::array<double, N>>& samples() const noexcept { return samples_; }

 private:
  std::vector<std::array<double, N>> samples_;
  double inv_step_ = 0.0;
};

/// Wraps an angle into [-pi, pi) (out-of-range angles: fmod).
double wrap_pi_slow(double a) noexcept;
/// Wraps an angle into [-pi, pi).
inline double wrap_pi(double a) noexcept {
  if (a >= -std::numbers::pi && a < std::numbers::pi) return a;
  return wrap_pi_slow(a);
}

// Inline: evaluated at every blade element.
template <int N>
inline std::array<double, N> PeriodicTable<N>::operator()(double a) const noexcept {
  const double s = (wrap_pi(a) + std::numbers::pi) * inv_step_;
  const auto last = static_cast<int>(samples_.size()) - 2;
  const int i = std::clamp(static_cast<int>(s), 0, last);
  const double t = s - i;
  std::array<double, N> out{};
  const auto& lo = samples_[static_cast<std::size_t>(i)];
  const auto& hi = samples_[static_cast<std::size_t>(i + 1)];
  for (int c = 0; c < N; ++c) out[c] = lo[c] + t * (hi[c] - lo[c]);
  return out;
}

}  // namespace heliwake::model
