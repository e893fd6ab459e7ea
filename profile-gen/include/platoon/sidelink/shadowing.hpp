#pragma once
// Shadowing of a pair of vehicles as a Gauss-Markov process on 100 ms steps,
// computed from a counter-based random source: the innovation of step k is a
// pure function of (seed, pair, k). Both directions of a pair hold their own
// copy of the state and apply the same recursion with the same innovations,
// so they agree bit for bit (reciprocity) without sharing memory: a
// transmitter touches only its own slots.
#include <cstdint>

namespace platoon::sidelink {

// Inverse of the standard normal CDF, |error| < 1e-8 (P. J. Acklam's rational
// approximation: central rational function, log-based tails). p in (0, 1).
double inverse_normal_cdf(double p);

// exp(x) for |x| < 700, relative error < 1e-13: 2^(n/64) from a table times
// a degree-4 polynomial of the remainder. The hot path's dB -> linear
// conversion, about twice as fast as std::exp here.
double fast_exp(double x);

// A standard normal variate from 64 random bits (53 bits -> (0, 1) -> inverse CDF).
double standard_normal(std::uint64_t bits);

// 64 well-mixed bits from (seed, pair key, step) (splitmix64 rounds).
std::uint64_t innovation_bits(std::uint64_t seed, std::uint64_t pair_key, std::int64_t step);

// Key of the unordered pair {a, b}, the same from both ends.
inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (static_cast<std::uint64_t>(a) << 32) | b
               : (static_cast<std::uint64_t>(b) << 32) | a;
}

struct ShadowState {
  double db = 0.0;
  std::int64_t step = 0;  // the step `db` is for
};

class ShadowProcess {
 public:
  // sigma_db: standard deviation; rho: correlation between consecutive steps.
  ShadowProcess(std::uint64_t seed, double sigma_db, double rho);

  // The state at step -1 (stationary draw); every pair starts there.
  ShadowState initial(std::uint64_t pair) const;
  // Moves `state` forward to `step` (>= state.step), one step at a time.
  void advance(ShadowState& state, std::uint64_t pair, std::int64_t step) const;

 private:
  std::uint64_t seed_;
  double sigma_db_, rho_, innovation_scale_;
};

}  // namespace platoon::sidelink
