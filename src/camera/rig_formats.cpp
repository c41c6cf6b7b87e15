// Format detection for `--rig` (rig_formats.hpp): from the content, never from the name alone.
#include "stereoguide/camera/rig_formats.hpp"

#include <system_error>

#include "camera/file_storage_keys.hpp"
#include "plain_yaml.hpp"
#include "stereoguide/camera/kalibr_camchain.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/ros_camera_info.hpp"
#include "stereoguide/camera/stereo_rectification.hpp"
#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace {

namespace fs = std::filesystem;

// What one file is, from its content.
enum class FileKind {
  stereoguide_rig,     // FileStorage with image size or M1 and R
  opencv_intrinsics,   // FileStorage with M1, no R
  opencv_extrinsics,   // FileStorage with R, no M1
  ros_camera_info,     // plain YAML with camera_matrix
  kalibr_camchain,     // plain YAML with cam0
  file_storage_other,  // FileStorage text none of the above (read_rig_file names what is missing)
};

// OpenCV FileStorage text starts with its YAML directive, an XML declaration or a JSON object;
// anything else is plain YAML, which FileStorage refuses.
bool is_file_storage_text(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  return text.compare(first, 5, "%YAML") == 0 || text[first] == '<' || text[first] == '{';
}

bool regular_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

FileKind classify(const fs::path& path) {
  const std::string file = path.string();
  const std::string text = read_document_text(path);
  if (is_file_storage_text(text)) {
    check_document_bounds(text, file);
    const cv::FileStorage storage = parse_file_storage(text, file);
    const bool size =
        detail::has_key(storage, "image_width") || detail::has_key(storage, "image_height");
    const bool M1 = detail::has_key(storage, "M1"), R = detail::has_key(storage, "R"),
               T = detail::has_key(storage, "T");
    // stereo_calib writes no image size; stereoguide's export adds one, and then the extrinsics
    // file beside it says which this is (a rig file that lost its R stays a rig file, whose
    // reader names the missing key).
    if (M1 && !R && !T &&
        (!size || regular_file(detail::sibling(path, "intrinsics", "extrinsics"))))
      return FileKind::opencv_intrinsics;
    if (!M1 && R && !size) return FileKind::opencv_extrinsics;
    if (size || (M1 && R)) return FileKind::stereoguide_rig;
    return FileKind::file_storage_other;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Error("empty file", file);
  const YAML::Node root = plain_yaml::parse(text, file);
  const bool ros = plain_yaml::has(root, "camera_matrix");
  const bool kalibr = plain_yaml::has(root, "cam0");
  if (ros && kalibr)
    throw Error(
        "ambiguous rig file: it has both camera_matrix (ROS camera_info) and cam0 (Kalibr); " +
            accepted_rig_formats(),
        file);
  if (ros) return FileKind::ros_camera_info;
  if (kalibr) return FileKind::kalibr_camchain;
  if (plain_yaml::has(root, "M1") || plain_yaml::has(root, "R")) {
    // A stereoguide/OpenCV file without its header: read_rig_file says what is wrong with it.
    return FileKind::file_storage_other;
  }
  throw Error("unknown rig format (no M1/R, camera_matrix or cam0 key); " + accepted_rig_formats(),
              file);
}

RigSource pair_of(const fs::path& a, const fs::path& b, const std::string& spec) {
  const FileKind ka = classify(a), kb = classify(b);
  if (ka == FileKind::ros_camera_info && kb == FileKind::ros_camera_info)
    return {RigFormat::ros_camera_info, {a, b}};
  if (ka == FileKind::opencv_intrinsics && kb == FileKind::opencv_extrinsics)
    return {RigFormat::opencv_stereo_calib, {a, b}};
  if (ka == FileKind::opencv_extrinsics && kb == FileKind::opencv_intrinsics)
    return {RigFormat::opencv_stereo_calib, {b, a}};
  throw Error(
      "two files must be a ROS camera_info pair (left.yaml,right.yaml) or OpenCV "
      "stereo_calib's intrinsics.yml,extrinsics.yml; " +
          accepted_rig_formats(),
      spec);
}

RigSource folder_source(const fs::path& folder, const std::string& spec) {
  const auto exists = [&](const char* name) {
    std::error_code ec;
    return fs::is_regular_file(folder / name, ec);
  };
  const bool opencv = exists("intrinsics.yml") && exists("extrinsics.yml");
  const bool ros = exists("left.yaml") && exists("right.yaml");
  if (opencv && ros)
    throw Error(
        "ambiguous rig folder: it holds both intrinsics.yml + extrinsics.yml and "
        "left.yaml + right.yaml; name the files (A,B)",
        spec);
  if (opencv) return pair_of(folder / "intrinsics.yml", folder / "extrinsics.yml", spec);
  if (ros) return pair_of(folder / "left.yaml", folder / "right.yaml", spec);
  throw Error(
      "a rig folder must hold intrinsics.yml + extrinsics.yml (OpenCV stereo_calib) or "
      "left.yaml + right.yaml (ROS camera_info); " +
          accepted_rig_formats(),
      spec);
}

}  // namespace

const char* to_string(RigFormat format) {
  switch (format) {
    case RigFormat::stereoguide:
      return "stereoguide";
    case RigFormat::opencv_stereo_calib:
      return "opencv";
    case RigFormat::ros_camera_info:
      return "ros";
    case RigFormat::kalibr_camchain:
      return "kalibr";
  }
  return "?";
}

std::string accepted_rig_formats() {
  return "accepted: a stereoguide rig file (docs/rig-file.md); OpenCV stereo_calib's "
         "intrinsics.yml + extrinsics.yml (one of them, A,B or their folder); a ROS camera_info "
         "pair (left.yaml,right.yaml or their folder); a Kalibr camchain (cam0, cam1)";
}

RigSource locate_rig(const std::string& spec) {
  if (spec.empty()) throw Error("empty rig path; " + accepted_rig_formats(), "--rig");
  const auto comma = spec.find(',');
  if (comma != std::string::npos) {
    const std::string a = spec.substr(0, comma), b = spec.substr(comma + 1);
    if (a.empty() || b.empty() || b.find(',') != std::string::npos)
      throw Error("a pair of rig files is A,B (two paths, one comma)", spec);
    return pair_of(a, b, spec);
  }
  const fs::path path(spec);
  std::error_code ec;
  if (fs::is_directory(path, ec)) return folder_source(path, spec);
  switch (classify(path)) {
    case FileKind::ros_camera_info:
      throw Error(
          "a ROS camera_info file describes one camera: pass the pair as "
          "left.yaml,right.yaml or the folder holding left.yaml and right.yaml",
          spec);
    case FileKind::kalibr_camchain:
      return {RigFormat::kalibr_camchain, {path}};
    case FileKind::opencv_intrinsics: {
      const fs::path extrinsics = detail::sibling(path, "intrinsics", "extrinsics");
      if (!regular_file(extrinsics))
        return {RigFormat::opencv_stereo_calib, {path}};  // read_rig_file says what is missing
      return pair_of(path, extrinsics, spec);
    }
    case FileKind::opencv_extrinsics: {
      const fs::path intrinsics = detail::sibling(path, "extrinsics", "intrinsics");
      if (!regular_file(intrinsics)) return {RigFormat::opencv_stereo_calib, {path}};
      return pair_of(intrinsics, path, spec);
    }
    case FileKind::stereoguide_rig:
    case FileKind::file_storage_other:
      break;
  }
  return {RigFormat::stereoguide, {path}};
}

StereoRig load_rig(const std::string& spec) {
  const RigSource source = locate_rig(spec);
  switch (source.format) {
    case RigFormat::ros_camera_info:
      return read_ros_camera_info_pair(source.files[0], source.files[1]);
    case RigFormat::kalibr_camchain:
      return read_kalibr_camchain(source.files[0]);
    case RigFormat::opencv_stereo_calib:
      if (source.files.size() == 2)
        return read_opencv_stereo_calib(source.files[0], source.files[1]);
      return read_rig_file(source.files[0]);
    case RigFormat::stereoguide:
      break;
  }
  return read_rig_file(source.files[0]);
}

std::vector<RigExportFile> rig_export_files(const StereoRig& rig, RigFormat format,
                                            const std::string& where) {
  switch (format) {
    case RigFormat::ros_camera_info: {
      const RosCameraInfoTexts ros = ros_camera_info_texts(rig, where);
      return {{"left.yaml", ros.left}, {"right.yaml", ros.right}};
    }
    case RigFormat::kalibr_camchain:
      return {{"", kalibr_camchain_text(rig, where)}};
    case RigFormat::opencv_stereo_calib: {
      validate_rig(rig, where);
      const StereoRectification r =
          rig.rectification ? *rig.rectification : rectify_stereo_rig(rig, {}, where);
      const OpenCvStereoCalibTexts texts = opencv_stereo_calib_texts(rig, r, where);
      return {{"intrinsics.yml", texts.intrinsics}, {"extrinsics.yml", texts.extrinsics}};
    }
    case RigFormat::stereoguide:
      break;
  }
  return {{"", rig_file_text(rig, ".yaml", where)}};
}

}  // namespace stereoguide
