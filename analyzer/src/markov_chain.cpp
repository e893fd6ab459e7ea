#include "platoon/analyzer/markov_chain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mixing.hpp"

namespace platoon::analyzer {

std::optional<StochasticIssue> find_stochastic_issue(const Eigen::MatrixXd& p, double tol) {
  if (p.rows() == 0) return StochasticIssue{"", "empty matrix"};
  if (p.rows() != p.cols())
    return StochasticIssue{"", fmt::format("{}x{}, must be square", p.rows(), p.cols())};
  for (Index i = 0; i < p.rows(); ++i) {
    for (Index j = 0; j < p.cols(); ++j) {
      const double v = p(i, j);
      if (!std::isfinite(v))
        return StochasticIssue{fmt::format("[{}][{}]", i, j), "not a finite number"};
      if (v < 0.0 || v > 1.0)
        return StochasticIssue{fmt::format("[{}][{}]", i, j),
                               fmt::format("{:.12g}, must be in [0, 1]", v)};
    }
    const double sum = p.row(i).sum();
    if (std::abs(sum - 1.0) > tol)
      return StochasticIssue{fmt::format("[{}]", i),
                             fmt::format("row sums to {:.12g}, must be 1 within {:g}", sum, tol)};
  }
  return std::nullopt;
}

Eigen::VectorXd stationary_law(const Eigen::MatrixXd& p) {
  const Index m = p.rows();
  if (m == 1) return Eigen::VectorXd::Ones(1);
  // pi solves (P^T - I) pi = 0 with sum(pi) = 1; it is unique iff the kernel of
  // P^T - I is one-dimensional (a single closed class).
  const Eigen::MatrixXd generator = p.transpose() - Eigen::MatrixXd::Identity(m, m);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(generator);
  lu.setThreshold(1e-10);
  if (lu.rank() < m - 1)
    throw std::domain_error(fmt::format(
        "the chain has {} closed classes, so its stationary law is not unique", m - lu.rank()));
  Eigen::MatrixXd system(m + 1, m);
  system << generator, Eigen::RowVectorXd::Ones(m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m + 1);
  rhs(m) = 1.0;
  Eigen::VectorXd pi = system.colPivHouseholderQr().solve(rhs);
  pi = pi.cwiseMax(0.0);  // remove round-off negatives of absent states
  return pi / pi.sum();
}

ModeChain ModeChain::explicit_matrix(Eigen::MatrixXd p) {
  if (auto issue = find_stochastic_issue(p))
    throw std::invalid_argument("P" + issue->where + ": " + issue->reason);
  ModeChain chain;
  chain.modes_ = p.rows();
  chain.explicit_ = std::move(p);
  return chain;
}

ModeChain ModeChain::independent(std::vector<Eigen::MatrixXd> factors) {
  ModeChain chain;
  chain.modes_ = 1;
  for (std::size_t l = 0; l < factors.size(); ++l) {
    if (auto issue = find_stochastic_issue(factors[l]))
      throw std::invalid_argument(fmt::format("factor {}{}: {}", l, issue->where, issue->reason));
    chain.strides_.push_back(chain.modes_);
    chain.modes_ *= factors[l].rows();
  }
  chain.factors_ = std::move(factors);
  return chain;
}

Eigen::MatrixXd ModeChain::dense() const {
  if (explicit_) return *explicit_;
  Eigen::MatrixXd p = Eigen::MatrixXd::Ones(1, 1);
  // Most significant factor first: P = F_{m-1} (x) ... (x) F_0.
  for (const auto& f : factors_) {
    Eigen::MatrixXd next(f.rows() * p.rows(), f.cols() * p.cols());
    for (Index a = 0; a < f.rows(); ++a)
      for (Index b = 0; b < f.cols(); ++b)
        next.block(a * p.rows(), b * p.cols(), p.rows(), p.cols()) = f(a, b) * p;
    p = std::move(next);
  }
  return p;
}

namespace {

Eigen::MatrixXd matrix_power(const Eigen::MatrixXd& p, unsigned n) {
  Eigen::MatrixXd result = Eigen::MatrixXd::Identity(p.rows(), p.cols());
  Eigen::MatrixXd square = p;
  while (n > 0) {
    if (n & 1U) result = result * square;
    n >>= 1U;
    if (n > 0) square = square * square;
  }
  return result;
}

// Rows of a product of stochastic matrices drift from 1 by round-off only;
// renormalise so that the result passes the 1e-9 validation again.
Eigen::MatrixXd renormalised_rows(Eigen::MatrixXd p) {
  p = p.cwiseMax(0.0);
  for (Index i = 0; i < p.rows(); ++i) p.row(i) /= p.row(i).sum();
  return p;
}

Eigen::MatrixXd iid_rows(const Eigen::VectorXd& pi) {
  return Eigen::VectorXd::Ones(pi.size()) * pi.transpose();
}

}  // namespace

ModeChain ModeChain::power(unsigned n) const {
  if (explicit_) return explicit_matrix(renormalised_rows(matrix_power(*explicit_, n)));
  std::vector<Eigen::MatrixXd> powered;
  powered.reserve(factors_.size());
  for (const auto& f : factors_) powered.push_back(renormalised_rows(matrix_power(f, n)));
  return independent(std::move(powered));
}

ModeChain ModeChain::independent_draws() const {
  if (explicit_) return explicit_matrix(iid_rows(stationary_law(*explicit_)));
  std::vector<Eigen::MatrixXd> draws;
  draws.reserve(factors_.size());
  for (const auto& f : factors_) draws.push_back(iid_rows(stationary_law(f)));
  return independent(std::move(draws));
}

Eigen::VectorXd ModeChain::stationary() const {
  if (explicit_) return stationary_law(*explicit_);
  Eigen::VectorXd pi = Eigen::VectorXd::Ones(1);
  for (const auto& f : factors_) {
    const Eigen::VectorXd law = stationary_law(f);
    Eigen::VectorXd next(pi.size() * law.size());
    // The new factor is the more significant digit.
    for (Index s = 0; s < law.size(); ++s) next.segment(s * pi.size(), pi.size()) = law(s) * pi;
    pi = std::move(next);
  }
  return pi;
}

void ModeChain::propagate(const double* in, double* out, Index block) const {
  if (explicit_) {
    detail::mix_dense(*explicit_, in, out, block);
    return;
  }
  if (in != out) std::copy_n(in, block * modes_, out);
  detail::mix_factored(factors_, strides_, modes_, out, block);
}

}  // namespace platoon::analyzer
