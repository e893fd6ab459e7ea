#pragma once
// Pearson chi-square goodness of fit for a set of multinomial rows (e.g. the
// rows of a transition matrix): observed counts against expected
// probabilities. Cells whose expected count is below 5 are pooled within their
// row, rows with fewer than two bins left add nothing.
#include <boost/math/distributions/chi_squared.hpp>
#include <cstddef>
#include <vector>

namespace platoon::test {

struct ChiSquare {
  double statistic = 0.0;
  int dof = 0;
  double p_value = 1.0;
};

inline ChiSquare chi_square_rows(const std::vector<std::vector<double>>& observed,
                                 const std::vector<std::vector<double>>& probabilities) {
  ChiSquare r;
  for (std::size_t row = 0; row < observed.size(); ++row) {
    double total = 0.0;
    for (double c : observed[row]) total += c;
    if (total == 0.0) continue;
    std::vector<double> obs, exp;
    double pooled_obs = 0.0, pooled_exp = 0.0;
    for (std::size_t j = 0; j < observed[row].size(); ++j) {
      const double e = total * probabilities[row][j];
      if (e < 5.0) {
        pooled_obs += observed[row][j];
        pooled_exp += e;
      } else {
        obs.push_back(observed[row][j]);
        exp.push_back(e);
      }
    }
    if (pooled_exp > 0.0) {
      if (pooled_exp < 5.0 && !exp.empty()) {
        // Too small on its own: merge the pool into the smallest regular bin.
        std::size_t smallest = 0;
        for (std::size_t j = 1; j < exp.size(); ++j) {
          if (exp[j] < exp[smallest]) smallest = j;
        }
        obs[smallest] += pooled_obs;
        exp[smallest] += pooled_exp;
      } else {
        obs.push_back(pooled_obs);
        exp.push_back(pooled_exp);
      }
    } else if (pooled_obs > 0.0) {
      // Observed where the model says impossible: an infinite misfit.
      r.statistic = 1e300;
    }
    if (exp.size() < 2) continue;
    for (std::size_t j = 0; j < exp.size(); ++j) {
      const double d = obs[j] - exp[j];
      r.statistic += d * d / exp[j];
    }
    r.dof += static_cast<int>(exp.size()) - 1;
  }
  if (r.dof > 0) {
    boost::math::chi_squared dist(r.dof);
    r.p_value =
        r.statistic >= 1e300 ? 0.0 : boost::math::cdf(boost::math::complement(dist, r.statistic));
  }
  return r;
}

}  // namespace platoon::test
