#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <vector>

#include "platoon/core/rng.hpp"

namespace platoon::core {
namespace {

std::vector<std::uint64_t> draw(RandomStream rng, int n) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(rng.next_u64());
  return out;
}

// Reference values from an independent implementation of splitmix64 seeding
// + xoshiro256** (and of the seed derivation): pins the byte-identical traces.
TEST(RandomStream, KnownAnswers) {
  EXPECT_EQ(draw(RandomStream(0), 3),
            (std::vector<std::uint64_t>{0x99ec5f36cb75f2b4ULL, 0xbf6e1f784956452aULL,
                                        0x1a5f849d4933e6e0ULL}));
  EXPECT_EQ(draw(RandomStream(12345), 3),
            (std::vector<std::uint64_t>{0xbe6a36374160d49bULL, 0x214aaa0637a688c6ULL,
                                        0xf69d16de9954d388ULL}));
  EXPECT_EQ(draw(RandomStream::for_link(42, 0, 2), 3),
            (std::vector<std::uint64_t>{0x8068c68905fafda6ULL, 0xe471694e05d96af4ULL,
                                        0x3b2d55789cd319e0ULL}));
  EXPECT_EQ(draw(RandomStream::for_purpose(42, 7, 3), 3),
            (std::vector<std::uint64_t>{0x0a0a3725c21407e6ULL, 0x9bfef2202a23d0cdULL,
                                        0xfe1690f958941921ULL}));
  RandomStream rng(0);
  EXPECT_EQ(rng.uniform(), 0.6012629994179048);
}

TEST(RandomStream, SameSeedSameSequence) {
  EXPECT_EQ(draw(RandomStream(7), 1000), draw(RandomStream(7), 1000));
  EXPECT_EQ(draw(RandomStream::for_link(7, 1, 3), 1000),
            draw(RandomStream::for_link(7, 1, 3), 1000));
  EXPECT_EQ(draw(RandomStream::for_purpose(7, 2, 9), 1000),
            draw(RandomStream::for_purpose(7, 2, 9), 1000));
}

TEST(RandomStream, DifferentSeedsAndLinksDiffer) {
  std::set<std::vector<std::uint64_t>> seen;
  const std::vector<std::vector<std::uint64_t>> streams = {
      draw(RandomStream(7), 8),
      draw(RandomStream(8), 8),
      draw(RandomStream::for_link(7, 0, 2), 8),
      draw(RandomStream::for_link(7, 2, 0), 8),  // direction matters
      draw(RandomStream::for_link(7, 0, 3), 8),
      draw(RandomStream::for_link(7, 1, 3), 8),
      draw(RandomStream::for_link(8, 0, 2), 8),
      draw(RandomStream::for_purpose(7, 0, 2), 8),  // purpose streams differ from links
      draw(RandomStream::for_purpose(7, 1, 0), 8),
  };
  for (const auto& s : streams) seen.insert(s);
  EXPECT_EQ(seen.size(), streams.size());
}

TEST(RandomStream, UniformRangeAndMoments) {
  RandomStream rng(99);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n;
  // sd of the mean of U(0,1): sqrt(1/12 / n)
  EXPECT_NEAR(mean, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(sum_sq / n - mean * mean, 1.0 / 12.0, 0.002);
}

TEST(RandomStream, BernoulliEdges) {
  RandomStream rng(3);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(rng.bernoulli(0.0));
    EXPECT_TRUE(rng.bernoulli(1.0));
  }
}

TEST(RandomStream, DiscreteFollowsWeights) {
  RandomStream rng(5);
  const std::array<double, 4> w = {1.0, 0.0, 3.0, 6.0};  // unnormalised
  std::array<int, 4> counts{};
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[rng.discrete(w)];
  EXPECT_EQ(counts[1], 0);  // zero weight never drawn
  for (std::size_t i : {0u, 2u, 3u}) {
    const double p = w[i] / 10.0;
    EXPECT_NEAR(counts[i], n * p, 4.0 * std::sqrt(n * p * (1 - p))) << i;
  }
}

TEST(RandomStream, DiscreteIsInverseCdf) {
  // The same uniform draw decides the index: index = first i with u*sum < cdf_i.
  const std::array<double, 3> w = {0.2, 0.5, 0.3};
  RandomStream a(11), b(11);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    const std::size_t expected = u < 0.2 ? 0 : (u < 0.7 ? 1 : 2);
    EXPECT_EQ(b.discrete(w), expected);
  }
}

TEST(RandomStream, DiscreteRejectsBadWeights) {
  RandomStream rng(1);
  EXPECT_THROW(rng.discrete(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(rng.discrete(std::vector<double>{0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(rng.discrete(std::vector<double>{0.5, -0.1}), std::invalid_argument);
  EXPECT_THROW(rng.discrete(std::vector<double>{0.5, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace platoon::core
