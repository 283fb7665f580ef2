#include "pipeline/kinematics/trajectory_derivatives.h"

#include "pipeline/core/error.h"

namespace msk {

void DifferentiateSamples(const Eigen::MatrixXd& q, double h, Eigen::MatrixXd* qdot,
                          Eigen::MatrixXd* qddot) {
  const Eigen::Index n = q.rows();
  MSK_DEMAND(n >= 4, "differentiation needs at least 4 samples");
  MSK_DEMAND(h > 0, "differentiation needs a positive sample interval");
  MSK_DEMAND(qdot && qddot, "null output");
  qdot->resize(n, q.cols());
  qddot->resize(n, q.cols());
  const double h2 = h * h;
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    qdot->row(k) = (q.row(k + 1) - q.row(k - 1)) / (2 * h);
    qddot->row(k) = (q.row(k + 1) - 2 * q.row(k) + q.row(k - 1)) / h2;
  }
  qdot->row(0) = (-3 * q.row(0) + 4 * q.row(1) - q.row(2)) / (2 * h);
  qddot->row(0) = (2 * q.row(0) - 5 * q.row(1) + 4 * q.row(2) - q.row(3)) / h2;
  const Eigen::Index l = n - 1;
  qdot->row(l) = (3 * q.row(l) - 4 * q.row(l - 1) + q.row(l - 2)) / (2 * h);
  qddot->row(l) = (2 * q.row(l) - 5 * q.row(l - 1) + 4 * q.row(l - 2) - q.row(l - 3)) / h2;
}

}  // namespace msk
