// \brief Redistancing a regional level set in its box by the fast sweeping method (Zhao 2005):
// cells next to a sign change keep the distance to the linearly interpolated crossings; the
// rest solve the Godunov upwind |∇φ| = 1 in 2^D sweep orderings, each swept by hyperplanes in
// parallel.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cpu/tracking/levelset_tracker.h"

namespace bubblesim::cpu {

template <int D>
void redistance(RegionalLevelSet<D>& phi, const Grid<D>& grid) {
  const std::size_t count = phi.storedCells();
  if (count == 0) return;
  Index<D> m = phi.hi() - phi.lo();
  std::size_t stride[3] = {1, 1, 1};
  for (int a = 1; a < D; ++a) stride[a] = stride[a - 1] * static_cast<std::size_t>(m[a - 1]);
  const double dx = grid.dx();
  const float band = phi.band();
  const float* v = phi.data();
  std::vector<double> dist(count, band);
  std::vector<char> fixed(count, 0);

#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(count); ++s) {
    const std::size_t n = static_cast<std::size_t>(s);
    const Index<D> c = phi.cellAt(n) - phi.lo();
    const double here = v[n];
    double inverse_sq = 0.0;
    bool crossing = false, on_surface = here == 0.0;
    for (int a = 0; a < D; ++a) {
      double along = std::numeric_limits<double>::infinity();
      for (int side = -1; side <= 1; side += 2) {
        const int k = c[a] + side;
        if (k < 0 || k >= m[a]) continue;
        const double there = v[n + side * static_cast<std::ptrdiff_t>(stride[a])];
        if ((here < 0) == (there < 0)) continue;
        along = std::min(along, dx * here / (here - there));
      }
      if (std::isfinite(along)) {
        crossing = true;
        if (along <= 0)
          on_surface = true;
        else
          inverse_sq += 1.0 / (along * along);
      }
    }
    if (on_surface) {
      dist[n] = 0.0;
      fixed[n] = 1;
    } else if (crossing) {
      // Keep the zero level where advection put it: the cell's own value when it is a plausible
      // distance (not beyond the crossing estimate), else the estimate.
      dist[n] = std::min(std::abs(here), 1.0 / std::sqrt(inverse_sq));
      fixed[n] = 1;
    }
  }

  // The Godunov update of an unfixed cell from its axis neighbours (local index n, cell c).
  auto relax = [&](std::size_t n, const Index<D>& c) {
    if (fixed[n]) return;
    double near[D];
    for (int a = 0; a < D; ++a) {
      near[a] = std::numeric_limits<double>::infinity();
      if (c[a] > 0) near[a] = std::min(near[a], dist[n - stride[a]]);
      if (c[a] < m[a] - 1) near[a] = std::min(near[a], dist[n + stride[a]]);
    }
    std::sort(near, near + D);
    double x = near[0] + dx;
    double sum = near[0], sum_sq = near[0] * near[0];
    for (int k = 1; k < D && x > near[k]; ++k) {
      sum += near[k];
      sum_sq += near[k] * near[k];
      const double kk = k + 1.0;
      const double disc = sum * sum - kk * (sum_sq - dx * dx);
      x = (sum + std::sqrt(std::max(0.0, disc))) / kk;
    }
    dist[n] = std::min(dist[n], x);
  };
  auto localIndex = [&](const Index<D>& c) {
    std::size_t n = 0;
    for (int a = 0; a < D; ++a) n += static_cast<std::size_t>(c[a]) * stride[a];
    return n;
  };

  // Sweeps: each of the 2^D orderings, updating the unfixed cells from their upwind neighbours.
  // A cell reads only its axis neighbours: in the raster order (x fastest) the upwind ones are
  // already updated and the downwind ones not, exactly as when the sweep advances by hyperplanes
  // Σ c'_a = const (c' the cell in the ordering's directions), whose cells are independent
  // (Detrixhe et al. 2013). So the threads take a hyperplane at a time and the result is the
  // serial sweep's, bit for bit. One thread, or hyperplanes too small to pay for a parallel
  // loop each (under kCellsPerPlane on average: a 2D bubble at 80×160 swept 4× slower on two
  // threads than on one), sweep in raster order, which also reads memory in order.
  constexpr std::size_t kCellsPerPlane = 512;
  int planes = 1;
  for (int a = 0; a < D; ++a) planes += m[a] - 1;
  const bool parallel =
      omp_get_max_threads() > 1 && count >= kCellsPerPlane * static_cast<std::size_t>(planes);
  for (int order = 0; order < (1 << D); ++order) {
    auto backwards = [&](int a) { return ((order >> a) & 1) != 0; };
    if (!parallel) {
      Index<D> c;
      for (int a = 0; a < D; ++a) c[a] = backwards(a) ? m[a] - 1 : 0;
      for (std::size_t visited = 0; visited < count; ++visited) {
        relax(localIndex(c), c);
        // Next cell of this ordering, x fastest.
        for (int a = 0; a < D; ++a) {
          if (backwards(a) ? --c[a] >= 0 : ++c[a] < m[a]) break;
          c[a] = backwards(a) ? m[a] - 1 : 0;
        }
      }
      continue;
    }
    const int last_plane = planes - 1;
    const int tail = D == 3 ? m[2] - 1 : 0;  // the largest c'_2
    for (int plane = 0; plane <= last_plane; ++plane) {
      // Cells with c'_0 + c'_1 (+ c'_2) = plane, rows of c'_0 shared among the threads.
      const int first0 = std::max(0, plane - (m[1] - 1) - tail), last0 = std::min(m[0] - 1, plane);
#pragma omp parallel for schedule(static)
      for (int i = first0; i <= last0; ++i) {
        const int rest = plane - i;  // c'_1 (+ c'_2)
        const int first1 = std::max(0, rest - tail), last1 = std::min(m[1] - 1, rest);
        for (int j = first1; j <= last1; ++j) {
          Index<D> c;
          c[0] = backwards(0) ? m[0] - 1 - i : i;
          c[1] = backwards(1) ? m[1] - 1 - j : j;
          if constexpr (D == 3) c[2] = backwards(2) ? m[2] - 1 - (rest - j) : rest - j;
          relax(localIndex(c), c);
        }
      }
    }
  }

  for (std::size_t n = 0; n < count; ++n) {
    const double sign = v[n] < 0 ? -1.0 : 1.0;
    phi.setStored(n, static_cast<float>(sign * std::min<double>(dist[n], band)));
  }
}

template void redistance<2>(RegionalLevelSet<2>&, const Grid<2>&);
template void redistance<3>(RegionalLevelSet<3>&, const Grid<3>&);

}  // namespace bubblesim::cpu
