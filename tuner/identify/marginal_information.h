// What a record says about the plant's parameters once the shooting nodes are accounted for.
//
// With J = [A B] the Jacobian of the weighted residuals, A the parameters' columns and B the
// nodes' (each row touches at most one node: the nodes are independent), the information about
// the parameters alone is the Schur complement
//   S = A'A - A'B (B'B)^-1 B'A = sum over rows of a a' - sum over nodes k of C_k' N_k^-1 C_k,
// N_k = B_k'B_k, C_k = B_k'A: what is left of A'A after each node has absorbed what it can
// explain. Its inverse is the parameters' covariance (the block Ceres' Covariance returns);
// its near-null directions are the parameter combinations the record cannot identify, even
// though their own columns of J are not small.
#pragma once

#include <Eigen/Core>
#include <ceres/crs_matrix.h>

namespace quadtune::identify {

// `jacobian`'s columns: the `parameters` first, then the nodes, `node_size` each.
Eigen::MatrixXd marginal_information(const ceres::CRSMatrix& jacobian, int parameters,
                                     int node_size);

}  // namespace quadtune::identify
