#include "platoon/core/ipg_estimation.hpp"

#include <fmt/format.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "platoon/core/markov.hpp"
#include "platoon_config.pb.h"

namespace platoon::core {

IpgCounts::IpgCounts(int grid) : grid_(grid) {
  if (grid < 1 || grid + 1 > kMaxIpgStates)
    throw std::invalid_argument(
        fmt::format("IpgCounts: a grid of {} gaps (1..{} allowed)", grid, kMaxIpgStates - 1));
  counts_.setZero(grid + 1, grid + 1);
}

void IpgCounts::add_gaps(const std::vector<std::uint32_t>& gaps) {
  for (std::size_t m = 1; m < gaps.size(); ++m) add_pair(gaps[m - 1], gaps[m]);
}

void IpgCounts::add_pair(std::uint32_t from, std::uint32_t to) {
  if (from == 0 || to == 0) throw std::invalid_argument("an inter-packet gap is at least 1 step");
  const auto grid = static_cast<std::uint32_t>(grid_);
  ++counts_(std::min(from, grid + 1) - 1, std::min(to, grid + 1) - 1);
  if (to > grid) {
    ++overflow_gaps_;
    overflow_steps_ += to;
  }
}

void IpgCounts::merge(const IpgCounts& other) {
  if (other.grid_ != grid_)
    throw std::invalid_argument(
        fmt::format("IpgCounts: cannot merge a grid of {} into one of {}", other.grid_, grid_));
  counts_ += other.counts_;
  overflow_gaps_ += other.overflow_gaps_;
  overflow_steps_ += other.overflow_steps_;
}

std::uint64_t IpgCounts::pairs() const {
  return counts_.topLeftCorner(grid_, grid_).sum();
}

std::uint64_t IpgCounts::omitted_pairs() const {
  return counts_.sum() - pairs();
}

std::vector<int> IpgCounts::rows_without_data(IpgGaps gaps) const {
  const int states = grid_ + (gaps == IpgGaps::Overflow ? 1 : 0);
  std::vector<int> rows;
  for (int g = 0; g < states; ++g)
    if (counts_.row(g).head(states).sum() == 0) rows.push_back(g + 1);
  return rows;
}

Eigen::MatrixXd IpgCounts::tpm(IpgGaps gaps) const {
  const int states = grid_ + (gaps == IpgGaps::Overflow ? 1 : 0);
  const Eigen::MatrixXd counts = counts_.topLeftCorner(states, states).cast<double>();
  const double total = counts.sum();
  if (total == 0.0) throw std::logic_error("no pair of consecutive gaps to estimate a TPM from");
  const Eigen::RowVectorXd next_gap_law = counts.colwise().sum() / total;
  Eigen::MatrixXd p(states, states);
  for (int g = 0; g < states; ++g) {
    const double row = counts.row(g).sum();
    p.row(g) = row > 0.0 ? Eigen::RowVectorXd(counts.row(g) / row) : next_gap_law;
  }
  return p;
}

double IpgCounts::delivery_ratio(IpgGaps gaps) const {
  const bool overflow = gaps == IpgGaps::Overflow;
  const int states = grid_ + (overflow ? 1 : 0);
  const Eigen::MatrixXd counts = counts_.topLeftCorner(states, states).cast<double>();
  const Eigen::VectorXd per_gap = counts.colwise().sum().transpose();  // by the later gap
  const double n = per_gap.sum();
  if (n == 0.0) return 0.0;
  double steps = overflow ? static_cast<double>(overflow_steps_) : 0.0;
  for (int g = 0; g < grid_; ++g) steps += (g + 1) * per_gap(g);
  return n / steps;
}

double IpgCounts::overflow_mean_gap() const {
  if (overflow_gaps_ == 0) return 0.0;
  return static_cast<double>(overflow_steps_) / static_cast<double>(overflow_gaps_);
}

namespace {

double round_significant(double x) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  return std::strtod(fmt::format("{:.12g}", x).c_str(), nullptr);
}

config::DensityClass to_proto(DensityClass density) {
  switch (density) {
    case DensityClass::Low:
      return config::DENSITY_LOW;
    case DensityClass::Medium:
      return config::DENSITY_MEDIUM;
    case DensityClass::High:
      return config::DENSITY_HIGH;
    case DensityClass::Unspecified:
      break;
  }
  return config::DENSITY_UNSPECIFIED;
}

}  // namespace

std::vector<double> printable_row(const Eigen::VectorXd& row) {
  std::vector<double> out(static_cast<std::size_t>(row.size()));
  std::size_t largest = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = round_significant(row(static_cast<Eigen::Index>(i)));
    if (out[i] > out[largest]) largest = i;
  }
  double others = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (i != largest) others += out[i];
  out[largest] = 1.0 - others;
  return out;
}

std::string loss_profile_text(const IpgProfile& profile, double density_veh_per_m) {
  config::LossProfile out;
  out.set_name(profile.name);
  out.set_density(to_proto(profile.density));
  out.set_congestion_control(profile.congestion_control);
  out.set_provenance(profile.provenance);
  out.set_density_veh_per_m(density_veh_per_m);
  out.set_step_ms(profile.step_ms);
  out.set_gaps(profile.gaps == IpgGaps::Overflow ? config::IPG_GAPS_OVERFLOW
                                                 : config::IPG_GAPS_TRUNCATED);
  for (const IpgTable& table : profile.tables) {
    config::IpgTable* t = out.add_table();
    t->set_distance_m(table.distance_m);
    const int states = table.states();
    IpgTable printed = table;
    for (int g = 0; g < states; ++g) {
      config::TpmRow* row = t->add_row();
      const std::vector<double> p = printable_row(table.tpm.row(g).transpose());
      for (std::size_t j = 0; j < p.size(); ++j) {
        row->add_p(p[j]);
        printed.tpm(g, static_cast<Eigen::Index>(j)) = p[j];
      }
    }
    if (table.overflow()) t->set_overflow_mean_gap(round_significant(table.overflow_mean_gap));
    printed.overflow_mean_gap = t->overflow_mean_gap();
    printed.stationary = stationary_distribution(printed.tpm);
    t->set_pdr(round_significant(printed.delivery_ratio()));
  }
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  if (!printer.PrintToString(out, &text)) throw std::runtime_error("cannot print a LossProfile");
  return text;
}

}  // namespace platoon::core
