#include "platoon/analyzer/drop_variant.hpp"

#include <cmath>

namespace platoon::analyzer {

DropVariantReport drop_variant(const std::function<double(unsigned)>& rho_of_power, double r2,
                               unsigned max_n0) {
  DropVariantReport report;
  report.r2 = r2;
  report.proposition_applies = r2 < 1.0;
  report.max_n0 = max_n0;
  for (unsigned n0 = 1; n0 <= max_n0; ++n0) {
    const double rho = rho_of_power(n0);
    report.steps.push_back({n0, rho, std::pow(rho, 1.0 / n0)});
    if (n0 == 1) report.rho_s = rho;
    if (rho < 1.0) {
      report.n0 = n0;
      break;
    }
  }
  if (report.n0) {
    const double rate = report.steps.back().per_step_rate;
    if (rate > 0.0 && rate < 1.0) {
      if (report.rho_s < 1.0 && report.rho_s > 0.0)
        report.slowdown_vs_original = std::log(report.rho_s) / std::log(rate);
      if (r2 < 1.0 && r2 > 0.0) report.slowdown_vs_bernoulli = std::log(r2) / std::log(rate);
    }
  }
  return report;
}

DropVariantReport drop_variant(const Mjls& system, unsigned max_n0, const SolverOptions& options) {
  return drop_variant(
      [&](unsigned n) {
        const Mjls powered = n == 1 ? system : with_chain(system, system.chain.power(n));
        return second_moment_radius(powered, options).rho;
      },
      bernoulli_r2(system), max_n0);
}

DropVariantReport drop_variant(const PlatoonModel& model, unsigned max_n0,
                               const PlatoonOptions& options) {
  const PlatoonAnalysis original = analyze_platoon(model, options);  // n0 = 1, and R2
  return drop_variant(
      [&](unsigned n) {
        if (n == 1) return original.rho_s;
        PlatoonOptions powered = options;
        powered.blocks.chain_power = n;
        return analyze_platoon(model, powered).rho_s;
      },
      original.r2, max_n0);
}

}  // namespace platoon::analyzer
