#include "melange/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <numbers>
#include <random>
#include <sstream>

#include "fjord/error.hpp"
#include "fjord/limits.hpp"
#include "melange/neighbour.hpp"

namespace fjord::melange {
namespace {

// The elements old[0], old[1], ... of `e` as a new element array; `bonds`
// are re-indexed and bonds of elements not taken are removed.
Elements reordered(const Elements& e, const std::vector<std::size_t>& old,
                   std::vector<std::array<std::uint32_t, 2>>& bonds) {
    Elements out;
    std::vector<std::uint32_t> new_index(e.size(), std::numeric_limits<std::uint32_t>::max());
    for (std::size_t i : old) {
        new_index[i] = static_cast<std::uint32_t>(
            out.add(e.x_m[i], e.y_m[i], e.radius_m[i], e.thickness_m[i], e.density_kg_m3[i], e.kind[i]));
        out.vx_m_s.back() = e.vx_m_s[i];
        out.vy_m_s.back() = e.vy_m_s[i];
        out.angle_rad.back() = e.angle_rad[i];
        out.omega_rad_s.back() = e.omega_rad_s[i];
        out.id.back() = e.id[i];
    }
    std::vector<std::array<std::uint32_t, 2>> kept;
    constexpr std::uint32_t gone = std::numeric_limits<std::uint32_t>::max();
    for (const auto& b : bonds)
        if (new_index[b[0]] != gone && new_index[b[1]] != gone) kept.push_back({new_index[b[0]], new_index[b[1]]});
    bonds = std::move(kept);
    out.update_derived();
    return out;
}

Elements without(const Elements& e, const std::vector<bool>& drop, std::vector<std::array<std::uint32_t, 2>>& bonds) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < e.size(); ++i)
        if (!drop[i]) keep.push_back(i);
    return reordered(e, keep, bonds);
}

// Largest overlap of any pair relative to the pair's smaller radius.
double max_relative_overlap(const Elements& e) {
    const PairList pairs = build_pair_list(e, {0.0, 100.0}, {});
    double worst = 0.0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint32_t i = pairs.i[k], j = pairs.j[k];
        const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]);
        worst = std::max(worst, overlap / std::min(e.radius_m[i], e.radius_m[j]));
    }
    return worst;
}

void bring_to_rest(Elements& e) {
    std::fill(e.vx_m_s.begin(), e.vx_m_s.end(), 0.0);
    std::fill(e.vy_m_s.begin(), e.vy_m_s.end(), 0.0);
    std::fill(e.omega_rad_s.begin(), e.omega_rad_s.end(), 0.0);
}

// Sets the radii of the growing icebergs to scale * final radius (thickness = diameter).
void set_growth(Elements& e, const std::vector<std::size_t>& grow, const std::vector<double>& final_r, double scale) {
    for (std::size_t k = 0; k < grow.size(); ++k) {
        e.radius_m[grow[k]] = scale * final_r[k];
        e.thickness_m[grow[k]] = 2.0 * scale * final_r[k];
    }
}

void add_icebergs(Elements& e, const Placement& pl, double density, std::vector<std::size_t>* indices) {
    for (std::size_t k = 0; k < pl.radius_m.size(); ++k) {
        const std::size_t i = e.add(pl.x_m[k], pl.y_m[k], pl.radius_m[k], 2.0 * pl.radius_m[k], density, Kind::iceberg);
        if (indices) indices->push_back(i);
    }
}

}  // namespace

Scene build_scene(const BuildParams& b, const DemParams& dem, int threads) {
    const ChannelParams& c = b.channel;
    std::mt19937_64 rng(b.seed);
    Scene scene;
    scene.channel = c;
    scene.terminus_width_m = 2.0 * half_width_m(c, c.head_x_m);
    Elements e;
    add_channel_walls(e, c, b.density_kg_m3);
    add_terminus_line(e, c, b.density_kg_m3);
    const double x0 = c.head_x_m + c.wall_radius_m;  // terminus front
    const double x1 = c.head_x_m + b.melange_length_m;

    // Temporary barrier across the channel at the mélange's down-fjord end
    // (terminus lines put their second row one spacing up-fjord of head_x).
    ChannelParams barrier = c;
    barrier.head_x_m = x1 + c.wall_radius_m + terminus_spacing_m(c);
    const std::size_t barrier_begin = e.size();
    add_terminus_line(e, barrier, b.density_kg_m3);
    for (std::size_t i = barrier_begin; i < e.size(); ++i) e.kind[i] = Kind::wall;
    const std::size_t barrier_end = e.size();

    // Main mélange: placed at a loose fraction, then grown to full size.
    constexpr double placement_fraction = 0.40;
    const double scale0 = std::min(1.0, std::sqrt(placement_fraction / b.packing_fraction));
    std::vector<double> radii = sample_radii_to_area(b.sizes, b.packing_fraction * channel_area_m2(c, x0, x1), rng);
    for (double& r : radii) r *= scale0;
    Placement main = place_disks(c, radii, x0, x1, 0.5, rng);
    std::vector<double> final_r = main.radius_m;
    for (double& r : final_r) r /= scale0;
    std::vector<std::size_t> grow;
    add_icebergs(e, main, b.density_kg_m3, &grow);

    std::size_t buffer_count = 0, buffer_rejected = 0;
    if (b.buffer_length_m > 0) {
        // beyond the barrier's down-fjord row
        const double bx0 = barrier.head_x_m + c.wall_radius_m + 1.0, bx1 = x1 + b.buffer_length_m;
        if (bx1 > bx0) {
            Placement buf = place_disks(
                c, sample_radii_to_area(b.sizes, b.buffer_packing_fraction * channel_area_m2(c, bx0, bx1), rng), bx0,
                bx1, 0.5, rng);
            add_icebergs(e, buf, b.density_kg_m3, nullptr);
            buffer_count = buf.radius_m.size();
            buffer_rejected = buf.rejected;
        }
    }
    e.update_derived();

    // Growth: about 0.25 % per stage, each followed by a short relaxation and a
    // quench (velocities to zero), so overlaps stay small and nothing is
    // thrown. The contact damping of the thickest pairs relaxes overlaps on a
    // time scale gamma m*/K of minutes, and friction blocks rearrangement, so
    // growth runs frictionless with 1 % of the damping (a packing algorithm,
    // not physics); the relaxation afterwards uses the scenario's contact law.
    // The step is the stable step of the smallest (initial) sizes.
    DemParams build_dem = dem;
    build_dem.dt_s = 0.0;
    // Growing disks push their overlaps apart from rest: energy from nothing,
    // which is the point of a packing algorithm, not a blow-up.
    build_dem.energy_jump_factor = std::numeric_limits<double>::infinity();
    DemParams grow_dem = build_dem;
    grow_dem.contact.friction = 0.0;
    grow_dem.contact.normal_damping_per_m_s *= 0.01;
    grow_dem.contact.tangential_damping_per_m_s *= 0.01;
    Melange model(std::move(e), grow_dem, threads);
    // The relaxation's steps, checked (fjord/limits.hpp) before the growth
    // with the growth's step, and again with its own.
    const auto relax_steps = [&](double dt_s) {
        const double steps = b.relax_time_s / dt_s;
        if (!limits::within(steps, limits::dem_steps))
            throw InputError("key 'melange.initial.relax_time_s' = " + limits::text(b.relax_time_s) +
                             " s at the scene's stable step of " + limits::text(dt_s) + " s takes " +
                             limits::text(steps) + " DEM steps; the limit is " + limits::text(limits::dem_steps) +
                             ": shorten melange.initial.relax_time_s");
        return steps;
    };
    relax_steps(model.dt_s());
    // Each stage relaxes in quenched chunks until no overlap exceeds 2 % of
    // the smaller radius; a stage that cannot get there in max_chunks is
    // jammed, and growth stops at that size (reported in the log).
    constexpr double growth_per_stage = 0.0025, overlap_tolerance = 0.02;
    constexpr std::size_t steps_per_chunk = 200;
    constexpr int max_chunks = 100;
    double scale = scale0;
    int stages = 0;
    bool jammed = false;
    const auto tell = [&](const std::string& stage) {
        if (b.progress) b.progress(stage);
    };
    tell("growing " + std::to_string(grow.size()) + " icebergs to full size in stages of 0.25 %");
    int reported = 0;
    while (scale < 1.0 && !jammed) {
        scale = std::min(1.0, scale + growth_per_stage);
        ++stages;
        if (const int decile = static_cast<int>(10.0 * (scale - scale0) / (1.0 - scale0)); decile > reported) {
            reported = decile;
            tell("growth " + std::to_string(10 * decile) + " % done (radii at " + std::to_string(scale) + ")");
        }
        set_growth(model.elements(), grow, final_r, scale);
        model.changed();
        int chunk = 0;
        for (; chunk < max_chunks; ++chunk) {
            model.advance(steps_per_chunk);
            bring_to_rest(model.elements());
            model.changed();  // the next chunk starts from rest, not from the saved half step
            if (max_relative_overlap(model.elements()) < overlap_tolerance) break;
        }
        jammed = chunk == max_chunks;
    }
    std::vector<bool> drop(model.elements().size(), false);
    for (std::size_t i = barrier_begin; i < barrier_end; ++i) drop[i] = true;
    scene.elements = without(model.elements(), drop, scene.bonds);
    tell("relaxing under drag for " + std::to_string(b.relax_time_s) + " s");
    {
        Melange relax(std::move(scene.elements), build_dem, threads);
        relax.advance(static_cast<std::size_t>(relax_steps(relax.dt_s())));
        scene.elements = relax.elements();
    }
    bring_to_rest(scene.elements);

    std::ostringstream log;
    log << "built " << (c.shape == ChannelShape::narrowed ? "narrowed" : "straight") << " channel scene: "
        << main.radius_m.size() << " icebergs in the mélange (" << main.rejected << " radii found no place), "
        << buffer_count << " in the buffer (" << buffer_rejected << " found no place), " << stages
        << " growth stages";
    if (jammed)
        log << "; JAMMED before full size: radii are " << scale << " of the drawn ones, packing fraction "
            << b.packing_fraction * scale * scale << " instead of " << b.packing_fraction;
    log << "; relaxed " << b.relax_time_s << " s";
    scene.log = log.str();
    return scene;
}

void sort_along_fjord(Scene& s) {
    std::vector<std::size_t> order(s.elements.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return s.elements.x_m[a] < s.elements.x_m[b]; });
    s.elements = reordered(s.elements, order, s.bonds);
}

namespace {

const char* terminus_group_name(TerminusGroup g) {
    switch (g) {
        case TerminusGroup::distance: return "distance";
        case TerminusGroup::region: return "region";
        case TerminusGroup::front_row: return "front_row";
    }
    return "?";
}

// The along-fjord range [lo, hi] of the terminus block, and whether an
// element at y lies within the block's across-fjord range.
struct TerminusBlock {
    double lo_m, hi_m;
    bool across_limited;  // distance: the whole box width
};

TerminusBlock terminus_block(const LiggghtsData& d, const ImportParams& p) {
    const auto inside_sides = [&](double y) { return y >= d.ylo_m + p.side_margin_m && y <= d.yhi_m - p.side_margin_m; };
    switch (p.terminus_group) {
        case TerminusGroup::distance:
            return {-std::numeric_limits<double>::infinity(), d.xlo_m + p.terminus_distance_m, false};
        case TerminusGroup::region: return {p.terminus_x_m, p.terminus_x_m + p.terminus_length_m, true};
        case TerminusGroup::front_row: {
            double first = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < d.x_m.size(); ++k)
                if (d.type[k] != 2 && inside_sides(d.y_m[k])) first = std::min(first, d.x_m[k]);
            return {first, first + p.terminus_length_m, true};
        }
    }
    return {0, 0, false};
}

}  // namespace

Scene scene_from_liggghts(const LiggghtsData& d, const ImportParams& p) {
    Scene scene;
    Elements e;
    const TerminusBlock block = terminus_block(d, p);
    const auto in_block = [&](std::size_t k) {
        const bool across = !block.across_limited ||
                            (d.y_m[k] >= d.ylo_m + p.side_margin_m && d.y_m[k] <= d.yhi_m - p.side_margin_m);
        return across && d.x_m[k] >= block.lo_m && (block.across_limited ? d.x_m[k] <= block.hi_m : d.x_m[k] < block.hi_m);
    };
    const auto in_corner = [&](std::size_t k) {
        const bool side = d.y_m[k] < d.ylo_m + p.side_margin_m || d.y_m[k] > d.yhi_m - p.side_margin_m;
        return side && (d.x_m[k] <= block.hi_m || d.x_m[k] >= d.xhi_m - p.corner_length_m);
    };
    double wall_y = std::numeric_limits<double>::max(), wall_r = 0, head = std::numeric_limits<double>::max();
    std::vector<long> frozen_ids;
    for (std::size_t k = 0; k < d.x_m.size(); ++k) {
        const double r = 0.5 * d.diameter_m[k];
        Kind kind = Kind::iceberg;
        if (d.type[k] == 2) {
            kind = Kind::wall;
            wall_y = std::min(wall_y, std::abs(d.y_m[k]));
            wall_r = r;
        } else if (in_block(k)) {
            kind = Kind::terminus;
            head = std::min(head, d.x_m[k]);
        } else if (p.freeze_corners && in_corner(k)) {
            kind = Kind::wall;
            frozen_ids.push_back(d.id[k]);
        }
        e.add(d.x_m[k], d.y_m[k], r, d.thickness_m[k], d.density_kg_m3[k], kind);
        if (!d.vx_m_s.empty()) {
            e.vx_m_s.back() = d.vx_m_s[k];
            e.vy_m_s.back() = d.vy_m_s[k];
            e.omega_rad_s.back() = d.omega_z_rad_s[k];
        }
    }
    if (head == std::numeric_limits<double>::max()) {
        std::ostringstream msg;
        msg << "import: no element of the data file is in the terminus group (melange.initial.terminus_group = \""
            << terminus_group_name(p.terminus_group) << "\": x from " << block.lo_m << " to " << block.hi_m << " m";
        if (block.across_limited) msg << ", y from " << d.ylo_m + p.side_margin_m << " to " << d.yhi_m - p.side_margin_m << " m";
        msg << "; the box is x " << d.xlo_m << " to " << d.xhi_m << " m). A file whose terminus has advanced needs "
            << "terminus_group = \"front_row\", or \"region\" with terminus_x_m at the terminus";
        throw InputError(msg.str());
    }
    e.update_derived();
    double largest_gap = 0;
    std::size_t wide = 0;
    for (const auto& b : d.bonds) {
        scene.bonds.push_back({static_cast<std::uint32_t>(b[0]), static_cast<std::uint32_t>(b[1])});
        const double gap = std::hypot(e.x_m[b[1]] - e.x_m[b[0]], e.y_m[b[1]] - e.y_m[b[0]]) - e.radius_m[b[0]] -
                           e.radius_m[b[1]];
        largest_gap = std::max(largest_gap, gap);
        if (gap > p.formation_gap_m) ++wide;
    }

    // Initial overlaps beyond the tolerance, found on a skin-free pair list.
    std::vector<bool> drop(e.size(), false);
    std::vector<bool> overlapping(e.size(), false);
    std::size_t treated = 0;
    {
        const PairList pairs = build_pair_list(e, {0.0, 100.0}, {});
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const std::uint32_t i = pairs.i[k], j = pairs.j[k];
            const double excess = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]) -
                                  p.overlap_tolerance_m;
            if (excess <= 0) continue;
            // Treat the smaller free element of the pair.
            const std::uint32_t v = (!is_free(e.kind[i]) || (is_free(e.kind[j]) && e.radius_m[j] < e.radius_m[i])) ? j : i;
            if (overlapping[v]) continue;
            overlapping[v] = true;
            ++treated;
            drop[v] = p.overlap_policy == OverlapPolicy::remove;
            if (p.overlap_policy == OverlapPolicy::shrink) e.radius_m[v] = std::max(0.5 * e.radius_m[v], e.radius_m[v] - excess);
        }
    }
    scene.elements = without(e, drop, scene.bonds);

    scene.channel.shape = ChannelShape::straight;
    scene.channel.wall_radius_m = wall_r > 0 ? wall_r : scene.channel.wall_radius_m;
    scene.channel.width_m = wall_r > 0 ? 2.0 * (wall_y - wall_r) : d.yhi_m - d.ylo_m;
    scene.channel.head_x_m = head == std::numeric_limits<double>::max() ? d.xlo_m : head;
    scene.channel.length_m = d.xhi_m - scene.channel.head_x_m;
    scene.terminus_width_m = scene.channel.width_m;
    std::size_t terminus = 0, walls = 0, icebergs = 0;
    double term_lo = std::numeric_limits<double>::max(), term_hi = -term_lo, term_y = 0;
    for (std::size_t i = 0; i < scene.elements.size(); ++i) {
        const Elements& s = scene.elements;
        if (s.kind[i] == Kind::terminus) {
            ++terminus;
            term_lo = std::min(term_lo, s.x_m[i]);
            term_hi = std::max(term_hi, s.x_m[i]);
            term_y = std::max(term_y, std::abs(s.y_m[i]) + s.radius_m[i]);
        } else if (s.kind[i] == Kind::wall) {
            ++walls;
        } else {
            ++icebergs;
        }
    }
    std::ostringstream log;
    log << "imported " << d.x_m.size() << " elements and " << d.bonds.size() << " bonds; " << treated
        << " elements overlapping by more than " << p.overlap_tolerance_m << " m were "
        << (p.overlap_policy == OverlapPolicy::remove ? "removed" : p.overlap_policy == OverlapPolicy::shrink ? "shrunk" : "kept")
        << "; channel width " << scene.channel.width_m << " m";
    log << "\nimport groups: terminus " << terminus << " elements (terminus_group = \""
        << terminus_group_name(p.terminus_group) << "\", centres at x " << term_lo << " to " << term_hi
        << " m, reaching |y| = " << term_y << " m); walls " << walls - frozen_ids.size() << " (type 2)";
    if (p.freeze_corners) {
        log << " and " << frozen_ids.size() << " frozen corner elements (file ids";
        for (std::size_t k = 0; k < frozen_ids.size() && k < 20; ++k) log << ' ' << frozen_ids[k];
        if (frozen_ids.size() > 20) log << " ...";
        log << ")";
    }
    log << "; icebergs " << icebergs;
    log << "\nimport bonds: all " << scene.bonds.size() << " bonds of the file's kept elements as given, with zero "
        << "initial loads, whatever their gap (largest " << largest_gap << " m; " << wide << " wider than "
        << p.formation_gap_m << " m)";
    scene.log = log.str();
    return scene;
}

}  // namespace fjord::melange
