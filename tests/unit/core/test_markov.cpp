#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "platoon/core/markov.hpp"

namespace platoon::core {
namespace {

TEST(Stochastic, AcceptsStochasticMatrix) {
  Eigen::MatrixXd p(3, 3);
  p << 0.5, 0.5, 0.0, 0.1, 0.8, 0.1, 1.0, 0.0, 0.0;
  EXPECT_FALSE(stochastic_error(p));
}

TEST(Stochastic, NamesTheProblem) {
  EXPECT_EQ(*stochastic_error(Eigen::MatrixXd(2, 3)), "matrix is 2x3, must be square");
  EXPECT_EQ(*stochastic_error(Eigen::MatrixXd(0, 0)), "matrix is empty");

  Eigen::MatrixXd p(3, 3);
  p << 0.5, 0.5, 0.0, 0.1, 0.8, 0.1, 0.3, 0.3, 0.38;
  EXPECT_EQ(*stochastic_error(p), "row 3 sums to 0.98, must be 1 within 1e-09");
  EXPECT_FALSE(stochastic_error(p, 0.05));  // within a looser tolerance

  p << 0.5, 0.5, 0.0, 0.1, 1.0, -0.1, 1.0, 0.0, 0.0;
  EXPECT_EQ(*stochastic_error(p), "row 2 column 3 is -0.1, must be non-negative");

  p << 0.5, 0.5, 0.0, 0.1, 0.8, 0.1, std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0;
  EXPECT_EQ(*stochastic_error(p), "row 3 column 1 is nan, must be finite");
}

TEST(Stationary, TwoStateChain) {
  const double a = 0.1, b = 0.3;
  Eigen::MatrixXd p(2, 2);
  p << 1 - a, a, b, 1 - b;
  const Eigen::VectorXd mu = stationary_distribution(p);
  ASSERT_EQ(mu.size(), 2);
  EXPECT_NEAR(mu(0), b / (a + b), 1e-14);
  EXPECT_NEAR(mu(1), a / (a + b), 1e-14);
}

TEST(Stationary, SatisfiesBalanceOnLargerChain) {
  Eigen::MatrixXd p(4, 4);
  p << 0.1, 0.2, 0.3, 0.4, 0.5, 0.5, 0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 1.0, 0.0, 0.0, 0.0;
  const Eigen::VectorXd mu = stationary_distribution(p);
  EXPECT_NEAR(mu.sum(), 1.0, 1e-14);
  EXPECT_LT((mu.transpose() * p - mu.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT(mu.minCoeff(), 0.0);
}

TEST(Stationary, PeriodicAndTransientStates) {
  Eigen::MatrixXd flip(2, 2);
  flip << 0, 1, 1, 0;
  const Eigen::VectorXd mu = stationary_distribution(flip);
  EXPECT_NEAR(mu(0), 0.5, 1e-14);
  EXPECT_NEAR(mu(1), 0.5, 1e-14);

  // State 0 is transient, {1, 2} is the only closed class.
  Eigen::MatrixXd p(3, 3);
  p << 0.5, 0.25, 0.25, 0.0, 0.2, 0.8, 0.0, 0.4, 0.6;
  const Eigen::VectorXd nu = stationary_distribution(p);
  EXPECT_NEAR(nu(0), 0.0, 1e-14);
  EXPECT_NEAR(nu(1), 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(nu(2), 2.0 / 3.0, 1e-14);
}

TEST(Stationary, NotUniqueThrows) {
  EXPECT_THROW(stationary_distribution(Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
  Eigen::MatrixXd p(3, 3);  // two closed classes {0} and {2}
  p << 1.0, 0.0, 0.0, 0.3, 0.4, 0.3, 0.0, 0.0, 1.0;
  EXPECT_THROW(stationary_distribution(p), std::invalid_argument);
  EXPECT_THROW(stationary_distribution(Eigen::MatrixXd(2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace platoon::core
