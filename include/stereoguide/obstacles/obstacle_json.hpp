#pragma once
// Off-floor regions as the JSON object `stereoguide obstacles` prints (DESIGN.md "Command line"):
// one function, so the CLI and the Python binding's to_dict() give the same keys and values.
#include <nlohmann/json.hpp>

#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace stereoguide::obstacles {

// Keys: count, threshold, regions (largest first: bbox_px [x, y, w, h], area_px, footprint_m (at
// most ~32 floor points, left camera frame), nearest_m, nearest_distance_m, cut_by_image_border).
nlohmann::json off_plane_json(const OffPlaneResult& result);

}  // namespace stereoguide::obstacles
