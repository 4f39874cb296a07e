#pragma once
// Contours of a scalar field sampled on a rectilinear grid, by marching squares (Lorensen & Cline
// 1987 in 2-D): each grid cell is treated on its own, the field is taken as linear along each cell
// edge, and the level crossing on an edge is found by linear interpolation.
//
// Two products, from one rule, so that lines and fills always agree:
//  - contour_segments(): the iso-line z = level as straight segments, one or two per cell;
//  - superlevel_polygons(): the region z >= level as one or two convex-ish polygons per cell
//    (the cell square clipped against the level, Sutherland–Hodgman style). Painting the
//    superlevel sets of increasing levels on top of each other gives a filled contour plot.
// Saddle cells (two opposite corners above, two below) are resolved by the cell-centre value,
// the mean of the four corners: centre >= level joins the two high corners, else they stay apart.
#include <cmath>
#include <cstddef>
#include <vector>

namespace bpmcal::reports {

struct Point2 {
  double x = 0.0, y = 0.0;
};

struct Segment2 {
  Point2 a, b;
};

// z sampled at (x[i], y[j]) for i < nx, j < ny, stored row by row: z[j * nx + i]. x and y strictly
// increasing, at least two of each.
struct Grid2D {
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> z;

  std::size_t nx() const { return x.size(); }
  std::size_t ny() const { return y.size(); }
  double at(std::size_t i, std::size_t j) const { return z[j * x.size() + i]; }
  // Checks the shape rules above (sizes, monotonic coordinates, finite values).
  bool valid() const;
  // The values span at most `relative` of their magnitude: filled contours would paint one
  // colour, so a report leaves such a surface out.
  bool nearly_constant(double relative = 1e-6) const;
};

std::vector<Segment2> contour_segments(const Grid2D& grid, double level);
// covered_from: cells whose four corners are all >= covered_from are left out. A filled contour
// plot paints level after level; such cells are painted over by the next level anyway, and
// leaving them out keeps the SVG small.
std::vector<std::vector<Point2>> superlevel_polygons(const Grid2D& grid, double level,
                                                     double covered_from = HUGE_VAL);

// Area of a simple polygon by the shoelace formula (positive for counter-clockwise order).
double polygon_area(const std::vector<Point2>& polygon);

}  // namespace bpmcal::reports
