#include "melange/neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "fjord/error.hpp"

namespace fjord::melange {
namespace {

struct Grid {
    double x0 = 0, y0 = 0, inv_cell = 1;
    long nx = 1, ny = 1;
    long cell_x(double x) const { return cell((x - x0) * inv_cell, nx); }
    long cell_y(double y) const { return cell((y - y0) * inv_cell, ny); }
    // Clamped before the conversion, which is undefined for NaN and for
    // values beyond long: a blown-up element (NaN) lands in cell 0 and the
    // step's own check reports it, with its id (Melange::advance).
    static long cell(double c, long n) {
        return c >= 0.0 ? static_cast<long>(std::min(c, static_cast<double>(n - 1))) : 0L;
    }
};

struct Box {
    double xmin, ymin, xmax, ymax;
};

Grid make_grid(const std::vector<Box>& boxes, double cell) {
    Grid g;
    double xmin = std::numeric_limits<double>::max(), ymin = xmin;
    double xmax = std::numeric_limits<double>::lowest(), ymax = xmax;
    for (const Box& b : boxes) {
        // The extent of the finite boxes only (see Grid::cell).
        if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) || !std::isfinite(b.ymax))
            continue;
        xmin = std::min(xmin, b.xmin);
        ymin = std::min(ymin, b.ymin);
        xmax = std::max(xmax, b.xmax);
        ymax = std::max(ymax, b.ymax);
    }
    if (!(xmin <= xmax)) xmin = xmax = ymin = ymax = 0.0;  // no finite box
    const double wx = xmax - xmin, wy = ymax - ymin;
    if (!std::isfinite(wx * wy)) throw NumericalError("the neighbour grid: elements more than 1e150 m apart");
    // Scattered elements (a far-flung iceberg, huge coordinates) would ask
    // for more cells than there is memory. A coarser grid finds the same
    // pairs (a cell at least the search range is all it needs), so the cells
    // grow until there are at most max_cells of them.
    const double max_cells = std::max(double{1 << 20}, 4.0 * static_cast<double>(boxes.size()));
    if (std::ceil(wx / cell) * std::ceil(wy / cell) > max_cells) cell = std::max(cell, std::sqrt(wx * wy / max_cells));
    while (std::ceil(wx / cell) * std::ceil(wy / cell) > max_cells) cell *= 2.0;  // thin extents: one side dominates
    g.x0 = xmin;
    g.y0 = ymin;
    g.inv_cell = 1.0 / cell;
    g.nx = std::max(1L, static_cast<long>(std::ceil(wx / cell)));
    g.ny = std::max(1L, static_cast<long>(std::ceil(wy / cell)));
    return g;
}

// Compressed cell -> element lists (CSR): each element in every cell its box covers.
void bin_boxes(const Grid& g, const std::vector<Box>& boxes, std::vector<std::uint32_t>& start,
               std::vector<std::uint32_t>& members) {
    const std::size_t ncell = static_cast<std::size_t>(g.nx * g.ny);
    start.assign(ncell + 1, 0);
    auto for_cells = [&](const Box& b, auto&& fn) {
        for (long cy = g.cell_y(b.ymin); cy <= g.cell_y(b.ymax); ++cy)
            for (long cx = g.cell_x(b.xmin); cx <= g.cell_x(b.xmax); ++cx) fn(static_cast<std::size_t>(cy * g.nx + cx));
    };
    for (const Box& b : boxes) for_cells(b, [&](std::size_t c) { ++start[c + 1]; });
    std::partial_sum(start.begin(), start.end(), start.begin());
    members.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t k = 0; k < boxes.size(); ++k) for_cells(boxes[k], [&](std::size_t c) { members[fill[c]++] = k; });
}

}  // namespace

PairList build_pair_list(const Elements& e, const NeighbourParams& p, const PairList& previous) {
    const std::size_t n = e.size();
    const double half_skin = 0.5 * p.skin_m;
    std::vector<Box> boxes(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double r = e.radius_m[k] + half_skin;
        boxes[k] = {e.x_m[k] - r, e.y_m[k] - r, e.x_m[k] + r, e.y_m[k] + r};
    }
    PairList out;
    if (n < 2) return out;
    const Grid g = make_grid(boxes, p.cell_size_m);
    std::vector<std::uint32_t> start, members;
    bin_boxes(g, boxes, start, members);

    std::vector<std::uint64_t> keys;
    for (std::size_t c = 0; c + 1 < start.size(); ++c) {
        for (std::uint32_t u = start[c]; u < start[c + 1]; ++u) {
            const std::uint32_t a = members[u];
            for (std::uint32_t w = u + 1; w < start[c + 1]; ++w) {
                const std::uint32_t b = members[w];
                if (e.inv_mass_per_kg[a] == 0.0 && e.inv_mass_per_kg[b] == 0.0) continue;
                const Box& A = boxes[a];
                const Box& B = boxes[b];
                const double ox = std::max(A.xmin, B.xmin), oy = std::max(A.ymin, B.ymin);
                if (ox > std::min(A.xmax, B.xmax) || oy > std::min(A.ymax, B.ymax)) continue;
                if (static_cast<std::size_t>(g.cell_y(oy) * g.nx + g.cell_x(ox)) != c) continue;  // tested elsewhere
                const double dx = e.x_m[b] - e.x_m[a], dy = e.y_m[b] - e.y_m[a];
                const double reach = e.radius_m[a] + e.radius_m[b] + p.skin_m;
                if (dx * dx + dy * dy >= reach * reach) continue;
                const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
                keys.push_back(lo << 32 | hi);
            }
        }
    }
    std::sort(keys.begin(), keys.end());
    out.i.resize(keys.size());
    out.j.resize(keys.size());
    out.tangential_m.assign(keys.size(), 0.0);
    std::size_t old = 0;
    for (std::size_t k = 0; k < keys.size(); ++k) {
        out.i[k] = static_cast<std::uint32_t>(keys[k] >> 32);
        out.j[k] = static_cast<std::uint32_t>(keys[k] & 0xffffffffu);
        // Both lists are sorted by (i, j): a merge carries the contact history over.
        while (old < previous.size() &&
               (std::uint64_t{previous.i[old]} << 32 | previous.j[old]) < keys[k])
            ++old;
        if (old < previous.size() && (std::uint64_t{previous.i[old]} << 32 | previous.j[old]) == keys[k])
            out.tangential_m[k] = previous.tangential_m[old];
    }
    return out;
}

}  // namespace fjord::melange
