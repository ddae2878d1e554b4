#pragma once
/// \file io/html_report.hpp
/// report.html: a study's or an analysis's report.md rendered as one self-contained web page
/// (issue 26). The Markdown is the content, written by one writer; the page is a second rendering
/// of it, so every section a report gains appears in both. The page adds what Markdown cannot
/// carry: figures drawn as inline SVG (ReportFigure, placed at the end of the section they
/// belong to), tables sortable by any column, and a table of contents. It loads nothing (no
/// scripts, fonts or images from elsewhere), so the file alone can be sent and opened offline.
///
/// The Markdown understood is what the report writers use: ATX headings, paragraphs, `-`/`*`
/// and numbered lists (with indented continuation lines), pipe tables with an alignment row,
/// fenced code blocks, and inline `code`, **strong**, *emphasis* and `[links](url)`. Anything
/// else is kept as text (escaped), never dropped.

#include <string>
#include <vector>

namespace wristlab {

/// One data series of a plot.
struct PlotSeries {
  enum class Style { kLine, kDashed, kPoints };
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite pairs are left out
  Style style = Style::kLine;
};

/// A line plot with axes, ticks and a legend.
struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  double x_step = 0.0;  ///< spacing of the x ticks (60 for angles in degrees); 0: chosen from the data
};

/// The plot as an <svg> element (with a viewBox, so it scales with the page; no size of its
/// own beyond it). Axes span the finite data, rounded to ticks.
std::string svg_plot(const Plot& plot);

/// A figure of the page: the plot with a caption, placed at the end of the first section whose
/// heading text starts with `section` (at the end of the page when none does, or when empty).
struct ReportFigure {
  std::string section;
  std::string caption;
  Plot plot;
};

/// Markdown to an HTML fragment (the body's content), headings with ids for the table of
/// contents.
std::string markdown_to_html(const std::string& markdown);

/// The whole page: `markdown` rendered, `figures` placed, the style and the sorting script
/// inline. The title is the first heading's text.
std::string report_html(const std::string& markdown, const std::vector<ReportFigure>& figures = {});

/// The name of the page beside report.md.
inline constexpr const char* kReportHtmlFile = "report.html";

}  // namespace wristlab
