#pragma once
// The demo report (issue 8): a small document model and its HTML. A report is a list of sections;
// a section is a list of panels; a panel puts one picture (a Vega-Lite chart or an image file)
// beside the numbers it shows (a table) and the command that reproduces them. The page loads the
// vendored Vega libraries from files written beside index.html (third_party/vega), so it opens
// offline, and it records in the DOM whether every chart rendered and every image loaded
// (body[data-report-status] = "ok" | "error", #report-errors), which the browser test reads.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::report {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Chart {
  nlohmann::json vega_lite;  // a complete Vega-Lite spec (data inline)
};

struct Image {
  std::string file;  // relative to the report directory
  std::string alt;
};

struct Panel {
  std::string title;
  std::string text;  // a sentence or two: what it shows, how to read it
  std::optional<Chart> chart;
  std::optional<Image> image;
  std::optional<Table> table;
  std::vector<std::string> commands;  // shell commands that reproduce the panel
};

struct Section {
  std::string id;  // HTML anchor, [a-z0-9-]
  std::string title;
  std::string text;
  std::vector<Panel> panels;
};

struct Report {
  std::string title;
  std::string subtitle;
  Table summary;  // headline numbers, first thing on the page
  std::vector<Section> sections;
};

// The page; charts get ids chart-<section>-<n>.
std::string render_html(const Report& report);

// Writes DIR/index.html and DIR/vega/{vega,vega-lite,vega-embed}.min.js, each atomically, the
// page last, so a reader never opens a page whose scripts are missing. Images referenced by
// panels must already be in DIR (Error naming the missing file otherwise).
std::filesystem::path write_report(const std::filesystem::path& directory, const Report& report);

// HTML text escaping (&, <, >, ", ').
std::string escape_html(const std::string& text);

// Number formatting for tables: fixed decimals, "−" for negatives as typeset minus, "–" for NaN.
std::string fixed(double value, int decimals);

}  // namespace stereoguide::report
