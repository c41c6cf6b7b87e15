#pragma once
// Scene files (docs/scene-format.md): YAML or JSON read with cv::FileStorage. A scene file holds
// the primitives of a Scene, a stereo rig (inline `rig` block with the rig-file keys, or a
// `rig_file` path relative to the scene file), the left camera's pose in the world (`camera`) and
// the render options (`render`). Everything is in SI units, angles in degrees where the key says.
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

struct SceneFile {
  Scene scene;
  StereoRig rig;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  RenderOptions render;
};

// Reads and validates a scene file. Throws stereoguide::Error naming the file and the key
// ("scene.yaml:stairs[0].rise_m") on: unreadable file, missing required key, wrong type or shape,
// non-finite or out-of-range value (sizes > 0, steps ≥ 1, supersample 1–16, unknown texture …),
// and on every rig-file check (validate_rig).
SceneFile read_scene_file(const std::filesystem::path& path);

// Writes a scene file (format from the extension: .yaml/.yml or .json) with the rig inline,
// atomically. read_scene_file(write_scene_file(x)) reproduces x (poses to ~1e-15).
void write_scene_file(const std::filesystem::path& path, const SceneFile& scene_file);

// The embedded default scene (default_scenes.hpp) as a SceneFile: humanoid head rig and pose,
// default stair scene, default render options.
SceneFile default_scene_file(std::uint64_t seed = 0);

// A scene file rendered: both images, the rig as written to rig.yaml (the scene's rig plus, when
// the floor is enabled, the exact ground plane of the camera pose), and truth.json's content.
struct RenderedScene {
  StereoImages images;
  StereoRig rig;
  nlohmann::json truth;
};
RenderedScene render_scene_file(const SceneFile& scene_file);

// The four files of a rendered scene, declared in a command's OutputFiles before the render
// (core/output_files.hpp): `directory` is created if missing (and removed again if the command
// fails), each file is checked (not a directory, not one of the command's inputs) now.
struct RenderedSceneOutputs {
  Output* left = nullptr;
  Output* right = nullptr;
  Output* rig = nullptr;
  Output* truth = nullptr;
  std::vector<std::filesystem::path> paths;  // left.png, right.png, rig.yaml, truth.json
};
RenderedSceneOutputs add_rendered_scene_outputs(OutputFiles& outputs,
                                                const std::filesystem::path& directory,
                                                const std::string& option = "--out");
// Writes the four files into the declared outputs (staged: they appear at outputs.commit()).
void write_rendered_scene(const RenderedSceneOutputs& files, const RenderedScene& rendered);

// Writes left.png, right.png, rig.yaml and truth.json into `directory` (created if missing), all
// or nothing (the two functions above, committed). Returns the paths written.
std::vector<std::filesystem::path> write_rendered_scene(const std::filesystem::path& directory,
                                                        const RenderedScene& rendered);

}  // namespace stereoguide::sim
