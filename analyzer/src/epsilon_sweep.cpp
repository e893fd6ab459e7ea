#include "platoon/analyzer/epsilon_sweep.hpp"

#include <cmath>
#include <stdexcept>

#include "platoon/analyzer/second_moment.hpp"

namespace platoon::analyzer {

GilbertParams default_counterexample_link() {
  // p_up = p_du / (p_du + p_ud) = 0.5 but p_uu = 0.1: a link that is up is
  // down at the next step with probability 0.9 (negative correlation).
  // Chosen by sweeping symmetric chains p_du = p_ud in [0.5, 0.99]: from
  // about 0.8 on the curves cross transversally; 0.9 gives a clear window
  // where the Markov radius is the larger one.
  return {0.1, 0.9, 0.9, 0.1};
}

namespace {

// Orthonormal basis of the complement of the all-ones vector.
Eigen::MatrixXd disagreement_basis(Index n) {
  Eigen::MatrixXd m(n, n);
  m.col(0) = Eigen::VectorXd::Ones(n);
  m.rightCols(n - 1) = Eigen::MatrixXd::Identity(n, n).leftCols(n - 1);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ();
  return q.rightCols(n - 1);
}

double markov_minus_bernoulli(const ConsensusExample& example, double epsilon, double* rho) {
  const Mjls system = consensus_mjls(example, epsilon);
  const double markov = second_moment_radius(system).rho;
  if (rho) *rho = markov;
  return markov - bernoulli_r2(system);
}

}  // namespace

Mjls consensus_mjls(const ConsensusExample& example, double epsilon) {
  const CommGraph graph = CommGraph::from_topology(example.topology, example.vehicles);
  const std::size_t links = graph.comm_links().size();
  if (links > 20) throw std::invalid_argument("too many comm links for the consensus example");
  const auto n = static_cast<Index>(example.vehicles);
  const Eigen::MatrixXd u = disagreement_basis(n);
  const Index modes = Index{1} << links;
  std::vector<Eigen::MatrixXd> per_mode;
  per_mode.reserve(static_cast<std::size_t>(modes));
  for (Index mode = 0; mode < modes; ++mode) {
    std::vector<bool> up(links);
    for (std::size_t l = 0; l < links; ++l) up[l] = (mode >> l) & 1;
    const Eigen::MatrixXd step = Eigen::MatrixXd::Identity(n, n) - epsilon * graph.laplacian(up);
    per_mode.push_back(u.transpose() * step * u);
  }
  const LinkChain link = gilbert_chain(example.link);
  return make_mjls(std::move(per_mode),
                   ModeChain::independent(std::vector<Eigen::MatrixXd>(links, link.tpm)));
}

std::vector<SweepPoint> epsilon_sweep(const ConsensusExample& example, double from, double to,
                                      int steps) {
  if (steps < 2) throw std::invalid_argument("--steps must be at least 2");
  if (!(from < to)) throw std::invalid_argument("--from must be below --to");
  std::vector<SweepPoint> sweep;
  for (int k = 0; k < steps; ++k) {
    const double eps = from + (to - from) * k / (steps - 1);
    const Mjls system = consensus_mjls(example, eps);
    sweep.push_back({eps, second_moment_radius(system).rho, bernoulli_r2(system)});
  }
  return sweep;
}

std::vector<Crossing> find_crossings(const ConsensusExample& example,
                                     const std::vector<SweepPoint>& sweep) {
  // Differences below this are round-off: for small eps both radii are
  // (1 - eps)^2 (see the header) and agree to ~1e-12.
  constexpr double kTie = 1e-9;
  const auto sign = [](double d) { return d > kTie ? 1 : (d < -kTie ? -1 : 0); };
  std::vector<Crossing> crossings;
  for (std::size_t k = 1; k < sweep.size(); ++k) {
    const int s0 = sign(sweep[k - 1].rho_markov - sweep[k - 1].r2);
    const int s1 = sign(sweep[k].rho_markov - sweep[k].r2);
    if (s0 == 0 || s1 == 0 || s0 == s1) continue;  // only transversal crossings
    double lo = sweep[k - 1].epsilon, hi = sweep[k].epsilon, rho = 0.0;
    while (hi - lo > 1e-10 * std::max(1.0, std::abs(hi))) {
      const double mid = 0.5 * (lo + hi);
      const int s = sign(markov_minus_bernoulli(example, mid, &rho));
      if (s == 0) {
        lo = hi = mid;
        break;
      }
      (s == s0 ? lo : hi) = mid;
    }
    const double at = 0.5 * (lo + hi);
    markov_minus_bernoulli(example, at, &rho);
    crossings.push_back({at, rho});
  }
  return crossings;
}

}  // namespace platoon::analyzer
