#include "platoon/sidelink/shadowing.hpp"

#include <array>
#include <bit>
#include <cmath>

namespace platoon::sidelink {
namespace {

std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Acklam's coefficients: central region, then the tails.
constexpr double kA[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                         1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
constexpr double kB[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                         6.680131188771972e+01, -1.328068155288572e+01};
constexpr double kC[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                         -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
constexpr double kD[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                         3.754408661907416e+00};
constexpr double kLow = 0.02425;

// 2^(k/64), k = 0..63 (exp2 of these arguments is exact to the last bit).
const std::array<double, 64> kTwoPow64th = [] {
  std::array<double, 64> t{};
  for (int k = 0; k < 64; ++k) t[static_cast<std::size_t>(k)] = std::exp2(k / 64.0);
  return t;
}();

double lower_tail(double p) {
  const double q = std::sqrt(-2.0 * std::log(p));
  return (((((kC[0] * q + kC[1]) * q + kC[2]) * q + kC[3]) * q + kC[4]) * q + kC[5]) /
         ((((kD[0] * q + kD[1]) * q + kD[2]) * q + kD[3]) * q + 1.0);
}

}  // namespace

double fast_exp(double x) {
  // x = (64 m + k) ln2/64 + r with |r| <= ln2/128; e^x = 2^m 2^(k/64) e^r.
  constexpr double kScale = 92.33248261689366;        // 64 / ln 2
  constexpr double kStepHi = 0.01083042469326756;     // ln2 / 64 to 32 bits: n kStepHi exact
  constexpr double kStepLo = 2.9815858269852933e-12;  // ln2 / 64 - kStepHi
  constexpr double kRound = 0x1.8p52;                 // adding it rounds to an integer
  const double n = (x * kScale + kRound) - kRound;
  const double r = (x - n * kStepHi) - n * kStepLo;
  const auto ni = static_cast<std::int64_t>(n);
  const std::int64_t k = ni & 63;  // floor division and remainder by 64
  const std::int64_t m = ni >> 6;
  const double poly = 1.0 + r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0))));
  const double two_m = std::bit_cast<double>(static_cast<std::uint64_t>(m + 1023) << 52);
  return kTwoPow64th[static_cast<std::size_t>(k)] * poly * two_m;
}

double inverse_normal_cdf(double p) {
  if (p < kLow) return lower_tail(p);
  if (p > 1.0 - kLow) return -lower_tail(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((kA[0] * r + kA[1]) * r + kA[2]) * r + kA[3]) * r + kA[4]) * r + kA[5]) * q /
         (((((kB[0] * r + kB[1]) * r + kB[2]) * r + kB[3]) * r + kB[4]) * r + 1.0);
}

double standard_normal(std::uint64_t bits) {
  const double u = (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
  return inverse_normal_cdf(u);
}

std::uint64_t innovation_bits(std::uint64_t seed, std::uint64_t pair_key, std::int64_t step) {
  return mix(mix(mix(seed) ^ pair_key) ^ static_cast<std::uint64_t>(step));
}

ShadowProcess::ShadowProcess(std::uint64_t seed, double sigma_db, double rho)
    : seed_(mix(seed ^ 0x5348414457ULL)),  // "SHADW": a stream of its own
      sigma_db_(sigma_db),
      rho_(rho),
      innovation_scale_(std::sqrt(1.0 - rho * rho) * sigma_db) {}

ShadowState ShadowProcess::initial(std::uint64_t pair) const {
  return {sigma_db_ * standard_normal(innovation_bits(seed_, pair, -1)), -1};
}

void ShadowProcess::advance(ShadowState& state, std::uint64_t pair, std::int64_t step) const {
  while (state.step < step) {
    ++state.step;
    state.db = rho_ * state.db +
               innovation_scale_ * standard_normal(innovation_bits(seed_, pair, state.step));
  }
}

}  // namespace platoon::sidelink
