#include "melange/scene/channel.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fjord/error.hpp"
#include "fjord/limits.hpp"

namespace fjord::melange {
namespace {

// --- random numbers ------------------------------------------------------
// std::normal_distribution and std::uniform_real_distribution use algorithms
// that differ between standard libraries; these are written out so that a seed
// gives the same mélange everywhere (up to libm's last-bit rounding of log/cos/sin/exp).

// Uniform in the open interval (0, 1): the top 52 bits k of one draw give
// (k + 1/2) / 2^52, exact in a double and never 0 or 1 (so log(u) is finite).
double uniform_open01(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 12) + 0.5) * 0x1p-52; }

double uniform_in(double a, double b, std::mt19937_64& rng) { return a + (b - a) * uniform_open01(rng); }

// Box–Muller: two independent standard normals from two uniforms.
std::array<double, 2> standard_normal_pair(std::mt19937_64& rng) {
    const double u1 = uniform_open01(rng);
    const double u2 = uniform_open01(rng);
    const double rho = std::sqrt(-2.0 * std::log(u1));
    const double phi = 2.0 * std::numbers::pi * u2;
    return {rho * std::cos(phi), rho * std::sin(phi)};
}

std::string num(double v) {
    std::array<char, 32> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return {buf.data(), res.ptr};
}

// Share of ln r ~ N(mean, sd) inside [r_min, r_max]: the rejection sampler's acceptance rate.
double acceptance_rate(const SizeDistribution& d) {
    if (d.log_radius_sd == 0) {
        const double r = std::exp(d.log_radius_mean);
        return (r >= d.radius_min_m && r <= d.radius_max_m) ? 1.0 : 0.0;
    }
    const auto cdf = [&](double r) {
        return 0.5 * std::erfc(-(std::log(r) - d.log_radius_mean) / (d.log_radius_sd * std::numbers::sqrt2));
    };
    return cdf(d.radius_max_m) - cdf(d.radius_min_m);
}

// A window holding almost none of the distribution would make rejection loop (nearly) forever.
void check_size_distribution(const SizeDistribution& d) {
    const std::string what =
        "size distribution with radius_min_m = " + num(d.radius_min_m) + ", radius_max_m = " + num(d.radius_max_m) +
        ", log_radius_mean = " + num(d.log_radius_mean) + ", log_radius_sd = " + num(d.log_radius_sd);
    if (!(d.radius_min_m > 0 && d.radius_max_m >= d.radius_min_m && d.log_radius_sd >= 0 &&
          std::isfinite(d.radius_max_m) && std::isfinite(d.log_radius_mean) && std::isfinite(d.log_radius_sd))) {
        throw InputError(what + ": needs 0 < radius_min_m <= radius_max_m (finite, m) and log_radius_sd >= 0");
    }
    if (acceptance_rate(d) < 1e-6) {
        throw InputError(what +
                         ": the radius window holds almost none of the log-normal; widen it or move "
                         "log_radius_mean inside it");
    }
}

// --- geometry ------------------------------------------------------------
double narrowing_centre_x(const ChannelParams& c) { return c.head_x_m + c.narrowing_x_m; }

double half_width_slope(const ChannelParams& c, double x_m) {
    if (c.shape == ChannelShape::straight) return 0.0;
    const double u = (x_m - narrowing_centre_x(c)) / c.narrowing_length_m;
    return 2.0 * c.narrowing_m * u * std::exp(-u * u) / c.narrowing_length_m;
}

// Half-width is unimodal in x (monotone on each side of the narrowing centre),
// so its minimum over [a, b] is at an end or at the centre if that lies inside.
double min_half_width(const ChannelParams& c, double a, double b) {
    const double mid = std::clamp(narrowing_centre_x(c), a, b);
    return std::min({half_width_m(c, a), half_width_m(c, b), half_width_m(c, mid)});
}

double max_half_width(const ChannelParams& c) {
    const double widening = c.shape == ChannelShape::narrowed ? std::max(0.0, -c.narrowing_m) : 0.0;
    return 0.5 * c.width_m + widening;
}

// Centre of the upper-side wall disk that touches the wall face at x: offset by
// the radius along the face's outward normal (-h', 1)/sqrt(1 + h'^2). A purely
// vertical offset would let the disks poke into the channel where the face is
// steep: at the narrowing the slope reaches narrowing * sqrt(2/e) / L_n, 1.7 for
// the defaults, and a vertical offset of 100 m is then only 50 m from the face.
std::array<double, 2> upper_wall_centre(const ChannelParams& c, double x_m) {
    const double slope = half_width_slope(c, x_m);
    const double norm = std::hypot(1.0, slope);
    return {x_m - c.wall_radius_m * slope / norm, half_width_m(c, x_m) + c.wall_radius_m / norm};
}

// The next face position whose wall centre is wall_spacing (straight-line) from
// the one at x_prev. Along a straight wall this is x_prev + wall_spacing exactly;
// where the face is steep it is nearer, so the wall has no wider gaps there.
double next_wall_x(const ChannelParams& c, double x_prev) {
    const auto p = upper_wall_centre(c, x_prev);
    const auto far_enough = [&](double x) {
        const auto q = upper_wall_centre(c, x);
        return std::hypot(q[0] - p[0], q[1] - p[1]) >= c.wall_spacing_m;
    };
    // march in eighths of the spacing to the first crossing, then bisect; `hi` always satisfies far_enough
    const double step = c.wall_spacing_m / 8.0;
    double lo = x_prev;
    double hi = x_prev + step;
    while (!far_enough(hi)) {
        lo = hi;
        hi += step;
        if (!(hi > lo))  // the step is lost in rounding at this x: the walls would never end
            throw InputError("channel: wall_spacing_m = " + num(c.wall_spacing_m) +
                             " is below the resolution of x = " + num(lo) +
                             " m; place the channel nearer x = 0 or raise wall_spacing_m");
    }
    for (int i = 0; i < 64; ++i) {
        const double mid = 0.5 * (lo + hi);
        (far_enough(mid) ? hi : lo) = mid;
    }
    return hi;
}

void check_wall_params(const ChannelParams& c) {
    if (!(c.wall_radius_m > 0 && c.wall_spacing_m > 0)) {
        throw InputError("channel: wall_radius_m = " + num(c.wall_radius_m) +
                         " and wall_spacing_m = " + num(c.wall_spacing_m) + " must both be positive (m)");
    }
}

// --- placement -----------------------------------------------------------
// Uniform bucket grid over the placement box. Each placed disk is listed in
// every cell its bounding box touches, so a candidate checks only the cells its
// own box (grown by the gap) touches, however widely the radii spread: two disks
// closer than the gap have intersecting boxes and so share a cell.
class DiskGrid {
public:
    DiskGrid(double x0, double y0, double x1, double y1, double cell)
        : m_x0(x0),
          m_y0(y0),
          m_cell(cell),
          m_nx(cell_count(x1 - x0, cell)),
          m_ny(cell_count(y1 - y0, cell)),
          m_cells(m_nx * m_ny) {}

    bool is_free(double x, double y, double r, double gap, const Placement& p) const {
        const Range b = cells_of(x, y, r + gap);
        for (std::size_t iy = b.iy0; iy <= b.iy1; ++iy) {
            for (std::size_t ix = b.ix0; ix <= b.ix1; ++ix) {
                for (const std::uint32_t j : m_cells[iy * m_nx + ix]) {
                    const double dx = x - p.x_m[j];
                    const double dy = y - p.y_m[j];
                    const double reach = r + p.radius_m[j] + gap;
                    if (dx * dx + dy * dy < reach * reach) return false;
                }
            }
        }
        return true;
    }

    void insert(std::uint32_t index, double x, double y, double r) {
        const Range b = cells_of(x, y, r);
        for (std::size_t iy = b.iy0; iy <= b.iy1; ++iy) {
            for (std::size_t ix = b.ix0; ix <= b.ix1; ++ix) m_cells[iy * m_nx + ix].push_back(index);
        }
    }

private:
    struct Range {
        std::size_t ix0, ix1, iy0, iy1;
    };

    static std::size_t cell_count(double extent, double cell) {
        return extent > cell ? static_cast<std::size_t>(std::ceil(extent / cell)) : 1;
    }

    // Clamping is safe: every disk lies inside the box, so clamped cells only merge edge cells.
    static std::size_t clamp_index(double offset, double cell, std::size_t n) {
        const double k = std::floor(offset / cell);
        return k <= 0 ? 0 : std::min(n - 1, static_cast<std::size_t>(k));
    }

    Range cells_of(double x, double y, double reach) const {
        return {clamp_index(x - reach - m_x0, m_cell, m_nx), clamp_index(x + reach - m_x0, m_cell, m_nx),
                clamp_index(y - reach - m_y0, m_cell, m_ny), clamp_index(y + reach - m_y0, m_cell, m_ny)};
    }

    double m_x0, m_y0, m_cell;
    std::size_t m_nx, m_ny;
    std::vector<std::vector<std::uint32_t>> m_cells;
};

// One disk: up to `attempts` uniform candidates, the first free one is taken.
bool try_place(const ChannelParams& c, double r, double x0, double x1, double gap, std::size_t attempts,
               std::mt19937_64& rng, DiskGrid& grid, Placement& out) {
    if (x1 - x0 < 2.0 * r) return false;
    for (std::size_t a = 0; a < attempts; ++a) {
        const double x = uniform_in(x0 + r, x1 - r, rng);
        // the narrowest half-width the disk (grown by the gap) spans keeps it off a converging wall
        const double y_max = min_half_width(c, x - r - gap, x + r + gap) - r - gap;
        if (y_max < 0) continue;
        const double y = uniform_in(-y_max, y_max, rng);
        if (!grid.is_free(x, y, r, gap, out)) continue;
        grid.insert(static_cast<std::uint32_t>(out.x_m.size()), x, y, r);
        out.x_m.push_back(x);
        out.y_m.push_back(y);
        out.radius_m.push_back(r);
        return true;
    }
    return false;
}

}  // namespace

double half_width_m(const ChannelParams& c, double x_m) {
    const double half = 0.5 * c.width_m;
    if (c.shape == ChannelShape::straight) return half;
    const double u = (x_m - narrowing_centre_x(c)) / c.narrowing_length_m;
    return half - c.narrowing_m * std::exp(-u * u);  // MODEL.md §1 "Channel geometry"
}

// Walls run from one spacing (or head_room) behind the head (so the terminus corner is lined)
// to head + length. Each element's derived state is set as it is added.
void add_channel_walls(Elements& e, const ChannelParams& c, double density_kg_m3) {
    check_wall_params(c);
    const double r = c.wall_radius_m;
    const double end_x = c.head_x_m + c.length_m + 1e-9 * c.wall_spacing_m;  // keep a wall that lands on the end
    const double start_x = c.head_x_m - std::max(c.wall_spacing_m, c.head_room_m);
    // At least (end - start) / spacing disks per side (more where a narrowed face is steep).
    const double per_side = (end_x - start_x) / c.wall_spacing_m;
    if (!limits::within(2.0 * per_side, limits::channel_disks))
        throw InputError("channel: length_m = " + num(c.length_m) + " and head_room_m = " + num(c.head_room_m) +
                         " lined at wall_spacing_m = " + num(c.wall_spacing_m) + " need " + limits::text(2.0 * per_side) +
                         " wall disks; the limit is " + limits::text(limits::channel_disks) +
                         ": raise wall_spacing_m or shorten the channel");
    std::size_t disks = 0;
    for (double x = start_x; x <= end_x; x = next_wall_x(c, x)) {
        const auto [cx, cy] = upper_wall_centre(c, x);
        if (++disks > limits::channel_disks / 2)
            throw InputError("channel: the walls need more than " + limits::text(limits::channel_disks) +
                             " disks (length_m = " + num(c.length_m) + ", wall_spacing_m = " + num(c.wall_spacing_m) +
                             "): raise wall_spacing_m or shorten the channel");
        for (const double side : {1.0, -1.0}) {
            const std::size_t i = e.add(cx, side * cy, r, 2.0 * r, density_kg_m3, Kind::wall);
            e.set_kind(i, Kind::wall);
        }
    }
}

// Both rows hold the same y positions, centred on the axis, with the outermost
// centres at most wall_radius inside the faces (terminus_edge = inside: as the
// study's deck, two rows of 25 at |y| <= 2400 m in a 5 km channel) or at most
// on the faces (wall). The terminus never pushes a wall disk (neither moves
// in response), so an edge disk reaching into the wall's disks costs nothing.
double terminus_spacing_m(const ChannelParams& c) { return std::max(c.wall_spacing_m, 2.0 * c.wall_radius_m); }

std::size_t add_terminus_line(Elements& e, const ChannelParams& c, double density_kg_m3) {
    check_wall_params(c);
    const double r = c.wall_radius_m;
    const double s = terminus_spacing_m(c);
    const double reach = half_width_m(c, c.head_x_m) - (c.terminus_edge == TerminusEdge::inside ? r : 0.0);
    if (reach < 0) {
        throw InputError("channel: half-width " + num(half_width_m(c, c.head_x_m)) +
                         " m at the head is below wall_radius_m = " + num(r) + "; the terminus does not fit");
    }
    const double row = std::floor(2.0 * reach / s + 1e-9) + 1.0;
    if (!limits::within(2.0 * row, limits::channel_disks))
        throw InputError("channel: the terminus line across " + num(2.0 * reach) + " m at a spacing of " + num(s) +
                         " m needs " + limits::text(2.0 * row) + " disks; the limit is " +
                         limits::text(limits::channel_disks) + ": raise wall_spacing_m or narrow the channel");
    const auto per_row = static_cast<std::size_t>(row);
    const double y0 = -0.5 * static_cast<double>(per_row - 1) * s;
    for (const double x : {c.head_x_m, c.head_x_m - s}) {
        for (std::size_t k = 0; k < per_row; ++k) {
            const std::size_t i = e.add(x, y0 + static_cast<double>(k) * s, r, 2.0 * r, density_kg_m3, Kind::terminus);
            e.set_kind(i, Kind::terminus);
        }
    }
    return 2 * per_row;
}

// Rejection sampling of the truncated log-normal (MODEL.md §1 "Iceberg size
// distribution"); the radius that crosses the target area is kept.
std::vector<double> sample_radii_to_area(const SizeDistribution& d, double target_area_m2, std::mt19937_64& rng) {
    check_size_distribution(d);
    std::vector<double> radii;
    double area = 0.0;
    while (area < target_area_m2) {
        for (const double z : standard_normal_pair(rng)) {
            const double r = std::exp(d.log_radius_mean + d.log_radius_sd * z);
            if (r < d.radius_min_m || r > d.radius_max_m || area >= target_area_m2) continue;
            radii.push_back(r);
            area += std::numbers::pi * r * r;
        }
    }
    return radii;
}

// Closed form: each side loses narrowing * exp(-u^2), u = (x - x_n)/L_n, and
// the integral of exp(-u^2) dx is L_n sqrt(pi)/2 [erf(u1) - erf(u0)].
// Signed like an integral (negative for x1 < x0).
double channel_area_m2(const ChannelParams& c, double x0_m, double x1_m) {
    const double straight = c.width_m * (x1_m - x0_m);
    if (c.shape == ChannelShape::straight) return straight;
    const double xn = narrowing_centre_x(c);
    const double l = c.narrowing_length_m;
    const double lost_per_side =
        c.narrowing_m * l * 0.5 * std::sqrt(std::numbers::pi) * (std::erf((x1_m - xn) / l) - std::erf((x0_m - xn) / l));
    return straight - 2.0 * lost_per_side;
}

Placement place_disks(const ChannelParams& c, std::vector<double> radii_m, double x0_m, double x1_m, double min_gap_m,
                      std::mt19937_64& rng, std::size_t attempts_per_disk) {
    std::sort(radii_m.begin(), radii_m.end(), std::greater<>());
    Placement out;
    if (radii_m.empty()) return out;
    if (!(radii_m.back() > 0 && x1_m > x0_m && min_gap_m >= 0)) {
        throw std::invalid_argument("place_disks: needs positive radii, x1 > x0 and min_gap >= 0");
    }
    const double y_reach = max_half_width(c);
    // Cells about the smallest disk's size keep lists short; the floor caps the grid at about a million cells.
    const double cell = std::max(2.0 * radii_m.back() + min_gap_m, std::sqrt((x1_m - x0_m) * 2.0 * y_reach / 1e6));
    DiskGrid grid(x0_m, -y_reach, x1_m, y_reach, cell);
    for (const double r : radii_m) {
        if (!try_place(c, r, x0_m, x1_m, min_gap_m, attempts_per_disk, rng, grid, out)) ++out.rejected;
    }
    return out;
}

}  // namespace fjord::melange
