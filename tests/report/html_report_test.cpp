#include "stereoguide/report/html_report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "stereoguide/core/error.hpp"
#include "stereoguide/report/vega_charts.hpp"
#include "support/test_support.hpp"

namespace stereoguide::report {
namespace {

Report small_report() {
  Report r;
  r.title = "T <&>";
  r.summary = {{"a", "b"}, {{"x", "ok"}, {"y", "MISSED"}}};
  Panel p;
  p.title = "chart";
  p.chart = Chart{xy_chart("c", {"x", "y"}, {{"s", 1, 2}, {"s", 2, 3}}, true)};
  p.table = Table{{"h"}, {{"</script><b>"}}};
  p.commands = {"stereoguide x --y 'z'"};
  r.sections.push_back({"one", "One", "text", {p, p}});
  return r;
}

TEST(HtmlReport, EscapesTextAndKeepsScriptsIntact) {
  const std::string html = render_html(small_report());
  EXPECT_NE(html.find("<title>T &lt;&amp;&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("&lt;/script&gt;&lt;b&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  // Two charts in section "one", each with its own container and spec.
  EXPECT_NE(html.find("id=\"chart-one-0\""), std::string::npos);
  EXPECT_NE(html.find("id=\"chart-one-1\""), std::string::npos);
  EXPECT_NE(html.find("\"chart-one-1\":{"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"missed\">MISSED</td>"), std::string::npos);
  // Scripts are loaded from beside the page (offline).
  EXPECT_NE(html.find("src=\"vega/vega-lite.min.js\""), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
}

TEST(HtmlReport, ChartJsonCannotCloseTheScriptElement) {
  Report r;
  Panel p;
  p.chart = Chart{xy_chart("</script>", {"x", "y"}, {}, false)};
  r.sections.push_back({"s", "S", "", {p}});
  const std::string html = render_html(r);
  // Only the page's own script elements close; the title inside the spec is written \u003c/script>.
  EXPECT_NE(html.find("\\u003c/script>"), std::string::npos);
  std::size_t closes = 0;
  for (auto pos = html.find("</script>"); pos != std::string::npos;
       pos = html.find("</script>", pos + 1))
    ++closes;
  EXPECT_EQ(closes, 4u);  // vega, vega-lite, vega-embed, the page script
}

TEST(HtmlReport, WritesPageAndLibrariesAndRefusesMissingImages) {
  testing::ScratchDir dir;
  const auto page = write_report(dir.path(), small_report());
  EXPECT_TRUE(std::filesystem::exists(page));
  for (const char* js : {"vega.min.js", "vega-lite.min.js", "vega-embed.min.js"}) {
    const auto path = dir.path() / "vega" / js;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_GT(std::filesystem::file_size(path), 50'000u) << path;  // the real library, not a stub
  }
  std::ifstream in(dir.path() / "vega" / "vega-lite.min.js");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("vegaLite"), std::string::npos);

  Report with_image = small_report();
  with_image.sections[0].panels[0].image = Image{"missing.png", "x"};
  testing::ScratchDir other;
  EXPECT_THROW(write_report(other.path(), with_image), Error);
  EXPECT_FALSE(std::filesystem::exists(other.path() / "index.html"));
}

TEST(Fixed, TypesetsSignsAndNonFinite) {
  EXPECT_EQ(fixed(1.23456, 2), "1.23");
  EXPECT_EQ(fixed(-1.5, 1), "\u22121.5");
  EXPECT_EQ(fixed(-0.0001, 2), "0.00");
  EXPECT_EQ(fixed(NAN, 2), "–");
}

TEST(VegaCharts, GroupedBarsKeepCallerOrderAndSymmetricLimits) {
  const auto spec = grouped_bar_chart("t", "focal", "mm",
                                      {{"X", "45 mm", "max +", 0.2}, {"X", "25 mm", "max +", 0.5}},
                                      {{"X", "45 mm", 0.55}});
  const auto& values = spec["data"]["values"];
  ASSERT_EQ(values.size(), 4u);  // two bars, the limit above and below zero
  EXPECT_DOUBLE_EQ(values[2]["value"].get<double>(), 0.55);
  EXPECT_DOUBLE_EQ(values[3]["value"].get<double>(), -0.55);
  const auto& x = spec["spec"]["layer"][0]["encoding"]["x"];
  EXPECT_EQ(x["sort"], nlohmann::json({"45 mm", "25 mm"}));
}

TEST(VegaCharts, LogScaleOnlyWhenAsked) {
  const auto linear = xy_chart("t", {"x", "y"}, {{"a", 1, 1}}, false);
  const auto log = xy_chart("t", {"x", "y"}, {{"a", 1, 1}}, false, true);
  EXPECT_FALSE(linear["encoding"]["y"]["scale"].contains("type"));
  EXPECT_EQ(log["encoding"]["y"]["scale"]["type"], "log");
}

}  // namespace
}  // namespace stereoguide::report
