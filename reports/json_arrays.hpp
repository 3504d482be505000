#pragma once
// Arrays of numbers and Eigen matrices as JSON arrays and back, numbers through json_number /
// number_from_json (so they round-trip bitwise). Internal to reports/: shared by the settings'
// JSON form (reports/settings.cpp) and the configuration records (reports/config_json.cpp).
// Layer 1 of reports/ (docs/architecture.md), with format.hpp, which it alone includes.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reports/format.hpp"

namespace heliwake::reports {

Json vector_json(const double* v, std::size_t n);
Json vector_json(const std::vector<double>& v);
template <typename Derived>
Json eigen_vector_json(const Eigen::MatrixBase<Derived>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(json_number(v(i)));
  return a;
}
Json matrix_json(const Eigen::MatrixXd& m);

std::vector<double> vector_from(const Json& j);
Eigen::VectorXd eigen_vector_from(const Json& j);
/// Rows of equal length (std::invalid_argument otherwise); `cols_if_empty` columns if no row.
Eigen::MatrixXd matrix_from(const Json& j, Eigen::Index cols_if_empty = 0);

}  // namespace heliwake::reports
