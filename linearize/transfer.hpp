#pragma once
// Frequency response of a real state-space model, H(jw) = C (jw I - A)^-1 B + D: by a dense LU
// at one frequency (dense_response), or over many frequencies from one reduction
// (HessenbergResponse), with the diagonal balancing it uses. Used by linearize's
// frequency_response (dense) and frequency-mismatch check (Hessenberg), and by analysis's Bode
// responses, either method (analysis/frequency_response.hpp).
//
// dense_response: a complex LU with partial pivoting (Eigen::PartialPivLU) of jw I - A as given,
// then H = C X + D; O(n^3) per frequency, backward error ~eps |jw I - A|.
//
// HessenbergResponse: A is balanced once by a diagonal G of exact powers of two (G^-1 A G,
// B -> G^-1 B, C -> C G; H unchanged) and reduced once to upper Hessenberg form
// T = Q^T (G^-1 A G) Q (Eigen::HessenbergDecomposition); per frequency (jw I - T) X = Q^T G^-1 B
// is solved by Hessenberg-structured Gaussian elimination with partial pivoting (only rows k and
// k+1 compete for the pivot of column k), O(n^2) per frequency and input instead of the O(n^3)
// of a dense LU, and H = C G Q X + D. Backward stable; the orthogonal reduction spreads a
// normwise error eps |A| over all entries, so on a lightly damped 4th-order cascade the relative
// error is ~2e-12 against ~2e-15 for a dense LU of jw I - A (tests/analysis/
// frequency_response_test.cpp). If jw is an eigenvalue of A the result is non-finite.

#include <Eigen/Core>

namespace heliwake::linearize {

/// Diagonal D (exact powers of two) such that D^-1 a D has (approximately) equal off-diagonal
/// row and column 1-norms (Parlett-Reinsch balancing without permutations). Rows/columns whose
/// off-diagonal part is zero keep scale 1.
Eigen::VectorXd balancing_scale(const Eigen::MatrixXd& a);

/// H(jw), p x m, by a dense complex LU of jw I - A (A n x n, B n x m, C p x n, D p x m; sizes
/// are the caller's to check). Non-finite if jw is an eigenvalue of A.
Eigen::MatrixXcd dense_response(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                const Eigen::MatrixXd& c, const Eigen::MatrixXd& d, double omega);

class HessenbergResponse {
 public:
  /// A n x n, B n x m, C p x n, D p x m (sizes are the caller's to check).
  HessenbergResponse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                     const Eigen::MatrixXd& d);
  /// H(jw), p x m.
  Eigen::MatrixXcd operator()(double omega) const;

 private:
  // Made once, all real: -T, Q^T G^-1 B, C G Q and D.
  Eigen::MatrixXd minus_t_, bq_, cq_, d_;
};

}  // namespace heliwake::linearize
