#include "reports/json_arrays.hpp"

#include <stdexcept>

namespace heliwake::reports {

Json vector_json(const double* v, std::size_t n) {
  Json a = Json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(json_number(v[i]));
  return a;
}
Json vector_json(const std::vector<double>& v) { return vector_json(v.data(), v.size()); }
Json matrix_json(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(eigen_vector_json(m.row(i)));
  return rows;
}

std::vector<double> vector_from(const Json& j) {
  std::vector<double> v;
  for (const auto& e : j) v.push_back(number_from_json(e));
  return v;
}
Eigen::VectorXd eigen_vector_from(const Json& j) {
  const auto v = vector_from(j);
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}
Eigen::MatrixXd matrix_from(const Json& j, Eigen::Index cols_if_empty) {
  const auto rows = static_cast<Eigen::Index>(j.size());
  const Eigen::Index cols = rows > 0 ? static_cast<Eigen::Index>(j[0].size()) : cols_if_empty;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Json& row = j[static_cast<std::size_t>(i)];
    if (static_cast<Eigen::Index>(row.size()) != cols)
      throw std::invalid_argument("ragged matrix in a config file");
    for (Eigen::Index k = 0; k < cols; ++k)
      m(i, k) = number_from_json(row[static_cast<std::size_t>(k)]);
  }
  return m;
}

}  // namespace heliwake::reports
