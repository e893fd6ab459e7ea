#pragma once
// Small helpers on finite Markov chains (row-stochastic matrices).
#include <Eigen/Dense>
#include <optional>
#include <string>

namespace platoon::core {

// Empty if P is square, non-negative and every row sums to 1 within `tol`;
// otherwise a reason naming the first offending row/column
// (e.g. "row 3 sums to 0.98, must be 1 within 1e-09").
std::optional<std::string> stochastic_error(const Eigen::MatrixXd& p, double tol = 1e-9);

// Stationary law mu (mu P = mu, sum mu = 1) of an irreducible chain.
Eigen::VectorXd stationary_distribution(const Eigen::MatrixXd& p);

}  // namespace platoon::core
