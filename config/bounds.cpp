// Resource bounds at load (common/fjord/limits.hpp): each count of work or
// output that follows from the keys alone, against its limit. The counts are
// computed in floating point and compared before anything is converted to an
// integer or allocated, so 1e300 m or 1e-300 s give a message, not a hang.
#include "config/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include "config/scenario_keys.hpp"
#include "fjord/limits.hpp"

namespace fjord::config::detail {
namespace {

std::string key_is(std::string_view key, double value) { return "key '" + std::string(key) + "' = " + format_real(value); }

std::string over(double count, std::string_view what, double limit, std::string_view fix) {
    return " gives " + limits::text(count) + " " + std::string(what) + "; the limit is " + limits::text(limit) + ": " +
           std::string(fix);
}

// A count of things that happen once per `interval` until run.end_time_s.
void per_interval(const ScenarioConfig& c, std::string_view key, double interval, std::string_view what, double limit,
                  std::vector<std::string>& out) {
    const double count = c.run.end_time_s / interval;
    if (!limits::within(count, limit))
        out.push_back(key_is(key, interval) + " with " + key_is("run.end_time_s", c.run.end_time_s) +
                      over(count, what, limit, "raise " + std::string(key) + " or shorten run.end_time_s"));
}

double standard_normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Static disks of a built channel (melange/scene/channel.cpp): two wall rows
// from max(spacing, head_room) up-fjord of the head to head + length, the
// disks a straight-line spacing apart (so closer in x where a narrowed face
// is steep: the face's path is at most 2 narrowing_m longer per side), and
// the terminus line and the builder's temporary barrier, two rows each.
double channel_disk_count(const melange::ChannelParams& ch) {
    const double along = ch.length_m + std::max(ch.wall_spacing_m, ch.head_room_m);
    const double path = along + (ch.shape == melange::ChannelShape::narrowed ? 2.0 * ch.narrowing_m : 0.0);
    const double walls = 2.0 * (std::floor(path / ch.wall_spacing_m) + 2.0);
    const double row = std::floor(ch.width_m / std::max(ch.wall_spacing_m, 2.0 * ch.wall_radius_m)) + 1.0;
    return walls + 4.0 * row;
}

void check_channel_scene(const ScenarioConfig& c, std::vector<std::string>& out) {
    const melange::ChannelParams& ch = c.melange.channel;
    const std::string keys = "melange.channel.* (" + key_is("length_m", ch.length_m) + ", " +
                             key_is("head_room_m", ch.head_room_m) + ", " + key_is("width_m", ch.width_m) + ", " +
                             key_is("wall_spacing_m", ch.wall_spacing_m) + ", " +
                             key_is("wall_radius_m", ch.wall_radius_m) + ")";
    const double disks = channel_disk_count(ch);
    if (!limits::within(disks, limits::channel_disks))
        out.push_back(keys + over(disks, "static disks (walls and terminus line)", limits::channel_disks,
                                  "raise melange.channel.wall_spacing_m or shorten the channel"));
    const double back = ch.head_x_m - std::max(ch.wall_spacing_m, ch.head_room_m) - ch.wall_radius_m;
    const double front = ch.head_x_m + ch.length_m + ch.wall_radius_m;
    const double extent = std::max({std::fabs(back), std::fabs(front), 0.5 * ch.width_m + ch.wall_radius_m});
    if (!limits::within(extent, limits::scene_extent_m))
        out.push_back("the channel of " + keys + " and " + key_is("melange.channel.head_x_m", ch.head_x_m) +
                      " reaches " + limits::text(extent) + " m from the origin; the limit is " +
                      limits::text(limits::scene_extent_m) + " m: place the channel nearer x = 0 or make it smaller");
}

void check_icebergs(const ScenarioConfig& c, std::vector<std::string>& out) {
    const InitialConfig& in = c.melange.initial;
    const double width = c.melange.channel.width_m;
    const double count = expected_iceberg_count(in.sizes, width * in.melange_length_m, in.packing_fraction) +
                         expected_iceberg_count(in.sizes, width * in.buffer_length_m, in.buffer_packing_fraction);
    if (!limits::within(count, limits::icebergs))
        out.push_back("the mélange of " + key_is("melange.initial.melange_length_m", in.melange_length_m) + " and " +
                      key_is("melange.initial.buffer_length_m", in.buffer_length_m) + " in " +
                      key_is("melange.channel.width_m", width) + " at " +
                      key_is("melange.initial.packing_fraction", in.packing_fraction) + ", radii from " +
                      key_is("melange.initial.radius_min_m", in.sizes.radius_min_m) + over(count, "icebergs (expected)",
                                                                                          limits::icebergs,
                      "shorten melange.initial.melange_length_m or raise melange.initial.radius_min_m or "
                      "log_radius_mean"));
}

void check_dem(const ScenarioConfig& c, std::vector<std::string>& out) {
    const OutputConfig& o = c.output;
    if (c.melange.dem.dt_s > 0) {
        const double steps = c.run.end_time_s / c.melange.dem.dt_s;
        if (!limits::within(steps, limits::dem_steps))
            out.push_back(key_is("melange.dt_s", c.melange.dem.dt_s) + " with " +
                          key_is("run.end_time_s", c.run.end_time_s) +
                          over(steps, "DEM steps", limits::dem_steps,
                               "raise melange.dt_s (0 = the stable step of the scene) or shorten run.end_time_s"));
    }
    per_interval(c, "output.series_interval_s", o.series_interval_s, "series rows", limits::output_rows, out);
    per_interval(c, "output.profile_interval_s", o.profile_interval_s, "profile rows", limits::output_rows, out);
    if (o.snapshot_interval_s > 0)
        per_interval(c, "output.snapshot_interval_s", o.snapshot_interval_s, "snapshots", limits::snapshots, out);
    if (c.melange.outflow)
        per_interval(c, "melange.outflow.interval_s", c.melange.outflow_interval_s, "outflow checks",
                     limits::periodic_checks, out);
    if (!c.melange.sea_ice.bonds.refreeze_on_rebuild)
        per_interval(c, "melange.sea_ice.refreeze_interval_s", c.melange.sea_ice.bonds.refreeze_interval_s,
                     "refreezes", limits::periodic_checks, out);
    if (run_kind(c) == RunKind::coupled)
        per_interval(c, "coupling.dt_min_s", c.coupling.dt_min_s, "exchanges (at most)", limits::output_rows, out);
    if (c.melange.initial.source != InitialSource::builder) return;  // an imported channel: checked when read
    check_channel_scene(c, out);
    check_icebergs(c, out);
    // Profile bins over the channel's length (melange/diagnostics.cpp).
    const double bins = std::ceil(c.melange.channel.length_m / o.profile_bin_m);
    const double values = bins * std::floor(c.run.end_time_s / o.profile_interval_s + 1.0);
    const std::string what = key_is("output.profile_bin_m", o.profile_bin_m) + " over " +
                             key_is("melange.channel.length_m", c.melange.channel.length_m);
    if (!limits::within(bins, limits::profile_bins))
        out.push_back(what + over(bins, "profile bins", limits::profile_bins, "raise output.profile_bin_m"));
    else if (!limits::within(values, limits::profile_values))
        out.push_back(what + " every " + key_is("output.profile_interval_s", o.profile_interval_s) + " until " +
                      key_is("run.end_time_s", c.run.end_time_s) +
                      over(values, "profile values", limits::profile_values,
                           "raise output.profile_bin_m or output.profile_interval_s"));
}

void check_glacier(const ScenarioConfig& c, std::vector<std::string>& out) {
    per_interval(c, "output.glacier_interval_s", c.output.glacier_interval_s, "glacier rows", limits::output_rows, out);
    per_interval(c, "glacier.numerics.max_step_s", c.glacier.numerics.max_step_s, "glacier solver steps (at least)",
                 limits::glacier_steps, out);
}

}  // namespace

double expected_iceberg_count(const melange::SizeDistribution& s, double area_m2, double packing_fraction) {
    // A window refused by the cross-key checks (radius_max_m <= radius_min_m) gives no count here.
    if (!(area_m2 > 0) || !(s.radius_max_m > s.radius_min_m)) return 0.0;
    const double mu = s.log_radius_mean, sd = s.log_radius_sd;
    const double la = std::log(s.radius_min_m), lb = std::log(s.radius_max_m);
    const double inside = standard_normal_cdf((lb - mu) / sd) - standard_normal_cdf((la - mu) / sd);
    // E[r^2; a < r < b] = exp(2 mu + 2 sd^2) [Phi((ln b - mu - 2 sd^2)/sd) - Phi((ln a - mu - 2 sd^2)/sd)]
    const double shifted = mu + 2.0 * sd * sd;
    const double moment = std::exp(2.0 * mu + 2.0 * sd * sd) *
                          (standard_normal_cdf((lb - shifted) / sd) - standard_normal_cdf((la - shifted) / sd));
    double mean_r2 = moment / inside;
    // Always between the window's ends; the closed form can round out of it
    // (or overflow) for extreme distributions: the smallest radius is the
    // upper bound on the count.
    const double a2 = s.radius_min_m * s.radius_min_m, b2 = s.radius_max_m * s.radius_max_m;
    mean_r2 = std::isfinite(mean_r2) ? std::clamp(mean_r2, a2, b2) : a2;
    return packing_fraction * area_m2 / (std::numbers::pi * mean_r2);
}

std::vector<std::string> resource_problems(const ScenarioConfig& c) {
    std::vector<std::string> out;
    const RunKind kind = run_kind(c);
    if (kind != RunKind::glacier_only) check_dem(c, out);
    if (kind != RunKind::melange_only) check_glacier(c, out);
    return out;
}

}  // namespace fjord::config::detail
