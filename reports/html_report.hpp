#pragma once
// HtmlReport: a self-contained HTML5 document built block by block — numbered sections with a
// table of contents, paragraphs, call-out notes, tables whose headers carry units, and figures
// inlined as SVG with numbered captions. One file, a small embedded stylesheet, no scripts, no
// fonts or images fetched from anywhere: it opens the same in any browser, offline, and the same
// input gives the same bytes.
#include <string>
#include <vector>

#include "reports/plot.hpp"

namespace bpmcal::reports {

struct TableColumn {
  std::string name;      // "Critical force"
  std::string unit;      // "N"; empty for dimensionless or text columns
  bool numeric = true;   // right-aligned with tabular figures
};

struct Table {
  std::string caption;
  std::vector<TableColumn> columns;
  std::vector<std::vector<std::string>> rows;  // cells as already formatted text
  // Optional CSS class per row ("error", "warning", "info"), e.g. for check findings.
  std::vector<std::string> row_classes;
  // Optional inline CSS per cell (rows x columns, "" for none), e.g. the background of a heat
  // table cell.
  std::vector<std::vector<std::string>> cell_styles;
  std::string css_class;  // e.g. "heat" (centred cells of equal width)
};

class HtmlReport {
public:
  explicit HtmlReport(std::string title);

  HtmlReport& subtitle(std::string text);
  HtmlReport& section(std::string heading);     // numbered h2, listed in the contents
  HtmlReport& subsection(std::string heading);  // h3
  HtmlReport& paragraph(std::string text);
  // A highlighted note ("warning" or "info"), e.g. to say that an input was not given.
  HtmlReport& note(std::string text, std::string kind = "info");
  HtmlReport& table(const Table& table);
  // Text shown as is, in a monospaced block (e.g. an input file echoed).
  HtmlReport& preformatted(std::string text);
  // Figures, each numbered, side by side when the page is wide enough.
  HtmlReport& figure(const Plot& plot, std::string caption);
  HtmlReport& figures(const std::vector<const Plot*>& plots, const std::vector<std::string>& captions);
  // The effective inputs, echoed at the end of the report ("dataset" -> path, checksum ...).
  HtmlReport& provenance(std::string key, std::string value);

  int figure_count() const { return figures_; }
  std::string html() const;

private:
  std::string figure_html(const Plot& plot, const std::string& caption);

  std::string title_, subtitle_;
  std::vector<std::string> blocks_;
  std::vector<std::pair<std::string, std::string>> toc_;  // anchor, heading
  std::vector<std::pair<std::string, std::string>> provenance_;
  int sections_ = 0;
  int figures_ = 0;
  int tables_ = 0;
};

}  // namespace bpmcal::reports
