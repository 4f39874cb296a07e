#pragma once
// Every figure of a rendered report, measured in headless Chromium (figure_probe.js): the pixels
// of its plot area, the marks its caption may name, and its text boxes. figure_problems() turns
// one figure's measurements into the faults a reader would see: a blank plot (nothing drawn, or
// one colour over the whole plot area, as a surface of a constant), a caption naming a mark the
// figure lacks ("the red line" where no red path is drawn), labels drawn over each other or over
// their bars.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/reports/chromium.hpp"

namespace bpmcal::reports::test {

struct FigureProbe {
  std::string id, title, caption, error;
  double ink = 0, dominant = 0;  // shares of the plot area's pixels
  int colours = 0;
  int red_lines = 0, dashed = 0, stars = 0, hollow_circles = 0, bands = 0;
  std::vector<std::string> overlaps;
};

struct ProbeRun {
  Rendering rendering;
  std::vector<FigureProbe> figures;
  bool finished = false;  // the script wrote its END line
};

// Renders a copy of `html` with the probe script appended (the report itself stays script-free)
// and reads back its measurements. --virtual-time-budget lets the images the script rasterises
// load before the DOM is dumped.
inline ProbeRun probe_report(const std::filesystem::path& html, const std::filesystem::path& work) {
  std::string page = read_all(html);
  const std::string script = read_all(std::filesystem::path(BPMCAL_SOURCE_DIR) / "tests/reports/figure_probe.js");
  const auto body_end = page.rfind("</body>");
  page.insert(body_end == std::string::npos ? page.size() : body_end, "<script>\n" + script + "\n</script>\n");
  std::filesystem::create_directories(work);
  const auto copy = work / "probe.html";
  std::ofstream(copy, std::ios::binary) << page;
  ProbeRun run;
  const std::string url = "file://" + std::filesystem::absolute(copy).string();
  const std::string cmd = std::string("timeout 180 ") + kChromium +
                          " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
                          " --disable-component-update --disable-sync --hide-scrollbars --virtual-time-budget=20000"
                          " --user-data-dir=" + (work / "profile").string() +
                          " --dump-dom --window-size=1200,3000 '" + url + "' > " + (work / "dom.html").string() + " 2> " +
                          (work / "chromium.err").string();
  run.rendering.status = std::system(cmd.c_str());
  run.rendering.dom = read_all(work / "dom.html");
  run.rendering.log = read_all(work / "chromium.err");
  const std::string& dom = run.rendering.dom;
  const auto open = dom.rfind("<pre id=\"figure-probe\">");  // the script's own comment names it too
  if (open == std::string::npos) return run;
  const auto start = dom.find('>', open) + 1;
  const auto end = dom.find("</pre>", start);
  std::string text = dom.substr(start, end - start);
  // --dump-dom escapes text: the JSON's quotes stay, &, < and > come back as entities.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  }
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line == "END") {
      run.finished = true;
      break;
    }
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    FigureProbe f;
    f.id = j.value("id", "");
    f.title = j.value("title", "");
    f.caption = j.value("caption", "");
    f.error = j.value("error", "");
    f.ink = j.value("ink", 0.0);
    f.dominant = j.value("dominant", 0.0);
    f.colours = j.value("colours", 0);
    f.red_lines = j.value("red_lines", 0);
    f.dashed = j.value("dashed", 0);
    f.stars = j.value("stars", 0);
    f.hollow_circles = j.value("hollow_circles", 0);
    f.bands = j.value("bands", 0);
    f.overlaps = j.value("overlaps", std::vector<std::string>{});
    run.figures.push_back(std::move(f));
  }
  return run;
}

inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// What a reader would call wrong with the figure; empty when nothing.
inline std::vector<std::string> figure_problems(const FigureProbe& f) {
  std::vector<std::string> p;
  if (!f.error.empty()) p.push_back("not measured: " + f.error);
  // Blank: (almost) no pixel off the white and grid background, or the plot area filled in one
  // colour. A sparse scatter plot inks a percent or two of it; a histogram half of it in one
  // colour; a surface of a constant all of it, the legend box and markers aside (the main job's
  // flat objective surface: 90 % of the area one viridis colour, 100 % inked).
  if (f.error.empty() && f.ink < 0.001) p.push_back("blank: nothing drawn in the plot area");
  if (f.error.empty() && f.ink > 0.9 && f.dominant > 0.85 * f.ink)
    p.push_back("blank: one colour over " + std::to_string(int(100 * f.dominant)) + " % of the plot area");
  const std::string cap = lower(f.caption);
  auto names = [&](const char* phrase) { return cap.find(phrase) != std::string::npos; };
  if (names("red line") && f.red_lines == 0) p.push_back("caption names a red line, the figure has none");
  if ((names("dashed") || names("dotted")) && f.dashed == 0) p.push_back("caption names a dashed or dotted line, the figure has none");
  if (names("star") && f.stars == 0) p.push_back("caption names a star, the figure has none");
  if (names("circles") && f.hollow_circles == 0) p.push_back("caption names (open) circles, the figure has none");
  if (names("band") && f.bands == 0) p.push_back("caption names a band, the figure has none");
  for (const auto& o : f.overlaps) p.push_back("overlapping labels: " + o);
  return p;
}

}  // namespace bpmcal::reports::test
