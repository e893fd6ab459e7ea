#pragma once
// IPG transition matrices estimated from observed inter-packet gaps: the
// row-normalised counts of consecutive gaps (IPG_m, IPG_{m+1}) of the paper's
// Sec. III-A, with its rule that gaps above 1000 ms (10 steps) are omitted
// (truncated tables), or with one more state for them (overflow tables).
// Used by `analyzer estimate-tpm` on links.csv and by the sidelink generator.
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "platoon/core/ipg_profile.hpp"

namespace platoon::core {

class IpgCounts {
 public:
  // Gaps of 1..grid steps are on the grid; a longer one is the overflow
  // state (index grid + 1). The paper's tables: grid 10 (1000 ms at 10 Hz).
  IpgCounts() : IpgCounts(kIpgStates) {}
  explicit IpgCounts(int grid);

  // The successive gaps of one link, in steps (a gap g >= 1).
  void add_gaps(const std::vector<std::uint32_t>& gaps);
  // One pair: a gap of `from` steps followed by one of `to` steps (any
  // length; above the grid it is counted in the overflow state).
  void add_pair(std::uint32_t from, std::uint32_t to);
  // Throws std::invalid_argument when the grids differ.
  void merge(const IpgCounts& other);

  int grid() const { return grid_; }
  // Pairs with both gaps on the grid: what a truncated table is made of.
  std::uint64_t pairs() const;
  // Pairs with a gap above the grid: omitted from a truncated table, as in
  // the paper; in the overflow state of an overflow table.
  std::uint64_t omitted_pairs() const;
  // g, g' in 1..grid + 1 (grid + 1: the overflow state).
  std::uint64_t count(int from_g, int to_g) const { return counts_(from_g - 1, to_g - 1); }
  // States (1-based) never followed by a counted gap, in a table of `gaps`.
  std::vector<int> rows_without_data(IpgGaps gaps = IpgGaps::Truncated) const;
  // Row-normalised counts (grid x grid truncated, grid + 1 square with the
  // overflow state). A row without data is not estimated: it is filled with
  // the law of the next gap over all counted pairs (the only thing the data
  // says about it), and rows_without_data() names it. Throws
  // std::logic_error when there are no pairs at all.
  Eigen::MatrixXd tpm(IpgGaps gaps = IpgGaps::Truncated) const;
  // Delivered / sent per step implied by the counted gaps, 1 / mean gap: of
  // the gaps on the grid (truncated), or of every gap, those above the grid
  // at their measured length (overflow). 0 without any gap.
  double delivery_ratio(IpgGaps gaps = IpgGaps::Truncated) const;
  // The gaps above the grid that follow a counted gap (the overflow column
  // of the counts): how many, and their mean length in steps (0 without
  // any), which an overflow table needs beside its TPM.
  std::uint64_t overflow_gaps() const { return overflow_gaps_; }
  double overflow_mean_gap() const;

 private:
  Eigen::Matrix<std::uint64_t, Eigen::Dynamic, Eigen::Dynamic> counts_;  // grid + 1 square
  int grid_;
  std::uint64_t overflow_gaps_ = 0, overflow_steps_ = 0;
};

// Rounds to 12 significant digits (so files do not carry build-dependent last
// bits) and puts the residual of the row sum on the largest entry, so the row
// sums to 1 within a few ulp after parsing.
std::vector<double> printable_row(const Eigen::VectorXd& row);

// The Protobuf text of a LossProfile (proto/platoon_config.proto) holding
// `profile`'s tables (its step and kind of gaps too), each with its
// pdr = 1 / E_mu[gap]; what load_profile reads.
std::string loss_profile_text(const IpgProfile& profile, double density_veh_per_m = 0.0);

}  // namespace platoon::core
