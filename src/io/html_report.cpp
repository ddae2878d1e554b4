#include "wristlab/io/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "wristlab/common/text.hpp"

namespace wristlab {

namespace {

std::string escape_html(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// The closing delimiter of an inline span opened at `open` (its length `n`), or npos: the
// span's first and last characters are not spaces.
std::size_t closing(const std::string& s, std::size_t open, const std::string& delim) {
  const std::size_t start = open + delim.size();
  if (start >= s.size() || s[start] == ' ') return std::string::npos;
  for (std::size_t k = s.find(delim, start); k != std::string::npos; k = s.find(delim, k + 1))
    if (k > start && s[k - 1] != ' ') return k;
  return std::string::npos;
}

// Inline Markdown: `code`, **strong**, *emphasis*, [text](url); everything else escaped.
std::string inline_html(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const char ch = s[i];
    if (ch == '\\' && i + 1 < s.size() && std::string("\\`*_[]|#").find(s[i + 1]) != std::string::npos) {
      out += escape_html(std::string(1, s[i + 1]));
      i += 2;
      continue;
    }
    if (ch == '`') {
      const std::size_t e = s.find('`', i + 1);
      if (e != std::string::npos) {
        out += "<code>" + escape_html(s.substr(i + 1, e - i - 1)) + "</code>";
        i = e + 1;
        continue;
      }
    }
    if (ch == '*' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t e = closing(s, i, "**");
      if (e != std::string::npos) {
        out += "<strong>" + inline_html(s.substr(i + 2, e - i - 2)) + "</strong>";
        i = e + 2;
        continue;
      }
    }
    if (ch == '*') {
      const std::size_t e = closing(s, i, "*");
      if (e != std::string::npos) {
        out += "<em>" + inline_html(s.substr(i + 1, e - i - 1)) + "</em>";
        i = e + 1;
        continue;
      }
    }
    if (ch == '[') {
      const std::size_t close = s.find("](", i);
      const std::size_t end = close == std::string::npos ? close : s.find(')', close + 2);
      if (end != std::string::npos && s.find('[', i + 1) > close) {
        out += "<a href=\"" + escape_html(s.substr(close + 2, end - close - 2)) + "\">" +
               inline_html(s.substr(i + 1, close - i - 1)) + "</a>";
        i = end + 1;
        continue;
      }
    }
    out += escape_html(std::string(1, ch));
    ++i;
  }
  return out;
}

// The cells of a table row: split at '|' outside `code` and not escaped.
std::vector<std::string> table_cells(const std::string& line) {
  std::string t = trim_blanks(line);
  if (!t.empty() && t.front() == '|') t.erase(0, 1);
  if (!t.empty() && t.back() == '|' && (t.size() < 2 || t[t.size() - 2] != '\\')) t.pop_back();
  std::vector<std::string> cells;
  std::string cell;
  bool code = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\\' && i + 1 < t.size() && t[i + 1] == '|') {
      cell += "\\|";
      ++i;
    } else if (t[i] == '`') {
      code = !code;
      cell += '`';
    } else if (t[i] == '|' && !code) {
      cells.push_back(trim_blanks(cell));
      cell.clear();
    } else {
      cell += t[i];
    }
  }
  cells.push_back(trim_blanks(cell));
  return cells;
}

bool is_table_separator(const std::string& line) {
  const std::string t = trim_blanks(line);
  if (t.empty() || t.find('-') == std::string::npos) return false;
  return std::all_of(t.begin(), t.end(), [](char c) { return c == '|' || c == '-' || c == ':' || c == ' '; });
}

bool is_table_row(const std::string& line) { return starts_with(trim_blanks(line), "|"); }

// The list marker's length ("- ", "* ", "12. "), or 0 when the line is no list item.
std::size_t list_marker(const std::string& line, bool& ordered) {
  if (starts_with(line, "- ") || starts_with(line, "* ")) {
    ordered = false;
    return 2;
  }
  std::size_t k = 0;
  while (k < line.size() && std::isdigit(static_cast<unsigned char>(line[k]))) ++k;
  if (k > 0 && k + 1 < line.size() && line[k] == '.' && line[k + 1] == ' ') {
    ordered = true;
    return k + 2;
  }
  return 0;
}

int heading_level(const std::string& line) {
  int n = 0;
  while (n < static_cast<int>(line.size()) && line[static_cast<std::size_t>(n)] == '#') ++n;
  return (n >= 1 && n <= 6 && static_cast<std::size_t>(n) < line.size() && line[static_cast<std::size_t>(n)] == ' ') ? n : 0;
}

// Text without Markdown's inline marks, for ids and titles.
std::string plain_text(const std::string& s) {
  std::string out;
  for (const char c : s)
    if (c != '`' && c != '*') out += c;
  return trim_blanks(out);
}

std::string slug(const std::string& s) {
  std::string out;
  for (const char c : plain_text(s)) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "section" : out;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// A Markdown block of the page, rendered; headings keep their level and text for placing
// figures and for the table of contents.
struct Block {
  int level = 0;  // heading level, 0 for other blocks
  std::string text, id, html;
};

std::string render_table(const std::vector<std::string>& rows) {
  const std::vector<std::string> head = table_cells(rows[0]);
  const std::vector<std::string> spec = table_cells(rows[1]);
  std::vector<std::string> align(head.size());
  for (std::size_t k = 0; k < spec.size() && k < align.size(); ++k) {
    const std::string& a = spec[k];
    const bool left = !a.empty() && a.front() == ':', right = !a.empty() && a.back() == ':';
    align[k] = right && left ? "center" : right ? "right" : left ? "left" : "";
  }
  const auto attr = [&](std::size_t k) {
    return k < align.size() && !align[k].empty() ? " class=\"a-" + align[k] + "\"" : std::string();
  };
  std::ostringstream os;
  os << "<div class=\"table-wrap\"><table class=\"sortable\">\n<thead><tr>";
  for (std::size_t k = 0; k < head.size(); ++k)
    os << "<th" << attr(k) << " scope=\"col\" tabindex=\"0\" aria-sort=\"none\">" << inline_html(head[k]) << "</th>";
  os << "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 2; r < rows.size(); ++r) {
    const std::vector<std::string> cells = table_cells(rows[r]);
    os << "<tr>";
    for (std::size_t k = 0; k < head.size(); ++k)
      os << "<td" << attr(k) << ">" << (k < cells.size() ? inline_html(cells[k]) : std::string()) << "</td>";
    os << "</tr>\n";
  }
  os << "</tbody></table></div>\n";
  return os.str();
}

std::vector<Block> parse_blocks(const std::string& markdown) {
  const std::vector<std::string> lines = split_lines(markdown);
  std::vector<Block> blocks;
  std::vector<std::string> ids;
  const auto unique_id = [&](const std::string& text) {
    std::string id = slug(text);
    const std::string base = id;
    for (int n = 2; std::find(ids.begin(), ids.end(), id) != ids.end(); ++n) id = base + "-" + std::to_string(n);
    ids.push_back(id);
    return id;
  };
  for (std::size_t i = 0; i < lines.size();) {
    const std::string& line = lines[i];
    if (trim_blanks(line).empty()) {
      ++i;
      continue;
    }
    if (const int level = heading_level(line)) {
      Block b;
      b.level = level;
      b.text = trim_blanks(line.substr(static_cast<std::size_t>(level)));
      b.id = unique_id(b.text);
      b.html = "<h" + std::to_string(level) + " id=\"" + b.id + "\">" + inline_html(b.text) + "</h" +
               std::to_string(level) + ">\n";
      blocks.push_back(b);
      ++i;
      continue;
    }
    if (starts_with(trim_blanks(line), "```")) {
      std::string code;
      for (++i; i < lines.size() && !starts_with(trim_blanks(lines[i]), "```"); ++i) code += lines[i] + "\n";
      if (i < lines.size()) ++i;
      blocks.push_back({0, "", "", "<pre><code>" + escape_html(code) + "</code></pre>\n"});
      continue;
    }
    if (is_table_row(line) && i + 1 < lines.size() && is_table_separator(lines[i + 1])) {
      std::vector<std::string> rows;
      for (; i < lines.size() && is_table_row(lines[i]); ++i) rows.push_back(lines[i]);
      blocks.push_back({0, "", "", render_table(rows)});
      continue;
    }
    bool ordered = false;
    if (list_marker(line, ordered) > 0) {
      const bool list_ordered = ordered;
      std::vector<std::string> items;
      for (; i < lines.size(); ++i) {
        bool o = false;
        const std::size_t m = list_marker(lines[i], o);
        if (m > 0 && o == list_ordered) items.push_back(lines[i].substr(m));
        else if (!items.empty() && starts_with(lines[i], "  ") && !trim_blanks(lines[i]).empty()) items.back() += " " + trim_blanks(lines[i]);
        else break;
      }
      std::string html = list_ordered ? "<ol>\n" : "<ul>\n";
      for (const std::string& item : items) html += "<li>" + inline_html(trim_blanks(item)) + "</li>\n";
      html += list_ordered ? "</ol>\n" : "</ul>\n";
      blocks.push_back({0, "", "", html});
      continue;
    }
    std::string para;
    for (; i < lines.size() && !trim_blanks(lines[i]).empty() && heading_level(lines[i]) == 0 &&
           !starts_with(trim_blanks(lines[i]), "```") &&
           !(is_table_row(lines[i]) && i + 1 < lines.size() && is_table_separator(lines[i + 1]));
         ++i) {
      bool o = false;
      if (!para.empty() && list_marker(lines[i], o) > 0) break;
      para += (para.empty() ? "" : " ") + trim_blanks(lines[i]);
    }
    blocks.push_back({0, "", "", "<p>" + inline_html(para) + "</p>\n"});
  }
  return blocks;
}

// Tick positions: 4 to 10 steps of 1, 2 or 5 times a power of ten covering [lo, hi].
// Or of the given spacing, when positive.
std::vector<double> ticks(double& lo, double& hi, double given_step = 0.0) {
  if (!(hi > lo)) {
    const double pad = std::abs(lo) > 0 ? std::abs(lo) * 0.1 : 1.0;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  if (given_step > 0 && (hi - lo) / given_step <= 50) {
    step = given_step;
  } else {
    for (const double f : {1.0, 2.0, 5.0, 10.0})
      if (f * mag >= raw) {
        step = f * mag;
        break;
      }
  }
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  std::vector<double> t;
  for (double v = lo; v <= hi + step * 1e-9; v += step) t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

std::string number(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

}  // namespace

std::string svg_plot(const Plot& plot) {
  const double W = 640, H = 400, left = 64, right = 16, top = 36, bottom = 52;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const PlotSeries& s : plot.series)
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) {
        x0 = std::min(x0, s.x[k]);
        x1 = std::max(x1, s.x[k]);
        y0 = std::min(y0, s.y[k]);
        y1 = std::max(y1, s.y[k]);
      }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  const std::vector<double> xt = ticks(x0, x1, plot.x_step), yt = ticks(y0, y1);
  const double pw = W - left - right, ph = H - top - bottom;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  const auto py = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  std::ostringstream os;
  os << "<svg class=\"plot\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\""
     << escape_html(plot.title) << "\" xmlns=\"http://www.w3.org/2000/svg\">\n";
  os << "<text class=\"title\" x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\">" << escape_html(plot.title) << "</text>\n";
  for (const double t : xt)
    os << "<line class=\"grid\" x1=\"" << number(px(t), 6) << "\" x2=\"" << number(px(t), 6) << "\" y1=\"" << top
       << "\" y2=\"" << top + ph << "\"/><text class=\"tick\" x=\"" << number(px(t), 6) << "\" y=\"" << top + ph + 16
       << "\" text-anchor=\"middle\">" << number(t) << "</text>\n";
  for (const double t : yt)
    os << "<line class=\"grid\" x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << number(py(t), 6) << "\" y2=\""
       << number(py(t), 6) << "\"/><text class=\"tick\" x=\"" << left - 6 << "\" y=\"" << number(py(t) + 4, 6)
       << "\" text-anchor=\"end\">" << number(t) << "</text>\n";
  os << "<rect class=\"frame\" x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph << "\"/>\n";
  os << "<text class=\"label\" x=\"" << left + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">"
     << escape_html(plot.x_label) << "</text>\n";
  os << "<text class=\"label\" transform=\"translate(16," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
     << escape_html(plot.y_label) << "</text>\n";
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const PlotSeries& series = plot.series[s];
    const char* colour = kPalette[s % (sizeof kPalette / sizeof kPalette[0])];
    if (series.style == PlotSeries::Style::kPoints) {
      os << "<g fill=\"" << colour << "\">";
      for (std::size_t k = 0; k < series.x.size() && k < series.y.size(); ++k)
        if (std::isfinite(series.x[k]) && std::isfinite(series.y[k]))
          os << "<circle cx=\"" << number(px(series.x[k]), 6) << "\" cy=\"" << number(py(series.y[k]), 6) << "\" r=\"3\"/>";
      os << "</g>\n";
    } else {
      os << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\""
         << (series.style == PlotSeries::Style::kDashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
      for (std::size_t k = 0; k < series.x.size() && k < series.y.size(); ++k)
        if (std::isfinite(series.x[k]) && std::isfinite(series.y[k]))
          os << number(px(series.x[k]), 6) << ',' << number(py(series.y[k]), 6) << ' ';
      os << "\"/>\n";
    }
    // The legend: one row per series, top right inside the frame.
    const double ly = top + 14 + 16 * static_cast<double>(s), lx = left + pw - 180;
    if (series.style == PlotSeries::Style::kPoints)
      os << "<circle cx=\"" << lx + 10 << "\" cy=\"" << ly - 4 << "\" r=\"3\" fill=\"" << colour << "\"/>";
    else
      os << "<line x1=\"" << lx << "\" x2=\"" << lx + 20 << "\" y1=\"" << ly - 4 << "\" y2=\"" << ly - 4 << "\" stroke=\""
         << colour << "\" stroke-width=\"2\"" << (series.style == PlotSeries::Style::kDashed ? " stroke-dasharray=\"6 4\"" : "")
         << "/>";
    os << "<text class=\"legend\" x=\"" << lx + 26 << "\" y=\"" << ly << "\">" << escape_html(series.label) << "</text>\n";
  }
  os << "</svg>";
  return os.str();
}

std::string markdown_to_html(const std::string& markdown) {
  std::string out;
  for (const Block& b : parse_blocks(markdown)) out += b.html;
  return out;
}

namespace {

const char* const kStyle = R"css(
:root { --fg: #1b1b1b; --bg: #fff; --muted: #5a5a5a; --line: #d0d0d0; --head: #f2f4f7; --accent: #1f5fa8; }
@media (prefers-color-scheme: dark) {
  :root { --fg: #e6e6e6; --bg: #15171a; --muted: #a0a0a0; --line: #3a3d42; --head: #22262b; --accent: #7fb0ff; }
  svg.plot { background: #fff; border-radius: 4px; }
}
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; }
body { margin: 0 auto; max-width: 72rem; padding: 1rem clamp(0.75rem, 3vw, 2.5rem); color: var(--fg);
  background: var(--bg); font: clamp(15px, 0.9rem + 0.35vw, 22px)/1.5 system-ui, -apple-system, "Segoe UI", sans-serif; }
h1 { font-size: 1.7em; line-height: 1.2; } h2 { font-size: 1.35em; margin-top: 2em; border-bottom: 1px solid var(--line); }
h3 { font-size: 1.1em; }
a { color: var(--accent); }
code { font-family: ui-monospace, "DejaVu Sans Mono", monospace; font-size: 0.92em; overflow-wrap: anywhere; }
p, li, figcaption { overflow-wrap: anywhere; }
td code, th code { overflow-wrap: normal; }
pre { overflow-x: auto; padding: 0.6em; background: var(--head); }
nav.toc { font-size: 0.92em; border: 1px solid var(--line); padding: 0.3em 1em; margin: 1em 0; }
nav.toc ul { padding-left: 1.2em; margin: 0.3em 0; }
.table-wrap { overflow-x: auto; margin: 1em 0; }
table { border-collapse: collapse; font-size: 0.9em; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid var(--line); padding: 0.25em 0.55em; vertical-align: top; }
th { background: var(--head); cursor: pointer; user-select: none; position: sticky; top: 0; }
th:focus { outline: 2px solid var(--accent); }
th[aria-sort="ascending"]::after { content: " \25B2"; } th[aria-sort="descending"]::after { content: " \25BC"; }
.a-right { text-align: right; } .a-center { text-align: center; } .a-left { text-align: left; }
td.a-right, td.a-center { white-space: nowrap; }
figure { margin: 1.5em 0; }
.figures { display: grid; grid-template-columns: repeat(auto-fill, minmax(min(100%, 26rem), 1fr)); gap: 1rem; }
svg.plot { width: 100%; height: auto; display: block; }
svg.plot text { font: 13px sans-serif; fill: #333; } svg.plot text.title { font-size: 15px; font-weight: 600; }
svg.plot .grid { stroke: #e3e3e3; } svg.plot .frame { fill: none; stroke: #888; }
figcaption { color: var(--muted); font-size: 0.88em; }
@media print { th { position: static; } nav.toc { display: none; } }
)css";

// Sorting: a click (or Enter) on a header sorts the rows by that column, numerically where
// both cells start with a number, as text otherwise; cells without a number ("-") go last.
const char* const kScript = R"js(
(function () {
  function key(cell) {
    var t = cell.textContent.trim();
    var m = t.match(/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?/);
    return m && t !== "-" ? { n: parseFloat(m[0]), t: t } : { n: null, t: t };
  }
  function sortBy(th) {
    var table = th.closest("table"), body = table.tBodies[0];
    var col = Array.prototype.indexOf.call(th.parentNode.children, th);
    var dir = th.getAttribute("aria-sort") === "ascending" ? -1 : 1;
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = key(a.cells[col]), y = key(b.cells[col]);
      if (x.n !== null && y.n !== null) return dir * (x.n - y.n);
      if (x.n !== null) return -1;
      if (y.n !== null) return 1;
      return dir * x.t.localeCompare(y.t);
    });
    rows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(th.parentNode.children, function (h) { h.setAttribute("aria-sort", "none"); });
    th.setAttribute("aria-sort", dir === 1 ? "ascending" : "descending");
  }
  document.querySelectorAll("table.sortable th").forEach(function (th) {
    th.addEventListener("click", function () { sortBy(th); });
    th.addEventListener("keydown", function (e) { if (e.key === "Enter") sortBy(th); });
  });
})();
)js";

std::string figure_html(const ReportFigure& f) {
  return "<figure>" + svg_plot(f.plot) + "<figcaption>" + inline_html(f.caption) + "</figcaption></figure>\n";
}

}  // namespace

std::string report_html(const std::string& markdown, const std::vector<ReportFigure>& figures) {
  const std::vector<Block> blocks = parse_blocks(markdown);
  // Each figure goes to the end of its section: before the next heading of the same or a
  // higher level than the section's.
  std::vector<std::vector<const ReportFigure*>> after(blocks.size() + 1);
  for (const ReportFigure& f : figures) {
    std::size_t at = blocks.size();
    if (!f.section.empty()) {
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (blocks[b].level == 0 || !starts_with(plain_text(blocks[b].text), f.section)) continue;
        std::size_t e = b + 1;
        while (e < blocks.size() && (blocks[e].level == 0 || blocks[e].level > blocks[b].level)) ++e;
        at = e;
        break;
      }
    }
    after[at].push_back(&f);
  }
  std::string title = "wristlab report";
  for (const Block& b : blocks)
    if (b.level > 0) {
      title = plain_text(b.text);
      break;
    }
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
     << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
     << "<meta name=\"generator\" content=\"wristlab\">\n"
     << "<link rel=\"icon\" href=\"data:,\">\n"
     << "<title>" << escape_html(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  const auto emit_figures = [&](std::size_t at) {
    if (after[at].empty()) return;
    os << "<div class=\"figures\">\n";
    for (const ReportFigure* f : after[at]) os << figure_html(*f);
    os << "</div>\n";
  };
  bool toc_done = false;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    emit_figures(b);
    // The table of contents of the second-level sections, before the first of them.
    if (!toc_done && blocks[b].level == 2) {
      toc_done = true;
      os << "<nav class=\"toc\" aria-label=\"Contents\"><strong>Contents</strong>\n<ul>\n";
      for (const Block& h : blocks)
        if (h.level == 2) os << "<li><a href=\"#" << h.id << "\">" << inline_html(h.text) << "</a></li>\n";
      os << "</ul></nav>\n";
    }
    os << blocks[b].html;
  }
  emit_figures(blocks.size());
  os << "<script>" << kScript << "</script>\n</body>\n</html>\n";
  return os.str();
}

}  // namespace wristlab
