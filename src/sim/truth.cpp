#include "stereoguide/sim/truth.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "ray_caster.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide::sim {

namespace {

using json = nlohmann::json;
constexpr double kRadToDeg = 180.0 / kPi;

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec_json(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json pose_json(const Eigen::Isometry3d& T) {
  json rows = json::array();
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back(json::array({M(r, 0), M(r, 1), M(r, 2), M(r, 3)}));
  return rows;
}

struct StereoContext {
  const Scene& scene;
  const StereoRig& rig;
  Eigen::Isometry3d T_world_left, T_world_right;
};

// `occlusion_tolerance_m`: what may lie in front of the point without hiding it (project_point).
json stereo_point_json(const StereoContext& s, const Eigen::Vector3d& p_world,
                       double occlusion_tolerance_m = 1e-6) {
  const ProjectedPoint l =
      project_point(s.scene, s.rig.left, s.T_world_left, p_world, occlusion_tolerance_m);
  const ProjectedPoint r =
      project_point(s.scene, s.rig.right, s.T_world_right, p_world, occlusion_tolerance_m);
  json j;
  j["p_world_m"] = vec_json(p_world);
  j["p_left_m"] = vec_json(l.p_camera);
  j["left_px"] = l.q_px ? vec_json(*l.q_px) : json(nullptr);
  j["left_visible"] = l.visible();
  j["right_px"] = r.q_px ? vec_json(*r.q_px) : json(nullptr);
  j["right_visible"] = r.visible();
  return j;
}

json sphere_view_json(const SphereView& v) {
  json j;
  j["center_px"] = v.center_px ? vec_json(*v.center_px) : json(nullptr);
  j["ellipse_center_px"] = v.ellipse_center_px ? vec_json(*v.ellipse_center_px) : json(nullptr);
  j["ellipse_semi_axes_px"] = v.ellipse_axes_px ? vec_json(*v.ellipse_axes_px) : json(nullptr);
  j["ellipse_angle_rad"] =
      v.ellipse_axes_px ? json(v.ellipse_angle_rad) : json(nullptr);  // no ellipse, no angle
  j["fully_in_front"] = v.fully_in_front;
  return j;
}

}  // namespace

ProjectedPoint project_point(const Scene& scene, const BrownCamera& camera,
                             const Eigen::Isometry3d& T_world_camera,
                             const Eigen::Vector3d& p_world, double occlusion_tolerance_m) {
  ProjectedPoint p;
  p.p_world = p_world;
  p.p_camera = T_world_camera.inverse() * p_world;
  p.q_px = camera.project_if_in_front(p.p_camera);
  if (p.q_px) {
    // Beyond the lens model's monotonic domain the projection is not the point's image.
    const auto back = camera.unproject(*p.q_px);
    if (!back || (back->head<2>() - p.p_camera.head<2>() / p.p_camera.z()).norm() > 1e-6)
      p.q_px.reset();
  }
  p.in_image = p.q_px && camera.contains(*p.q_px);
  const Eigen::Vector3d origin = T_world_camera.translation();
  const double distance = (p_world - origin).norm();
  if (distance > 0) {
    const detail::PreparedScene prepared(scene, origin);
    const auto x =
        prepared.intersect((p_world - origin) / distance, distance - occlusion_tolerance_m);
    p.occluded = x.has_value();
  }
  return p;
}

std::vector<ProjectedPoint> project_points(const Scene& scene, const BrownCamera& camera,
                                           const Eigen::Isometry3d& T_world_camera,
                                           const std::vector<Eigen::Vector3d>& p_world) {
  std::vector<ProjectedPoint> out;
  out.reserve(p_world.size());
  for (const auto& p : p_world) out.push_back(project_point(scene, camera, T_world_camera, p));
  return out;
}

std::vector<Eigen::Vector3d> chessboard_corners_board(const Chessboard& board) {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(static_cast<std::size_t>(board.rows * board.cols));
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      corners.emplace_back(c * board.square_m, r * board.square_m, 0.0);
  return corners;
}

std::vector<Eigen::Vector3d> chessboard_corners_world(const Chessboard& board) {
  std::vector<Eigen::Vector3d> corners = chessboard_corners_board(board);
  for (auto& p : corners) p = board.T_world_board * p;
  return corners;
}

StairKeyPoints stair_key_points(const Staircase& stair) {
  const double h = 0.5 * stair.width_m;
  const Eigen::Isometry3d& T = stair.T_world_stair;
  StairKeyPoints k;
  k.baseline_left_world = T * Eigen::Vector3d(0, h, 0);
  k.baseline_right_world = T * Eigen::Vector3d(0, -h, 0);
  for (int i = 0; i < stair.steps; ++i) {
    const double x = i * stair.tread_m, z = (i + 1) * stair.rise_m;
    k.riser_top_edges_world.emplace_back(T * Eigen::Vector3d(x, h, z),
                                         T * Eigen::Vector3d(x, -h, z));
  }
  return k;
}

StairMeasurementTruth stair_measurement_truth(const Staircase& stair, const BrownCamera& left,
                                              const Eigen::Isometry3d& T_world_left) {
  const StairKeyPoints k = stair_key_points(stair);
  const Eigen::Isometry3d T_left_world = T_world_left.inverse();
  Eigen::Vector3d a = T_left_world * k.baseline_left_world,
                  b = T_left_world * k.baseline_right_world;
  // Order by left-image u; points behind the camera keep their normalised x order.
  auto u_of = [&](const Eigen::Vector3d& p) {
    const auto q = left.project_if_in_front(p);
    return q ? q->x() : p.x() / std::max(std::abs(p.z()), 1e-9);
  };
  if (u_of(b) < u_of(a)) std::swap(a, b);
  StairMeasurementTruth t;
  t.endpoint_a_left = a;
  t.endpoint_b_left = b;
  t.step_height_m = stair.rise_m;
  // distance: along the floor, from the point under the camera to the baseline line, along the
  // stair's horizontal normal n_s (its +x projected on the floor).
  Eigen::Vector3d n_s = stair.T_world_stair.linear().col(0);
  n_s.z() = 0;
  n_s.normalize();
  Eigen::Vector3d under_camera = T_world_left.translation();
  under_camera.z() = 0;
  Eigen::Vector3d origin = stair.T_world_stair.translation();
  origin.z() = 0;
  t.distance_m = (origin - under_camera).dot(n_s);
  Eigen::Vector3d forward = T_world_left.linear().col(2);
  forward.z() = 0;
  forward.normalize();
  t.yaw_deg =
      std::atan2(forward.x() * n_s.y() - forward.y() * n_s.x(), forward.dot(n_s)) * kRadToDeg;
  return t;
}

std::vector<Eigen::Vector3d> plate_corners_world(const Plate& plate) {
  const Eigen::Isometry3d& T = plate.T_world_plate;
  return {T * Eigen::Vector3d(0, 0, 0), T * Eigen::Vector3d(plate.width_m, 0, 0),
          T * Eigen::Vector3d(plate.width_m, plate.height_m, 0),
          T * Eigen::Vector3d(0, plate.height_m, 0)};
}

SphereView sphere_view(const Sphere& sphere, const BrownCamera& camera,
                       const Eigen::Isometry3d& T_world_camera) {
  SphereView v;
  const Eigen::Vector3d C = T_world_camera.inverse() * sphere.center_world;
  const double r = sphere.radius_m;
  v.center_px = camera.project_if_in_front(C);
  v.fully_in_front = C.z() > r;
  if (!v.fully_in_front || C.norm() <= r) return v;
  // Conic on the normalised plane, then in (pinhole) pixels: A_px = K⁻ᵀ A K⁻¹.
  const Eigen::Matrix3d A =
      C * C.transpose() - (C.squaredNorm() - r * r) * Eigen::Matrix3d::Identity();
  Eigen::Matrix3d K_inv;
  K_inv << 1 / camera.fx, 0, -camera.cx / camera.fx, 0, 1 / camera.fy, -camera.cy / camera.fy, 0, 0,
      1;
  const Eigen::Matrix3d Ap = K_inv.transpose() * A * K_inv;
  const Eigen::Matrix2d M = Ap.topLeftCorner<2, 2>();
  const Eigen::Vector2d center = -M.inverse() * Ap.topRightCorner<2, 1>();
  // Far beyond any sensible scene (|C| ~ 1e150 m) the conic overflows: no ellipse then, rather
  // than NaN pixels.
  if (!Ap.allFinite() || !center.allFinite()) return v;
  const Eigen::Vector3d ch(center.x(), center.y(), 1);
  const double f_c = ch.dot(Ap * ch);  // conic value at the centre (< 0 inside)
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(M / -f_c);
  const Eigen::Vector2d lambda = es.eigenvalues();  // ascending: the first is the major axis
  if (lambda.minCoeff() > 0) {
    v.ellipse_axes_px = Eigen::Vector2d(1 / std::sqrt(lambda(0)), 1 / std::sqrt(lambda(1)));
    const Eigen::Vector2d major = es.eigenvectors().col(0);
    v.ellipse_angle_rad = std::atan2(major.y(), major.x());
  }
  // Centre through the real lens: back to normalised coordinates, distort, to pixels.
  const Eigen::Vector2d xy((center.x() - camera.cx) / camera.fx,
                           (center.y() - camera.cy) / camera.fy);
  v.ellipse_center_px = camera.normalized_to_pixel(camera.distort(xy));
  // Silhouette: the tangent cone's rays at half angle α, sin α = r/|C|, around the axis Ĉ.
  const Eigen::Vector3d axis = C.normalized();
  Eigen::Vector3d e1 = axis.cross(Eigen::Vector3d::UnitX());
  if (e1.norm() < 1e-6) e1 = axis.cross(Eigen::Vector3d::UnitY());
  e1.normalize();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const double sin_a = r / C.norm(), cos_a = std::sqrt(1 - sin_a * sin_a);
  for (int k = 0; k < 72; ++k) {
    const double phi = 2 * kPi * k / 72;
    const Eigen::Vector3d ray = cos_a * axis + sin_a * (std::cos(phi) * e1 + std::sin(phi) * e2);
    if (const auto q = camera.project_if_in_front(ray)) v.silhouette_px.push_back(*q);
  }
  return v;
}

nlohmann::json truth_json(const Scene& scene, const StereoRig& rig,
                          const Eigen::Isometry3d& T_world_left) {
  const StereoContext s{scene, rig, T_world_left, T_world_left * rig.T_left_right()};
  json j;
  j["frames"] =
      "world: x forward, y left, z up, floor z = 0; cameras: OpenCV (x right, y down, z forward)";
  j["T_world_left"] = pose_json(s.T_world_left);
  j["T_world_right"] = pose_json(s.T_world_right);
  j["image_size"] = json::array({rig.left.width, rig.left.height});
  {
    const Eigen::Vector3d n = T_world_left.linear().transpose() * Eigen::Vector3d::UnitZ();
    j["ground_plane_left"] = {{"normal", vec_json(n)}, {"d_m", T_world_left.translation().z()}};
  }
  j["chessboards"] = json::array();
  for (const Chessboard& b : scene.chessboards) {
    json jb{{"cols", b.cols},
            {"rows", b.rows},
            {"square_m", b.square_m},
            {"margin_m", b.margin_m},
            {"T_world_board", pose_json(b.T_world_board)}};
    jb["corners"] = json::array();
    for (const auto& p : chessboard_corners_world(b))
      jb["corners"].push_back(stereo_point_json(s, p));
    j["chessboards"].push_back(jb);
  }
  j["stairs"] = json::array();
  for (const Staircase& st : scene.stairs) {
    const StairKeyPoints k = stair_key_points(st);
    const StairMeasurementTruth m = stair_measurement_truth(st, rig.left, T_world_left);
    json js{{"steps", st.steps},
            {"rise_m", st.rise_m},
            {"tread_m", st.tread_m},
            {"width_m", st.width_m},
            {"top_depth_m", st.top_depth_m},
            {"T_world_stair", pose_json(st.T_world_stair)}};
    js["baseline"] = {{"left_end", stereo_point_json(s, k.baseline_left_world)},
                      {"right_end", stereo_point_json(s, k.baseline_right_world)}};
    js["riser_top_edges"] = json::array();
    for (const auto& [a, b] : k.riser_top_edges_world)
      js["riser_top_edges"].push_back(
          {{"left_end", stereo_point_json(s, a)}, {"right_end", stereo_point_json(s, b)}});
    // yaw is measured from the camera's forward direction on the floor, which does not exist for
    // a camera looking straight down (or up): null then, not a number that looks like data.
    const Eigen::Vector3d forward = T_world_left.linear().col(2);
    const bool yaw_defined = forward.head<2>().norm() > 1e-9;
    js["measurement"] = {
        {"endpoints_m", json::array({vec_json(m.endpoint_a_left), vec_json(m.endpoint_b_left)})},
        {"step_height_m", m.step_height_m},
        {"distance_m", m.distance_m},
        {"yaw_deg", yaw_defined ? json(m.yaw_deg) : json(nullptr)}};
    j["stairs"].push_back(js);
  }
  j["spheres"] = json::array();
  for (const Sphere& sp : scene.spheres) {
    // A centre is always behind its own sphere's surface: visible means in the image with nothing
    // else in front of the sphere's near side (it was always false).
    json js{{"radius_m", sp.radius_m},
            {"center", stereo_point_json(s, sp.center_world, sp.radius_m + 1e-6)}};
    js["left_view"] = sphere_view_json(sphere_view(sp, rig.left, s.T_world_left));
    js["right_view"] = sphere_view_json(sphere_view(sp, rig.right, s.T_world_right));
    j["spheres"].push_back(js);
  }
  j["plates"] = json::array();
  for (const Plate& p : scene.plates) {
    json jp{{"width_m", p.width_m},
            {"height_m", p.height_m},
            {"thickness_m", p.thickness_m},
            {"corner_radius_m", p.corner_radius_m},
            {"T_world_plate", pose_json(p.T_world_plate)}};
    jp["corners"] = json::array();  // bottom-left, bottom-right, top-right, top-left
    for (const auto& c : plate_corners_world(p)) jp["corners"].push_back(stereo_point_json(s, c));
    j["plates"].push_back(jp);
  }
  j["boxes"] = json::array();
  for (const Box& b : scene.boxes)
    j["boxes"].push_back(
        {{"size_m", vec_json(b.size_m)}, {"T_world_box", pose_json(b.T_world_box)}});
  return j;
}

void write_truth_json(const std::filesystem::path& path, const Scene& scene, const StereoRig& rig,
                      const Eigen::Isometry3d& T_world_left) {
  write_file(path, truth_json(scene, rig, T_world_left).dump(2) + "\n");
}

}  // namespace stereoguide::sim
