#pragma once
// Kalibr's camchain YAML (ethz-asl/kalibr, `kalibr_calibrate_cameras` output camchain-*.yaml;
// written by kalibr_common/ConfigReader.py CameraChainParameters, documented on the Kalibr wiki
// "YAML formats"):
//
//   cam0:
//     camera_model: pinhole
//     intrinsics: [fu, fv, pu, pv]
//     distortion_model: radtan
//     distortion_coeffs: [k1, k2, r1, r2]
//     resolution: [width, height]
//     rostopic: /cam0/image_raw
//   cam1:
//     T_cn_cnm1:              4x4: maps cam0 coordinates into cam1 (X_cam1 = T · X_cam0)
//     - [r, r, r, t]
//     ...
//
// cam0 is the left (reference) camera and T_cn_cnm1 of cam1 is exactly the rig's (R, T), in
// metres. Kalibr's radtan is OpenCV's (k1, k2, p1, p2); its pinhole projection uses OpenCV's
// pixel convention. Models stereoguide cannot represent (camera_model omni, ds, eucm;
// distortion_model equidistant, fov) are refused by name. The ground plane goes in cam0's side
// key `stereoguide_ground_plane: [nx, ny, nz, d]`, which Kalibr's reader ignores.
#include <filesystem>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

// Throws Error naming the file and key path (cam1.T_cn_cnm1) for a missing key, a wrong length,
// an unsupported model, a T_cn_cnm1 whose last row is not 0 0 0 1, and what validate_rig() refuses.
StereoRig read_kalibr_camchain(const std::filesystem::path& path);
StereoRig parse_kalibr_camchain(const std::string& text, const std::string& file);

// True when the parsed YAML text has a cam0 key.
bool looks_like_kalibr_camchain(const std::string& text, const std::string& file);

// The camchain text of `rig`. Kalibr's radtan has four coefficients: a rig with a non-zero k3
// (or k4..k6) is refused (Error, where: `where`, key D1/D2) rather than truncated; so is a rig
// without image size.
std::string kalibr_camchain_text(const StereoRig& rig, const std::string& where);

}  // namespace stereoguide
