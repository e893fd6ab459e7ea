#include <gtest/gtest.h>

#include "platoon/analyzer/second_moment.hpp"
#include "test_helpers.hpp"

namespace platoon::analyzer {
namespace {

using testing::dense_rho;
using testing::gilbert_tpm;
using testing::krylov_only;
using testing::random_matrices;
using testing::random_stochastic;

struct RandomCase {
  std::uint64_t seed;
  Eigen::Index modes;
  Eigen::Index n;
  double radius_lo, radius_hi;  // spectral radii of the A_i
};

class RandomMjls : public ::testing::TestWithParam<RandomCase> {};

TEST_P(RandomMjls, OperatorRadiusEqualsDenseEigenvaluesOfS) {
  const RandomCase c = GetParam();
  std::mt19937_64 rng(c.seed);
  const Mjls system = make_mjls(random_matrices(rng, c.modes, c.n, c.radius_lo, c.radius_hi),
                                ModeChain::explicit_matrix(random_stochastic(rng, c.modes, 0.2)));
  const double reference = dense_rho(system);
  const SpectralResult automatic = second_moment_radius(system);
  const SpectralResult krylov = second_moment_radius(system, krylov_only());
  EXPECT_NEAR(automatic.rho, reference, 1e-8 * reference) << automatic.method;
  EXPECT_NEAR(krylov.rho, reference, 1e-8 * reference) << krylov.method;
  // The Collatz-Wielandt bounds bracket the radius.
  for (const auto& r : {automatic, krylov}) {
    EXPECT_LE(r.certificate.lower, reference * (1 + 1e-9)) << r.method;
    EXPECT_GE(r.certificate.upper, reference * (1 - 1e-9)) << r.method;
    EXPECT_LT(r.certificate.upper - r.certificate.lower, 1e-6 * reference) << r.method;
  }
}

INSTANTIATE_TEST_SUITE_P(
    StableAndUnstable, RandomMjls,
    ::testing::Values(RandomCase{1, 3, 2, 0.3, 0.9}, RandomCase{2, 4, 3, 0.5, 1.2},
                      RandomCase{3, 6, 4, 0.8, 1.5}, RandomCase{4, 8, 3, 0.2, 0.7},
                      RandomCase{5, 5, 5, 0.9, 1.1}, RandomCase{6, 12, 2, 0.5, 1.5},
                      RandomCase{7, 2, 6, 0.6, 0.95}, RandomCase{8, 10, 4, 1.0, 2.0}));

TEST(SecondMoment, KroneckerChainMatchesDenseS) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const ModeChain chain =
        ModeChain::independent({gilbert_tpm(0.1 + 0.2 * trial, 0.5), random_stochastic(rng, 3),
                                gilbert_tpm(0.7, 0.05 + 0.1 * trial)});
    const Mjls system = make_mjls(random_matrices(rng, chain.modes(), 3, 0.4, 1.3), chain);
    const double reference = dense_rho(system);
    EXPECT_NEAR(second_moment_radius(system).rho, reference, 1e-8 * reference);
    EXPECT_NEAR(second_moment_radius(system, krylov_only()).rho, reference, 1e-8 * reference);
  }
}

TEST(SecondMoment, SingleModeGivesSpectralRadiusSquared) {
  std::mt19937_64 rng(12);
  const Eigen::MatrixXd a = testing::random_matrix(rng, 4, 0.87);
  const Mjls system = make_mjls({a}, ModeChain::explicit_matrix(Eigen::MatrixXd::Ones(1, 1)));
  const SpectralResult r = second_moment_radius(system);
  EXPECT_EQ(r.method, "single-mode");
  EXPECT_NEAR(r.rho, 0.87 * 0.87, 1e-12);
  EXPECT_NEAR(dense_rho(system), 0.87 * 0.87, 1e-12);
}

TEST(SecondMoment, IidChainGivesR2) {
  std::mt19937_64 rng(13);
  Eigen::VectorXd pi = Eigen::VectorXd::Random(5).cwiseAbs() + Eigen::VectorXd::Constant(5, 0.1);
  pi /= pi.sum();
  const Eigen::MatrixXd iid = Eigen::VectorXd::Ones(5) * pi.transpose();  // all rows equal
  const Mjls system =
      make_mjls(random_matrices(rng, 5, 3, 0.5, 1.4), ModeChain::explicit_matrix(iid));
  const double r2 = testing::r2_by_definition(system, pi);
  EXPECT_NEAR(bernoulli_r2(system), r2, 1e-10);
  EXPECT_NEAR(second_moment_radius(system).rho, r2, 1e-8 * r2);
  EXPECT_NEAR(second_moment_radius(system, krylov_only()).rho, r2, 1e-8 * r2);
}

TEST(SecondMoment, CollatzWielandtBoundsHoldForAnyPositiveTuple) {
  std::mt19937_64 rng(14);
  const Mjls system = make_mjls(random_matrices(rng, 4, 3, 0.5, 1.2),
                                ModeChain::explicit_matrix(random_stochastic(rng, 4)));
  const double rho = dense_rho(system);
  const SecondMomentOperator op(system);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd tuple(op.rows());
    for (Eigen::Index i = 0; i < system.modes(); ++i) {
      const Eigen::MatrixXd g = Eigen::MatrixXd::Random(3, 3);
      const Eigen::MatrixXd x = g * g.transpose() + 0.1 * Eigen::MatrixXd::Identity(3, 3);
      Eigen::Index k = 0;
      for (Eigen::Index c = 0; c < 3; ++c)
        for (Eigen::Index r = 0; r <= c; ++r) tuple(i * 6 + k++) = x(r, c);
    }
    const Bounds b = collatz_wielandt_bounds(op, tuple);
    EXPECT_LE(b.lower, rho * (1 + 1e-12));
    EXPECT_GE(b.upper, rho * (1 - 1e-12));
  }
}

// 2^6 modes of 3 x 3 matrices: 384 packed unknowns, Krylov path by default.
Mjls six_links_of_3x3() {
  std::mt19937_64 rng(15);
  std::vector<Eigen::MatrixXd> factors;
  for (int l = 0; l < 6; ++l) factors.push_back(gilbert_tpm(0.05 + 0.1 * l, 0.6 - 0.05 * l));
  const ModeChain chain = ModeChain::independent(factors);
  return make_mjls(random_matrices(rng, chain.modes(), 3, 0.6, 1.1), chain);
}

TEST(SecondMoment, ManyModesKrylovMatchesDenseFallback) {
  const Mjls system = six_links_of_3x3();
  const SpectralResult krylov = second_moment_radius(system);
  const SpectralResult dense = second_moment_radius_dense(system);
  EXPECT_EQ(krylov.method, "krylov");
  EXPECT_NEAR(krylov.rho, dense.rho, 1e-8 * dense.rho);
  EXPECT_TRUE(krylov.certificate.converged);
  EXPECT_LT(krylov.certificate.residual, 1e-6);
}

// Told that another block has a radius of at least `dominated_below`, the
// solver stops once it certifies its own radius is smaller, and only then.
TEST(SecondMoment, DominanceStopsOnlyWithACertifiedUpperBoundBelowTheBar) {
  const Mjls system = six_links_of_3x3();
  const SpectralResult exact = second_moment_radius(system);
  ASSERT_FALSE(exact.dominated);

  SolverOptions above;
  above.dominated_below = exact.rho * 1.01;
  const SpectralResult dominated = second_moment_radius(system, above);
  EXPECT_TRUE(dominated.dominated);
  EXPECT_EQ(dominated.method, "krylov (dominated)");
  EXPECT_LT(dominated.certificate.upper, above.dominated_below);
  EXPECT_GE(dominated.certificate.upper, exact.rho * (1 - 1e-12));
  EXPECT_LE(dominated.certificate.lower, exact.rho * (1 + 1e-12));
  EXPECT_LT(dominated.certificate.operator_applications, exact.certificate.operator_applications);

  SolverOptions below;
  below.dominated_below = exact.rho * 0.99;
  const SpectralResult solved = second_moment_radius(system, below);
  EXPECT_FALSE(solved.dominated);
  EXPECT_NEAR(solved.rho, exact.rho, 1e-12 * exact.rho);
  EXPECT_LE(solved.certificate.upper - solved.certificate.lower, 1e-6 * solved.rho);
}

}  // namespace
}  // namespace platoon::analyzer
