#include "stereoguide/obstacles/obstacle_json.hpp"

#include <algorithm>

namespace stereoguide::obstacles {

nlohmann::json off_plane_json(const OffPlaneResult& res) {
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& r : res.regions) {
    // A footprint has a point per image column: ~32 of them describe its shape.
    nlohmann::json fp = nlohmann::json::array();
    const std::size_t step = std::max<std::size_t>(1, r.footprint_left_m.size() / 32);
    for (std::size_t k = 0; k < r.footprint_left_m.size(); k += step) {
      const auto& p = r.footprint_left_m[k];
      fp.push_back({p.x(), p.y(), p.z()});
    }
    regions.push_back(
        {{"bbox_px", {r.bbox_px.x, r.bbox_px.y, r.bbox_px.width, r.bbox_px.height}},
         {"area_px", r.area_px},
         {"footprint_m", fp},
         {"nearest_m", {r.nearest_left_m.x(), r.nearest_left_m.y(), r.nearest_left_m.z()}},
         {"nearest_distance_m", r.nearest_distance_m},
         {"cut_by_image_border", r.cut_by_image_border}});
  }
  return {{"count", res.regions.size()}, {"threshold", res.threshold}, {"regions", regions}};
}

}  // namespace stereoguide::obstacles
