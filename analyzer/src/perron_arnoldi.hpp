#pragma once
// The rightmost eigenpair of the second-moment operator by explicitly
// restarted Arnoldi, written for tuples of millions of modes.
//
// Why not Spectra here: on vectors of 10^7 entries its Arnoldi step
// re-orthogonalises up to five times (its test V^T f ~ eps ||f|| cannot hold
// once rounding grows like sqrt(n) eps), so orthogonalisation, not the
// operator, took 60 % of the time of an N = 24 APLF block. Classical
// Gram-Schmidt applied twice is enough for a basis of a few vectors, and its
// passes over the basis are split over the cores. With one wanted
// eigenvalue, restarting from the Ritz vector is what implicit restarts with
// exact shifts do as well. Spectra stays the fallback for crowded spectra.
//
// Reductions are summed over fixed row chunks in a fixed order, so the result
// does not depend on the number of cores.
#include <Eigen/Core>
#include <functional>

#include "platoon/analyzer/second_moment.hpp"

namespace platoon::analyzer::detail {

struct RitzPair {
  double value = 0.0;      // rightmost Ritz value (its real part)
  Eigen::VectorXd vector;  // its Ritz vector (real part), unit norm
  bool converged = false;  // residual <= tolerance * |value|
  bool stopped = false;    // `stop_after_cycle` said so
  Index restarts = 0;
};

// Asked after every cycle that did not converge, with the Ritz value and its
// unit Ritz vector: true ends the iteration there (e.g. once the caller has
// learnt all it needs about the radius).
using CycleCheck = std::function<bool(double value, const Eigen::VectorXd& vector)>;

// `basis`: Krylov vectors per cycle (the memory is basis + 1 tuples);
// `max_restarts`: cycles after the first.
RitzPair rightmost_ritz_pair(const SecondMomentOperator& op, const Eigen::VectorXd& start,
                             Index basis, Index max_restarts, double tolerance,
                             const CycleCheck& stop_after_cycle = {});

}  // namespace platoon::analyzer::detail
