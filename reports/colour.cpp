#include "reports/colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace bpmcal::reports {

std::string series_colour(int index) {
  // Okabe–Ito order; its yellow (#f0e442) is replaced by Tol's indigo (#332288), since thin
  // yellow lines vanish on a white page.
  static const std::array<const char*, 8> palette = {"#0072b2", "#d55e00", "#009e73", "#e69f00",
                                                     "#cc79a7", "#56b4e9", "#000000", "#332288"};
  const int n = static_cast<int>(palette.size());
  return palette[static_cast<std::size_t>(((index % n) + n) % n)];
}

std::string viridis(double u) {
  static const std::array<std::array<int, 3>, 9> anchors = {{{0x44, 0x01, 0x54},
                                                             {0x47, 0x2d, 0x7b},
                                                             {0x3b, 0x52, 0x8b},
                                                             {0x2c, 0x72, 0x8e},
                                                             {0x21, 0x91, 0x8c},
                                                             {0x28, 0xae, 0x80},
                                                             {0x5e, 0xc9, 0x62},
                                                             {0xad, 0xdc, 0x30},
                                                             {0xfd, 0xe7, 0x25}}};
  if (!(u >= 0.0)) u = 0.0;  // also catches NaN
  u = std::min(u, 1.0);
  const double pos = u * 8.0;
  const int i = std::min(7, static_cast<int>(pos));
  const double f = pos - i;
  char buf[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(anchors[i][c] + f * (anchors[i + 1][c] - anchors[i][c])));
  }
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

}  // namespace bpmcal::reports
