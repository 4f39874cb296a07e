#include "reports/marching_squares.hpp"

#include <array>
#include <algorithm>
#include <cmath>

namespace bpmcal::reports {
namespace {

// The four corners of cell (i, j), counter-clockwise from the lower left, with their values.
struct Cell {
  std::array<Point2, 4> p;
  std::array<double, 4> z;
};

Cell cell_at(const Grid2D& g, std::size_t i, std::size_t j) {
  Cell c;
  c.p = {Point2{g.x[i], g.y[j]}, Point2{g.x[i + 1], g.y[j]}, Point2{g.x[i + 1], g.y[j + 1]},
         Point2{g.x[i], g.y[j + 1]}};
  c.z = {g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1), g.at(i, j + 1)};
  return c;
}

// Crossing of `level` on the edge from corner a to corner b (their values straddle the level).
Point2 crossing(const Cell& c, int a, int b, double level) {
  const double t = (level - c.z[a]) / (c.z[b] - c.z[a]);
  return {c.p[a].x + t * (c.p[b].x - c.p[a].x), c.p[a].y + t * (c.p[b].y - c.p[a].y)};
}

bool is_saddle(const std::array<bool, 4>& in) {
  return in[0] == in[2] && in[1] == in[3] && in[0] != in[1];
}

}  // namespace

bool Grid2D::nearly_constant(double relative) const {
  if (z.empty()) return true;
  const auto [lo, hi] = std::minmax_element(z.begin(), z.end());
  return !(*hi - *lo > relative * std::max(std::abs(*lo), std::abs(*hi)));
}

bool Grid2D::valid() const {
  if (x.size() < 2 || y.size() < 2 || z.size() != x.size() * y.size()) return false;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) return false;
  }
  for (std::size_t j = 1; j < y.size(); ++j) {
    if (!(y[j] > y[j - 1])) return false;
  }
  for (double v : z) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::vector<std::vector<Point2>> superlevel_polygons(const Grid2D& grid, double level,
                                                     double covered_from) {
  std::vector<std::vector<Point2>> polys;
  for (std::size_t j = 0; j + 1 < grid.ny(); ++j) {
    for (std::size_t i = 0; i + 1 < grid.nx(); ++i) {
      const Cell c = cell_at(grid, i, j);
      std::array<bool, 4> in;
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        in[k] = c.z[k] >= level;
        count += in[k];
      }
      if (count == 0) continue;
      if (c.z[0] >= covered_from && c.z[1] >= covered_from && c.z[2] >= covered_from &&
          c.z[3] >= covered_from) {
        continue;
      }
      if (count == 4) {
        polys.push_back({c.p[0], c.p[1], c.p[2], c.p[3]});
        continue;
      }
      const double centre = 0.25 * (c.z[0] + c.z[1] + c.z[2] + c.z[3]);
      if (is_saddle(in) && centre < level) {
        // Two separate corner triangles.
        for (int k = 0; k < 4; ++k) {
          if (!in[k]) continue;
          const int prev = (k + 3) % 4, next = (k + 1) % 4;
          polys.push_back({crossing(c, prev, k, level), c.p[k], crossing(c, k, next, level)});
        }
        continue;
      }
      // Walk the square's boundary keeping inside corners and edge crossings.
      std::vector<Point2> poly;
      for (int k = 0; k < 4; ++k) {
        const int next = (k + 1) % 4;
        if (in[k]) poly.push_back(c.p[k]);
        if (in[k] != in[next]) poly.push_back(crossing(c, k, next, level));
      }
      polys.push_back(std::move(poly));
    }
  }
  return polys;
}

std::vector<Segment2> contour_segments(const Grid2D& grid, double level) {
  // The iso-line is the part of each superlevel polygon's boundary that lies inside the cell:
  // the edges that join two crossing points. Generating them from the same walk keeps lines and
  // fills identical, saddles included.
  std::vector<Segment2> segs;
  for (std::size_t j = 0; j + 1 < grid.ny(); ++j) {
    for (std::size_t i = 0; i + 1 < grid.nx(); ++i) {
      const Cell c = cell_at(grid, i, j);
      std::array<bool, 4> in;
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        in[k] = c.z[k] >= level;
        count += in[k];
      }
      if (count == 0 || count == 4) continue;
      const double centre = 0.25 * (c.z[0] + c.z[1] + c.z[2] + c.z[3]);
      if (is_saddle(in)) {
        // Cut off the corners of the minority side: the outside ones if the centre is inside.
        const bool cut_outside = centre >= level;
        for (int k = 0; k < 4; ++k) {
          if (in[k] == cut_outside) continue;
          const int prev = (k + 3) % 4, next = (k + 1) % 4;
          segs.push_back({crossing(c, prev, k, level), crossing(c, k, next, level)});
        }
        continue;
      }
      std::vector<Point2> cross;
      for (int k = 0; k < 4; ++k) {
        const int next = (k + 1) % 4;
        if (in[k] != in[next]) cross.push_back(crossing(c, k, next, level));
      }
      if (cross.size() == 2) segs.push_back({cross[0], cross[1]});
    }
  }
  return segs;
}

double polygon_area(const std::vector<Point2>& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point2& a = polygon[k];
    const Point2& b = polygon[(k + 1) % polygon.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

}  // namespace bpmcal::reports
