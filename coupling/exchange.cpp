// The exchange maps; conventions in exchange.hpp.
#include "coupling/exchange.hpp"

#include <algorithm>
#include <cmath>

#include "fjord/error.hpp"
#include "fjord/limits.hpp"

namespace fjord::coupling {

Frame frame_at_start(double front_x_glacier_m, double terminus_x_dem_m) {
    return Frame{front_x_glacier_m - terminus_x_dem_m};
}

glacier::Drivers force_driver(const melange::IntervalDiagnostics& interval, glacier::Drivers others) {
    const double F = interval.mean_buttressing_force_N_m;
    others.melange_force_N_m = [F](double) { return F; };
    return others;
}

glacier::Drivers force_driver(double force_N_m, glacier::Drivers others) {
    others.melange_force_N_m = [force_N_m](double) { return force_N_m; };
    return others;
}

double terminus_velocity_m_s(double front_start_x_m, double front_end_x_m, double duration_s) {
    return duration_s > 0 ? (front_end_x_m - front_start_x_m) / duration_s : 0.0;
}

ExchangeInterval next_exchange_interval(const config::CouplingConfig& c, double previous_dt_c_s,
                                        double since_event_s, double max_speed_m_s) {
    if (since_event_s < c.after_event_s) return {c.dt_min_s, io::ExchangeReason::after_event};
    if (max_speed_m_s > c.fast_speed_m_s) return {c.dt_min_s, io::ExchangeReason::fast};
    return {std::clamp(2.0 * previous_dt_c_s, c.dt_min_s, c.dt_max_s), io::ExchangeReason::quiescent};
}

CalvedIcebergs calved_icebergs(const CalvedBlock& b, const melange::Elements& scene, double overlap_tolerance_m) {
    CalvedIcebergs out;
    out.block_volume_m3 = b.length_m * b.thickness_m * b.width_m;
    const double count = std::max(1.0, std::floor(b.width_m / b.length_m));
    if (!limits::within(count, limits::calved_icebergs))
        throw InputError("a calved block " + limits::text(b.length_m) + " m long across " + limits::text(b.width_m) +
                         " m enters as " + limits::text(count) + " icebergs; the limit is " +
                         limits::text(limits::calved_icebergs) +
                         ": raise glacier.calving.aspect_ratio or glacier.calving.width_fraction (the block is "
                         "width_fraction aspect_ratio h_g long)");
    const auto n = static_cast<std::size_t>(count);
    const double spacing = b.width_m / static_cast<double>(n);
    const double r = 0.5 * std::min(b.length_m, spacing);
    const double x = b.front_x_m + 0.5 * b.length_m;
    for (std::size_t k = 0; k < n; ++k) {
        const double y = -0.5 * b.width_m + (static_cast<double>(k) + 0.5) * spacing;
        bool clear = true;
        for (std::size_t i = 0; i < scene.size() && clear; ++i)
            clear = std::hypot(scene.x_m[i] - x, scene.y_m[i] - y) > scene.radius_m[i] + r - overlap_tolerance_m;
        if (!clear) continue;
        melange::NewElement e;
        e.x_m = x;
        e.y_m = y;
        e.radius_m = r;
        e.thickness_m = b.thickness_m;
        e.density_kg_m3 = b.density_kg_m3;
        e.vx_m_s = b.speed_m_s;
        e.kind = melange::Kind::calving;
        out.elements.push_back(e);
        out.inserted_volume_m3 += melange::disk_volume_m3(r, b.thickness_m);
    }
    return out;
}

bool sea_ice_allows_surrogate(const config::CouplingConfig& c, double sea_ice_thickness_m) {
    return sea_ice_thickness_m > c.surrogate_above_thickness_m || sea_ice_thickness_m < c.surrogate_below_thickness_m;
}

CalvedBlock calved_block(const glacier::CalvingEventRecord& ev, double front_x_m, double dem_width_m,
                         double density_kg_m3, double speed_m_s) {
    const double width_fraction = ev.width_m / dem_width_m;
    return {front_x_m, dem_width_m, width_fraction * ev.length_m, ev.thickness_m, density_kg_m3, speed_m_s};
}

}  // namespace fjord::coupling
