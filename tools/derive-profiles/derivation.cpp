#include "derivation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <string>

namespace platoon::profiles {
namespace {

using Index = Eigen::Index;

constexpr std::array<double, 6> kPdrLow{0.986, 0.980, 0.968, 0.916, 0.715, 0.331};
constexpr std::array<double, 6> kPdrMedium{0.962, 0.945, 0.906, 0.784, 0.558, 0.247};
constexpr std::array<double, 6> kPdrHigh{0.949, 0.924, 0.844, 0.673, 0.451, 0.197};

// Piecewise linear through (kTableDistancesM, y), constant below the first
// distance; only called for d <= the last distance.
double piecewise_linear(const std::array<double, 6>& y, double distance_m) {
  if (distance_m <= kTableDistancesM.front()) return y.front();
  for (std::size_t i = 1; i < kTableDistancesM.size(); ++i) {
    if (distance_m <= kTableDistancesM[i]) {
      const double x0 = kTableDistancesM[i - 1];
      const double x1 = kTableDistancesM[i];
      const double t = (distance_m - x0) / (x1 - x0);
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  }
  return y.back();
}

// Row vector times matrix, fixed summation order.
Eigen::VectorXd row_times(const Eigen::VectorXd& v, const Eigen::MatrixXd& m) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m.cols());
  for (Index j = 0; j < m.cols(); ++j) {
    double acc = 0.0;
    for (Index i = 0; i < m.rows(); ++i) acc += v(i) * m(i, j);
    out(j) = acc;
  }
  return out;
}

// Matrix times column vector, fixed summation order.
Eigen::VectorXd times_col(const Eigen::MatrixXd& m, const Eigen::VectorXd& v) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m.rows());
  for (Index i = 0; i < m.rows(); ++i) {
    double acc = 0.0;
    for (Index j = 0; j < m.cols(); ++j) acc += m(i, j) * v(j);
    out(i) = acc;
  }
  return out;
}

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double acc = 0.0;
  for (Index i = 0; i < a.size(); ++i) acc += a(i) * b(i);
  return acc;
}

double sum(const Eigen::VectorXd& a) {
  double acc = 0.0;
  for (Index i = 0; i < a.size(); ++i) acc += a(i);
  return acc;
}

// Solves a x = b by Gaussian elimination with partial pivoting (fixed order).
// Throws if a pivot is below `tiny` (singular system).
Eigen::VectorXd solve(Eigen::MatrixXd a, Eigen::VectorXd b, double tiny, const char* what) {
  const Index n = a.rows();
  for (Index k = 0; k < n; ++k) {
    Index pivot = k;
    for (Index i = k + 1; i < n; ++i)
      if (std::abs(a(i, k)) > std::abs(a(pivot, k))) pivot = i;
    if (!(std::abs(a(pivot, k)) > tiny))
      throw std::invalid_argument(fmt::format("{}: singular system", what));
    if (pivot != k) {
      a.row(k).swap(a.row(pivot));
      std::swap(b(k), b(pivot));
    }
    for (Index i = k + 1; i < n; ++i) {
      const double f = a(i, k) / a(k, k);
      if (f == 0.0) continue;
      for (Index j = k; j < n; ++j) a(i, j) -= f * a(k, j);
      b(i) -= f * b(k);
    }
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (Index i = n - 1; i >= 0; --i) {
    double acc = b(i);
    for (Index j = i + 1; j < n; ++j) acc -= a(i, j) * x(j);
    x(i) = acc / a(i, i);
  }
  return x;
}

// Q diag(w): scales column j of q by w(j).
Eigen::MatrixXd scale_columns(const Eigen::MatrixXd& q, const Eigen::VectorXd& w) {
  Eigen::MatrixXd out = q;
  for (Index j = 0; j < q.cols(); ++j)
    for (Index i = 0; i < q.rows(); ++i) out(i, j) = q(i, j) * w(j);
  return out;
}

// alpha: hidden-state law right after a delivery, pi_h .* d / (pi_h . d).
Eigen::VectorXd post_delivery_law(const LinkHmm& hmm) {
  Eigen::VectorXd alpha = hmm.stationary.cwiseProduct(hmm.delivery);
  const double total = sum(alpha);
  if (!(total > 0.0)) throw std::invalid_argument("link model never delivers");
  for (Index i = 0; i < alpha.size(); ++i) alpha(i) /= total;
  return alpha;
}

Eigen::VectorXd ones(Index n) {
  return Eigen::VectorXd::Ones(n);
}

}  // namespace

double density_veh_per_m(Density density) {
  switch (density) {
    case Density::Low:
      return 0.1;
    case Density::Medium:
      return 0.2;
    case Density::High:
      return 0.3;
  }
  throw std::invalid_argument("unknown density class");
}

std::string_view density_label(Density density) {
  switch (density) {
    case Density::Low:
      return "low";
    case Density::Medium:
      return "medium";
    case Density::High:
      return "high";
  }
  throw std::invalid_argument("unknown density class");
}

const std::array<double, 6>& published_pdr(Density density) {
  switch (density) {
    case Density::Low:
      return kPdrLow;
    case Density::Medium:
      return kPdrMedium;
    case Density::High:
      return kPdrHigh;
  }
  throw std::invalid_argument("unknown density class");
}

void validate(const ModelParameters& p) {
  auto fail = [](std::string_view name, double value, std::string_view rule) {
    throw std::invalid_argument(fmt::format("{} = {} {}", name, value, rule));
  };
  if (!(p.half_duplex >= 0.0 && p.half_duplex < 1.0))
    fail("half_duplex", p.half_duplex, "must be in [0, 1)");
  if (!(p.mean_conflict_tx >= 1.0 && std::isfinite(p.mean_conflict_tx)))
    fail("mean_conflict_tx", p.mean_conflict_tx, "must be a finite number >= 1");
  if (!(p.conflict_loss > 0.0 && p.conflict_loss <= 1.0))
    fail("conflict_loss", p.conflict_loss, "must be in (0, 1]");
  if (!(p.cc_range_m > 0.0 && std::isfinite(p.cc_range_m)))
    fail("cc_range_m", p.cc_range_m, "must be positive");
  if (!(p.cc_vehicles_b > 0.0 && std::isfinite(p.cc_vehicles_b)))
    fail("cc_vehicles_b", p.cc_vehicles_b, "must be positive");
  if (!(p.distance_step_m > 0.0 && std::isfinite(p.distance_step_m)))
    fail("distance_step_m", p.distance_step_m, "must be positive");
  if (!(p.distance_max_m >= p.distance_step_m && std::isfinite(p.distance_max_m)))
    fail("distance_max_m", p.distance_max_m, "must be >= distance_step_m");
  if (p.distance_max_m / p.distance_step_m > 10000.0)
    fail("distance_max_m", p.distance_max_m, "gives more than 10000 tables");
}

double interpolated_pdr(Density density, double distance_m) {
  const auto& pdr = published_pdr(density);
  if (distance_m <= kTableDistancesM.back()) return piecewise_linear(pdr, distance_m);
  const double last = pdr[5];
  const double ratio = pdr[5] / pdr[4];
  return last * std::pow(ratio, (distance_m - kTableDistancesM[5]) / 100.0);
}

double below_sensing(double distance_m, const ModelParameters& params) {
  if (distance_m <= kTableDistancesM.back()) return piecewise_linear(kBelowSensingLow, distance_m);
  // Beyond the table: keep the 0.1 veh/m conditional collision ratio of
  // 500 m, r = c / (1 - h - s), so PDR = (1 - h - s)(1 - r).
  const double h = params.half_duplex;
  const double s500 = kBelowSensingLow.back();
  const double pdr500 = kPdrLow.back();
  const double c500 = std::max(0.0, 1.0 - pdr500 - h - s500);
  const double r = c500 / (1.0 - h - s500);
  const double sensed = interpolated_pdr(Density::Low, distance_m) / (1.0 - r);
  return std::clamp(1.0 - h - sensed, 0.0, 1.0 - h);
}

LossBreakdown loss_breakdown(Density density, double distance_m, int itt_ms,
                             const ModelParameters& params) {
  if (itt_ms < kSlotMs) throw std::invalid_argument("ITT must be >= 100 ms");
  LossBreakdown loss;
  loss.half_duplex = params.half_duplex;
  loss.below_sensing = below_sensing(distance_m, params);
  const double collisions = std::max(
      0.0, 1.0 - interpolated_pdr(density, distance_m) - loss.half_duplex - loss.below_sensing);
  loss.collision = collisions * static_cast<double>(kSlotMs) / static_cast<double>(itt_ms);
  return loss;
}

double sensed_vehicles(Density density, const ModelParameters& params) {
  return density_veh_per_m(density) * 2.0 * params.cc_range_m;
}

int congestion_itt_ms(double sensed, const ModelParameters& params) {
  const double itt = std::min(600.0, 100.0 * std::max(1.0, sensed / params.cc_vehicles_b));
  return static_cast<int>(std::lround(itt));
}

std::vector<bool> transmit_pattern(int itt_ms) {
  if (itt_ms < kSlotMs || itt_ms > 600) throw std::invalid_argument("ITT must be in [100, 600] ms");
  const int period = itt_ms / std::gcd(itt_ms, kSlotMs);
  std::vector<bool> tx(static_cast<std::size_t>(period));
  for (int k = 0; k < period; ++k)
    tx[static_cast<std::size_t>(k)] = ((k + 1) * kSlotMs) / itt_ms > (k * kSlotMs) / itt_ms;
  return tx;
}

LinkHmm build_link_hmm(const LossBreakdown& loss, int itt_ms, const ModelParameters& params) {
  validate(params);
  const double pdr = loss.pdr();
  if (!(pdr > 0.0)) throw std::invalid_argument(fmt::format("PDR {} must be positive", pdr));
  const double sigma = loss.conflict() / params.conflict_loss;  // stationary conflict share
  const double exit = 1.0 / params.mean_conflict_tx;
  if (!(sigma < 1.0))
    throw std::invalid_argument(
        fmt::format("conflict share (h + c) / conflict_loss = {:.6g} must be < 1", sigma));
  const double entry = exit * sigma / (1.0 - sigma);
  if (!(entry <= 1.0))
    throw std::invalid_argument(
        fmt::format("conflict share {:.6g} is unreachable with mean episodes of {} transmissions",
                    sigma, params.mean_conflict_tx));
  // Below-sensing loss conditional on no conflict loss: i.i.d. per packet.
  const double not_conflict_lost = 1.0 - loss.conflict();
  const double sensed = 1.0 - loss.below_sensing / not_conflict_lost;

  const std::vector<bool> tx = transmit_pattern(itt_ms);
  const int period = static_cast<int>(tx.size());
  const Index n = 2 * period;
  const double m[2][2] = {{1.0 - entry, entry}, {exit, 1.0 - exit}};

  LinkHmm hmm;
  hmm.period_slots = period;
  hmm.transmissions_per_period = static_cast<int>(std::count(tx.begin(), tx.end(), true));
  hmm.conflict_share = sigma;
  hmm.transition = Eigen::MatrixXd::Zero(n, n);
  hmm.delivery = Eigen::VectorXd::Zero(n);
  hmm.stationary = Eigen::VectorXd::Zero(n);
  for (int phase = 0; phase < period; ++phase) {
    const int next = (phase + 1) % period;
    const bool next_tx = tx[static_cast<std::size_t>(next)];
    for (int z = 0; z < 2; ++z) {
      const Index from = 2 * phase + z;
      for (int z2 = 0; z2 < 2; ++z2) {
        const double p = next_tx ? m[z][z2] : (z == z2 ? 1.0 : 0.0);
        hmm.transition(from, 2 * next + z2) = p;
      }
      if (tx[static_cast<std::size_t>(phase)])
        hmm.delivery(from) = z == 0 ? sensed : (1.0 - params.conflict_loss) * sensed;
      hmm.stationary(from) = (z == 0 ? 1.0 - sigma : sigma) / static_cast<double>(period);
    }
  }
  hmm.per_packet_pdr = (1.0 - sigma * params.conflict_loss) * sensed;
  hmm.per_slot_delivery = dot(hmm.stationary, hmm.delivery);
  return hmm;
}

Eigen::VectorXd gap_marginal(const LinkHmm& hmm, int max_gap) {
  const Eigen::MatrixXd e = scale_columns(hmm.transition, ones(hmm.delivery.size()) - hmm.delivery);
  const Eigen::MatrixXd d = scale_columns(hmm.transition, hmm.delivery);
  const Eigen::VectorXd d1 = times_col(d, ones(hmm.delivery.size()));
  Eigen::VectorXd y = post_delivery_law(hmm);  // alpha E^{g-1}
  Eigen::VectorXd out(max_gap);
  for (int g = 0; g < max_gap; ++g) {
    out(g) = dot(y, d1);
    y = row_times(y, e);
  }
  return out;
}

Eigen::MatrixXd gap_pair_law(const LinkHmm& hmm, int max_gap) {
  const Index n = hmm.delivery.size();
  const Eigen::MatrixXd e = scale_columns(hmm.transition, ones(n) - hmm.delivery);
  const Eigen::MatrixXd d = scale_columns(hmm.transition, hmm.delivery);
  // u[g'-1] = E^{g'-1} D 1: Pr(next gap = g' | hidden state now).
  std::vector<Eigen::VectorXd> u;
  u.push_back(times_col(d, ones(n)));
  for (int g = 1; g < max_gap; ++g) u.push_back(times_col(e, u.back()));
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(max_gap, max_gap);
  Eigen::VectorXd y = post_delivery_law(hmm);  // alpha E^{g-1}
  for (int g = 0; g < max_gap; ++g) {
    const Eigen::VectorXd w = row_times(y, d);  // alpha E^{g-1} D
    for (int g2 = 0; g2 < max_gap; ++g2) joint(g, g2) = dot(w, u[static_cast<std::size_t>(g2)]);
    y = row_times(y, e);
  }
  return joint;
}

double mean_gap_untruncated(const LinkHmm& hmm) {
  // E[G] = sum_{g>=0} Pr(G > g) = alpha (I - E)^{-1} 1.
  const Index n = hmm.delivery.size();
  const Eigen::MatrixXd e = scale_columns(hmm.transition, ones(n) - hmm.delivery);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) - e;
  const Eigen::VectorXd x = solve(a, ones(n), 1e-300, "mean_gap_untruncated");
  return dot(post_delivery_law(hmm), x);
}

DerivedTpm derive_tpm(const LinkHmm& hmm) {
  const Eigen::MatrixXd joint = gap_pair_law(hmm, kGapStates);
  const Eigen::VectorXd marginal = gap_marginal(hmm, kGapStates);
  DerivedTpm out;
  out.tail_mass = std::max(0.0, 1.0 - sum(marginal));
  const double kept = sum(marginal);
  if (!(kept > 0.0)) throw std::invalid_argument("no gap of at most 1000 ms can occur");
  out.marginal = marginal / kept;
  out.tpm = Eigen::MatrixXd::Zero(kGapStates, kGapStates);
  out.occurs.assign(kGapStates, false);
  for (Index g = 0; g < kGapStates; ++g) {
    double row_mass = 0.0;
    for (Index g2 = 0; g2 < kGapStates; ++g2) row_mass += joint(g, g2);
    out.occurs[static_cast<std::size_t>(g)] = marginal(g) > 0.0;
    if (marginal(g) > 0.0 && row_mass > 0.0) {
      for (Index g2 = 0; g2 < kGapStates; ++g2) out.tpm(g, g2) = joint(g, g2) / row_mass;
    } else {
      out.occurs[static_cast<std::size_t>(g)] = false;
      out.tpm.row(g) = out.marginal.transpose();
    }
  }
  return out;
}

Eigen::VectorXd stationary_law(const Eigen::MatrixXd& p) {
  const Index n = p.rows();
  if (n == 0 || p.cols() != n) throw std::invalid_argument("stationary_law: matrix must be square");
  if (closed_class_count(p) != 1)
    throw std::invalid_argument("stationary_law: stationary law is not unique");
  // mu (P - I) = 0 with the last equation replaced by sum(mu) = 1.
  Eigen::MatrixXd a(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) a(i, j) = p(j, i) - (i == j ? 1.0 : 0.0);
  for (Index j = 0; j < n; ++j) a(n - 1, j) = 1.0;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b(n - 1) = 1.0;
  Eigen::VectorXd mu = solve(a, b, 1e-14, "stationary_law");
  for (Index i = 0; i < n; ++i) mu(i) = std::max(0.0, mu(i));
  const double total = sum(mu);
  for (Index i = 0; i < n; ++i) mu(i) /= total;
  return mu;
}

int closed_class_count(const Eigen::MatrixXd& p, double eps) {
  const Index n = p.rows();
  // reach(i, j): j reachable from i (transitive closure, Warshall).
  std::vector<std::vector<bool>> reach(static_cast<std::size_t>(n),
                                       std::vector<bool>(static_cast<std::size_t>(n), false));
  auto at = [](std::vector<std::vector<bool>>& r, Index i, Index j) {
    return r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  };
  for (Index i = 0; i < n; ++i) {
    reach[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = true;
    for (Index j = 0; j < n; ++j)
      if (p(i, j) > eps) reach[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = true;
  }
  for (Index k = 0; k < n; ++k)
    for (Index i = 0; i < n; ++i)
      if (at(reach, i, k))
        for (Index j = 0; j < n; ++j)
          if (at(reach, k, j))
            reach[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = true;
  // A state is in a closed class iff everything it reaches reaches it back.
  // Count classes by their smallest member.
  int classes = 0;
  for (Index i = 0; i < n; ++i) {
    bool closed = true;
    bool smallest = true;
    for (Index j = 0; j < n; ++j) {
      if (at(reach, i, j) && !at(reach, j, i)) closed = false;
      if (j < i && at(reach, i, j) && at(reach, j, i)) smallest = false;
    }
    if (closed && smallest) ++classes;
  }
  return classes;
}

double mean_gap(const Eigen::VectorXd& law) {
  double acc = 0.0;
  for (Index g = 0; g < law.size(); ++g) acc += static_cast<double>(g + 1) * law(g);
  return acc;
}

}  // namespace platoon::profiles
