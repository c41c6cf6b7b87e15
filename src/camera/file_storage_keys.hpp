#pragma once
// Internal to camera: what the rig readers ask of an opened cv::FileStorage and its neighbours.
#include <filesystem>
#include <opencv2/core/persistence.hpp>
#include <string>

namespace stereoguide::detail {

// Whether the file's top-level map has `key`. A top level that is not a map (a scalar, a list)
// has no keys: FileStorage's operator[] would throw cv::Exception there (found by fuzzing).
inline bool has_key(const cv::FileStorage& storage, const std::string& key) {
  if (!storage.root().isMap()) return false;
  const cv::FileNode node = storage[key];
  return !node.empty() && !node.isNone();
}

// stereo_calib's other file beside `path`: "intrinsics" <-> "extrinsics" in the name (also
// left_intrinsics.yml <-> left_extrinsics.yml), else extrinsics.yml / intrinsics.yml in the folder.
inline std::filesystem::path sibling(const std::filesystem::path& path, const std::string& from,
                                     const std::string& to) {
  std::string name = path.filename().string();
  const auto pos = name.find(from);
  if (pos != std::string::npos) {
    name.replace(pos, from.size(), to);
  } else {
    name = to + ".yml";
  }
  return path.parent_path() / name;
}

}  // namespace stereoguide::detail
