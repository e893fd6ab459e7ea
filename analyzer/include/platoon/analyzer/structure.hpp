#pragma once
// Block-triangular structure of an MJLS and why it splits rho(S).
//
// Claim. Let every A_i be block lower triangular with the same partition of
// the state into blocks 1..b (A_i^{pq} = 0 for q > p). Then
//   rho(S) = max_p rho(S_p),   S_p = (P^T (x) I) blkdiag(A_i^{pp} (x) A_i^{pp}).
// Proof. (1) Index the entries of vec(Q) by pairs (a, c) of state indices and
// group them by block pair (p, q) = (block(a), block(c)). The entry
// (A (x) A)_{(a,c),(a',c')} = A_{aa'} A_{cc'} vanishes unless
// block(a') <= block(a) and block(c') <= block(c), so with the block pairs in
// any order compatible with that componentwise partial order (e.g. by
// p + q), every A_i (x) A_i, hence S after the same permutation of each mode's
// entries, is block triangular with diagonal blocks
//   S_{pq} = (P^T (x) I) blkdiag(A_i^{pp} (x) A_i^{qq}),
// and the spectrum of S is the union of their spectra.
// (2) For p != q, S_{pq} is the cross-moment recursion
// E[x^p_k (x^q_k)^T 1{theta_k = j}] of two uncoupled subsystems driven by the
// same chain. Any initial tuple is a combination of rank-one tuples
// u_i w_i^T, realised with deterministic x^p_0 = u_i, x^q_0 = w_i given
// theta_0 = i, and Cauchy-Schwarz gives
// |E[x^p_k (x^q_k)^T ...]| <= (E|x^p_k|^2)^{1/2} (E|x^q_k|^2)^{1/2}, so
// rho(S_{pq}) <= (rho(S_pp) rho(S_qq))^{1/2} <= max(rho(S_pp), rho(S_qq)).
// Hence rho(S) = max_p rho(S_pp) = max_p rho(S_p).
// (3) Marginal chain. When the chain is a product of independent links and
// A_i^{pp} only depends on the links in a subset R (for a platoon follower
// block: the links into that block), order the modes as (theta_R, theta_rest).
// Then S_p = [(P_R^T (x) I) blkdiag_{theta_R}(A^{pp} (x) A^{pp})] (x) P_rest^T,
// a Kronecker product, so rho(S_p) = rho(S_p restricted to R) * rho(P_rest)
// and rho(P_rest) = 1 (stochastic). Each block is therefore a small MJLS
// driven only by its own links, which is what analyze_platoon solves.
// The same argument applies to any P that is a Kronecker product over links,
// e.g. P^n0 (drop variant) or the Bernoulli chain (R2).
#include <Eigen/Dense>
#include <vector>

#include "platoon/analyzer/mjls.hpp"

namespace platoon::analyzer {

// Strongly connected components of a directed graph given by
// `edge[r][c]` = "c influences r", listed so that a component only receives
// edges from components listed before it (a block lower-triangular order).
std::vector<std::vector<Index>> triangular_blocks(const std::vector<std::vector<bool>>& edge);

// Same for the union sparsity pattern of the system matrices.
std::vector<std::vector<Index>> triangular_blocks(const std::vector<Eigen::MatrixXd>& matrices);

// The diagonal block of every system matrix on `states` (same chain).
Mjls diagonal_block(const Mjls& system, const std::vector<Index>& states);

}  // namespace platoon::analyzer
