#include "engine/pair_search.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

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
  const double cell = 1.0 / grid.inv_cell;
  // Every sphere outside the 3 x 3 x 3 cells around i is at least one cell width from x_i, hence
  // at a clearance of at least cell - factor (r_i + r_max) >= margin: where every clearance
  // starts.
  const auto clear_init = [&](double* clear) {
    for (std::size_t i = 0; i < n; ++i) clear[i] = cell - factor * (radius[i] + rmax);
  };

  // Spheres [i0, i1): each i's partners j > i (cell order, then sorted) appended to oi, oj; an
  // unlisted pair within the cells lowers the clearance of both spheres in `clear` (when given).
  // The pruning skips only gaps that cannot lower either, so the final minima do not depend on
  // the order the pairs are met in.
  const auto scan = [&](std::size_t i0, std::size_t i1, std::vector<std::uint32_t>& oi,
                        std::vector<std::uint32_t>& oj, double* clear) {
    for (std::size_t i = i0; i < i1; ++i) {
      long cx, cy, cz;
      grid.cell_of(x[i], cx, cy, cz);
      const Vec3 xi = x[i];
      const double fi = factor * radius[i];
      const std::size_t b = oj.size();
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
                oi.push_back(static_cast<std::uint32_t>(i));
                oj.push_back(j);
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
      std::sort(oj.begin() + static_cast<long>(b), oj.end());
    }
  };

  if (threads <= 1 || n <= 4000) {
    double* clear = clearance ? clearance->data() : nullptr;
    if (clear) clear_init(clear);
    scan(0, n, out.i, out.j, clear);
    if (clear)
      for (std::size_t i = 0; i < n; ++i) clear[i] = std::max(clear[i], margin);
    return;
  }

  // Several threads: the same scan over chunks of spheres, each chunk's pairs into its own list
  // and each thread's clearances into its own array. The lists are joined in chunk order (the
  // one-thread list) and the arrays by their minimum (exact and order-free): the same bits as on
  // one thread, for every pair visited once.
  constexpr std::size_t kChunkSpheres = 512;
  const long chunks = static_cast<long>((n + kChunkSpheres - 1) / kChunkSpheres);
  std::vector<PairIndexList> parts(static_cast<std::size_t>(chunks));
  std::vector<std::vector<double>> own(static_cast<std::size_t>(threads));
  std::vector<std::size_t> offset(static_cast<std::size_t>(chunks) + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    double* clear = nullptr;
    if (clearance) {
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      own[static_cast<std::size_t>(t)].resize(n);
      clear = own[static_cast<std::size_t>(t)].data();
      clear_init(clear);
    }
#pragma omp for schedule(dynamic, 1)
    for (long c = 0; c < chunks; ++c) {
      const std::size_t i0 = static_cast<std::size_t>(c) * kChunkSpheres;
      PairIndexList& p = parts[static_cast<std::size_t>(c)];
      scan(i0, std::min(n, i0 + kChunkSpheres), p.i, p.j, clear);
    }
#pragma omp single
    {
      for (long c = 0; c < chunks; ++c)
        offset[static_cast<std::size_t>(c) + 1] = offset[static_cast<std::size_t>(c)] + parts[static_cast<std::size_t>(c)].size();
      out.i.resize(offset.back());
      out.j.resize(offset.back());
    }
#pragma omp for schedule(static) nowait
    for (long c = 0; c < chunks; ++c) {
      const PairIndexList& p = parts[static_cast<std::size_t>(c)];
      std::copy(p.i.begin(), p.i.end(), out.i.begin() + static_cast<long>(offset[static_cast<std::size_t>(c)]));
      std::copy(p.j.begin(), p.j.end(), out.j.begin() + static_cast<long>(offset[static_cast<std::size_t>(c)]));
    }
    if (clearance) {
#pragma omp for schedule(static)
      for (long k = 0; k < static_cast<long>(n); ++k) {
        double m = std::numeric_limits<double>::infinity();
        for (const std::vector<double>& o : own)
          if (!o.empty()) m = std::min(m, o[static_cast<std::size_t>(k)]);
        (*clearance)[static_cast<std::size_t>(k)] = std::max(m, margin);
      }
    }
  }
}

PairIndexList pairs_within(const Spheres& s, double factor, double margin, int threads) {
  PairIndexList out;
  find_pairs(s.x, s.radius, factor, margin, threads, out);
  return out;
}

}  // namespace bpmcal::engine
