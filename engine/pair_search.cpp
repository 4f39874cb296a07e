#include "engine/pair_search.hpp"

#include "engine/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bpmcal::engine {

namespace {

struct CellGrid {
  Vec3 lo;
  double inv_cell = 1.0;
  long nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> start;  // per cell, into `items`; size cells + 1
  std::vector<std::uint32_t> items;  // sphere indices, ascending within a cell

  long cell_of(const Vec3& p, long& cx, long& cy, long& cz) const {
    cx = std::clamp(static_cast<long>((p.x() - lo.x()) * inv_cell), 0L, nx - 1);
    cy = std::clamp(static_cast<long>((p.y() - lo.y()) * inv_cell), 0L, ny - 1);
    cz = std::clamp(static_cast<long>((p.z() - lo.z()) * inv_cell), 0L, nz - 1);
    return (cz * ny + cy) * nx + cx;
  }

  void build(const std::vector<Vec3>& x, double cell) {
    const std::size_t n = x.size();
    Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
    lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    for (const Vec3& p : x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (n == 0) lo = hi = Vec3::Zero();
    // Keep the grid at most a few cells per sphere: a sparse scene gets bigger cells.
    const Vec3 ext = (hi - lo).cwiseMax(Vec3::Constant(cell));
    const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
    for (;;) {
      nx = static_cast<long>(ext.x() / cell) + 1;
      ny = static_cast<long>(ext.y() / cell) + 1;
      nz = static_cast<long>(ext.z() / cell) + 1;
      if (static_cast<double>(nx) * ny * nz <= max_cells) break;
      cell *= 1.26;
    }
    inv_cell = 1.0 / cell;
    const std::size_t cells = static_cast<std::size_t>(nx * ny * nz);
    start.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell_id(n);
    long cx, cy, cz;
    for (std::size_t k = 0; k < n; ++k) {
      cell_id[k] = static_cast<std::uint32_t>(cell_of(x[k], cx, cy, cz));
      ++start[cell_id[k] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    items.resize(n);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) items[fill[cell_id[k]]++] = static_cast<std::uint32_t>(k);
  }
};

}  // namespace

void find_pairs(const std::vector<Vec3>& x, const std::vector<double>& radius, double factor,
                double margin, int threads, PairIndexList& out, std::vector<double>* clearance) {
  const std::size_t n = x.size();
  out.i.clear();
  out.j.clear();
  if (clearance) clearance->assign(n, std::numeric_limits<double>::infinity());  // alone
  if (n < 2) return;
  const double rmax = *std::max_element(radius.begin(), radius.end());
  CellGrid grid;
  grid.build(x, 2.0 * rmax * factor + margin);
  const bool parallel = threads > 1 && n > 4000;
  if (!parallel) {
    // One pass: each i's partners j > i in cell order, then sorted; an unlisted pair lowers the
    // clearance of both spheres (the same minima as the parallel pass below: the 3 x 3 x 3
    // blocks are symmetric, and the pruning only skips gaps that cannot lower either).
    const double cell = 1.0 / grid.inv_cell;
    if (clearance)
      for (std::size_t i = 0; i < n; ++i) (*clearance)[i] = cell - factor * (radius[i] + rmax);
    double* clear = clearance ? clearance->data() : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
      long cx, cy, cz;
      grid.cell_of(x[i], cx, cy, cz);
      const Vec3 xi = x[i];
      const double fi = factor * radius[i];
      const std::size_t b = out.j.size();
      for (long z = std::max(0L, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
        for (long y = std::max(0L, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y)
          for (long xx = std::max(0L, cx - 1); xx <= std::min(grid.nx - 1, cx + 1); ++xx) {
            const std::size_t c = static_cast<std::size_t>((z * grid.ny + y) * grid.nx + xx);
            for (std::uint32_t k = grid.start[c]; k < grid.start[c + 1]; ++k) {
              const std::uint32_t j = grid.items[k];
              if (j <= i) continue;
              const double reach = fi + factor * radius[j];
              const double d2 = (x[j] - xi).squaredNorm();
              const double listed = reach + margin;
              if (d2 < listed * listed) {
                out.i.push_back(static_cast<std::uint32_t>(i));
                out.j.push_back(j);
                continue;
              }
              if (!clear) continue;
              const double far = reach + std::max(clear[i], clear[j]);
              if (d2 >= far * far) continue;
              const double gap = std::sqrt(d2) - reach;
              clear[i] = std::min(clear[i], gap);
              clear[j] = std::min(clear[j], gap);
            }
          }
      std::sort(out.j.begin() + static_cast<long>(b), out.j.end());
    }
    if (clear)
      for (std::size_t i = 0; i < n; ++i) clear[i] = std::max(clear[i], margin);
    return;
  }
  if (clearance) {
    // Every sphere outside the 3 x 3 x 3 cells around i is at least one cell width from x_i,
    // hence at a clearance of at least cell - factor (r_i + r_max) >= margin; inside them the
    // spheres are looked at one by one (all j != i, unlisted ones only).
    const double cell = 1.0 / grid.inv_cell;
    const long nn = static_cast<long>(n);
    parallel_for_dynamic(nn, threads, [&](long il) {
      const std::size_t i = static_cast<std::size_t>(il);
      long cx, cy, cz;
      grid.cell_of(x[i], cx, cy, cz);
      const Vec3 xi = x[i];
      const double fi = factor * radius[i];
      double best = cell - factor * (radius[i] + rmax);
      for (long z = std::max(0L, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
        for (long y = std::max(0L, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y)
          for (long xx = std::max(0L, cx - 1); xx <= std::min(grid.nx - 1, cx + 1); ++xx) {
            const std::size_t c = static_cast<std::size_t>((z * grid.ny + y) * grid.nx + xx);
            for (std::uint32_t k = grid.start[c]; k < grid.start[c + 1]; ++k) {
              const std::uint32_t j = grid.items[k];
              if (j == i) continue;
              const double reach = fi + factor * radius[j];
              const double d2 = (x[j] - xi).squaredNorm();
              const double listed = reach + margin;
              if (d2 < listed * listed) continue;  // listed: checked every step
              const double far = reach + best;
              if (d2 >= far * far) continue;
              best = std::sqrt(d2) - reach;
            }
          }
      (*clearance)[i] = std::max(best, margin);
    });
  }

  // Visits each j > i within reach of i, in cell order.
  auto visit = [&](std::size_t i, auto&& emit) {
    long cx, cy, cz;
    grid.cell_of(x[i], cx, cy, cz);
    const Vec3 xi = x[i];
    const double ri = radius[i] * factor + margin;
    for (long z = std::max(0L, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
      for (long y = std::max(0L, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y)
        for (long xx = std::max(0L, cx - 1); xx <= std::min(grid.nx - 1, cx + 1); ++xx) {
          const std::size_t c = static_cast<std::size_t>((z * grid.ny + y) * grid.nx + xx);
          for (std::uint32_t k = grid.start[c]; k < grid.start[c + 1]; ++k) {
            const std::uint32_t j = grid.items[k];
            if (j <= i) continue;
            const double reach = ri + radius[j] * factor;
            if ((x[j] - xi).squaredNorm() < reach * reach) emit(j);
          }
        }
  };

  std::vector<std::uint32_t> count(n + 1, 0);
  const long nn = static_cast<long>(n);
  parallel_for_dynamic(nn, threads, [&](long i) {
    std::uint32_t c = 0;
    visit(static_cast<std::size_t>(i), [&](std::uint32_t) { ++c; });
    count[static_cast<std::size_t>(i) + 1] = c;
  });
  for (std::size_t k = 0; k < n; ++k) count[k + 1] += count[k];
  out.i.resize(count[n]);
  out.j.resize(count[n]);
  parallel_for_dynamic(nn, threads, [&](long i) {
    const std::size_t b = count[static_cast<std::size_t>(i)];
    std::size_t e = b;
    visit(static_cast<std::size_t>(i), [&](std::uint32_t j) {
      out.i[e] = static_cast<std::uint32_t>(i);
      out.j[e++] = j;
    });
    std::sort(out.j.begin() + static_cast<long>(b), out.j.begin() + static_cast<long>(e));
  });
}

PairIndexList pairs_within(const Spheres& s, double factor, double margin, int threads) {
  PairIndexList out;
  find_pairs(s.x, s.radius, factor, margin, threads, out);
  return out;
}

}  // namespace bpmcal::engine
