#pragma once
// IPG transition matrices estimated from observed inter-packet gaps: the
// row-normalised counts of consecutive gaps (IPG_m, IPG_{m+1}) of the paper's
// Sec. III-A, with its rule that gaps above 1000 ms (10 steps) are omitted.
// Used by `analyzer estimate-tpm` on links.csv and by the sidelink generator.
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "platoon/core/ipg_profile.hpp"

namespace platoon::core {

class IpgCounts {
 public:
  // The successive gaps of one link, in steps (a gap g >= 1). A pair with a
  // gap above kIpgStates is omitted (and counted), as in the paper.
  void add_gaps(const std::vector<std::uint32_t>& gaps);
  // One pair: a gap of `from` steps followed by one of `to` steps.
  void add_pair(std::uint32_t from, std::uint32_t to);
  void merge(const IpgCounts& other);

  std::uint64_t pairs() const;  // pairs counted in the matrix
  std::uint64_t omitted_pairs() const { return omitted_; }
  std::uint64_t count(int from_g, int to_g) const { return counts_(from_g - 1, to_g - 1); }
  // States g (1-based) that were never followed by a counted gap.
  std::vector<int> rows_without_data() const;
  // Row-normalised counts. A row without data is not estimated: it is filled
  // with the law of the next gap over all counted pairs (the only thing the
  // data says about it), and rows_without_data() names it. Throws
  // std::logic_error when there are no pairs at all.
  Eigen::MatrixXd tpm() const;
  // Delivered / sent per step implied by the counted gaps: 1 / mean gap.
  double delivery_ratio() const;

 private:
  Eigen::Matrix<std::uint64_t, kIpgStates, kIpgStates> counts_ =
      Eigen::Matrix<std::uint64_t, kIpgStates, kIpgStates>::Zero();
  std::uint64_t omitted_ = 0;
};

// Rounds to 12 significant digits (so files do not carry build-dependent last
// bits) and puts the residual of the row sum on the largest entry, so the row
// sums to 1 within a few ulp after parsing.
std::vector<double> printable_row(const Eigen::VectorXd& row);

// The Protobuf text of a LossProfile (proto/platoon_config.proto) holding
// `profile`'s tables, each with its pdr = 1 / E_mu[g]; what load_profile reads.
std::string loss_profile_text(const IpgProfile& profile, double density_veh_per_m = 0.0);

}  // namespace platoon::core
