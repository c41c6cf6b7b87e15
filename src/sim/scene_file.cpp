// Scene files: docs/scene-format.md. Every error names the file and the key path
// ("scene.yaml:stairs[0].rise_m") so a user can find what to fix.
#include "stereoguide/sim/scene_file.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::sim {

namespace {

namespace fs = std::filesystem;

constexpr double kMaxMagnitude = 1e6;

// Reads typed values from FileStorage nodes; `path` is the key path for messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what, const std::string& path) const {
    throw Error(what, file_ + ":" + path);
  }

  static bool present(const cv::FileNode& n) { return !n.empty() && !n.isNone(); }

  // Refuses keys outside `allowed` (typos would otherwise be silently ignored) and repeated keys
  // (FileStorage keeps both and reads the first, so the second would be silently ignored).
  void only_keys(const cv::FileNode& map, const std::string& path,
                 const std::set<std::string>& allowed) const {
    if (!map.isMap()) fail("must be a map (key: value block)", path);
    std::set<std::string> seen;
    for (const std::string& key : map.keys()) {
      if (!allowed.count(key))
        fail("unknown key '" + key + "'", path.empty() ? key : path + "." + key);
      if (!seen.insert(key).second) fail("key given twice", path.empty() ? key : path + "." + key);
    }
  }

  double number(const cv::FileNode& n, const std::string& path) const {
    if (!present(n)) fail("missing key", path);
    if (!n.isReal() && !n.isInt()) fail("must be a number", path);
    const double v = static_cast<double>(n);
    if (!std::isfinite(v)) fail("must be finite", path);
    // 1e308 is finite, but its squares are not: positions, sizes and angles beyond a million
    // (metres, degrees) give infinities and nulls in the truth, never a scene.
    if (std::abs(v) > kMaxMagnitude) fail("must be within ±1e6 (SI units)", path);
    return v;
  }
  double number(const cv::FileNode& map, const std::string& key, const std::string& path,
                std::optional<double> fallback) const {
    const cv::FileNode n = map[key];
    if (!present(n)) {
      if (fallback) return *fallback;
      fail("missing key", join(path, key));
    }
    return number(n, join(path, key));
  }
  double positive(const cv::FileNode& map, const std::string& key, const std::string& path,
                  std::optional<double> fallback) const {
    const double v = number(map, key, path, fallback);
    if (!(v > 0)) fail("must be > 0", join(path, key));
    return v;
  }
  double non_negative(const cv::FileNode& map, const std::string& key, const std::string& path,
                      std::optional<double> fallback) const {
    const double v = number(map, key, path, fallback);
    if (!(v >= 0)) fail("must be >= 0", join(path, key));
    return v;
  }
  int integer(const cv::FileNode& map, const std::string& key, const std::string& path,
              std::optional<int> fallback, int lo, int hi) const {
    const cv::FileNode n = map[key];
    if (!present(n)) {
      if (fallback) return *fallback;
      fail("missing key", join(path, key));
    }
    if (!n.isInt()) fail("must be an integer", join(path, key));
    const int v = static_cast<int>(n);
    if (v < lo || v > hi)
      fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", join(path, key));
    return v;
  }
  std::vector<double> numbers(const cv::FileNode& n, const std::string& path, std::size_t count_a,
                              std::size_t count_b = 0) const {
    if (!present(n)) fail("missing key", path);
    if (!n.isSeq()) fail("must be a list of numbers", path);
    std::vector<double> v;
    int i = 0;
    for (const auto& e : n) v.push_back(number(e, path + "[" + std::to_string(i++) + "]"));
    if (v.size() != count_a && v.size() != count_b) {
      std::string want =
          std::to_string(count_a) + (count_b ? " or " + std::to_string(count_b) : "");
      fail("must have " + want + " numbers, has " + std::to_string(v.size()), path);
    }
    return v;
  }
  Eigen::Vector3d vec3(const cv::FileNode& map, const std::string& key, const std::string& path,
                       std::optional<Eigen::Vector3d> fallback = std::nullopt) const {
    const cv::FileNode n = map[key];
    if (!present(n)) {
      if (fallback) return *fallback;
      fail("missing key", join(path, key));
    }
    const auto v = numbers(n, join(path, key), 3);
    return {v[0], v[1], v[2]};
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  // Fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) · Ry(pitch) · Rx(roll).
  return (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return Eigen::Vector3d(ypr.z(), ypr.y(), ypr.x()) / kDeg;
}

Eigen::Isometry3d read_pose(const Reader& r, const cv::FileNode& n, const std::string& path) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = r.vec3(n, "position_m", path);
  T.linear() = rotation_from_rpy_deg(r.vec3(n, "rpy_deg", path, Eigen::Vector3d::Zero()));
  return T;
}

Material read_material(const Reader& r, const cv::FileNode& parent, const std::string& path,
                       const Material& fallback) {
  const cv::FileNode n = parent["material"];
  if (!Reader::present(n)) return fallback;
  const std::string p = Reader::join(path, "material");
  r.only_keys(n, p, {"albedo_rgb", "texture", "texture_scale_m", "texture_contrast"});
  Material m = fallback;
  m.albedo_rgb = r.vec3(n, "albedo_rgb", p, fallback.albedo_rgb);
  for (int i = 0; i < 3; ++i)
    if (m.albedo_rgb[i] < 0 || m.albedo_rgb[i] > 1)
      r.fail("albedo must be in [0, 1]", p + ".albedo_rgb");
  const cv::FileNode t = n["texture"];
  if (Reader::present(t)) {
    if (!t.isString()) r.fail("must be one of solid, checker, noise", p + ".texture");
    const std::string name = static_cast<std::string>(t);
    if (name == "solid")
      m.texture = Texture::solid;
    else if (name == "checker")
      m.texture = Texture::checker;
    else if (name == "noise")
      m.texture = Texture::noise;
    else
      r.fail("unknown texture '" + name + "' (solid, checker, noise)", p + ".texture");
  }
  m.texture_scale_m = r.positive(n, "texture_scale_m", p, fallback.texture_scale_m);
  m.texture_contrast = r.non_negative(n, "texture_contrast", p, fallback.texture_contrast);
  if (m.texture_contrast > 1) r.fail("must be in [0, 1]", p + ".texture_contrast");
  return m;
}

constexpr std::size_t kMaxObjectsPerList = 1000;
// truth.json lists every chessboard corner in both images (≈ 500 bytes each): 20 000 corners
// ≈ 10 MB, where a 1000 × 1000 board wrote 542 MB.
constexpr int kMaxChessboardCorners = 20000;

// Applies `each(node, path)` to every element of an optional list.
template <class F>
void for_each_item(const Reader& r, const cv::FileNode& root, const std::string& key, F each) {
  const cv::FileNode n = root[key];
  if (!Reader::present(n)) return;
  if (!n.isSeq()) r.fail("must be a list", key);
  // Every object is ray-cast per sample and written to truth.json: bound the lists.
  if (n.size() > kMaxObjectsPerList)
    r.fail(
        "at most " + std::to_string(kMaxObjectsPerList) + " items, has " + std::to_string(n.size()),
        key);
  int i = 0;
  for (const auto& item : n) {
    const std::string path = key + "[" + std::to_string(i++) + "]";
    each(item, path);
  }
}

cv::Mat matrix_node(const Reader& r, const cv::FileNode& n, const std::string& path, int rows,
                    int cols, int alt_cols = -1, int alt_cols2 = -1) {
  if (!Reader::present(n)) r.fail("missing key", path);
  cv::Mat m;
  if (n.isSeq()) {
    std::vector<double> v;
    int i = 0;
    for (const auto& e : n) v.push_back(r.number(e, path + "[" + std::to_string(i++) + "]"));
    // An empty list would reach cv::Mat::reshape, which throws on an empty matrix (fuzz finding).
    if (v.empty())
      r.fail("is an empty list, expected " + std::to_string(rows * cols) + " numbers", path);
    m = cv::Mat(v, true).reshape(1, 1);
  } else if (n.isMap()) {
    // Its data read as written and checked against its dt (no saturation to 8 bits, …).
    const cv::Mat data = read_file_storage_matrix(n, r.file() + ":" + path);
    if (data.empty())
      r.fail("has no data, expected " + std::to_string(rows * cols) + " numbers", path);
    m = data.reshape(1, 1).clone();
  } else {
    r.fail("must be a matrix (a list of numbers or !!opencv-matrix)", path);
  }
  if (!cv::checkRange(m)) r.fail("has a non-finite value", path);
  const int count = m.cols;
  if (count == rows * cols) return m.reshape(1, rows);
  if (alt_cols > 0 && count == rows * alt_cols) return m.reshape(1, rows);
  if (alt_cols2 > 0 && count == rows * alt_cols2) return m.reshape(1, rows);
  r.fail("has " + std::to_string(count) + " numbers, expected " + std::to_string(rows * cols) +
             (alt_cols > 0 ? " (or " + std::to_string(rows * alt_cols) + ", " +
                                 std::to_string(rows * alt_cols2) + ")"
                           : ""),
         path);
}

StereoRig read_rig_block(const Reader& r, const cv::FileNode& n) {
  r.only_keys(n, "rig",
              {"image_width", "image_height", "M1", "D1", "M2", "D2", "R", "T", "ground_plane"});
  const int w = r.integer(n, "image_width", "rig", std::nullopt, 1, 100000);
  const int h = r.integer(n, "image_height", "rig", std::nullopt, 1, 100000);
  const cv::Size size(w, h);
  StereoRig rig;
  rig.left = BrownCamera::from_opencv(matrix_node(r, n["M1"], "rig.M1", 3, 3),
                                      matrix_node(r, n["D1"], "rig.D1", 1, 5, 4, 8), size,
                                      r.file() + ":rig.M1/D1");
  rig.right = BrownCamera::from_opencv(matrix_node(r, n["M2"], "rig.M2", 3, 3),
                                       matrix_node(r, n["D2"], "rig.D2", 1, 5, 4, 8), size,
                                       r.file() + ":rig.M2/D2");
  const cv::Mat R = matrix_node(r, n["R"], "rig.R", 3, 3);
  const cv::Mat T = matrix_node(r, n["T"], "rig.T", 1, 3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rig.T_right_left.linear()(i, j) = R.at<double>(i, j);
    rig.T_right_left.translation()(i) = T.at<double>(0, i);
  }
  if (Reader::present(n["ground_plane"])) {
    const cv::Mat g = matrix_node(r, n["ground_plane"], "rig.ground_plane", 1, 4);
    GroundPlane plane;
    plane.normal_left = Eigen::Vector3d(g.at<double>(0, 0), g.at<double>(0, 1), g.at<double>(0, 2));
    plane.d_m = g.at<double>(0, 3);
    rig.ground = plane;
  }
  validate_rig(rig, r.file() + ":rig");
  return rig;
}

Eigen::Isometry3d read_camera_pose(const Reader& r, const cv::FileNode& n) {
  r.only_keys(
      n, "camera",
      {"position_m", "yaw_deg", "pitch_down_deg", "roll_deg", "look_at_m", "R_world_camera"});
  const Eigen::Vector3d position = r.vec3(n, "position_m", "camera");
  const bool has_angles = Reader::present(n["yaw_deg"]) || Reader::present(n["pitch_down_deg"]) ||
                          Reader::present(n["roll_deg"]);
  const bool has_look_at = Reader::present(n["look_at_m"]);
  const bool has_R = Reader::present(n["R_world_camera"]);
  if (int(has_angles) + int(has_look_at) + int(has_R) > 1)
    r.fail("give one of yaw_deg/pitch_down_deg/roll_deg, look_at_m or R_world_camera", "camera");
  if (has_look_at) {
    const Eigen::Vector3d target = r.vec3(n, "look_at_m", "camera");
    const Eigen::Vector3d z = target - position;
    if (z.norm() < 1e-9 || z.normalized().cross(Eigen::Vector3d::UnitZ()).norm() < 1e-6)
      r.fail("must differ from position_m and not be straight above or below it",
             "camera.look_at_m");
    return T_world_camera_look_at(position, target);
  }
  if (has_R) {
    const auto v = r.numbers(n["R_world_camera"], "camera.R_world_camera", 9);
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        R.determinant() < 0)
      r.fail("must be a rotation (orthonormal, det +1)", "camera.R_world_camera");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = position;
    return T;
  }
  return T_world_camera_from_angles(position, r.number(n, "yaw_deg", "camera", 0.0) * kDeg,
                                    r.number(n, "pitch_down_deg", "camera", 0.0) * kDeg,
                                    r.number(n, "roll_deg", "camera", 0.0) * kDeg);
}

RenderOptions read_render(const Reader& r, const cv::FileNode& n) {
  RenderOptions o;
  if (!Reader::present(n)) return o;
  r.only_keys(n, "render", {"supersample", "noise_sigma", "blur_sigma_px", "seed", "roi"});
  o.supersample = r.integer(n, "supersample", "render", o.supersample, 1, 16);
  o.noise_sigma = r.non_negative(n, "noise_sigma", "render", o.noise_sigma);
  o.blur_sigma_px = r.non_negative(n, "blur_sigma_px", "render", o.blur_sigma_px);
  // The blur margin is an int of 4σ pixels (a σ of 1e9 overflowed it into an empty region and an
  // OpenCV assertion); beyond 100 px an optical blur leaves nothing to render.
  if (o.blur_sigma_px > 100) r.fail("must be at most 100 (pixels)", "render.blur_sigma_px");
  o.seed = static_cast<std::uint64_t>(r.integer(n, "seed", "render", 0, 0, 2147483647));
  if (Reader::present(n["roi"])) {
    const auto v = r.numbers(n["roi"], "render.roi", 4);
    for (double x : v)
      if (x != std::floor(x) || x < 0 || x > 1e6)  // bounded before the int cast (and x + width)
        r.fail("must be 4 non-negative integers [x, y, width, height], at most 1000000",
               "render.roi");
    o.roi = cv::Rect(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
                     static_cast<int>(v[3]));
  }
  return o;
}

// The renderer holds a ray table of width × height × supersample² directions (≈ 23 bytes a
// sample with the images): refuse sizes that would exhaust memory instead of failing in the
// middle (or swapping the machine to a halt). 2²⁶ samples ≈ 1.5 GB, ~10 s per view.
constexpr double kMaxSamplesPerView = 67108864.0;

void check_render_size(const Reader& r, const StereoRig& rig, const RenderOptions& o) {
  const double pixels = static_cast<double>(rig.left.width) * static_cast<double>(rig.left.height);
  const double samples = pixels * o.supersample * o.supersample;
  if (samples > kMaxSamplesPerView) {
    std::string what = "image " + std::to_string(rig.left.width) + "x" +
                       std::to_string(rig.left.height) + " with supersample " +
                       std::to_string(o.supersample) + " needs ";
    what += std::to_string(static_cast<long long>(samples / 1e6));
    what +=
        " M ray samples per view, more than the renderer's limit of 67 M (about 1.5 GB); lower "
        "render.supersample or the image size";
    r.fail(what, pixels > kMaxSamplesPerView ? "rig.image_width" : "render.supersample");
  }
  if (o.roi) {
    const cv::Rect full(0, 0, rig.left.width, rig.left.height);
    if (o.roi->width <= 0 || o.roi->height <= 0 || (*o.roi & full) != *o.roi)
      r.fail("must be a non-empty region [x, y, width, height] inside the " +
                 std::to_string(rig.left.width) + "x" + std::to_string(rig.left.height) + " image",
             "render.roi");
  }
}

Scene read_scene_body(const Reader& r, const cv::FileNode& root) {
  Scene s;
  if (Reader::present(root["background_rgb"])) {
    s.background_rgb = r.vec3(root, "background_rgb", "");
    if (s.background_rgb.minCoeff() < 0 || s.background_rgb.maxCoeff() > 1)
      r.fail("must be in [0, 1] (linear colour)", "background_rgb");
  }
  if (const cv::FileNode n = root["lighting"]; Reader::present(n)) {
    r.only_keys(n, "lighting", {"direction_to_light", "ambient", "diffuse"});
    const Eigen::Vector3d l =
        r.vec3(n, "direction_to_light", "lighting", s.lighting.direction_to_light_world);
    if (!(l.norm() >= 1e-9 && std::isfinite(l.norm())))  // an overflowing norm normalises to zero
      r.fail("must not be zero (nor overflow its length)", "lighting.direction_to_light");
    s.lighting.direction_to_light_world = l.normalized();
    s.lighting.ambient = r.non_negative(n, "ambient", "lighting", s.lighting.ambient);
    s.lighting.diffuse = r.non_negative(n, "diffuse", "lighting", s.lighting.diffuse);
  }
  if (const cv::FileNode n = root["floor"]; Reader::present(n)) {
    r.only_keys(n, "floor", {"enabled", "material"});
    s.floor.enabled = r.integer(n, "enabled", "floor", 1, 0, 1) == 1;
    s.floor.material = read_material(r, n, "floor", s.floor.material);
  }
  if (const cv::FileNode n = root["wall"]; Reader::present(n)) {
    r.only_keys(n, "wall", {"normal", "offset_m", "material"});
    Wall w;
    const Eigen::Vector3d normal = r.vec3(n, "normal", "wall", w.normal_world);
    if (!(normal.norm() >= 1e-9 && std::isfinite(normal.norm())))
      r.fail("must not be zero (nor overflow its length)", "wall.normal");
    w.normal_world = normal.normalized();
    w.offset_m = r.number(n, "offset_m", "wall", std::nullopt);
    w.material = read_material(r, n, "wall", w.material);
    s.wall = w;
  }
  for_each_item(r, root, "boxes", [&](const cv::FileNode& n, const std::string& p) {
    r.only_keys(n, p, {"position_m", "rpy_deg", "size_m", "material"});
    Box b;
    b.T_world_box = read_pose(r, n, p);
    b.size_m = r.vec3(n, "size_m", p);
    if (!(b.size_m.minCoeff() > 0)) r.fail("must be > 0", p + ".size_m");
    b.material = read_material(r, n, p, b.material);
    s.boxes.push_back(b);
  });
  for_each_item(r, root, "stairs", [&](const cv::FileNode& n, const std::string& p) {
    r.only_keys(n, p,
                {"position_m", "rpy_deg", "steps", "rise_m", "tread_m", "width_m", "top_depth_m",
                 "material"});
    Staircase st;
    st.T_world_stair = read_pose(r, n, p);
    st.steps = r.integer(n, "steps", p, st.steps, 1, 100);
    st.rise_m = r.positive(n, "rise_m", p, st.rise_m);
    st.tread_m = r.positive(n, "tread_m", p, st.tread_m);
    st.width_m = r.positive(n, "width_m", p, st.width_m);
    st.top_depth_m = r.positive(n, "top_depth_m", p, st.top_depth_m);
    st.material = read_material(r, n, p, st.material);
    s.stairs.push_back(st);
  });
  for_each_item(r, root, "spheres", [&](const cv::FileNode& n, const std::string& p) {
    r.only_keys(n, p, {"center_m", "radius_m", "material"});
    Sphere sp;
    sp.center_world = r.vec3(n, "center_m", p);
    sp.radius_m = r.positive(n, "radius_m", p, std::nullopt);
    sp.material = read_material(r, n, p, sp.material);
    s.spheres.push_back(sp);
  });
  for_each_item(r, root, "plates", [&](const cv::FileNode& n, const std::string& p) {
    r.only_keys(n, p,
                {"position_m", "rpy_deg", "width_m", "height_m", "thickness_m", "corner_radius_m",
                 "material"});
    Plate pl;
    pl.T_world_plate = read_pose(r, n, p);
    pl.width_m = r.positive(n, "width_m", p, pl.width_m);
    pl.height_m = r.positive(n, "height_m", p, pl.height_m);
    pl.thickness_m = r.positive(n, "thickness_m", p, pl.thickness_m);
    pl.corner_radius_m = r.non_negative(n, "corner_radius_m", p, pl.corner_radius_m);
    if (pl.corner_radius_m > 0.5 * std::min(pl.width_m, pl.height_m))
      r.fail("must be at most half the smaller side", p + ".corner_radius_m");
    pl.material = read_material(r, n, p, pl.material);
    s.plates.push_back(pl);
  });
  int corners = 0;
  for_each_item(r, root, "chessboards", [&](const cv::FileNode& n, const std::string& p) {
    r.only_keys(n, p, {"position_m", "rpy_deg", "cols", "rows", "square_m", "margin_m"});
    Chessboard b;
    b.T_world_board = read_pose(r, n, p);
    b.cols = r.integer(n, "cols", p, b.cols, 2, 1000);
    b.rows = r.integer(n, "rows", p, b.rows, 2, 1000);
    b.square_m = r.positive(n, "square_m", p, b.square_m);
    b.margin_m = r.non_negative(n, "margin_m", p, b.margin_m);
    s.chessboards.push_back(b);
    corners += b.cols * b.rows;
    if (corners > kMaxChessboardCorners)
      r.fail("the chessboards have more than " + std::to_string(kMaxChessboardCorners) +
                 " corners in all (cols x rows summed; truth.json lists each)",
             p);
  });
  return s;
}

// ---- writing ----

void write_vec(cv::FileStorage& fs, const std::string& key, const Eigen::Vector3d& v) {
  fs << key << std::vector<double>{v.x(), v.y(), v.z()};
}

void write_pose(cv::FileStorage& fs, const Eigen::Isometry3d& T) {
  write_vec(fs, "position_m", T.translation());
  write_vec(fs, "rpy_deg", rpy_deg_from_rotation(T.linear()));
}

void write_material(cv::FileStorage& fs, const Material& m) {
  fs << "material"
     << "{";
  write_vec(fs, "albedo_rgb", m.albedo_rgb);
  fs << "texture"
     << (m.texture == Texture::solid     ? "solid"
         : m.texture == Texture::checker ? "checker"
                                         : "noise");
  fs << "texture_scale_m" << m.texture_scale_m << "texture_contrast" << m.texture_contrast;
  fs << "}";
}

cv::Mat to_mat(const Eigen::Matrix3d& R) {
  cv::Mat m(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.at<double>(i, j) = R(i, j);
  return m;
}

}  // namespace

SceneFile read_scene_file(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  // One validated reader (core/document_reader.hpp): bounded size and nesting, 32-bit integer
  // literals, no repeated key at any level, before any value is read.
  const std::string text = read_document_text(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error("empty scene file (see docs/scene-format.md)", file);
  check_document_bounds(text, file);
  cv::FileStorage storage = parse_file_storage(text, file);
  const Reader r(file);
  const cv::FileNode root = storage.root();
  if (!root.isMap()) throw Error("the top level must be a map", file);
  r.only_keys(root, "",
              {"rig", "rig_file", "camera", "render", "lighting", "background_rgb", "floor", "wall",
               "boxes", "stairs", "spheres", "plates", "chessboards"});
  if (root.keys().empty())
    throw Error("empty scene file (no keys; see docs/scene-format.md)", file);
  SceneFile out;
  const bool has_rig = Reader::present(root["rig"]),
             has_rig_file = Reader::present(root["rig_file"]);
  if (has_rig == has_rig_file)
    r.fail("give exactly one of 'rig' (inline) or 'rig_file' (path)", "rig");
  if (has_rig) {
    out.rig = read_rig_block(r, root["rig"]);
  } else {
    if (!root["rig_file"].isString()) r.fail("must be a path", "rig_file");
    fs::path rig_path = static_cast<std::string>(root["rig_file"]);
    if (rig_path.is_relative()) rig_path = path.parent_path() / rig_path;
    if (!fs::is_regular_file(rig_path, ec))
      r.fail("rig file not found: " + rig_path.string() +
                 " (a relative path is relative to the scene file)",
             "rig_file");
    out.rig = load_rig(rig_path.string());
  }
  if (!Reader::present(root["camera"]))
    r.fail("missing key (the left camera's pose in the world)", "camera");
  out.T_world_left = read_camera_pose(r, root["camera"]);
  out.render = read_render(r, root["render"]);
  check_render_size(r, out.rig, out.render);
  out.scene = read_scene_body(r, root);
  // rig.yaml gets the floor's ground plane, whose d (the camera height) must be positive.
  if (out.scene.floor.enabled && !(out.T_world_left.translation().z() > 0))
    r.fail("the left camera must be above the floor (z > 0) when the floor is enabled",
           "camera.position_m");
  return out;
}

void write_scene_file(const fs::path& path, const SceneFile& sf) {
  // FileStorage writes to memory; the bytes go through the output layer (checked, atomic).
  std::string text;
  {
    const std::string ext = path.extension() == ".json" ? ".json" : ".yaml";
    cv::FileStorage fs(ext, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) throw Error("cannot write file", path.string());
    const StereoRig& rig = sf.rig;
    fs << "rig"
       << "{";
    fs << "image_width" << rig.left.width << "image_height" << rig.left.height;
    fs << "M1" << rig.left.camera_matrix() << "D1" << rig.left.dist_coeffs();
    fs << "M2" << rig.right.camera_matrix() << "D2" << rig.right.dist_coeffs();
    fs << "R" << to_mat(rig.T_right_left.linear());
    const Eigen::Vector3d t = rig.T_right_left.translation();
    fs << "T" << cv::Mat((cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z()));
    if (rig.ground) {
      const Eigen::Vector3d n = rig.ground->normal_left;
      fs << "ground_plane" << std::vector<double>{n.x(), n.y(), n.z(), rig.ground->d_m};
    }
    fs << "}";
    fs << "camera"
       << "{";
    write_vec(fs, "position_m", sf.T_world_left.translation());
    const Eigen::Matrix3d R = sf.T_world_left.linear();
    fs << "R_world_camera" << std::vector<double>{R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                                                  R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
    fs << "}";
    const RenderOptions& o = sf.render;
    fs << "render"
       << "{"
       << "supersample" << o.supersample << "noise_sigma" << o.noise_sigma << "blur_sigma_px"
       << o.blur_sigma_px << "seed" << static_cast<int>(o.seed);
    if (o.roi) fs << "roi" << std::vector<int>{o.roi->x, o.roi->y, o.roi->width, o.roi->height};
    fs << "}";
    const Scene& s = sf.scene;
    fs << "lighting"
       << "{";
    write_vec(fs, "direction_to_light", s.lighting.direction_to_light_world);
    fs << "ambient" << s.lighting.ambient << "diffuse" << s.lighting.diffuse << "}";
    write_vec(fs, "background_rgb", s.background_rgb);
    fs << "floor"
       << "{"
       << "enabled" << int(s.floor.enabled);
    write_material(fs, s.floor.material);
    fs << "}";
    if (s.wall) {
      fs << "wall"
         << "{";
      write_vec(fs, "normal", s.wall->normal_world);
      fs << "offset_m" << s.wall->offset_m;
      write_material(fs, s.wall->material);
      fs << "}";
    }
    if (!s.boxes.empty()) {
      fs << "boxes"
         << "[";
      for (const Box& b : s.boxes) {
        fs << "{";
        write_pose(fs, b.T_world_box);
        write_vec(fs, "size_m", b.size_m);
        write_material(fs, b.material);
        fs << "}";
      }
      fs << "]";
    }
    if (!s.stairs.empty()) {
      fs << "stairs"
         << "[";
      for (const Staircase& st : s.stairs) {
        fs << "{";
        write_pose(fs, st.T_world_stair);
        fs << "steps" << st.steps << "rise_m" << st.rise_m << "tread_m" << st.tread_m << "width_m"
           << st.width_m << "top_depth_m" << st.top_depth_m;
        write_material(fs, st.material);
        fs << "}";
      }
      fs << "]";
    }
    if (!s.spheres.empty()) {
      fs << "spheres"
         << "[";
      for (const Sphere& sp : s.spheres) {
        fs << "{";
        write_vec(fs, "center_m", sp.center_world);
        fs << "radius_m" << sp.radius_m;
        write_material(fs, sp.material);
        fs << "}";
      }
      fs << "]";
    }
    if (!s.plates.empty()) {
      fs << "plates"
         << "[";
      for (const Plate& p : s.plates) {
        fs << "{";
        write_pose(fs, p.T_world_plate);
        fs << "width_m" << p.width_m << "height_m" << p.height_m << "thickness_m" << p.thickness_m
           << "corner_radius_m" << p.corner_radius_m;
        write_material(fs, p.material);
        fs << "}";
      }
      fs << "]";
    }
    if (!s.chessboards.empty()) {
      fs << "chessboards"
         << "[";
      for (const Chessboard& b : s.chessboards) {
        fs << "{";
        write_pose(fs, b.T_world_board);
        fs << "cols" << b.cols << "rows" << b.rows << "square_m" << b.square_m << "margin_m"
           << b.margin_m;
        fs << "}";
      }
      fs << "]";
    }
    text = fs.releaseAndGetString();
  }
  write_file(path, text);
}

RenderedScene render_scene_file(const SceneFile& sf) {
  RenderedScene out;
  out.images = render_stereo(sf.scene, sf.rig, sf.T_world_left, sf.render);
  out.rig = sf.rig;
  if (sf.scene.floor.enabled) out.rig.ground = ground_plane_in_camera(sf.T_world_left);
  out.truth = truth_json(sf.scene, sf.rig, sf.T_world_left);
  out.truth["render"] = {{"supersample", sf.render.supersample},
                         {"noise_sigma", sf.render.noise_sigma},
                         {"blur_sigma_px", sf.render.blur_sigma_px},
                         {"seed", sf.render.seed}};
  return out;
}

RenderedSceneOutputs add_rendered_scene_outputs(OutputFiles& outputs, const fs::path& directory,
                                                const std::string& option) {
  outputs.add_directory(directory, option);
  RenderedSceneOutputs files;
  for (const char* name : {"left.png", "right.png", "rig.yaml", "truth.json"})
    files.paths.push_back(directory / name);
  files.left = &outputs.add(files.paths[0].string(), option, {.format = OutputFormat::image});
  files.right = &outputs.add(files.paths[1].string(), option, {.format = OutputFormat::image});
  files.rig = &outputs.add(files.paths[2].string(), option);
  files.truth = &outputs.add(files.paths[3].string(), option);
  return files;
}

void write_rendered_scene(const RenderedSceneOutputs& files, const RenderedScene& rendered) {
  // Checked before anything is written, so that a rig the rig file cannot hold (validate_rig) is
  // reported against rig.yaml.
  const std::string rig_name = files.paths[2].string();
  const std::string rig_text = rig_file_text(rendered.rig, ".yaml", rig_name);
  files.left->write_image(rendered.images.left);
  files.right->write_image(rendered.images.right);
  files.rig->write(rig_text);
  files.truth->write(rendered.truth.dump(2) + "\n");
}

std::vector<fs::path> write_rendered_scene(const fs::path& directory,
                                           const RenderedScene& rendered) {
  validate_rig(rendered.rig, (directory / "rig.yaml").string());
  OutputFiles outputs;
  const RenderedSceneOutputs files = add_rendered_scene_outputs(outputs, directory);
  write_rendered_scene(files, rendered);
  outputs.commit();
  return files.paths;
}

SceneFile default_scene_file(std::uint64_t seed) {
  SceneFile sf;
  sf.rig = humanoid_head_rig();
  sf.T_world_left = humanoid_head_pose();
  sf.scene = default_stair_scene();
  sf.render = default_render_options(seed);
  return sf;
}

}  // namespace stereoguide::sim
