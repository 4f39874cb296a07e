#pragma once
// Headless Chromium for the rendering tests: a screenshot and the DOM after rendering, with the
// browser's log. Chromium is a test dependency (Debian's chromium package; the README's set-up
// and CI install it), so a missing browser is a failure with a clear message, never a skip.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bpmcal::reports::test {

inline const char* kChromium = "/usr/bin/chromium";

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder under the system temp folder, removed with the object.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("bpmcal-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

struct Rendering {
  int status = -1;
  std::string png;   // the screenshot file's bytes
  std::string dom;   // --dump-dom output: the DOM after rendering
  std::string log;   // the browser's stderr log
};

// Renders file `html` at 1200 x height px in one browser run (--screenshot and --dump-dom
// together), with a fresh profile folder.
inline Rendering render_in_chromium(const std::filesystem::path& html, const std::filesystem::path& work,
                                    int height_px = 3000) {
  Rendering r;
  const std::string url = "file://" + std::filesystem::absolute(html).string();
  const auto png = work / "screenshot.png";
  const std::string cmd =
      std::string("timeout 120 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --enable-logging=stderr --v=0 --hide-scrollbars --user-data-dir=" + (work / "profile").string() +
      " --screenshot=" + png.string() + " --dump-dom --window-size=1200," + std::to_string(height_px) +
      " '" + url + "' > " + (work / "dom.html").string() + " 2> " + (work / "chromium.err").string();
  r.status = std::system(cmd.c_str());
  r.png = read_all(png);
  r.dom = read_all(work / "dom.html");
  r.log = read_all(work / "chromium.err");
  return r;
}

// Width and height from a PNG's IHDR chunk (0, 0 when not a PNG).
inline std::pair<unsigned, unsigned> png_size(const std::string& png) {
  if (png.size() < 24 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(png[at])) << 24) | (unsigned(static_cast<unsigned char>(png[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(png[at + 2])) << 8) | unsigned(static_cast<unsigned char>(png[at + 3]));
  };
  return {be32(16), be32(20)};
}

// Lines of the browser log that report a page problem: console messages (the report has no
// scripts, so any is unexpected), uncaught exceptions, blocked resource loads.
inline std::string page_problems(const std::string& log) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find(":CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos ||
        line.find("Not allowed to load") != std::string::npos || line.find("ERR_FILE_NOT_FOUND") != std::string::npos) {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace bpmcal::reports::test
