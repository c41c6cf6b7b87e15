#include "stereoguide/calib/extrinsics_uncertainty.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "stereoguide/core/angles.hpp"

namespace stereoguide::calib {

namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

struct Problem {
  const StereoRig* rig;
  std::vector<Eigen::Vector3d> object;               // board frame
  std::vector<std::vector<Eigen::Vector2d>> ql, qr;  // per view
  int views() const { return static_cast<int>(ql.size()); }
  int parameters() const { return 6 + 6 * views(); }
  int residuals() const { return 4 * static_cast<int>(object.size()) * views(); }

  // θ: ω (3), T (3), per view rotation vector (3) and translation (3).
  Eigen::VectorXd residual(const Eigen::VectorXd& theta) const {
    Eigen::VectorXd r(residuals());
    const Eigen::Matrix3d R = exp_so3(theta.segment<3>(0)) * rig->T_right_left.linear();
    const Eigen::Vector3d T = theta.segment<3>(3);
    int k = 0;
    for (int v = 0; v < views(); ++v) {
      const Eigen::Matrix3d Rb = exp_so3(theta.segment<3>(6 + 6 * v));
      const Eigen::Vector3d tb = theta.segment<3>(9 + 6 * v);
      for (std::size_t i = 0; i < object.size(); ++i) {
        const Eigen::Vector3d p_left = Rb * object[i] + tb;
        r.segment<2>(k) = rig->left.project(p_left) - ql[static_cast<std::size_t>(v)][i];
        r.segment<2>(k + 2) =
            rig->right.project(R * p_left + T) - qr[static_cast<std::size_t>(v)][i];
        k += 4;
      }
    }
    return r;
  }
};

}  // namespace

Result<ExtrinsicsUncertainty> stereo_extrinsics_uncertainty(const StereoRig& rig,
                                                            const StereoCornerSet& corners,
                                                            const BoardSpec& board) {
  Problem problem{&rig, {}, {}, {}};
  const std::vector<cv::Point3f> object = board.object_points();
  for (const cv::Point3f& p : object) problem.object.emplace_back(p.x, p.y, p.z);
  Eigen::VectorXd theta(6 + 6 * static_cast<int>(corners.pairs.size()));
  theta.segment<3>(0).setZero();
  theta.segment<3>(3) = rig.T_right_left.translation();
  int v = 0;
  for (const StereoCornerPair& pair : corners.pairs) {
    if (pair.q_left.size() != object.size() || pair.q_right.size() != object.size())
      return Failure{FailureKind::degenerate, "a view's corner count differs from the board's"};
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, pair.q_left, rig.left.camera_matrix(), rig.left.dist_coeffs(), rvec,
                      tvec))
      return Failure{FailureKind::degenerate, "solvePnP failed on " + pair.left_name};
    Eigen::Vector3d r_e, t_e;
    cv::cv2eigen(rvec, r_e);
    cv::cv2eigen(tvec, t_e);
    theta.segment<3>(6 + 6 * v) = r_e;
    theta.segment<3>(9 + 6 * v) = t_e;
    std::vector<Eigen::Vector2d> l, r;
    for (std::size_t i = 0; i < object.size(); ++i) {
      l.emplace_back(pair.q_left[i].x, pair.q_left[i].y);
      r.emplace_back(pair.q_right[i].x, pair.q_right[i].y);
    }
    problem.ql.push_back(l);
    problem.qr.push_back(r);
    ++v;
  }
  const int n = problem.residuals(), p = problem.parameters();
  if (n <= p) return Failure{FailureKind::degenerate, "fewer residuals than parameters"};
  // The board poses are re-fitted with R, T fixed (a few Gauss-Newton steps), so the residual
  // and the Jacobian are taken at the optimum of the pose parameters, as stereoCalibrate's are.
  const auto jacobian = [&](const Eigen::VectorXd& at) {
    Eigen::MatrixXd J(n, p);
    for (int j = 0; j < p; ++j) {
      const double h = j < 3 || (j >= 6 && (j - 6) % 6 < 3) ? 1e-6 : 1e-7;  // rad or m
      Eigen::VectorXd plus = at, minus = at;
      plus(j) += h;
      minus(j) -= h;
      J.col(j) = (problem.residual(plus) - problem.residual(minus)) / (2 * h);
    }
    return J;
  };
  for (int step = 0; step < 3; ++step) {
    const Eigen::MatrixXd J = jacobian(theta);
    const Eigen::MatrixXd Jp = J.rightCols(p - 6);
    const Eigen::VectorXd delta =
        (Jp.transpose() * Jp).ldlt().solve(-Jp.transpose() * problem.residual(theta));
    theta.tail(p - 6) += delta;
  }
  const Eigen::VectorXd r = problem.residual(theta);
  const Eigen::MatrixXd J = jacobian(theta);
  const Eigen::MatrixXd normal = J.transpose() * J;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
    return Failure{FailureKind::degenerate, "the corners do not determine R and T"};
  const double s2 = r.squaredNorm() / (n - p);
  const Eigen::MatrixXd cov = s2 * ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  ExtrinsicsUncertainty out;
  for (int i = 0; i < 3; ++i) {
    out.sigma_rotation_deg(i) = std::sqrt(cov(i, i)) / kDeg;
    out.sigma_T_m(i) = std::sqrt(cov(3 + i, 3 + i));
  }
  const Eigen::Vector3d u = rig.T_right_left.translation().normalized();
  out.sigma_baseline_m = std::sqrt(u.dot(cov.block<3, 3>(3, 3) * u));
  out.residual_sigma_px = std::sqrt(s2);
  return out;
}

}  // namespace stereoguide::calib
