#pragma once
// Internal: the measurement update of a static-model EKF (METHODS A1) for a state whose
// observations touch only a few entries. H is given on the touched columns only (m × k for the
// index list idx), so one update costs O(n² m) instead of O(n² · n).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace stereoguide::calib::detail {

struct SequentialEkf {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;

  // P⁻ = P + Q (Q = q_process² I), S = H P⁻ Hᵀ + diag(r), K = P⁻ Hᵀ S⁻¹,
  // x += K · innovation, P = P⁻ − K S Kᵀ (= P⁻ − K (P⁻Hᵀ)ᵀ).
  void update(const std::vector<int>& idx, const Eigen::MatrixXd& H,
              const Eigen::VectorXd& innovation, const Eigen::VectorXd& r_diag, double q_process) {
    const Eigen::Index n = x.size();
    const Eigen::Index m = H.rows();
    if (q_process > 0) P.diagonal().array() += q_process * q_process;
    Eigen::MatrixXd PHt = Eigen::MatrixXd::Zero(n, m);
    for (size_t j = 0; j < idx.size(); ++j)
      PHt.noalias() += P.col(idx[j]) * H.col(static_cast<Eigen::Index>(j)).transpose();
    Eigen::MatrixXd S = r_diag.asDiagonal();
    for (size_t j = 0; j < idx.size(); ++j)
      S.noalias() += H.col(static_cast<Eigen::Index>(j)) * PHt.row(idx[j]);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
    const Eigen::MatrixXd Kt = ldlt.solve(PHt.transpose());  // m × n = (P Hᵀ S⁻¹)ᵀ
    x.noalias() += Kt.transpose() * innovation;
    P.noalias() -= Kt.transpose() * PHt.transpose();
    (void)m;
  }
  void symmetrize() { P = 0.5 * (P + P.transpose()).eval(); }
};

}  // namespace stereoguide::calib::detail
