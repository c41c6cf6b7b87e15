#include "stereoguide/report/html_report.hpp"

#include <cmath>
#include <cstdio>

#include "report/vega_assets.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::report {

namespace {

constexpr const char* kStyle = R"css(
:root { --ink: #1d2330; --muted: #5b6475; --line: #dde2ea; --accent: #2f6fdf; --bg: #f6f8fb; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: var(--ink); background: var(--bg); }
header { background: #16213a; color: #fff; padding: 28px 40px 22px; }
header h1 { margin: 0 0 4px; font-size: 26px; }
header p { margin: 0; color: #c9d3e8; }
nav { padding: 8px 40px; background: #fff; border-bottom: 1px solid var(--line); position: sticky; top: 0; z-index: 2; }
nav a { margin-right: 18px; color: var(--accent); text-decoration: none; font-weight: 600; }
main { padding: 10px 40px 40px; max-width: 1500px; }
section { margin-top: 28px; }
section > h2 { margin: 0 0 4px; font-size: 21px; border-bottom: 2px solid var(--accent); display: inline-block; }
section > p { color: var(--muted); margin: 6px 0 12px; max-width: 1100px; }
.panel { background: #fff; border: 1px solid var(--line); border-radius: 8px; padding: 16px 18px; margin: 14px 0; }
.panel h3 { margin: 0 0 4px; font-size: 16px; }
.panel > p { margin: 0 0 10px; color: var(--muted); max-width: 1100px; }
.panel-body { display: flex; flex-wrap: wrap; gap: 22px; align-items: flex-start; }
.visual { flex: 0 1 auto; max-width: 100%; }
.visual img { max-width: 720px; width: 100%; border: 1px solid var(--line); border-radius: 4px; display: block; }
.numbers { flex: 1 1 360px; min-width: 320px; }
table { border-collapse: collapse; font-size: 13.5px; font-variant-numeric: tabular-nums; margin-bottom: 10px; }
th, td { border-bottom: 1px solid var(--line); padding: 4px 10px; text-align: right; white-space: nowrap; }
th:first-child, td:first-child { text-align: left; }
th { background: #eef2f8; font-weight: 600; }
.summary table { font-size: 14.5px; }
.summary th, .summary td { text-align: left; white-space: normal; }
td.missed { color: #b3261e; font-weight: 600; }
td.ok { color: #1e7a34; font-weight: 600; }
pre { background: #0f1626; color: #d7e3ff; padding: 8px 12px; border-radius: 6px; overflow-x: auto; font-size: 12.5px; margin: 4px 0; }
#report-errors { background: #ffe8e6; color: #8a1c10; border: 1px solid #f3b6ae; padding: 10px 14px; border-radius: 6px; white-space: pre-wrap; }
footer { color: var(--muted); padding: 0 40px 30px; font-size: 13px; }
)css";

// Runs after load: every chart through vega-embed (SVG), then checks every image, and records
// the outcome in the DOM for people (#report-errors) and for the browser test (data-* on body).
constexpr const char* kScript = R"js(
const reportErrors = [];
// Console errors count as failures too (the browser test reads them back from the DOM).
const consoleError = console.error.bind(console);
console.error = function (...args) { reportErrors.push('console.error: ' + args.join(' ')); consoleError(...args); };
window.addEventListener('error', function (event) {
  const t = event.target;
  if (t && t.tagName === 'IMG') reportErrors.push('image failed to load: ' + t.getAttribute('src'));
  else reportErrors.push('script error: ' + (event.message || event));
}, true);
async function renderReport() {
  let rendered = 0;
  const ids = Object.keys(reportCharts);
  if (typeof vegaEmbed !== 'function') {
    reportErrors.push('vega-embed did not load (vega/*.min.js missing?)');
  } else {
    for (const id of ids) {
      try {
        await vegaEmbed('#' + id, reportCharts[id], {actions: false, renderer: 'svg'});
        if (document.querySelector('#' + id + ' svg')) rendered++;
        else reportErrors.push('chart ' + id + ' produced no SVG');
      } catch (e) {
        reportErrors.push('chart ' + id + ': ' + e);
      }
    }
  }
  for (const img of document.images) {
    if (!(img.complete && img.naturalWidth > 0)) reportErrors.push('image not loaded: ' + img.getAttribute('src'));
  }
  const body = document.body;
  body.dataset.chartsTotal = ids.length;
  body.dataset.chartsRendered = rendered;
  body.dataset.imagesTotal = document.images.length;
  const box = document.getElementById('report-errors');
  if (reportErrors.length) { box.textContent = reportErrors.join('\n'); box.hidden = false; }
  body.dataset.reportStatus = reportErrors.length ? 'error' : 'ok';
}
window.addEventListener('load', renderReport);
)js";

void append_table(std::string& html, const Table& table) {
  html += "<table>\n<thead><tr>";
  for (const auto& h : table.header) {
    html += "<th>";
    html += escape_html(h);
    html += "</th>";
  }
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    html += "<tr>";
    for (const auto& cell : row) {
      // Verdict cells of the summary are coloured so a missed target stands out.
      html += cell == "ok"       ? "<td class=\"ok\">"
              : cell == "MISSED" ? "<td class=\"missed\">"
                                 : "<td>";
      html += escape_html(cell);
      html += "</td>";
    }
    html += "</tr>\n";
  }
  html += "</tbody></table>\n";
}

// JSON inside <script>: "</script" would end the element and "<!--" changes how the parser reads
// it. '<' only occurs inside JSON strings, where the escape \u003c means the same character.
std::string script_safe_json(const nlohmann::json& value) {
  const std::string text = value.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

// Section ids become HTML ids and CSS selectors in the page script: keep them to [a-z0-9-].
std::string safe_id(const std::string& id) {
  std::string out;
  for (char c : id) out += ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-') ? c : '-';
  return out.empty() ? "section" : out;
}

}  // namespace

std::string escape_html(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  // "-0.00" is noise, not a sign.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  if (s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

std::string render_html(const Report& report) {
  std::string html;
  nlohmann::json charts = nlohmann::json::object();
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>";
  html += escape_html(report.title);
  html += "</title>\n<style>";
  html += kStyle;
  html += "</style>\n";
  html +=
      "<script src=\"vega/vega.min.js\"></script>\n<script "
      "src=\"vega/vega-lite.min.js\"></script>\n";
  html +=
      "<script src=\"vega/vega-embed.min.js\"></script>\n</head>\n<body "
      "data-report-status=\"pending\">\n";
  html += "<header><h1>";
  html += escape_html(report.title);
  html += "</h1><p>";
  html += escape_html(report.subtitle);
  html += "</p></header>\n<nav>";
  for (const auto& section : report.sections) {
    html += "<a href=\"#";
    html += safe_id(section.id);
    html += "\">";
    html += escape_html(section.title);
    html += "</a>";
  }
  html += "</nav>\n<main>\n<pre id=\"report-errors\" hidden></pre>\n";
  if (!report.summary.rows.empty()) {
    html += "<section class=\"summary\" id=\"summary\"><h2>Summary</h2>\n";
    append_table(html, report.summary);
    html += "</section>\n";
  }
  for (const auto& section : report.sections) {
    html += "<section id=\"";
    html += safe_id(section.id);
    html += "\"><h2>";
    html += escape_html(section.title);
    html += "</h2>\n";
    if (!section.text.empty()) {
      html += "<p>";
      html += escape_html(section.text);
      html += "</p>\n";
    }
    int chart_index = 0;
    for (const auto& panel : section.panels) {
      html += "<div class=\"panel\">";
      if (!panel.title.empty()) {
        html += "<h3>";
        html += escape_html(panel.title);
        html += "</h3>";
      }
      if (!panel.text.empty()) {
        html += "<p>";
        html += escape_html(panel.text);
        html += "</p>";
      }
      html += "\n<div class=\"panel-body\">\n";
      if (panel.chart || panel.image) {
        html += "<div class=\"visual\">";
        if (panel.chart) {
          std::string id = "chart-";
          id += safe_id(section.id);
          id += '-';
          id += std::to_string(chart_index++);
          charts[id] = panel.chart->vega_lite;
          html += "<div class=\"chart\" id=\"";
          html += id;
          html += "\"></div>";
        }
        if (panel.image) {
          html += "<img src=\"";
          html += escape_html(panel.image->file);
          html += "\" alt=\"";
          html += escape_html(panel.image->alt);
          html += "\">";
        }
        html += "</div>\n";
      }
      if (panel.table || !panel.commands.empty()) {
        html += "<div class=\"numbers\">\n";
        if (panel.table) append_table(html, *panel.table);
        for (const auto& command : panel.commands) {
          html += "<pre><code>";
          html += escape_html(command);
          html += "</code></pre>\n";
        }
        html += "</div>\n";
      }
      html += "</div></div>\n";
    }
    html += "</section>\n";
  }
  html +=
      "</main>\n<footer>Plots: Vega-Lite (vendored in vega/, BSD-3-Clause). Every number on this "
      "page was "
      "measured by the run that wrote it; the commands beside each panel reproduce it.</footer>\n";
  html += "<script>\nconst reportCharts = ";
  html += script_safe_json(charts);
  html += ";\n";
  html += kScript;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

std::filesystem::path write_report(const std::filesystem::path& directory, const Report& report) {
  for (const auto& section : report.sections) {
    for (const auto& panel : section.panels) {
      if (panel.image && !std::filesystem::exists(directory / panel.image->file)) {
        throw Error("report image missing", (directory / panel.image->file).string());
      }
    }
  }
  std::filesystem::create_directories(directory / "vega");
  write_text_atomically(directory / "vega" / "vega.min.js", assets::vega_min_js());
  write_text_atomically(directory / "vega" / "vega-lite.min.js", assets::vega_lite_min_js());
  write_text_atomically(directory / "vega" / "vega-embed.min.js", assets::vega_embed_min_js());
  const auto page = directory / "index.html";
  write_text_atomically(page, render_html(report));
  return page;
}

}  // namespace stereoguide::report
