#include "platoon/core/markov.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace platoon::core {

std::optional<std::string> stochastic_error(const Eigen::MatrixXd& p, double tol) {
  if (p.rows() == 0 || p.cols() == 0) return std::string("matrix is empty");
  if (p.rows() != p.cols())
    return fmt::format("matrix is {}x{}, must be square", p.rows(), p.cols());
  for (Eigen::Index r = 0; r < p.rows(); ++r) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < p.cols(); ++c) {
      const double v = p(r, c);
      if (!std::isfinite(v))
        return fmt::format("row {} column {} is {}, must be finite", r + 1, c + 1, v);
      if (v < 0.0)
        return fmt::format("row {} column {} is {}, must be non-negative", r + 1, c + 1, v);
      sum += v;
    }
    if (!(std::abs(sum - 1.0) <= tol))
      return fmt::format("row {} sums to {:.12g}, must be 1 within {:g}", r + 1, sum, tol);
  }
  return std::nullopt;
}

Eigen::VectorXd stationary_distribution(const Eigen::MatrixXd& p) {
  const Eigen::Index n = p.rows();
  if (n == 0 || p.cols() != n)
    throw std::invalid_argument("stationary_distribution: matrix must be square and non-empty");
  // mu (P - I) = 0  <=>  (P - I)^T mu^T = 0. The n equations sum to zero
  // (rows of P sum to 1), so any one of them is redundant: replace the last by
  // the normalisation sum(mu) = 1. The system is regular iff the stationary
  // law is unique (exactly one closed class).
  Eigen::MatrixXd a = (p - Eigen::MatrixXd::Identity(n, n)).transpose();
  a.row(n - 1).setOnes();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b(n - 1) = 1.0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  lu.setThreshold(1e-10);
  if (!lu.isInvertible())
    throw std::invalid_argument("stationary_distribution: stationary law is not unique");
  Eigen::VectorXd mu = lu.solve(b);
  const double residual = (mu.transpose() * p - mu.transpose()).cwiseAbs().maxCoeff();
  if (!mu.allFinite() || residual > 1e-8 || mu.minCoeff() < -1e-9)
    throw std::invalid_argument("stationary_distribution: no valid stationary law");
  mu = mu.cwiseMax(0.0);
  mu /= mu.sum();
  return mu;
}

}  // namespace platoon::core
