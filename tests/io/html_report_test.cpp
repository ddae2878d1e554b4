// report.html's rendering of report.md: each Markdown construct the report writers use becomes
// its HTML element with the text intact and escaped, tables become sortable tables with the
// alignment of their separator row, figures land in the section they name, and the page fetches
// nothing (no src= or href= to another file or host). The browser test (tests/browser/) checks
// the same page in Chromium.
#include "wristlab/io/html_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace wristlab {
namespace {

std::size_t html_count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++n;
  return n;
}

TEST(HtmlReport, HeadingsParagraphsListsAndInlineMarks) {
  const std::string html = markdown_to_html(
      "# Study `x`\n\nOne line\ncontinued <here> & there.\n\n- first `a|b`\n  continued\n- **bold** and *em*\n\n"
      "1. one\n2. two\n\n## Results: base\n\nfactor * SD stays text; [docs](docs/study.md).\n");
  EXPECT_NE(html.find("<h1 id=\"study-x\">Study <code>x</code></h1>"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>One line continued &lt;here&gt; &amp; there.</p>"), std::string::npos) << html;
  EXPECT_NE(html.find("<li>first <code>a|b</code> continued</li>"), std::string::npos) << html;
  EXPECT_NE(html.find("<li><strong>bold</strong> and <em>em</em></li>"), std::string::npos) << html;
  EXPECT_NE(html.find("<ol>\n<li>one</li>\n<li>two</li>\n</ol>"), std::string::npos) << html;
  EXPECT_NE(html.find("<h2 id=\"results-base\">"), std::string::npos) << html;
  EXPECT_NE(html.find("factor * SD stays text; <a href=\"docs/study.md\">docs</a>."), std::string::npos) << html;
}

TEST(HtmlReport, TablesKeepEveryCellAndTheirAlignment) {
  const std::string html = markdown_to_html(
      "| Hypothesis | A [deg] | note |\n|---|--:|:-:|\n| `a|b` | 1.5 | x |\n| `c` | -0.25 |  |\n");
  EXPECT_EQ(html_count(html, "<table class=\"sortable\">"), 1u);
  EXPECT_EQ(html_count(html, "<th "), 3u);
  EXPECT_EQ(html_count(html, "<tr>"), 3u);  // the header row and two body rows
  // The pipe inside `code` is part of the cell, not a column boundary.
  EXPECT_NE(html.find("<td><code>a|b</code></td><td class=\"a-right\">1.5</td><td class=\"a-center\">x</td>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"a-right\">-0.25</td><td class=\"a-center\"></td>"), std::string::npos) << html;
}

TEST(HtmlReport, FiguresGoToTheEndOfTheirSectionAndThePageIsSelfContained) {
  ReportFigure f;
  f.section = "Results:";
  f.caption = "the caption";
  f.plot.title = "curve";
  f.plot.series.push_back({"line", {0.0, 1.0}, {0.0, 2.0}, PlotSeries::Style::kLine});
  const std::string page =
      report_html("# T\n\n## Experiment\n\ntext\n\n## Results: base\n\n| a |\n|---|\n| 1 |\n\n### Sub\n\nmore\n\n## Other\n\nend\n",
                  {f});
  const std::size_t results = page.find("<h2 id=\"results-base\">"), figure = page.find("<figure>"),
                    sub = page.find("<h3 id=\"sub\">"), other = page.find("<h2 id=\"other\">");
  ASSERT_NE(figure, std::string::npos);
  // After the section's own subsections, before the next section of its level.
  EXPECT_LT(results, figure);
  EXPECT_LT(sub, figure);
  EXPECT_LT(figure, other);
  EXPECT_NE(page.find("<title>T</title>"), std::string::npos);
  // Contents: one link per second-level section.
  EXPECT_NE(page.find("<a href=\"#experiment\">"), std::string::npos);
  EXPECT_NE(page.find("<a href=\"#other\">"), std::string::npos);
  // Nothing loaded from elsewhere: no src= at all, and the only href= are anchors, the data:
  // icon (which stops the browser asking for favicon.ico) and the SVG namespace (not a fetch).
  EXPECT_EQ(page.find(" src="), std::string::npos);
  // (No std::regex: GCC 12 warns falsely in its code at -O1, the sanitizer build's level.)
  for (std::size_t k = page.find("href=\""); k != std::string::npos; k = page.find("href=\"", k + 1)) {
    const std::size_t begin = k + 6, end = page.find('"', begin);
    const std::string target = page.substr(begin, end - begin);
    EXPECT_TRUE(target.rfind("#", 0) == 0 || target == "data:,") << target;
  }
}

TEST(HtmlReport, PlotMapsDataOntoTheFrameLinearly) {
  Plot p;
  p.title = "t";
  // x over [0, 6] and y over [0, 3] are already on ticks of 1 and 0.5, so the axes are exactly
  // those ranges: the frame is x in [64, 624] and y in [36, 348] (viewBox 640 x 400 less the
  // margins), and (3, 1.5) maps to its centre (344, 192).
  p.series.push_back({"pts", {0.0, 3.0, 6.0}, {0.0, 1.5, 3.0}, PlotSeries::Style::kPoints});
  const std::string svg = svg_plot(p);
  EXPECT_NE(svg.find("viewBox=\"0 0 640 400\""), std::string::npos);
  EXPECT_NE(svg.find("<circle cx=\"64\" cy=\"348\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<circle cx=\"344\" cy=\"192\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<circle cx=\"624\" cy=\"36\""), std::string::npos) << svg;
  // A non-finite point is left out, not drawn at NaN.
  p.series[0].y[1] = std::nan("");
  EXPECT_EQ(html_count(svg_plot(p), "<circle cx="), 3u);  // two points and the legend's marker
  EXPECT_EQ(svg_plot(p).find("nan"), std::string::npos);
  // A given x spacing: ticks at 0, 60, ..., 360 for angles over [0, 355].
  Plot angles;
  angles.x_step = 60.0;
  angles.series.push_back({"a", {0.0, 355.0}, {0.0, 1.0}, PlotSeries::Style::kLine});
  const std::string a = svg_plot(angles);
  EXPECT_NE(a.find(">360</text>"), std::string::npos);
  EXPECT_EQ(a.find(">400</text>"), std::string::npos);
  EXPECT_EQ(html_count(a, "text-anchor=\"middle\">") - 3, 7u);  // 0..360 by 60, less title and labels
}

}  // namespace
}  // namespace wristlab
