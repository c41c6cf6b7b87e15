#pragma once
// The simulated world that stands in for the robot's surroundings: analytic primitives that the
// renderer ray-casts. World frame: x forward, y left, z up, floor z = 0 (docs/conventions.md).
// sim depends on camera/geometry/robot only, never on perception, so its truth is independent.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::sim {

enum class Texture {
  solid,    // flat albedo (painted faces: no texture for dense stereo, as in paper A)
  checker,  // squares of side texture_scale_m
  noise,    // smooth value noise at texture_scale_m (floors and walls: stereo needs texture)
};

struct Material {
  Eigen::Vector3d albedo_rgb{0.6, 0.6, 0.6};  // linear [0, 1]
  Texture texture = Texture::solid;
  double texture_scale_m = 0.05;
  double texture_contrast = 0.35;  // relative albedo modulation of checker / noise
};

struct Floor {
  bool enabled = true;
  Material material{.albedo_rgb = {0.55, 0.5, 0.45},
                    .texture = Texture::noise,
                    .texture_scale_m = 0.03,
                    .texture_contrast = 0.5};
};

// An infinite vertical or tilted plane: points p with normal·p = offset_m (normal is unit, facing
// the robot side).
struct Wall {
  Eigen::Vector3d normal_world{-1, 0, 0};
  double offset_m = -8.0;
  Material material{.albedo_rgb = {0.7, 0.7, 0.72},
                    .texture = Texture::noise,
                    .texture_scale_m = 0.08,
                    .texture_contrast = 0.4};
};

// Axis-aligned in its own frame, centred on its origin.
struct Box {
  Eigen::Isometry3d T_world_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m{0.3, 0.3, 0.3};
  Material material;
};

// Stair frame: origin at the middle of the first riser's bottom edge (on the floor), x pointing up
// the stair (away from whoever faces it), y along the edges (left), z up. Step i (0-based) occupies
// x in [i·tread, depth], z in [i·rise, (i+1)·rise], |y| ≤ width/2; the top step extends to
// `top_depth_m` beyond the last riser.
struct Staircase {
  Eigen::Isometry3d T_world_stair = Eigen::Isometry3d::Identity();
  int steps = 2;
  double rise_m = 0.10;
  double tread_m = 0.25;
  double width_m = 0.80;
  double top_depth_m = 0.25;
  Material material{.albedo_rgb = {0.15, 0.65, 0.2},  // green, as in paper A
                    .texture = Texture::solid,
                    .texture_scale_m = 0.05,
                    .texture_contrast = 0.0};
};

struct Sphere {
  Eigen::Vector3d center_world{2, 0, 0.1};
  double radius_m = 0.1;
  Material material{.albedo_rgb = {0.8, 0.08, 0.06},  // red ball (paper A)
                    .texture = Texture::solid,
                    .texture_scale_m = 0.05,
                    .texture_contrast = 0.0};
};

// A checker X-corner (2 × 2 squares of side square_m) printed on a plate's front face, centred on
// `center_m` (plate frame, z = 0): the squares with x − cx and y − cy of the same sign are light.
// A printed saddle point is one 3-D point in every view, unlike a thick plate's silhouette corner,
// whose two cameras see opposite side faces (docs/handeye.md).
struct XCornerMark {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double square_m = 0.006;
  double light_albedo = 0.85, dark_albedo = 0.06;
};

// A thin plate (the floppy disks of METHODS B3): a rectangle width × height in its frame's x-y
// plane, origin at its bottom-left corner, thickness along −z (the front face is z = 0, normal +z),
// corners rounded with corner_radius_m (0 = sharp). `marks` are printed on the front face.
struct Plate {
  Eigen::Isometry3d T_world_plate = Eigen::Isometry3d::Identity();
  double width_m = 0.090;
  double height_m = 0.094;
  double thickness_m = 0.003;
  double corner_radius_m = 0.002;
  Material material{.albedo_rgb = {0.1, 0.1, 0.12},
                    .texture = Texture::solid,
                    .texture_scale_m = 0.05,
                    .texture_contrast = 0.0};
  std::vector<XCornerMark> marks;
};

// A printed chessboard on a thin flat board. Board frame = OpenCV object-point frame: inner corner
// (0, 0) at the origin, x along the `cols` inner corners, y along the `rows`, z into the board, so
// the printed face is z = 0 facing −z. Squares of side square_m; a white margin of margin_m.
struct Chessboard {
  Eigen::Isometry3d T_world_board = Eigen::Isometry3d::Identity();
  int cols = 9;  // inner corners, as OpenCV counts them
  int rows = 6;
  double square_m = 0.025;
  double margin_m = 0.03;
};

struct Lighting {
  Eigen::Vector3d direction_to_light_world = Eigen::Vector3d(-0.4, 0.3, 1.0).normalized();
  double ambient = 0.35;
  double diffuse = 0.65;
};

struct Scene {
  Floor floor;
  std::optional<Wall> wall;
  std::vector<Box> boxes;
  std::vector<Staircase> stairs;
  std::vector<Sphere> spheres;
  std::vector<Plate> plates;
  std::vector<Chessboard> chessboards;
  Lighting lighting;
  Eigen::Vector3d background_rgb{0.55, 0.6, 0.68};  // what a ray that hits nothing sees
};

}  // namespace stereoguide::sim
