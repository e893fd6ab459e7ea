#pragma once
// Mixing over modes, the expensive half of the second-moment operator:
//   x_j <- sum_i G(i, j) x_i   for blocks x_i of `block` doubles,
// with G = P (the plain operator) or a diagonally rescaled P (see
// SecondMomentOperator). For a factored chain G is a Kronecker product and is
// applied one factor axis at a time. Factors are processed in groups whose
// working set fits in cache, so a pass over memory handles many factors, and
// tiles of a group are spread over the cores.
#include <Eigen/Dense>
#include <vector>

namespace platoon::analyzer::detail {

using Eigen::Index;

// In place, factor l acting on the mixed-radix digit with stride strides[l].
void mix_factored(const std::vector<Eigen::MatrixXd>& weights, const std::vector<Index>& strides,
                  Index modes, double* x, Index block);

// out = in * G with in, out viewed as block x modes matrices (may alias).
void mix_dense(const Eigen::MatrixXd& weights, const double* in, double* out, Index block);

}  // namespace platoon::analyzer::detail
