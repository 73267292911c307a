#include "tuner/identify/marginal_information.h"

#include <vector>

#include <Eigen/Cholesky>

namespace quadtune::identify {

Eigen::MatrixXd marginal_information(const ceres::CRSMatrix& jacobian, int parameters,
                                     int node_size) {
  const int nodes = (jacobian.num_cols - parameters) / node_size;
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(parameters, parameters);
  std::vector<Eigen::MatrixXd> n(nodes, Eigen::MatrixXd::Zero(node_size, node_size));
  std::vector<Eigen::MatrixXd> c(nodes, Eigen::MatrixXd::Zero(node_size, parameters));
  Eigen::VectorXd a(parameters), b(node_size);
  for (int r = 0; r < jacobian.num_rows; ++r) {
    a.setZero();
    b.setZero();
    int node = -1;
    for (int at = jacobian.rows[r]; at < jacobian.rows[r + 1]; ++at) {
      const int col = jacobian.cols[at];
      if (col < parameters) {
        a[col] = jacobian.values[at];
      } else {
        node = (col - parameters) / node_size;
        b[(col - parameters) % node_size] = jacobian.values[at];
      }
    }
    ata.noalias() += a * a.transpose();
    if (node >= 0) {
      n[node].noalias() += b * b.transpose();
      c[node].noalias() += b * a.transpose();
    }
  }
  Eigen::MatrixXd s = ata;
  for (int k = 0; k < nodes; ++k) {
    s.noalias() -= c[k].transpose() * n[k].ldlt().solve(c[k]);
  }
  return s;
}

}  // namespace quadtune::identify
