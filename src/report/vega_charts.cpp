#include "stereoguide/report/vega_charts.hpp"

#include <algorithm>

namespace stereoguide::report {

namespace {

using nlohmann::json;

json base_spec(const std::string& title) {
  return json{{"$schema", "https://vega.github.io/schema/vega-lite/v5.json"},
              {"title", title},
              {"config", {{"font", "system-ui, sans-serif"}, {"view", {{"stroke", "#dde2ea"}}}}}};
}

// First-seen order, so categories and series appear as the caller listed them, not alphabetically.
template <class Rows, class Key>
json ordered_unique(const Rows& rows, Key key) {
  std::vector<std::string> seen;
  for (const auto& row : rows) {
    const std::string k = key(row);
    if (std::find(seen.begin(), seen.end(), k) == seen.end()) seen.push_back(k);
  }
  return json(seen);
}

}  // namespace

json xy_chart(const std::string& title, const AxisTitles& axes, const std::vector<XYPoint>& points,
              bool connect, bool log_y, int width_px, int height_px) {
  json values = json::array();
  for (const auto& p : points) values.push_back({{"series", p.series}, {"x", p.x}, {"y", p.y}});
  json spec = base_spec(title);
  spec["width"] = width_px;
  spec["height"] = height_px;
  spec["data"] = {{"values", values}};
  if (connect) {
    spec["mark"] = {{"type", "line"}, {"point", true}, {"tooltip", true}};
  } else {
    spec["mark"] = {
        {"type", "point"}, {"filled", true}, {"size", 55}, {"opacity", 0.8}, {"tooltip", true}};
  }
  // A log scale has no zero; Vega-Lite warns when asked to include it.
  const json y_scale = log_y ? json{{"type", "log"}} : json{{"zero", true}};
  spec["encoding"] = {
      {"x",
       {{"field", "x"}, {"type", "quantitative"}, {"title", axes.x}, {"scale", {{"zero", false}}}}},
      {"y", {{"field", "y"}, {"type", "quantitative"}, {"title", axes.y}, {"scale", y_scale}}},
      {"color",
       {{"field", "series"},
        {"type", "nominal"},
        {"title", nullptr},
        {"sort", ordered_unique(points, [](const XYPoint& p) { return p.series; })}}}};
  return spec;
}

json grouped_bar_chart(const std::string& title, const std::string& category_title,
                       const std::string& value_title, const std::vector<BarValue>& values,
                       const std::vector<BarLimit>& limits, int facet_width_px, int height_px) {
  json rows = json::array();
  for (const auto& v : values) {
    rows.push_back({{"kind", "bar"},
                    {"facet", v.facet},
                    {"category", v.category},
                    {"series", v.series},
                    {"value", v.value}});
  }
  // A bound is symmetric: a tick above and one below zero.
  for (const auto& l : limits) {
    for (double sign : {1.0, -1.0}) {
      rows.push_back({{"kind", "limit"},
                      {"facet", l.facet},
                      {"category", l.category},
                      {"series", "bound"},
                      {"value", sign * l.limit}});
    }
  }
  const json categories = ordered_unique(values, [](const BarValue& v) { return v.category; });
  const json series = ordered_unique(values, [](const BarValue& v) { return v.series; });
  const json x = {
      {"field", "category"}, {"type", "nominal"}, {"sort", categories}, {"title", category_title}};
  json bars = {
      {"transform", json::array({{{"filter", "datum.kind === 'bar'"}}})},
      {"mark", {{"type", "bar"}, {"tooltip", true}}},
      {"encoding",
       {{"x", x},
        {"xOffset", {{"field", "series"}, {"sort", series}}},
        {"y", {{"field", "value"}, {"type", "quantitative"}, {"title", value_title}}},
        {"color",
         {{"field", "series"}, {"type", "nominal"}, {"sort", series}, {"title", nullptr}}}}}};
  json layer = json::array({bars});
  if (!limits.empty()) {
    layer.push_back(
        {{"transform", json::array({{{"filter", "datum.kind === 'limit'"}}})},
         {"mark",
          {{"type", "tick"},
           {"color", "#c0392b"},
           {"thickness", 2},
           {"strokeDash", {4, 3}},
           {"tooltip", true}}},
         {"encoding", {{"x", x}, {"y", {{"field", "value"}, {"type", "quantitative"}}}}}});
  }
  json spec = base_spec(title);
  spec["data"] = {{"values", rows}};
  spec["facet"] = {{"column",
                    {{"field", "facet"},
                     {"type", "nominal"},
                     {"title", nullptr},
                     {"sort", ordered_unique(values, [](const BarValue& v) { return v.facet; })}}}};
  spec["spec"] = {{"width", facet_width_px}, {"height", height_px}, {"layer", layer}};
  spec["resolve"] = {{"scale", {{"y", "independent"}}}};
  return spec;
}

}  // namespace stereoguide::report
