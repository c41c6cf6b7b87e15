#include "stereoguide/calib/ekf_calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "calib/sequential_ekf.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/opencv_pose.hpp"
#include "stereoguide/geometry/rigid_transform.hpp"

namespace stereoguide::calib {

namespace {
// METHODS A1's R(q), q = (q0, q1, q2, q3) as the state holds it: geometry's
// rotation_from_quaternion (exactly the paper's matrix, a rotation times |q|² when |q| ≠ 1).
Eigen::Matrix3d R_of(const Eigen::Vector4d& q) {
  return rotation_from_quaternion(q[0], q[1], q[2], q[3]);
}
}  // namespace

// Columns: ∂(R(q) p)/∂q0 … ∂q3 (differentiating the matrix above entry by entry).
Eigen::Matrix<double, 3, 4> d_Rp_d_q(const Eigen::Vector4d& q, const Eigen::Vector3d& p) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double X = p.x(), Y = p.y(), Z = p.z();
  Eigen::Matrix<double, 3, 4> J;
  J.col(0) << w * X - z * Y + y * Z, z * X + w * Y - x * Z, -y * X + x * Y + w * Z;
  J.col(1) << x * X + y * Y + z * Z, y * X - x * Y - w * Z, z * X + w * Y - x * Z;
  J.col(2) << -y * X + x * Y + w * Z, x * X + y * Y + z * Z, -w * X + z * Y - y * Z;
  J.col(3) << -z * X - w * Y + x * Z, w * X - z * Y + y * Z, x * X + y * Y + z * Z;
  return 2 * J;
}

namespace {
// Columns of the 2×9 intrinsic Jacobian (fx fy cx cy k1 k2 p1 p2 k3) that the state holds:
// the paper's fu fv u0 v0 k1 k2 k5(= OpenCV k3), or all nine with the tangential extension.
constexpr int kPaperColumns[7] = {0, 1, 2, 3, 4, 5, 8};
constexpr int kFullColumns[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};

int intrinsic_count(const EkfOptions& o) { return o.estimate_tangential ? 9 : 7; }
const int* intrinsic_columns(const EkfOptions& o) {
  return o.estimate_tangential ? kFullColumns : kPaperColumns;
}

BrownCamera camera_from_state(const BrownCamera& base, const Eigen::VectorXd& x, Eigen::Index o) {
  BrownCamera c = base;
  c.model = DistortionModel::k5;
  c.fx = x[o + 0];
  c.fy = x[o + 1];
  c.cx = x[o + 2];
  c.cy = x[o + 3];
  c.dist.fill(0);
  c.dist[0] = x[o + 4];
  c.dist[1] = x[o + 5];
  if (x.size() - o == 9) {
    c.dist[2] = x[o + 6];
    c.dist[3] = x[o + 7];
    c.dist[4] = x[o + 8];
  } else {
    c.dist[4] = x[o + 6];
  }
  return c;
}

Eigen::Vector4d quaternion_of(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond qq(R);
  qq.normalize();
  if (qq.w() < 0) qq.coeffs() *= -1;
  return {qq.w(), qq.x(), qq.y(), qq.z()};
}

Eigen::Isometry3d pose_of(const Eigen::Vector4d& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_of(q.normalized());
  T.translation() = t;
  return T;
}

void write_pose(Eigen::VectorXd& x, Eigen::Index o, const Eigen::Isometry3d& T) {
  x.segment<4>(o) = quaternion_of(T.linear());
  x.segment<3>(o + 4) = T.translation();
}

// Pose block prior σ: quaternion entries, translation as a fraction of the distance.
void pose_prior(Eigen::VectorXd& p0_diag, Eigen::Index o, const Eigen::Vector3d& t) {
  p0_diag.segment<4>(o).setConstant(0.05 * 0.05);
  const double s = 0.1 * t.norm() + 0.01;
  p0_diag.segment<3>(o + 4).setConstant(s * s);
}

// Round-robin order over views (point j of every view before point j+1), so the shared
// intrinsics see every view early (interpretation: the paper processes "all points" per pass).
std::vector<std::pair<int, int>> visit_order(const std::vector<CalibrationView>& views) {
  size_t max_points = 0;
  for (const auto& v : views) max_points = std::max(max_points, v.p_board.size());
  std::vector<std::pair<int, int>> order;
  for (size_t j = 0; j < max_points; ++j)
    for (size_t v = 0; v < views.size(); ++v)
      if (j < views[v].p_board.size()) order.emplace_back(static_cast<int>(v), static_cast<int>(j));
  return order;
}

}  // namespace

// A pass that has diverged can move a board point behind a camera, where the projection (and
// every Jacobian) is undefined: stop with an error that says so, never abort or return garbage.
static void require_in_front(const Eigen::Vector3d& p_cam) {
  if (!(p_cam.z() > 0)) {
    throw Error(
        "EKF calibration diverged: a board point moved behind the camera (too few or badly "
        "detected "
        "views? try more views spread over the image, --subpix-window adaptive, or --method "
        "opencv)",
        "--method ekf");
  }
}

Eigen::Vector2d project_board_point(const BrownCamera& camera, const Eigen::Vector4d& q,
                                    const Eigen::Vector3d& t, const Eigen::Vector3d& p_board,
                                    Eigen::Matrix<double, 2, 7>* d_q_d_pose,
                                    Eigen::Matrix<double, 2, 9>* d_q_d_intr) {
  SG_EXPECTS(camera.model != DistortionModel::k4);
  const Eigen::Vector3d p_cam = R_of(q) * p_board + t;
  require_in_front(p_cam);
  Eigen::Matrix<double, 2, 3> d_q_d_p;
  Eigen::MatrixXd d_q_d_params;
  const Eigen::Vector2d q_px =
      camera.project(p_cam, d_q_d_pose ? &d_q_d_p : nullptr, d_q_d_intr ? &d_q_d_params : nullptr);
  if (d_q_d_pose) {
    d_q_d_pose->leftCols<4>() = d_q_d_p * d_Rp_d_q(q, p_board);
    d_q_d_pose->rightCols<3>() = d_q_d_p;
  }
  if (d_q_d_intr) *d_q_d_intr = d_q_d_params.leftCols<9>();
  return q_px;
}

std::vector<CalibrationView> make_views(const std::vector<std::vector<cv::Point3f>>& p_board,
                                        const std::vector<std::vector<cv::Point2f>>& q_px) {
  SG_EXPECTS(p_board.size() == q_px.size());
  std::vector<CalibrationView> views(p_board.size());
  for (size_t v = 0; v < p_board.size(); ++v) {
    SG_EXPECTS(p_board[v].size() == q_px[v].size());
    for (size_t j = 0; j < p_board[v].size(); ++j) {
      views[v].p_board.emplace_back(p_board[v][j].x, p_board[v][j].y, p_board[v][j].z);
      views[v].q_px.emplace_back(q_px[v][j].x, q_px[v][j].y);
    }
  }
  return views;
}

InitialEstimate initial_estimate_zhang(const std::vector<CalibrationView>& views,
                                       cv::Size image_size) {
  std::vector<std::vector<cv::Point3f>> obj(views.size());
  std::vector<std::vector<cv::Point2f>> img(views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    for (size_t j = 0; j < views[v].p_board.size(); ++j) {
      const auto& p = views[v].p_board[j];
      SG_EXPECTS(p.z() == 0);
      obj[v].emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
      img[v].emplace_back(static_cast<float>(views[v].q_px[j].x()),
                          static_cast<float>(views[v].q_px[j].y()));
    }
  }
  const cv::Mat K = cv::initCameraMatrix2D(obj, img, image_size, 1.0);
  InitialEstimate init;
  init.camera =
      BrownCamera::from_opencv(K, cv::Mat::zeros(1, 5, CV_64F), image_size, "initial estimate");
  for (size_t v = 0; v < views.size(); ++v) {
    cv::Mat rvec, tvec;
    cv::solvePnP(obj[v], img[v], K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    init.T_camera_board.push_back(isometry_from_opencv(rvec, tvec));
  }
  return init;
}

std::optional<InitialEstimate> initial_estimate_dlt(const CalibrationView& view,
                                                    cv::Size image_size) {
  const size_t n = view.p_board.size();
  if (n < 6) return std::nullopt;
  // Hartley normalisation of both point sets.
  Eigen::Vector2d mq = Eigen::Vector2d::Zero();
  Eigen::Vector3d mp = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mq += view.q_px[i];
    mp += view.p_board[i];
  }
  mq /= static_cast<double>(n);
  mp /= static_cast<double>(n);
  double sq = 0, sp = 0;
  for (size_t i = 0; i < n; ++i) {
    sq += (view.q_px[i] - mq).norm();
    sp += (view.p_board[i] - mp).norm();
  }
  sq = std::sqrt(2.0) * static_cast<double>(n) / sq;
  sp = std::sqrt(3.0) * static_cast<double>(n) / sp;
  Eigen::MatrixXd A(2 * n, 12);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d q = (view.q_px[i] - mq) * sq;
    Eigen::Vector4d X;
    X << (view.p_board[i] - mp) * sp, 1.0;
    const auto r = static_cast<Eigen::Index>(2 * i);
    A.row(r) << X.transpose(), Eigen::RowVector4d::Zero(), -q.x() * X.transpose();
    A.row(r + 1) << Eigen::RowVector4d::Zero(), X.transpose(), -q.y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s[10] > 1e-9 * s[0])) return std::nullopt;  // points coplanar or too few: no unique P
  const Eigen::VectorXd h = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn << h.segment<4>(0).transpose(), h.segment<4>(4).transpose(), h.segment<4>(8).transpose();
  Eigen::Matrix3d Tq = Eigen::Matrix3d::Identity();
  Tq(0, 0) = Tq(1, 1) = sq;
  Tq.block<2, 1>(0, 2) = -sq * mq;
  Eigen::Matrix4d Up = Eigen::Matrix4d::Identity();
  Up.topLeftCorner<3, 3>() *= sp;
  Up.block<3, 1>(0, 3) = -sp * mp;
  Eigen::Matrix<double, 3, 4> P = Tq.inverse() * Pn * Up;
  Eigen::Matrix3d M = P.leftCols<3>();
  if (M.determinant() < 0) {
    P = -P;
    M = -M;
  }
  // M = K R with K upper triangular: K Kᵀ = M Mᵀ. With J the exchange matrix, J K J is lower
  // triangular and the Cholesky factor of J M Mᵀ J.
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1;
  const Eigen::LLT<Eigen::Matrix3d> llt(J * M * M.transpose() * J);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix3d Ks = J * llt.matrixL().toDenseMatrix() * J;
  const Eigen::Matrix3d R = Ks.inverse() * M;
  const Eigen::Vector3d t = Ks.inverse() * P.col(3);
  const Eigen::Matrix3d K = Ks / Ks(2, 2);
  InitialEstimate init;
  init.camera.fx = K(0, 0);
  init.camera.fy = K(1, 1);
  init.camera.cx = K(0, 2);
  init.camera.cy = K(1, 2);
  init.camera.model = DistortionModel::k5;
  init.camera.width = image_size.width;
  init.camera.height = image_size.height;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  if ((T * mp).z() <= 0) return std::nullopt;  // points behind the camera: not a real view
  init.T_camera_board.push_back(T);
  return init;
}

namespace {

struct PassResiduals {
  double sum_sq = 0;
  size_t points = 0;
  std::vector<double> per_view_rms;
  std::vector<Eigen::Vector2d> per_view_mean;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
};

PassResiduals residuals_of(const std::vector<CalibrationView>& views, const Eigen::VectorXd& x,
                           const BrownCamera& base, bool normalised_quaternion) {
  const auto V = static_cast<Eigen::Index>(views.size());
  const BrownCamera cam = camera_from_state(base, x, 7 * V);
  PassResiduals r;
  for (Eigen::Index v = 0; v < V; ++v) {
    Eigen::Vector4d q = x.segment<4>(7 * v);
    if (normalised_quaternion) q.normalize();
    const Eigen::Vector3d t = x.segment<3>(7 * v + 4);
    double s = 0;
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    const auto& view = views[static_cast<size_t>(v)];
    for (size_t j = 0; j < view.p_board.size(); ++j) {
      const Eigen::Vector2d e = view.q_px[j] - project_board_point(cam, q, t, view.p_board[j]);
      s += e.squaredNorm();
      m += e;
    }
    const auto nj = static_cast<double>(view.p_board.size());
    r.per_view_rms.push_back(std::sqrt(s / nj));
    r.per_view_mean.push_back(m / nj);
    r.sum_sq += s;
    r.mean += m;
    r.points += view.p_board.size();
  }
  r.mean /= static_cast<double>(r.points);
  return r;
}

}  // namespace

namespace {
// Final covariance: remove the last pass's prior information (reinflate mode) and rescale from
// the assumed R = σ² to the measured σ̂².
Eigen::MatrixXd data_covariance(const Eigen::MatrixXd& P, const Eigen::MatrixXd& P_prior,
                                bool remove_prior, double scale) {
  if (!remove_prior) return P * scale;
  const Eigen::LDLT<Eigen::MatrixXd> lp(P), lq(P_prior);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(P.rows(), P.cols());
  const Eigen::MatrixXd info = lp.solve(I) - lq.solve(I);
  const Eigen::LDLT<Eigen::MatrixXd> li(0.5 * (info + info.transpose()));
  if (li.info() != Eigen::Success || !li.isPositive()) return P * scale;
  return li.solve(I) * scale;
}

// The pass loop shared by the mono and stereo filters. `observe(ekf)` runs all point updates of a
// pass with the given pixel variance; `sum_sq(x)` is the squared residual sum at x.
template <typename Observe, typename SumSq>
int run_passes(detail::SequentialEkf& ekf, const Eigen::MatrixXd& P0, const EkfOptions& options,
               double points, double residuals_per_point, Observe&& observe, SumSq&& sum_sq,
               Eigen::MatrixXd& P_out, bool& converged_out) {
  const double dof =
      std::max(1.0, residuals_per_point * points - static_cast<double>(ekf.x.size()));
  double sigma_px = options.pixel_sigma_px;
  double previous_rms = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd P_prior = P0;
  int passes = 0;
  for (int pass = 0; pass < options.passes; ++pass) {
    if (pass > 0) {
      if (options.pass_covariance == PassCovariance::reset) P_prior = P0;
      if (options.pass_covariance == PassCovariance::reinflate)
        P_prior = ekf.P * options.reinflation;
      if (options.pass_covariance != PassCovariance::carry) ekf.P = P_prior;
    }
    observe(ekf, sigma_px * sigma_px);
    ekf.symmetrize();
    ++passes;
    const double ss = sum_sq(ekf.x);
    const double rms = std::sqrt(ss / (0.5 * residuals_per_point * points));
    const double sigma_hat = std::sqrt(ss / dof);
    const bool converged = std::abs(previous_rms - rms) < options.convergence_px;
    previous_rms = rms;
    converged_out = converged;
    if (converged || pass + 1 == options.passes) {
      P_out = data_covariance(ekf.P, P_prior, options.pass_covariance == PassCovariance::reinflate,
                              (sigma_hat * sigma_hat) / (sigma_px * sigma_px));
      break;
    }
    sigma_px = std::max(sigma_hat, 1e-6);
  }
  return passes;
}
}  // namespace

EkfCalibration calibrate_camera_ekf(const std::vector<CalibrationView>& views,
                                    const InitialEstimate& init, const EkfOptions& options) {
  SG_EXPECTS(!views.empty() && views.size() == init.T_camera_board.size());
  SG_EXPECTS(options.passes >= 1 && options.pixel_sigma_px > 0 && options.quaternion_sigma > 0);
  const auto V = static_cast<Eigen::Index>(views.size());
  const int ni = intrinsic_count(options);
  const int* columns = intrinsic_columns(options);
  const Eigen::Index n = 7 * V + ni, oi = 7 * V;
  BrownCamera base = init.camera;
  base.model = DistortionModel::k5;

  Eigen::VectorXd x(n);
  Eigen::VectorXd p0(n);
  for (Eigen::Index v = 0; v < V; ++v) {
    write_pose(x, 7 * v, init.T_camera_board[static_cast<size_t>(v)]);
    pose_prior(p0, 7 * v, init.T_camera_board[static_cast<size_t>(v)].translation());
  }
  const double sf = 0.1 * base.fx, sc = 0.05 * std::max(base.width, base.height), sk = 0.5,
               sp = 0.01;
  if (ni == 9) {
    x.segment(oi, 9) << base.fx, base.fy, base.cx, base.cy, base.dist[0], base.dist[1],
        base.dist[2], base.dist[3], base.dist[4];
    p0.segment(oi, 9) << sf * sf, sf * sf, sc * sc, sc * sc, sk * sk, sk * sk, sp * sp, sp * sp,
        sk * sk;
  } else {
    x.segment(oi, 7) << base.fx, base.fy, base.cx, base.cy, base.dist[0], base.dist[1],
        base.dist[4];
    p0.segment(oi, 7) << sf * sf, sf * sf, sc * sc, sc * sc, sk * sk, sk * sk, sk * sk;
  }
  const auto order = visit_order(views);
  const Eigen::MatrixXd P0 = p0.asDiagonal();

  detail::SequentialEkf ekf{x, P0};
  std::vector<int> idx(static_cast<size_t>(7 + ni));
  Eigen::MatrixXd H(3, 7 + ni);
  Eigen::VectorXd innov(3), rdiag(3);
  auto observe = [&](detail::SequentialEkf& f, double r_px) {
    rdiag << r_px, r_px, options.quaternion_sigma * options.quaternion_sigma;
    for (const auto& [v, j] : order) {
      const Eigen::Index o = 7 * v;
      const BrownCamera cam = camera_from_state(base, f.x, oi);
      const Eigen::Vector4d q = f.x.segment<4>(o);
      Eigen::Matrix<double, 2, 7> d_pose;
      Eigen::Matrix<double, 2, 9> d_intr;
      const auto& view = views[static_cast<size_t>(v)];
      const Eigen::Vector2d q_hat = project_board_point(
          cam, q, f.x.segment<3>(o + 4), view.p_board[static_cast<size_t>(j)], &d_pose, &d_intr);
      for (int k = 0; k < 7; ++k) idx[static_cast<size_t>(k)] = static_cast<int>(o) + k;
      for (int k = 0; k < ni; ++k) idx[static_cast<size_t>(7 + k)] = static_cast<int>(oi) + k;
      H.setZero();
      H.block<2, 7>(0, 0) = d_pose;
      for (int k = 0; k < ni; ++k) H.block<2, 1>(0, 7 + k) = d_intr.col(columns[k]);
      H.block<1, 4>(2, 0) = 2 * q.transpose();  // ∂(|q|² − 1)/∂q
      innov.head<2>() = view.q_px[static_cast<size_t>(j)] - q_hat;
      innov[2] = 0 - (q.squaredNorm() - 1);
      f.update(idx, H, innov, rdiag, options.process_noise);
    }
  };
  auto sum_sq = [&](const Eigen::VectorXd& s) {
    return residuals_of(views, s, base, false).sum_sq;
  };
  EkfCalibration out;
  out.passes_run = run_passes(ekf, P0, options, static_cast<double>(order.size()), 2.0, observe,
                              sum_sq, out.covariance, out.converged);
  double max_qnorm_err = 0;
  for (Eigen::Index v = 0; v < V; ++v)
    max_qnorm_err = std::max(max_qnorm_err, std::abs(ekf.x.segment<4>(7 * v).squaredNorm() - 1));
  out.max_quaternion_norm_error = max_qnorm_err;
  for (Eigen::Index v = 0; v < V; ++v) {
    ekf.x.segment<4>(7 * v).normalize();
    out.T_camera_board.push_back(pose_of(ekf.x.segment<4>(7 * v), ekf.x.segment<3>(7 * v + 4)));
  }
  out.camera = camera_from_state(base, ekf.x, oi);
  for (int k = 0; k < ni; ++k)
    out.sigma_intrinsics[static_cast<size_t>(columns[k])] =
        std::sqrt(std::max(0.0, out.covariance(oi + k, oi + k)));
  const PassResiduals r = residuals_of(views, ekf.x, base, true);
  const double total_points = static_cast<double>(order.size());
  out.rms_px = std::sqrt(r.sum_sq / total_points);
  out.residual_sigma_px =
      std::sqrt(r.sum_sq / std::max(1.0, 2.0 * total_points - static_cast<double>(n)));
  out.per_view_rms_px = r.per_view_rms;
  out.mean_signed_error_px_per_view = r.per_view_mean;
  out.mean_signed_error_px = r.mean;
  return out;
}

namespace {
// δθ (rotation vector of R(q̄)ᵀ R(q̄ + δq)) per unit δq, by central differences: 3×4.
Eigen::Matrix<double, 3, 4> d_theta_d_q(const Eigen::Vector4d& q) {
  Eigen::Matrix<double, 3, 4> J;
  const Eigen::Matrix3d R0 = R_of(q.normalized());
  for (int k = 0; k < 4; ++k) {
    const double h = 1e-6;
    Eigen::Vector4d qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Eigen::AngleAxisd ap(R0.transpose() * R_of(qp.normalized()));
    const Eigen::AngleAxisd am(R0.transpose() * R_of(qm.normalized()));
    J.col(k) = (ap.angle() * ap.axis() - am.angle() * am.axis()) / (2 * h);
  }
  return J;
}
}  // namespace

EkfStereoExtrinsics estimate_stereo_extrinsics_ekf(
    const BrownCamera& left, const BrownCamera& right,
    const std::vector<CalibrationView>& views_left, const std::vector<CalibrationView>& views_right,
    const std::vector<Eigen::Isometry3d>& T_left_board_init,
    const std::vector<Eigen::Isometry3d>& T_right_board_init, const EkfOptions& options) {
  SG_EXPECTS(!views_left.empty() && views_left.size() == views_right.size());
  SG_EXPECTS(T_left_board_init.size() == views_left.size() &&
             T_right_board_init.size() == views_left.size());
  const auto V = static_cast<Eigen::Index>(views_left.size());
  const Eigen::Index n = 7 * V + 7, os = 7 * V;
  // Initial T_right_left: mean over views of T_right_board · T_left_board⁻¹ (sign-aligned
  // quaternion average, mean translation).
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_ref = Eigen::Vector4d::Zero();
  for (Eigen::Index v = 0; v < V; ++v) {
    const auto i = static_cast<size_t>(v);
    const Eigen::Isometry3d T_rl = T_right_board_init[i] * T_left_board_init[i].inverse();
    Eigen::Vector4d q = quaternion_of(T_rl.linear());
    if (v == 0) q_ref = q;
    if (q.dot(q_ref) < 0) q = -q;
    q_sum += q;
    t_sum += T_rl.translation();
  }
  Eigen::VectorXd x(n), p0(n);
  for (Eigen::Index v = 0; v < V; ++v) {
    write_pose(x, 7 * v, T_left_board_init[static_cast<size_t>(v)]);
    pose_prior(p0, 7 * v, T_left_board_init[static_cast<size_t>(v)].translation());
  }
  x.segment<4>(os) = q_sum.normalized();
  x.segment<3>(os + 4) = t_sum / static_cast<double>(V);
  pose_prior(p0, os, x.segment<3>(os + 4));

  size_t total_points = 0;
  for (const auto& v : views_left) total_points += v.p_board.size();
  const auto order = visit_order(views_left);

  auto residuals = [&](const Eigen::VectorXd& s, std::vector<double>* rms_l,
                       std::vector<double>* rms_r) {
    const Eigen::Vector4d q_rl = s.segment<4>(os).normalized();
    const Eigen::Matrix3d R_rl = R_of(q_rl);
    const Eigen::Vector3d t_rl = s.segment<3>(os + 4);
    double total = 0;
    for (Eigen::Index v = 0; v < V; ++v) {
      const Eigen::Vector4d q = s.segment<4>(7 * v).normalized();
      const Eigen::Matrix3d R = R_of(q);
      const Eigen::Vector3d t = s.segment<3>(7 * v + 4);
      const auto& vl = views_left[static_cast<size_t>(v)];
      const auto& vr = views_right[static_cast<size_t>(v)];
      double sl = 0, sr = 0;
      for (size_t j = 0; j < vl.p_board.size(); ++j) {
        const Eigen::Vector3d p_left = R * vl.p_board[j] + t;
        const Eigen::Vector3d p_right = R_rl * p_left + t_rl;
        require_in_front(p_left);
        require_in_front(p_right);
        sl += (vl.q_px[j] - left.project(p_left)).squaredNorm();
        sr += (vr.q_px[j] - right.project(p_right)).squaredNorm();
      }
      const auto nj = static_cast<double>(vl.p_board.size());
      if (rms_l) rms_l->push_back(std::sqrt(sl / nj));
      if (rms_r) rms_r->push_back(std::sqrt(sr / nj));
      total += sl + sr;
    }
    return total;
  };

  const Eigen::MatrixXd P0 = p0.asDiagonal();
  detail::SequentialEkf ekf{x, P0};
  std::vector<int> idx(14);
  Eigen::MatrixXd H(6, 14);
  Eigen::VectorXd innov(6), rdiag(6);
  auto observe = [&](detail::SequentialEkf& f, double r_px) {
    const double r_q = options.quaternion_sigma * options.quaternion_sigma;
    rdiag << r_px, r_px, r_px, r_px, r_q, r_q;
    for (const auto& [v, j] : order) {
      const Eigen::Index o = 7 * v;
      const Eigen::Vector4d q = f.x.segment<4>(o), q_rl = f.x.segment<4>(os);
      const Eigen::Vector3d t = f.x.segment<3>(o + 4), t_rl = f.x.segment<3>(os + 4);
      const Eigen::Vector3d& p_board =
          views_left[static_cast<size_t>(v)].p_board[static_cast<size_t>(j)];
      const Eigen::Vector3d p_left = R_of(q) * p_board + t;
      const Eigen::Matrix3d R_rl = R_of(q_rl);
      const Eigen::Vector3d p_right = R_rl * p_left + t_rl;
      Eigen::Matrix<double, 2, 3> d_ql_d_p, d_qr_d_p;
      require_in_front(p_left);
      require_in_front(p_right);
      const Eigen::Vector2d ql = left.project(p_left, &d_ql_d_p);
      const Eigen::Vector2d qr = right.project(p_right, &d_qr_d_p);
      const Eigen::Matrix<double, 3, 4> d_pl_d_q = d_Rp_d_q(q, p_board);
      for (int k = 0; k < 7; ++k) {
        idx[static_cast<size_t>(k)] = static_cast<int>(o) + k;
        idx[static_cast<size_t>(7 + k)] = static_cast<int>(os) + k;
      }
      H.setZero();
      H.block<2, 4>(0, 0) = d_ql_d_p * d_pl_d_q;
      H.block<2, 3>(0, 4) = d_ql_d_p;
      H.block<2, 4>(2, 0) = d_qr_d_p * R_rl * d_pl_d_q;
      H.block<2, 3>(2, 4) = d_qr_d_p * R_rl;
      H.block<2, 4>(2, 7) = d_qr_d_p * d_Rp_d_q(q_rl, p_left);
      H.block<2, 3>(2, 11) = d_qr_d_p;
      H.block<1, 4>(4, 0) = 2 * q.transpose();
      H.block<1, 4>(5, 7) = 2 * q_rl.transpose();
      innov.segment<2>(0) = views_left[static_cast<size_t>(v)].q_px[static_cast<size_t>(j)] - ql;
      innov.segment<2>(2) = views_right[static_cast<size_t>(v)].q_px[static_cast<size_t>(j)] - qr;
      innov[4] = -(q.squaredNorm() - 1);
      innov[5] = -(q_rl.squaredNorm() - 1);
      f.update(idx, H, innov, rdiag, options.process_noise);
    }
  };
  Eigen::MatrixXd P_final;
  EkfStereoExtrinsics out;
  const int passes = run_passes(
      ekf, P0, options, static_cast<double>(total_points), 4.0, observe,
      [&](const Eigen::VectorXd& s) { return residuals(s, nullptr, nullptr); }, P_final,
      out.converged);
  ekf.P = P_final;
  for (Eigen::Index v = 0; v <= V; ++v) ekf.x.segment<4>(7 * v).normalize();
  for (Eigen::Index v = 0; v < V; ++v)
    out.T_left_board.push_back(pose_of(ekf.x.segment<4>(7 * v), ekf.x.segment<3>(7 * v + 4)));
  out.T_right_left = pose_of(ekf.x.segment<4>(os), ekf.x.segment<3>(os + 4));
  const Eigen::Matrix<double, 3, 4> Jt = d_theta_d_q(ekf.x.segment<4>(os));
  const Eigen::Matrix4d Pq = ekf.P.block<4, 4>(os, os);
  out.sigma_rotation_translation.head<3>() =
      (Jt * Pq * Jt.transpose()).diagonal().cwiseMax(0).cwiseSqrt();
  out.sigma_rotation_translation.tail<3>() =
      ekf.P.diagonal().segment<3>(os + 4).cwiseMax(0).cwiseSqrt();
  const double sum_sq = residuals(ekf.x, &out.per_view_rms_left_px, &out.per_view_rms_right_px);
  out.rms_px = std::sqrt(sum_sq / (2.0 * static_cast<double>(total_points)));
  out.passes_run = passes;
  return out;
}

}  // namespace stereoguide::calib
