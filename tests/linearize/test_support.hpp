#pragma once
// Shared helpers of the linearization tests (and the linear-model record tests of reports/): a
// portable seeded random source, bitwise comparisons and a two-time-scale test model.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "linearize/layout.hpp"
#include "linearize/linear_model.hpp"

namespace heliwake::test {

/// Portable uniform [-1, 1) numbers from a fixed seed (mt19937_64 output is fully specified).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double operator()() { return 2.0 * static_cast<double>(gen_() >> 11) * 0x1.0p-53 - 1.0; }
  Eigen::MatrixXd matrix(Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) m(i, j) = (*this)();
    return m;
  }

 private:
  std::mt19937_64 gen_;
};

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
inline bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

inline const std::vector<int> kFast{1, 4, 5};  // interleaved on purpose
inline const std::vector<int> kSlow{0, 2, 3, 6};

/// 7 states (4 slow, 3 fast at kFast), 2 inputs, 3 outputs. Fast eigenvalues ~ -fast_rate,
/// slow ones O(1).
inline linearize::LinearModel two_time_scale(double fast_rate) {
  Rng rng(777);
  const int n = 7;
  linearize::LinearModel m;
  m.A = rng.matrix(n, n);
  for (int i : kSlow) m.A(i, i) -= 1.5;
  for (int i : kFast)
    for (int j : kFast) m.A(i, j) = (i == j ? -fast_rate : 0.0) + 0.1 * fast_rate * rng();
  for (int i : kFast)
    for (int j : kSlow) m.A(i, j) *= fast_rate;  // fast states are driven hard by slow ones
  m.B = rng.matrix(n, 2);
  for (int i : kFast) m.B.row(i) *= fast_rate;
  m.C = rng.matrix(3, n);
  m.D = 0.1 * rng.matrix(3, 2);
  m.x0 = rng.matrix(n, 1);
  m.u0 = rng.matrix(2, 1);
  std::vector<std::string> names, units;
  for (int i = 0; i < n; ++i) {
    names.push_back("x" + std::to_string(i));
    units.push_back("m");
  }
  m.states = linearize::state_layout(names, units);
  m.inputs = linearize::input_layout({"u0", "u1"}, {"rad", "rad"});
  m.outputs = linearize::state_layout({"y0", "y1", "y2"}, {"-", "-", "-"});
  m.method = "region";
  m.ladder_nodes = 4;
  m.state_amplitudes = Eigen::VectorXd::LinSpaced(n, 0.1, 0.7);
  m.input_amplitudes = Eigen::Vector2d(0.01, 0.02);
  for (int i = 0; i < n; ++i) m.state_fits.push_back({0.1 + i, 0.01 * i, 0.02 * i});
  m.input_fits = {{0.01, 0.5, 0.25}, {0.02, 0.125, 1.0 / 3.0}};
  return m;
}

}  // namespace heliwake::test
