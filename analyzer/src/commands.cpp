#include "platoon/analyzer/commands.hpp"

#include <fmt/format.h>

#include <cmath>

#include "platoon/analyzer/drop_variant.hpp"
#include "platoon/analyzer/second_moment.hpp"
#include "platoon/analyzer/structure.hpp"

namespace platoon::analyzer {

using json = nlohmann::ordered_json;

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Index k = 0; k < v.size(); ++k) out.push_back(v(k));
  return out;
}

// A verdict is certified when the Collatz-Wielandt bounds fall on one side of 1.
bool certified(double rho, const Certificate& c) {
  return rho < 1.0 ? c.upper < 1.0 : c.lower >= 1.0;
}

double platoon_modes(const PlatoonModel& model) {
  double modes = 1.0;
  for (const auto& l : model.links) modes *= static_cast<double>(l.states());
  return modes;
}

// A mode count: exact integer while it fits, else a double (2^231 modes for
// an N = 24 APLF platoon).
json count_json(double modes) {
  if (modes <= 9007199254740992.0) return json(static_cast<std::uint64_t>(modes));
  return json(modes);
}

json platoon_pi(const PlatoonModel& model) {
  const double modes = platoon_modes(model);
  if (modes <= kMaxPrintedModes) {
    std::vector<Eigen::MatrixXd> tpms;
    for (const auto& l : model.links) tpms.push_back(l.tpm);
    // Per mode of the link chain; with 2-state links mode bit l = link l up.
    return vector_json(ModeChain::independent(std::move(tpms)).stationary());
  }
  json up = json::array();
  for (const auto& l : model.links) up.push_back(l.up_probability());
  return json{{"modes", count_json(modes)},
              {"link_up_probability", up},
              {"note", fmt::format("per-mode law not printed for more than {} modes; links are "
                                   "independent, so it is the product of the per-link laws",
                                   kMaxPrintedModes)}};
}

json links_json(const PlatoonModel& model) {
  json links = json::array();
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const CommLink& link = model.graph.comm_links()[l];
    links.push_back({{"bit", l},
                     {"sender", link.sender},
                     {"receiver", link.receiver},
                     {"states", model.links[l].states()},
                     {"up_probability", model.links[l].up_probability()}});
  }
  return links;
}

json block_json(const BlockResult& b) {
  return {{"vehicles", b.vehicles},
          {"links", b.links},
          {"link_modes", count_json(b.link_modes)},
          {"modes", b.modes},
          {"n", b.n},
          {"rho", b.spectral.rho},
          // Solved only until certified below another block (rho is then an
          // estimate; certificate.upper is what holds).
          {"dominated", b.spectral.dominated},
          {"R2", b.r2},
          {"method", b.spectral.method},
          {"certificate", certificate_json(b.spectral.certificate)}};
}

json platoon_report(const PlatoonModel& model, const MjlsCommandOptions& options) {
  json report{{"kind", "platoon"},
              {"N", model.graph.vehicles()},
              {"topology", to_string(model.graph.topology())},
              {"dynamics", model.dynamics == Dynamics::Error ? "err" : "abs"},
              {"Kp", model.gains.kp},
              {"Kd", model.gains.kd},
              {"T", model.gains.step_s}};
  const auto followers = model.graph.vehicles() - 1;
  report["n"] = model.dynamics == Dynamics::Error ? 2 * followers : 2 * model.graph.vehicles();
  report["modes"] = count_json(platoon_modes(model));
  if (options.decompose) {
    const PlatoonAnalysis a = analyze_platoon(model, options.platoon);
    report["rho_S"] = a.rho_s;
    report["R2"] = a.r2;
    report["stable"] = a.rho_s < 1.0;
    report["certified"] = certified(a.rho_s, a.certificate);
    report["method"] = a.method;
    report["certificate"] = certificate_json(a.certificate);
    json blocks = json::array();
    for (const auto& b : a.blocks) blocks.push_back(block_json(b));
    report["blocks"] = blocks;
  } else {
    const Mjls full = full_platoon_mjls(model, 1);
    const SpectralResult r = second_moment_radius(full, options.platoon.solver);
    report["rho_S"] = r.rho;
    report["R2"] = bernoulli_r2(full);
    report["stable"] = r.rho < 1.0;
    report["certified"] = certified(r.rho, r.certificate);
    report["method"] = r.method;
    report["certificate"] = certificate_json(r.certificate);
  }
  report["pi"] = platoon_pi(model);
  report["links"] = links_json(model);
  return report;
}

json generic_report(const Mjls& system, const MjlsCommandOptions& options) {
  json report{{"kind", "generic"}, {"modes", system.modes()}, {"n", system.dim()}};
  const auto blocks =
      options.decompose ? triangular_blocks(system.matrices) : std::vector<std::vector<Index>>{};
  if (blocks.size() > 1) {
    // Same chain, smaller state: structure.hpp, part (1)-(2) of the proof.
    BlockwiseRadius total;
    json block_reports = json::array();
    for (const auto& states : blocks) {
      const SpectralResult r =
          second_moment_radius(diagonal_block(system, states), options.platoon.solver);
      total.add(r);
      block_reports.push_back({{"states", states},
                               {"rho", r.rho},
                               {"method", r.method},
                               {"certificate", certificate_json(r.certificate)}});
    }
    report["rho_S"] = total.rho;
    report["method"] = "triangular+" + total.methods;
    report["certificate"] = certificate_json(total.certificate);
    report["certified"] = certified(total.rho, total.certificate);
    report["blocks"] = block_reports;
  } else {
    const SpectralResult r = second_moment_radius(system, options.platoon.solver);
    report["rho_S"] = r.rho;
    report["method"] = r.method;
    report["certificate"] = certificate_json(r.certificate);
    report["certified"] = certified(r.rho, r.certificate);
  }
  report["stable"] = report["rho_S"].get<double>() < 1.0;
  try {
    report["R2"] = bernoulli_r2(system);
    if (static_cast<double>(system.modes()) <= kMaxPrintedModes)
      report["pi"] = vector_json(system.chain.stationary());
    else
      report["pi"] = {{"modes", system.modes()},
                      {"note", fmt::format("per-mode law not printed for more than {} modes",
                                           kMaxPrintedModes)}};
  } catch (const std::domain_error& e) {
    report["R2"] = nullptr;
    report["pi"] = nullptr;
    report["warning"] = fmt::format("R2 undefined: {}", e.what());
  }
  return report;
}

}  // namespace

json certificate_json(const Certificate& c) {
  return {{"lower", c.lower},
          {"upper", c.upper},
          {"residual", c.residual},
          {"converged", c.converged},
          {"operator_applications", c.operator_applications}};
}

json mjls_report(const CaseSpec& spec, const MjlsCommandOptions& options) {
  return std::visit(
      Overloaded{[&](const GenericCase& c) { return generic_report(c.system, options); },
                 [&](const PlatoonCase& c) { return platoon_report(c.model, options); }},
      spec);
}

json drop_variant_report(const CaseSpec& spec, unsigned max_n0, const MjlsCommandOptions& options) {
  const DropVariantReport r = std::visit(
      Overloaded{
          [&](const GenericCase& c) {
            return drop_variant(c.system, max_n0, options.platoon.solver);
          },
          [&](const PlatoonCase& c) { return drop_variant(c.model, max_n0, options.platoon); }},
      spec);
  json search = json::array();
  for (const auto& s : r.steps)
    search.push_back({{"n0", s.n0}, {"rho", s.rho}, {"per_step_rate", s.per_step_rate}});
  const auto optional_number = [](const std::optional<double>& v) {
    return v ? json(*v) : json(nullptr);
  };
  json report{{"rho_S", r.rho_s},
              {"R2", r.r2},
              {"proposition_applies", r.proposition_applies},
              {"n0", r.n0 ? json(*r.n0) : json(nullptr)},
              {"max_n0", r.max_n0},
              {"capped", !r.n0.has_value()},
              {"per_step_rate_original", r.rho_s},
              {"per_step_rate_bernoulli", r.r2},
              {"slowdown_vs_original", optional_number(r.slowdown_vs_original)},
              {"slowdown_vs_bernoulli", optional_number(r.slowdown_vs_bernoulli)},
              {"search", search},
              {"definitions",
               {{"rho_variant", "rho(((P^n0)^T (x) I) D): the variant applies A every n0-th step"},
                {"per_step_rate", "rho_variant^(1/n0): per-step decay factor of E|z|^2"},
                {"slowdown_vs_original",
                 "ln rho_S / ln per_step_rate: times more steps than the "
                 "original for the same decay (null if rho_S >= 1)"},
                {"slowdown_vs_bernoulli",
                 "ln R2 / ln per_step_rate: same against an i.i.d. "
                 "channel with the stationary law"}}}};
  if (r.n0) {
    report["rho_variant"] = r.steps.back().rho;
    report["per_step_rate_variant"] = r.steps.back().per_step_rate;
  } else {
    report["rho_variant"] = nullptr;
    report["per_step_rate_variant"] = nullptr;
    report["note"] = fmt::format(
        "no n0 <= {} gives rho < 1{}", r.max_n0,
        r.proposition_applies ? "; raise --max-n0" : " (R2 >= 1: Proposition 1 does not apply)");
  }
  return report;
}

void write_sweep_csv(std::ostream& out, const std::vector<SweepPoint>& sweep) {
  out << "eps,rho_markov,r2\n";
  for (const auto& p : sweep)
    out << fmt::format("{:.10g},{:.15g},{:.15g}\n", p.epsilon, p.rho_markov, p.r2);
}

json crossings_json(const std::vector<Crossing>& crossings) {
  json out = json::array();
  for (const auto& c : crossings) out.push_back({{"epsilon", c.epsilon}, {"rho", c.rho}});
  return out;
}

}  // namespace platoon::analyzer
