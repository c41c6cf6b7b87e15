#pragma once
// Vega-Lite specs for the report's plots (https://vega.github.io/vega-lite/, v5): a few builders
// with the data inline, so each chart is one JSON value beside the table that holds the same rows.
// Field names inside the specs are fixed ("x", "y", "series", …) so callers only pass rows.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::report {

struct XYPoint {
  std::string series;
  double x = 0;
  double y = 0;
};

struct AxisTitles {
  std::string x, y;
};

// Points (and, when `connect`, lines through them in x order) coloured by series.
nlohmann::json xy_chart(const std::string& title, const AxisTitles& axes,
                        const std::vector<XYPoint>& points, bool connect, bool log_y = false,
                        int width_px = 420, int height_px = 260);

// Grouped bars: one group per `category` (x axis, in the given order), one bar per `series`
// within it, faceted into one small chart per `facet` (columns). Optional `limit` marks draw a
// dashed tick per (facet, category) at ±limit — e.g. paper B's one-pixel error bound.
struct BarValue {
  std::string facet;
  std::string category;
  std::string series;
  double value = 0;
};
struct BarLimit {
  std::string facet;
  std::string category;
  double limit = 0;
};
nlohmann::json grouped_bar_chart(const std::string& title, const std::string& category_title,
                                 const std::string& value_title,
                                 const std::vector<BarValue>& values,
                                 const std::vector<BarLimit>& limits = {}, int facet_width_px = 180,
                                 int height_px = 220);

}  // namespace stereoguide::report
