#include "melange/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fjord/error.hpp"
#include "fjord/limits.hpp"

namespace fjord::melange {

double buttressing_force_N_m(const Elements& e, double terminus_width_m) {
    double fx = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == Kind::terminus) fx += e.fx_N[i];
    return -fx / terminus_width_m;
}

double kinetic_energy_J(const Elements& e) {
    double ke = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (!is_free(e.kind[i])) continue;
        const double v2 = e.vx_m_s[i] * e.vx_m_s[i] + e.vy_m_s[i] * e.vy_m_s[i];
        const double inertia = disk_inertia_kg_m2(e.mass_kg[i], e.radius_m[i]);
        ke += 0.5 * e.mass_kg[i] * v2 + 0.5 * inertia * e.omega_rad_s[i] * e.omega_rad_s[i];
    }
    return ke;
}

double max_speed_m_s(const Elements& e) {
    double v2 = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i)
        if (is_free(e.kind[i])) v2 = std::max(v2, e.vx_m_s[i] * e.vx_m_s[i] + e.vy_m_s[i] * e.vy_m_s[i]);
    return std::sqrt(v2);
}

double terminus_x_m(const Elements& e) {
    double front = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == Kind::terminus) front = std::isnan(front) ? e.x_m[i] + e.radius_m[i] : std::max(front, e.x_m[i] + e.radius_m[i]);
    return front;
}

double packing_fraction(const Elements& e, const ChannelParams& c) {
    double front = std::numeric_limits<double>::lowest(), edge = front, area = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        const double reach = e.x_m[i] + e.radius_m[i];
        if (e.kind[i] == Kind::terminus) front = std::max(front, reach);
        if (is_free(e.kind[i])) {
            edge = std::max(edge, reach);
            area += std::numbers::pi * e.radius_m[i] * e.radius_m[i];
        }
    }
    if (front == std::numeric_limits<double>::lowest()) front = c.head_x_m;
    if (edge <= front) return 0.0;
    return area / channel_area_m2(c, front, edge);
}

std::vector<double> ProfileBins::centres_m() const {
    std::vector<double> out(count);
    for (std::size_t k = 0; k < count; ++k) out[k] = x0_m + (static_cast<double>(k) + 0.5) * bin_m;
    return out;
}

ProfileBins profile_bins_for(const ChannelParams& c, double bin_m) {
    ProfileBins b;
    b.x0_m = c.head_x_m;
    b.bin_m = bin_m;
    const double count = std::ceil(c.length_m / bin_m);
    if (!(count >= 0) || !limits::within(count, limits::profile_bins))
        throw InputError("key 'output.profile_bin_m' = " + limits::text(bin_m) + " over the channel's " +
                         limits::text(c.length_m) + " m gives " + limits::text(count) + " profile bins; the limit is " +
                         limits::text(limits::profile_bins) + ": raise output.profile_bin_m");
    b.count = static_cast<std::size_t>(count);
    return b;
}

std::vector<double> velocity_profile_m_s(const Elements& e, const ProfileBins& bins) {
    std::vector<double> sum(bins.count, 0.0), weight(bins.count, 0.0);
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (!is_free(e.kind[i])) continue;
        const double k = std::floor((e.x_m[i] - bins.x0_m) / bins.bin_m);
        if (k < 0 || k >= static_cast<double>(bins.count)) continue;
        const double a = e.radius_m[i] * e.radius_m[i];
        sum[static_cast<std::size_t>(k)] += a * e.vx_m_s[i];
        weight[static_cast<std::size_t>(k)] += a;
    }
    for (std::size_t k = 0; k < bins.count; ++k)
        sum[k] = weight[k] > 0 ? sum[k] / weight[k] : std::numeric_limits<double>::quiet_NaN();
    return sum;
}

InertialNumber inertial_number(const Elements& e, const ProfileBins& bins, double buttressing_force_N_m) {
    const std::vector<double> profile = velocity_profile_m_s(e, bins);
    double area = 0, diameter = 0, density = 0, thickness = 0, agitation = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.kind[i] != Kind::iceberg) continue;
        const double k = std::floor((e.x_m[i] - bins.x0_m) / bins.bin_m);
        if (k < 0 || k >= static_cast<double>(bins.count)) continue;
        const double a = e.radius_m[i] * e.radius_m[i];
        const double dvx = e.vx_m_s[i] - profile[static_cast<std::size_t>(k)], dvy = e.vy_m_s[i];
        area += a;
        diameter += a * 2.0 * e.radius_m[i];
        density += a * e.density_kg_m3[i];
        thickness += a * e.thickness_m[i];
        agitation += a * (dvx * dvx + dvy * dvy);
    }
    InertialNumber n;
    if (!(area > 0)) {
        n.value = std::numeric_limits<double>::infinity();
        return n;
    }
    n.diameter_m = diameter / area;
    n.density_kg_m3 = density / area;
    n.pressure_Pa = buttressing_force_N_m / (thickness / area);
    double gradient = 0;
    std::size_t last = bins.count;  // the last non-empty bin
    for (std::size_t k = 0; k < bins.count; ++k) {
        if (std::isnan(profile[k])) continue;
        if (last < bins.count)
            gradient = std::max(gradient, std::fabs(profile[k] - profile[last]) / (static_cast<double>(k - last) * bins.bin_m));
        last = k;
    }
    n.shear_rate_per_s = std::max(gradient, std::sqrt(agitation / area) / n.diameter_m);
    n.value = inertial_number(n.shear_rate_per_s, n.diameter_m, n.density_kg_m3, n.pressure_Pa);
    return n;
}

}  // namespace fjord::melange
