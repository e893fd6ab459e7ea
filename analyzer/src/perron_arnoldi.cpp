#include "perron_arnoldi.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "parallel.hpp"

namespace platoon::analyzer::detail {

namespace {

// 16 Ki rows: a chunk of a 9-vector basis is ~1 MiB, in the L2 cache.
constexpr Index kRowsPerChunk = Index{1} << 14;
constexpr Index kMinChunksPerThread = 4;

Index chunk_count(Index rows) {
  return (rows + kRowsPerChunk - 1) / kRowsPerChunk;
}

// body(chunk, first_row, rows) over fixed row chunks, on the cores.
template <class Body>
void for_each_chunk(Index rows, const Body& body) {
  parallel_for(chunk_count(rows), kMinChunksPerThread, [&](Index begin, Index end) {
    for (Index c = begin; c < end; ++c) {
      const Index first = c * kRowsPerChunk;
      body(c, first, std::min(kRowsPerChunk, rows - first));
    }
  });
}

using ConstSegment = Eigen::Map<const Eigen::VectorXd>;
using Segment = Eigen::Map<Eigen::VectorXd>;

// V(:, 0:cols)^T w, summed over the chunks in order.
Eigen::VectorXd project(const Eigen::MatrixXd& v, Index cols, const double* w) {
  Eigen::MatrixXd partial(cols, chunk_count(v.rows()));
  for_each_chunk(v.rows(), [&](Index c, Index first, Index rows) {
    partial.col(c).noalias() =
        v.block(first, 0, rows, cols).transpose() * ConstSegment(w + first, rows);
  });
  return partial.rowwise().sum();
}

// w -= V(:, 0:cols) h, and in the same pass (the chunk of V still in cache)
// V(:, 0:cols)^T w of the result and its squared norm, in the last row.
Eigen::VectorXd subtract_and_project(const Eigen::MatrixXd& v, Index cols, const Eigen::VectorXd& h,
                                     double* w) {
  Eigen::MatrixXd partial(cols + 1, chunk_count(v.rows()));
  for_each_chunk(v.rows(), [&](Index c, Index first, Index rows) {
    const auto basis = v.block(first, 0, rows, cols);
    Segment chunk(w + first, rows);
    chunk.noalias() -= basis * h;
    partial.col(c).head(cols).noalias() = basis.transpose() * chunk;
    partial(cols, c) = chunk.squaredNorm();
  });
  return partial.rowwise().sum();
}

// out = V(:, 0:cols) y
void combine(const Eigen::MatrixXd& v, Index cols, const Eigen::VectorXd& y, Eigen::VectorXd& out) {
  out.resize(v.rows());
  for_each_chunk(v.rows(), [&](Index, Index first, Index rows) {
    out.segment(first, rows).noalias() = v.block(first, 0, rows, cols) * y;
  });
}

double norm(const double* w, Index rows) {
  Eigen::VectorXd partial(chunk_count(rows));
  for_each_chunk(rows, [&](Index c, Index first, Index n) {
    partial(c) = ConstSegment(w + first, n).squaredNorm();
  });
  return std::sqrt(partial.sum());
}

void scale(double* w, Index rows, double factor) {
  for_each_chunk(rows, [&](Index, Index first, Index n) { Segment(w + first, n) *= factor; });
}

// w minus its components along V(:, 0:cols), twice ("twice is enough"), in
// three passes over the basis: returns the coefficients and sets the norm of
// what is left.
Eigen::VectorXd orthogonalise(const Eigen::MatrixXd& v, Index cols, double* w, double& rest_norm) {
  const Eigen::VectorXd coefficients = project(v, cols, w);
  const Eigen::VectorXd correction = subtract_and_project(v, cols, coefficients, w).head(cols);
  rest_norm = std::sqrt(subtract_and_project(v, cols, correction, w)(cols));
  return coefficients + correction;
}

}  // namespace

RitzPair rightmost_ritz_pair(const SecondMomentOperator& op, const Eigen::VectorXd& start,
                             Index basis, Index max_restarts, double tolerance,
                             const CycleCheck& stop_after_cycle) {
  const Index n = start.size();
  const Index m = std::clamp<Index>(basis, 1, n);
  Eigen::MatrixXd v(n, m + 1);
  Eigen::MatrixXd h(m + 1, m);
  Eigen::VectorXd ritz_vector;
  v.col(0) = start;
  scale(v.col(0).data(), n, 1.0 / norm(v.col(0).data(), n));
  RitzPair out;
  for (Index cycle = 0;; ++cycle) {
    h.setZero();
    Index steps = m;
    bool invariant = false;
    for (Index j = 0; j < m; ++j) {
      double* w = v.col(j + 1).data();
      op.perform_op(v.col(j).data(), w);
      double beta = 0.0;
      const Eigen::VectorXd coefficients = orthogonalise(v, j + 1, w, beta);
      h.col(j).head(j + 1) = coefficients;
      h(j + 1, j) = beta;
      // Nothing new (or not a number): the basis spans an invariant subspace.
      if (!(beta > 1e-13 * coefficients.norm())) {
        steps = j + 1;
        invariant = true;
        break;
      }
      scale(w, n, 1.0 / beta);
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(h.topLeftCorner(steps, steps));
    if (eig.info() != Eigen::Success) return out;
    const Eigen::VectorXcd& values = eig.eigenvalues();
    Index k = 0;
    for (Index i = 1; i < steps; ++i)
      if (values(i).real() > values(k).real()) k = i;
    // The eigenvector up to a complex phase: turn its largest entry real.
    Eigen::VectorXcd y = eig.eigenvectors().col(k);
    Index largest = 0;
    y.cwiseAbs().maxCoeff(&largest);
    y *= std::conj(y(largest)) / std::abs(y(largest));
    Eigen::VectorXd coordinates = y.real();
    coordinates /= coordinates.norm();
    // ||T V y - theta V y|| = h(steps, steps - 1) |y_last| for a unit y.
    const double residual =
        invariant ? 0.0 : std::abs(h(steps, steps - 1) * coordinates(steps - 1));
    const std::complex<double> theta = values(k);
    out.value = theta.real();
    out.restarts = cycle;
    out.converged =
        std::abs(theta.imag()) <= 1e-8 * std::abs(theta) && residual <= tolerance * std::abs(theta);
    combine(v, steps, coordinates, ritz_vector);
    scale(ritz_vector.data(), n, 1.0 / norm(ritz_vector.data(), n));
    out.stopped = !out.converged && !invariant && stop_after_cycle &&
                  stop_after_cycle(out.value, ritz_vector);
    if (out.converged || invariant || out.stopped || cycle >= max_restarts) {
      out.vector = std::move(ritz_vector);
      return out;
    }
    v.col(0) = ritz_vector;
  }
}

}  // namespace platoon::analyzer::detail
