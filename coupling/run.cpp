#include "coupling/run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "coupling/h5/output_writer.hpp"
#include "fjord/units.hpp"
#include "coupling/glacier_run.hpp"
#include "fjord_version.hpp"
#include "glacier/sea_ice.hpp"
#include "coupling/setup.hpp"
#include "fjord/error.hpp"
#include "melange/calving.hpp"
#include "melange/diagnostics.hpp"


namespace fjord::coupling {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::size_t steps_for(double interval_s, double dt_s) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(interval_s / dt_s)));
}

SeriesRow series_row(const melange::Melange& m, const RunState& run) {
    const melange::Elements& e = m.elements();
    const melange::BondCounters bonds = m.bond_counters();
    SeriesRow r;
    r.time_s = m.time_s();
    r.buttressing_force_N_m = melange::buttressing_force_N_m(e, run.terminus_width_m);
    r.kinetic_energy_J = melange::kinetic_energy_J(e);
    r.packing_fraction = melange::packing_fraction(e, run.channel);
    r.terminus_x_m = melange::terminus_x_m(e);
    r.max_speed_m_s = melange::max_speed_m_s(e);
    r.sea_ice_thickness_m = m.sea_ice_thickness_m();
    r.bond_count = m.bonds().size();
    r.bonds_broken_tension = bonds.broken_tension;
    r.bonds_broken_compression = bonds.broken_compression;
    r.bonds_broken_shear = bonds.broken_shear;
    r.bonds_formed = bonds.formed;
    return r;
}

SnapshotView snapshot_view(const melange::Melange& m) {
    const melange::Elements& e = m.elements();
    SnapshotView v;
    v.time_s = m.time_s();
    v.x_m = e.x_m;
    v.y_m = e.y_m;
    v.vx_m_s = e.vx_m_s;
    v.vy_m_s = e.vy_m_s;
    v.angle_rad = e.angle_rad;
    v.omega_rad_s = e.omega_rad_s;
    v.radius_m = e.radius_m;
    v.thickness_m = e.thickness_m;
    v.fx_N = e.fx_N;
    v.fy_N = e.fy_N;
    v.kind = std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(e.kind.data()), e.kind.size());
    v.bond_i = m.bonds().i;
    v.bond_j = m.bonds().j;
    v.bond_thickness_m = m.sea_ice_thickness_m();
    return v;
}

// The calving events of the scenario on the run's step grid.
struct CalvingSchedule {
    struct Entry {
        melange::CalvingEvent event;
        std::size_t start_step, end_step;
        std::vector<std::size_t> block;
    };
    std::vector<Entry> entries;

    CalvingSchedule(const std::vector<melange::CalvingEvent>& events, double t0_s, double dt_s) {
        for (const melange::CalvingEvent& ev : events) {
            if (ev.start_s < t0_s) {
                spdlog::warn("calving event at t = {} s is before the start of this run (t = {} s): skipped",
                             ev.start_s, t0_s);
                continue;
            }
            const auto start = static_cast<std::size_t>(std::llround((ev.start_s - t0_s) / dt_s));
            entries.push_back({ev, start, start + steps_for(ev.duration_s, dt_s), {}});
        }
    }
    std::size_t next_after(std::size_t step) const {
        std::size_t next = std::numeric_limits<std::size_t>::max();
        for (const Entry& en : entries) {
            if (en.start_step > step) next = std::min(next, en.start_step);
            if (en.end_step > step) next = std::min(next, en.end_step);
        }
        return next;
    }
    // Starts and ends the events due at `step`.
    void apply(std::size_t step, melange::Melange& m) {
        bool changed = false;
        for (Entry& en : entries) {
            if (en.start_step == step) {
                en.block = melange::start_calving(m.elements(), en.event);
                spdlog::info("calving event: {} terminus elements ({} m wide at y = {} m) move down-fjord at {} m/s "
                             "for {} s",
                             en.block.size(), en.event.width_m, en.event.center_y_m, en.event.speed_m_s,
                             en.event.duration_s);
                changed = true;
            }
            if (en.end_step == step) {
                melange::end_calving(m.elements(), en.block);
                changed = true;
            }
        }
        if (changed) m.changed();
    }
};

void progress(const melange::Melange& m, double start_s, double end_s, double wall_s, std::size_t steps_done) {
    const double t = m.time_s() - start_s;  // simulated so far in this run
    const double pss = wall_s > 0 ? static_cast<double>(steps_done * m.elements().size()) / wall_s : 0.0;
    const double eta = t > 0 ? wall_s * (end_s - t) / t : 0.0;
    spdlog::info("t = {:.3f} h of {:.3f} h | wall {:.1f} s | ETA {:.1f} s | {:.3g} particle-steps/s | step {} dt {:.4g} s "
                 "(limit {:.4g} s: {})",
                 t / units::seconds_per_hour, end_s / units::seconds_per_hour, wall_s, eta, pss, m.counters().steps, m.dt_s(), m.max_timestep().value_s,
                 m.max_timestep().reason);
}

}  // namespace

RunSummary run_scenario(const ScenarioConfig& cfg) {
    if (is_glacier_run(cfg)) return run_glacier_scenario(cfg);
    const auto t_setup = Clock::now();
    const bool fresh = cfg.melange.initial.source != InitialSource::state;
    RunState run = initial_state(cfg);
    const double t0 = run.dem.time_s;
    if (cfg.run.end_time_s <= t0)
        throw InputError("run.end_time_s = " + std::to_string(cfg.run.end_time_s) +
                         " s is not after the start of the run, t = " + std::to_string(t0) +
                         " s (the time of melange.initial.state_file); run.end_time_s is absolute simulated time");
    melange::Melange model = make_melange(cfg, run, fresh);
    spdlog::info("set up {} elements, {} bonds in {:.1f} s", model.elements().size(), model.bonds().size(),
                 seconds_since(t_setup));

    const melange::ProfileBins bins = melange::profile_bins_for(run.channel, cfg.output.profile_bin_m);
    OutputWriter out(cfg.output.path, {cfg.resolved_toml, cfg.run.seed, FJORD_VERSION}, bins.centres_m());

    const double dt = model.dt_s();
    const SeaIceConfig& ice = cfg.melange.sea_ice;
    const std::size_t total = static_cast<std::size_t>(std::llround((cfg.run.end_time_s - t0) / dt));
    const std::size_t never = std::numeric_limits<std::size_t>::max();
    const std::size_t series_every = steps_for(cfg.output.series_interval_s, dt);
    const std::size_t profile_every = steps_for(cfg.output.profile_interval_s, dt);
    const std::size_t snapshot_every =
        cfg.output.snapshot_interval_s > 0 ? steps_for(cfg.output.snapshot_interval_s, dt) : total + 1;
    const bool interval_refreeze = !ice.bonds.refreeze_on_rebuild;
    auto refreeze_step = [&] {
        return interval_refreeze ? static_cast<std::size_t>(std::max(0.0, std::ceil((run.next_refreeze_s - t0) / dt - 1e-9)))
                                 : never;
    };
    CalvingSchedule calving(cfg.melange.calving_events, t0, dt);
    std::size_t snapshots = 0;

    // At each boundary: the forcing, refreezing, calving events, then output.
    auto boundary = [&](std::size_t step) {
        model.set_sea_ice_thickness(sea_ice_thickness_m(ice, model.time_s()));
        if (step == refreeze_step()) {
            model.refreeze();
            run.next_refreeze_s += ice.refreeze_interval_s;
        }
        calving.apply(step, model);
        if (step % series_every == 0 || step == total) out.append_series(series_row(model, run));
        if (step % profile_every == 0) out.append_profile(model.time_s(), melange::velocity_profile_m_s(model.elements(), bins));
        if (step % snapshot_every == 0 || step == total) {
            out.write_snapshot(snapshot_view(model));
            ++snapshots;
        }
    };

    const auto t_loop = Clock::now();
    double last_progress = 0.0;
    std::size_t step = 0;
    boundary(0);
    while (step < total) {
        const std::size_t next = std::min({total, (step / series_every + 1) * series_every,
                                           (step / profile_every + 1) * profile_every,
                                           (step / snapshot_every + 1) * snapshot_every, refreeze_step(),
                                           calving.next_after(step)});
        model.advance(next - step);
        step = next;
        boundary(step);
        if (seconds_since(t_loop) - last_progress >= cfg.run.progress_interval_s) {
            last_progress = seconds_since(t_loop);
            progress(model, t0, cfg.run.end_time_s - t0, last_progress, step);
        }
    }
    if (!cfg.output.state_path.empty()) {
        write_state(cfg.output.state_path, {model.state(), run.channel, run.terminus_width_m, run.next_refreeze_s},
                    {cfg.resolved_toml, cfg.run.seed, FJORD_VERSION});
        spdlog::info("state at t = {} s written to {}", model.time_s(), cfg.output.state_path.string());
    }

    RunSummary s;
    s.simulated_s = model.time_s() - t0;
    s.wall_s = seconds_since(t_loop);
    s.steps = step;
    s.elements = model.elements().size();
    s.snapshots = snapshots;
    s.particle_steps_per_s = s.wall_s > 0 ? static_cast<double>(step * s.elements) / s.wall_s : 0.0;
    const SeriesRow last = series_row(model, run);
    std::ostringstream text;
    text << "Simulated " << s.simulated_s / units::seconds_per_hour << " h (to t = " << model.time_s() << " s) of "
         << s.elements << " elements in " << s.steps << " steps of " << dt << " s (" << model.max_timestep().reason
         << ") in " << s.wall_s << " s wall time on " << model.threads() << " thread(s): " << s.particle_steps_per_s
         << " particle-steps/s, " << model.counters().rebuilds << " neighbour-list builds. At the end the terminus is at x = "
         << last.terminus_x_m << " m, the buttressing force is " << last.buttressing_force_N_m / 1e3
         << " kN/m, the packing fraction " << last.packing_fraction << ", the fastest iceberg moves at "
         << last.max_speed_m_s << " m/s; sea ice " << last.sea_ice_thickness_m << " m, " << last.bond_count
         << " bonds (" << last.bonds_formed << " formed, " << last.bonds_broken_tension << " broken in tension, "
         << last.bonds_broken_compression << " in compression, " << last.bonds_broken_shear << " in shear). "
         << s.snapshots << " snapshots; result: " << cfg.output.path.string();
    s.text = text.str();
    out.finish(s.text);
    return s;
}

std::string BenchResult::line() const {
    std::ostringstream o;
    o << "particle_steps_per_s=" << particle_steps_per_s << " elements=" << elements << " contacts=" << contacts
      << " bonds=" << bonds << " threads=" << threads << " steps=" << steps;
    return o.str();
}

BenchResult bench_scenario(const ScenarioConfig& cfg, std::size_t steps) {
    const bool fresh = cfg.melange.initial.source != InitialSource::state;
    RunState run = initial_state(cfg);
    melange::Melange model = make_melange(cfg, run, fresh);
    model.advance(std::min<std::size_t>(steps / 10 + 1, 2000));  // warm-up: caches, thread pool
    const auto t0 = Clock::now();
    model.advance(steps);
    BenchResult r;
    r.wall_s = seconds_since(t0);
    r.elements = model.elements().size();
    r.contacts = model.counters().contacts;
    r.bonds = model.bonds().size();
    r.threads = model.threads();
    r.steps = steps;
    r.particle_steps_per_s = static_cast<double>(steps * r.elements) / r.wall_s;
    return r;
}

}  // namespace fjord::coupling
