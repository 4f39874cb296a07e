#include "reports/html_report.hpp"

#include "reports/xml_text.hpp"

namespace bpmcal::reports {
namespace {

// One small stylesheet: readable measure, system-independent font stack matching the figures,
// tables with tabular figures, figures scaling down on narrow screens, print-friendly.
constexpr const char* kStyle = R"(
:root { --ink: #222; --muted: #666; --rule: #d9d9d9; --accent: #0072b2; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: var(--ink);
  font-size: 15px; line-height: 1.5; margin: 0; background: #f6f6f4; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 32px 48px; background: #fff;
  min-height: 100vh; }
h1 { font-size: 27px; margin: 8px 0 2px; }
.subtitle { color: var(--muted); margin: 0 0 16px; }
h2 { font-size: 21px; margin: 36px 0 10px; padding-bottom: 4px; border-bottom: 2px solid var(--accent); }
h3 { font-size: 17px; margin: 22px 0 8px; }
p { max-width: 80ch; margin: 8px 0; }
nav.toc { background: #f3f6f9; border: 1px solid #dde5ee; border-radius: 4px; padding: 8px 18px;
  display: inline-block; }
nav.toc ol { margin: 4px 0; padding-left: 20px; }
nav.toc a { color: var(--accent); text-decoration: none; }
.note { border-left: 4px solid var(--accent); background: #eef5fb; padding: 8px 12px; margin: 12px 0;
  max-width: 90ch; }
.note.warning { border-color: #d55e00; background: #fdf1ea; }
table { border-collapse: collapse; margin: 4px 0 18px; font-size: 13.5px; }
p.table-caption { color: var(--muted); font-size: 13.5px; margin: 16px 0 2px; }
p.table-caption b { color: var(--ink); }
th, td { padding: 4px 10px; border-bottom: 1px solid var(--rule); text-align: left; vertical-align: top; }
th { background: #f0f0ee; font-weight: 600; border-bottom: 2px solid #bbb; }
th .unit { font-weight: normal; color: var(--muted); }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tbody tr:nth-child(even) { background: #fafafa; }
tr.error td { background: #fde8e6; }
tr.warning td { background: #fff5dc; }
tr.best td { background: #e6f4ea; }
.figures { display: grid; grid-template-columns: repeat(auto-fit, minmax(520px, 1fr)); gap: 12px 24px;
  align-items: start; }
figure { margin: 10px 0; }
figure svg { display: block; max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: var(--muted); font-size: 13.5px; margin-top: 4px; max-width: 80ch; }
figcaption b { color: var(--ink); }
dl.provenance { display: grid; grid-template-columns: max-content 1fr; gap: 2px 16px; font-size: 13px; }
dl.provenance dt { color: var(--muted); }
dl.provenance dd { margin: 0; font-family: "DejaVu Sans Mono", monospace; word-break: break-all; }
pre { background: #f7f7f5; border: 1px solid var(--rule); padding: 8px 12px; font-size: 12.5px;
  font-family: "DejaVu Sans Mono", monospace; overflow-x: auto; max-width: 100%; white-space: pre-wrap; }
table.heat td.num { min-width: 5.5em; text-align: center; }
footer { margin-top: 40px; color: var(--muted); font-size: 12.5px; border-top: 1px solid var(--rule);
  padding-top: 8px; }
@media print { body { background: #fff; } main { padding: 0; } figure { break-inside: avoid; } }
)";

}  // namespace

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

HtmlReport& HtmlReport::subtitle(std::string text) {
  subtitle_ = std::move(text);
  return *this;
}

HtmlReport& HtmlReport::section(std::string heading) {
  ++sections_;
  const std::string anchor = "s" + std::to_string(sections_);
  const std::string numbered = std::to_string(sections_) + ". " + heading;
  blocks_.push_back("<h2 id=\"" + anchor + "\">" + xml_escape(numbered) + "</h2>\n");
  toc_.emplace_back(anchor, numbered);
  return *this;
}

HtmlReport& HtmlReport::subsection(std::string heading) {
  blocks_.push_back("<h3>" + xml_escape(heading) + "</h3>\n");
  return *this;
}

HtmlReport& HtmlReport::paragraph(std::string text) {
  blocks_.push_back("<p>" + xml_escape(text) + "</p>\n");
  return *this;
}

HtmlReport& HtmlReport::note(std::string text, std::string kind) {
  blocks_.push_back("<div class=\"note " + xml_escape(kind) + "\">" + xml_escape(text) + "</div>\n");
  return *this;
}

HtmlReport& HtmlReport::preformatted(std::string text) {
  blocks_.push_back("<pre>" + xml_escape(text) + "</pre>\n");
  return *this;
}

HtmlReport& HtmlReport::table(const Table& t) {
  ++tables_;
  // The caption is a paragraph above the table, not a <caption>, so that a narrow table does
  // not squeeze its caption into a narrow column.
  std::string h;
  if (!t.caption.empty()) {
    h += "<p class=\"table-caption\"><b>Table " + std::to_string(tables_) + ".</b> " + xml_escape(t.caption) + "</p>\n";
  }
  h += t.css_class.empty() ? std::string("<table>\n") : "<table class=\"" + xml_escape(t.css_class) + "\">\n";
  h += "<thead><tr>";
  for (const auto& c : t.columns) {
    h += c.numeric ? "<th class=\"num\">" : "<th>";
    h += xml_escape(c.name);
    if (!c.unit.empty()) h += " <span class=\"unit\">(" + xml_escape(c.unit) + ")</span>";
    h += "</th>";
  }
  h += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const bool cls = r < t.row_classes.size() && !t.row_classes[r].empty();
    h += cls ? "<tr class=\"" + xml_escape(t.row_classes[r]) + "\">" : std::string("<tr>");
    for (std::size_t c = 0; c < t.rows[r].size(); ++c) {
      const bool num = c < t.columns.size() && t.columns[c].numeric;
      const std::string style = r < t.cell_styles.size() && c < t.cell_styles[r].size() ? t.cell_styles[r][c] : "";
      h += num ? "<td class=\"num\"" : "<td";
      if (!style.empty()) h += " style=\"" + xml_escape(style) + "\"";
      h += ">";
      h += xml_escape(t.rows[r][c]);
      h += "</td>";
    }
    h += "</tr>\n";
  }
  h += "</tbody>\n</table>\n";
  blocks_.push_back(std::move(h));
  return *this;
}

std::string HtmlReport::figure_html(const Plot& plot, const std::string& caption) {
  ++figures_;
  const std::string id = "fig" + std::to_string(figures_);
  std::string h = "<figure id=\"" + id + "\">\n" + plot.svg(id);
  h += "<figcaption><b>Figure " + std::to_string(figures_) + ".</b> " + xml_escape(caption) +
       "</figcaption>\n</figure>\n";
  return h;
}

HtmlReport& HtmlReport::figure(const Plot& plot, std::string caption) {
  blocks_.push_back(figure_html(plot, caption));
  return *this;
}

HtmlReport& HtmlReport::figures(const std::vector<const Plot*>& plots,
                                const std::vector<std::string>& captions) {
  std::string h = "<div class=\"figures\">\n";
  for (std::size_t k = 0; k < plots.size(); ++k) {
    h += figure_html(*plots[k], k < captions.size() ? captions[k] : std::string());
  }
  h += "</div>\n";
  blocks_.push_back(std::move(h));
  return *this;
}

HtmlReport& HtmlReport::provenance(std::string key, std::string value) {
  provenance_.emplace_back(std::move(key), std::move(value));
  return *this;
}

std::string HtmlReport::html() const {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<meta name=\"generator\" content=\"bpmcal " BPMCAL_VERSION "\">\n";
  h += "<title>" + xml_escape(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<main>\n";
  h += "<h1>" + xml_escape(title_) + "</h1>\n";
  if (!subtitle_.empty()) h += "<p class=\"subtitle\">" + xml_escape(subtitle_) + "</p>\n";
  if (toc_.size() > 1) {
    h += "<nav class=\"toc\"><b>Contents</b>\n<ol>\n";
    for (const auto& [anchor, heading] : toc_) {
      h += "<li><a href=\"#" + anchor + "\">" + xml_escape(heading.substr(heading.find(' ') + 1)) + "</a></li>\n";
    }
    h += "</ol>\n</nav>\n";
  }
  for (const auto& b : blocks_) h += b;
  if (!provenance_.empty()) {
    h += "<h2 id=\"provenance\">Inputs</h2>\n<dl class=\"provenance\">\n";
    for (const auto& [k, v] : provenance_) h += "<dt>" + xml_escape(k) + "</dt><dd>" + xml_escape(v) + "</dd>\n";
    h += "</dl>\n";
  }
  h += "<footer>Generated by bpmcal " BPMCAL_VERSION
       ". Self-contained: all figures are inline SVG; no scripts, no network.</footer>\n";
  h += "</main>\n</body>\n</html>\n";
  return h;
}

}  // namespace bpmcal::reports
