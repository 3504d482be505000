#include "linearize/transfer.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>

namespace heliwake::linearize {
namespace {

using Complex = std::complex<double>;

// Solves M X = X_in in place for upper Hessenberg M (destroyed) by Gaussian elimination with
// partial pivoting; only rows k and k+1 compete for the pivot of column k (compared by squared
// magnitude: no hypot). Plain loops: at n ~ 20 and a few right-hand sides Eigen's block products
// cost more in dispatch than in arithmetic.
void solve_hessenberg(Eigen::MatrixXcd& m, Eigen::MatrixXcd& x) {
  const Eigen::Index n = m.rows(), nr = x.cols();
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::norm(m(k + 1, k)) > std::norm(m(k, k))) {
      for (Eigen::Index j = k; j < n; ++j) std::swap(m(k, j), m(k + 1, j));
      for (Eigen::Index r = 0; r < nr; ++r) std::swap(x(k, r), x(k + 1, r));
    }
    const Complex sub = m(k + 1, k);
    if (sub == Complex(0.0, 0.0)) continue;
    const Complex l = sub / m(k, k);
    for (Eigen::Index j = k + 1; j < n; ++j) m(k + 1, j) -= l * m(k, j);
    m(k + 1, k) = Complex(0.0, 0.0);
    for (Eigen::Index r = 0; r < nr; ++r) x(k + 1, r) -= l * x(k, r);
  }
  for (Eigen::Index r = 0; r < nr; ++r) {
    for (Eigen::Index k = n - 1; k >= 0; --k) {
      Complex v = x(k, r);
      for (Eigen::Index j = k + 1; j < n; ++j) v -= m(k, j) * x(j, r);
      x(k, r) = v / m(k, k);
    }
  }
}

}  // namespace

Eigen::VectorXd balancing_scale(const Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd m = a.cwiseAbs();
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = m.col(i).sum() - m(i, i);
      const double r = m.row(i).sum() - m(i, i);
      if (!(c > 0.0) || !(r > 0.0)) continue;
      const double e = std::clamp(std::round(0.5 * std::log2(r / c)), -60.0, 60.0);
      if (e == 0.0) continue;
      const double f = std::exp2(e);
      if (c * f + r / f < 0.95 * (c + r)) {
        d(i) *= f;
        m.row(i) /= f;
        m.col(i) *= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

HessenbergResponse::HessenbergResponse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                       const Eigen::MatrixXd& c, const Eigen::MatrixXd& d)
    : d_(d.cast<Complex>()) {
  if (a.rows() == 0) return;
  const Eigen::VectorXd g = balancing_scale(a);
  const Eigen::MatrixXd ab = g.cwiseInverse().asDiagonal() * a * g.asDiagonal();
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(ab);
  minus_t_ = -hess.matrixH().cast<Complex>();
  const Eigen::MatrixXd q = hess.matrixQ();
  bq_ = (q.transpose() * (g.cwiseInverse().asDiagonal() * b)).cast<Complex>();
  cq_ = ((c * g.asDiagonal()) * q).cast<Complex>();
}

Eigen::MatrixXcd HessenbergResponse::operator()(double omega) const {
  Eigen::MatrixXcd h = d_;
  const Eigen::Index n = minus_t_.rows();
  if (n == 0) return h;
  Eigen::MatrixXcd shifted = minus_t_;
  shifted.diagonal().array() += Complex(0.0, omega);
  Eigen::MatrixXcd x = bq_;
  solve_hessenberg(shifted, x);
  for (Eigen::Index r = 0; r < h.cols(); ++r)
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < h.rows(); ++i) h(i, r) += cq_(i, j) * x(j, r);
  return h;
}

}  // namespace heliwake::linearize
