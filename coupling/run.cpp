// The one run loop (ARCHITECTURE rule 12, GLACIER.md §6). Every run is the
// same loop over two models; a scene that needs only one gets a stand-in
// for the other:
//   mélange-only (melange.model = dem, glacier.model = prescribed_front):
//     the DEM with a front that advances at a prescribed speed, and the
//     scenario's prescribed calving events;
//   glacier-only (glacier.model = two_stage | level0, melange.model =
//     surrogate | prescribed | none): the glacier under a stand-in F_m(t);
//   coupled (glacier.model = two_stage | level0, melange.model = dem).
// Per pass, at time t: forcing that changes at t is applied (sea ice to the
// DEM; calving events; the outflow check), each output group writes if it
// is due, then both models advance to the next stop: the earliest output
// time, forcing change, exchange or event. The glacier may stop earlier, at
// a located calving event; the loop then goes on from there. Stops fall on
// the DEM's time grid (within half a step of the asked-for time): output
// times are never forcing or exchange times, so the output cadence cannot
// change the physics of a mélange-only or glacier-only run (tested); in a
// coupled run an output stop adds a point at which the terminus meets the
// glacier's front (docs/coupling.md).
//
// The coupled pass over [t0, t1] (advance_coupled), glacier first:
//   1. the glacier integrates to t1 under F_m = the DEM's time-mean force
//      over the previous exchange interval, held constant; CVODE locates a
//      calving root and stops there, so t1 may be the event time t*;
//   2. the DEM's terminus line moves over [t0, t1] at the velocity that
//      takes it from where it is, at the DEM's time, to the glacier's front
//      at t1 (the front just before the event at t*), and the DEM advances
//      to t1;
//   3. the DEM's terminus front and the glacier's front are compared (they
//      differ by the DEM's time grid only, at most v dt/2, which the next
//      piece takes up: the line never jumps; beyond
//      coupling.front_tolerance_m the run stops);
//   4. at an event, the DEM is at t* too: the terminus line steps back to
//      the glacier's new front and the calved block enters the DEM as
//      icebergs in front of it (exchange.hpp, calved_icebergs);
//   5. at the end of an exchange interval (or at the event) the DEM's mean
//      force over the interval becomes F_m for the next one, and the next
//      interval is chosen (next_exchange_interval).
// The glacier feels the mélange one interval late and the mélange follows
// the glacier's front (to v dt/2): the splitting error is first order in dt_c,
// in F_m alone (GLACIER.md §6; the reverse order would lag the front instead
// and let the two drift apart between exchanges).
#include "coupling/run.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "coupling/exchange.hpp"
#include "coupling/models.hpp"
#include "coupling/process_memory.hpp"
#include "coupling/report.hpp"
#include "coupling/schedule.hpp"
#include "coupling/time_scale.hpp"
#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "fjord/limits.hpp"
#include "fjord/units.hpp"
#include "fjord_version.hpp"
#include "forcing/frontal_melt.hpp"
#include "forcing/melange_stand_in.hpp"
#include "forcing/sea_ice.hpp"
#include "io/atomic_file.hpp"
#include "io/result_file.hpp"
#include "io/state_file.hpp"
#include "melange/diagnostics.hpp"

namespace fjord::coupling {
namespace {

namespace fs = std::filesystem;
using config::RunKind;
using config::ScenarioConfig;

// Icebergs that left through the fjord mouth (melange.outflow.*), cumulative.
struct Exported {
    std::uint64_t icebergs = 0;
    double volume_m3 = 0;
};

io::SeriesRow series_row(const melange::Melange& m, const melange::IntervalDiagnostics& interval,
                         const Exported& exported) {
    const melange::Elements& e = m.elements();
    io::SeriesRow r;
    r.time_s = m.time_s();
    r.buttressing_force_N_m = melange::buttressing_force_N_m(e, m.terminus_width_m());
    r.mean_buttressing_force_N_m = interval.mean_buttressing_force_N_m;
    r.kinetic_energy_J = melange::kinetic_energy_J(e);
    r.packing_fraction = melange::packing_fraction(e, m.channel());
    r.terminus_x_m = melange::terminus_x_m(e);
    r.max_speed_m_s = melange::max_speed_m_s(e);
    r.sea_ice_thickness_m = m.sea_ice_thickness_m();
    r.dt_s = m.dt_s();
    r.dt_limit_s = m.max_timestep().value_s;
    r.dt_limit_element_id = m.max_timestep().element;
    r.dt_limit_partner_id = m.max_timestep().partner;
    r.bond_count = m.bonds().size();
    r.bonds_broken_tension = interval.bonds.broken_tension;
    r.bonds_broken_compression = interval.bonds.broken_compression;
    r.bonds_broken_shear = interval.bonds.broken_shear;
    r.bonds_formed = interval.bonds.formed;
    r.icebergs_exported = exported.icebergs;
    r.volume_exported_m3 = exported.volume_m3;
    return r;
}

// Wall time spent in each part of a run [s], for the summary.
struct WallSplit {
    double dem = 0, glacier = 0, exchange = 0, output = 0;
};

// Adds the wall time of its scope to `total`.
class WallTimer {
public:
    explicit WallTimer(double& total) : m_total(total), m_start(std::chrono::steady_clock::now()) {}
    ~WallTimer() { m_total += std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count(); }
    WallTimer(const WallTimer&) = delete;
    WallTimer& operator=(const WallTimer&) = delete;

private:
    double& m_total;
    std::chrono::steady_clock::time_point m_start;
};

// The icebergs wholly down-fjord of x_m, and their ice volume.
struct PastTheMouth {
    std::vector<ElementId> ids;
    double volume_m3 = 0;
};
PastTheMouth past_the_mouth(const melange::Elements& e, double x_m) {
    PastTheMouth out;
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == melange::Kind::iceberg && e.x_m[i] - e.radius_m[i] > x_m) {
            out.ids.push_back(e.id[i]);
            out.volume_m3 += melange::disk_volume_m3(e.radius_m[i], e.thickness_m[i]);
        }
    return out;
}

// The counts known only once the scene is built (its stable step, an imported
// channel's length), against their limits (fjord/limits.hpp), before the
// result file exists; the counts the keys alone give were checked at load.
void check_dem_work(const ScenarioConfig& cfg, const melange::Melange& m, double start_s) {
    const double span_s = cfg.run.end_time_s - start_s;
    const double steps = span_s / m.dt_s();
    if (!limits::within(steps, limits::dem_steps))
        throw InputError("the DEM step of this scene is " + limits::text(m.dt_s()) + " s (" +
                         m.max_timestep().reason + "): the " + limits::text(span_s) +
                         " s to run.end_time_s take " + limits::text(steps) + " DEM steps; the limit is " +
                         limits::text(limits::dem_steps) +
                         ": shorten run.end_time_s, or lengthen the step (melange.dt_safety, "
                         "melange.steps_per_collision, melange.contact.normal_modulus_Pa)");
    const std::size_t bins = melange::profile_bins_for(m.channel(), cfg.output.profile_bin_m).count;
    const double values = static_cast<double>(bins) * std::floor(span_s / cfg.output.profile_interval_s + 1.0);
    if (!limits::within(values, limits::profile_values))
        throw InputError("key 'output.profile_bin_m' = " + limits::text(cfg.output.profile_bin_m) + " gives " +
                         std::to_string(bins) + " profile bins over the channel, and key 'output.profile_interval_s' = " +
                         limits::text(cfg.output.profile_interval_s) + " until run.end_time_s gives " +
                         limits::text(values) + " profile values; the limit is " +
                         limits::text(limits::profile_values) +
                         ": raise output.profile_bin_m or output.profile_interval_s");
}

io::GlacierRow glacier_row(const glacier::GlacierModel& g, const config::ForcingConfig& f) {
    const glacier::GlacierState s = g.state();
    const glacier::GlacierDiagnostics d = g.diagnostics();
    const double t = g.time_s();
    io::GlacierRow r;
    r.time_s = t;
    r.H_m = s.H_m;
    r.L_m = s.L_m;
    r.front_x_m = d.front_x_m;
    r.extension_m = d.extension_length_m;
    r.theta = d.theta;
    r.F_filtered_N_m = d.force_N_m;
    r.u_g_m_s = d.u_g_m_s;
    r.F_melange_N_m = g.drivers().melange_force_N_m ? g.drivers().melange_force_N_m(t) : 0.0;
    r.critical_force_N_m = d.critical_force_N_m;
    r.sea_ice_thickness_m = forcing::sea_ice_thickness_m(f.sea_ice, t);
    r.frontal_melt_m_per_day = forcing::frontal_melt_m_s(f.melt, t) * units::seconds_per_day;
    return r;
}

// A run value of a checkpoint, of `size` values (0: any number).
template <class T>
const std::vector<T>& saved(const std::map<std::string, std::vector<T>>& values, const std::string& name,
                            std::size_t size) {
    const auto found = values.find(name);
    if (found == values.end() || (size > 0 && found->second.size() != size))
        throw InputError("the checkpoint has no run value '" + name + "'" +
                         (size > 0 ? " of " + std::to_string(size) + " values" : std::string()) +
                         ": it is damaged, or from a program that keeps another run state");
    return found->second;
}
const std::vector<double>& reals(const io::Checkpoint& c, const std::string& name, std::size_t size) {
    return saved(c.reals, name, size);
}
const std::vector<std::uint64_t>& counts(const io::Checkpoint& c, const std::string& name, std::size_t size) {
    return saved(c.counts, name, size);
}

// Which drivers a glacier pass ran under (the glacier's replay log, below).
enum class GlacierDrivers : std::uint64_t { stand_in = 0, dem_force = 1, surrogate = 2 };

// The models of a run, their schedules and their output, and one pass of
// the loop split into its steps.
class Run {
public:
    // The models first: bad input (a data file, a state file) stops the run
    // before a result file exists.
    // resume: a checkpoint of this scenario to continue (the models, the
    // loop's state and the result file's position come from it; restore()).
    Run(const ScenarioConfig& cfg, const io::Checkpoint* resume)
        : m_cfg(cfg), m_kind(config::run_kind(cfg)), m_quiet(resume != nullptr) {
        // Files in the way of this run's outputs stop it before any work; a
        // checkpoint of an interrupted run is one (resume it, or remove it).
        if (!resume) io::require_new_file(fjord::partial_path_of(cfg.output.path));
        if (!resume) io::require_new_file(fjord::checkpoint_path_of(cfg.output.path));
        if (!cfg.output.state_path.empty()) io::require_new_file(fjord::partial_path_of(cfg.output.state_path));
        if (m_kind != RunKind::glacier_only) {
            if (resume && !resume->dem)
                throw InputError("the checkpoint holds no mélange state, but its scenario has a DEM: it is damaged");
            if (resume)
                m_dem.emplace(*resume->dem, cfg.melange.dem, cfg.run.threads, true);
            else
                m_dem.emplace(make_melange(cfg, [this](const std::string& line) { note(line); }));
            m_front = {melange::terminus_x_m(m_dem->elements()), cfg.melange.terminus_velocity_m_s, m_dem->time_s()};
        }
        if (m_kind == RunKind::coupled) {
            m_force_N_m = melange::buttressing_force_N_m(m_dem->elements(), m_dem->terminus_width_m());
            // A mélange continued from a state file (a spin-up) meets a glacier
            // that starts (glacier.initial.*) at the state's time.
            m_glacier_start = {m_force_N_m, m_dem->time_s()};
            if (resume) m_glacier_start = reals(*resume, "glacier_start", 2);
            m_glacier = make_glacier(cfg, m_glacier_start[0], m_glacier_start[1]);
            m_frame = frame_at_start(m_glacier->diagnostics().front_x_m, m_front.start_x_m);
            if (!resume) m_dem->set_terminus(m_front.start_x_m, 0.0);
            m_others = stand_in_drivers(cfg.forcing);
            m_dt_c = {cfg.coupling.dt_min_s, io::ExchangeReason::quiescent};
            m_exchange_start_s = m_dem->time_s();
        } else if (m_kind == RunKind::glacier_only) {
            m_glacier = make_glacier(cfg);
        }
        m_start = resume ? reals(*resume, "start_s", 1)[0] : now_s();
        if (m_start >= cfg.run.end_time_s)
            throw InputError("run.end_time_s = " + std::to_string(cfg.run.end_time_s) +
                             " s is not after the start of the run, t = " + std::to_string(m_start) +
                             " s (the time of melange.initial.state_file); run.end_time_s is absolute simulated time");
        if (m_dem) check_dem_work(cfg, *m_dem, m_start);
        const config::OutputConfig& o = cfg.output;
        const io::ConfigRecord record{cfg.resolved_toml, cfg.run.seed, FJORD_VERSION};
        if (resume)
            m_file.emplace(o.path, record, resume->output);
        else
            m_file.emplace(o.path, record);
        for (const std::string& line : m_setup_log) m_file->log(line);
        if (m_dem) {
            m_sea_ice.emplace(cfg.forcing.sea_ice);
            m_calving.emplace(cfg.melange.calving_events, m_start, [this](const std::string& line) { note(line); });
            m_bins = melange::profile_bins_for(m_dem->channel(), o.profile_bin_m);
            m_scale.emplace(cfg.melange.time_scale);
            if (!resume) m_dem->set_time_scale(m_scale->scale());
            // Coupled runs evaluate S at each exchange, the others on a cadence.
            if (m_kind != RunKind::coupled && cfg.melange.time_scale.mode != config::TimeScaleMode::off)
                m_scale_checks.emplace(m_start, cfg.melange.time_scale.control_interval_s);
            m_series_out = &m_file->series();
            m_profile_out = &m_file->profiles(m_bins.centres_m());
            m_snapshot_out = &m_file->snapshots();
            m_series.emplace(m_start, o.series_interval_s);
            m_profiles.emplace(m_start, o.profile_interval_s);
            m_snapshots.emplace(m_start, o.snapshot_interval_s);
            if (cfg.melange.outflow) {
                const melange::ChannelParams& c = m_dem->channel();
                m_outflow_x_m = cfg.melange.outflow_x_m != 0.0 ? cfg.melange.outflow_x_m : c.head_x_m + c.length_m;
                m_outflow.emplace(m_start, cfg.melange.outflow_interval_s);
            }
        }
        if (m_glacier) {
            const bool years = m_kind == RunKind::glacier_only;
            m_glacier_out = &m_file->glacier(years);
            m_event_out = &m_file->events(years);
            m_glacier_rows.emplace(m_start, o.glacier_interval_s);
        }
        if (m_kind == RunKind::coupled) m_coupling_out = &m_file->coupling();
        m_report.emplace(cfg, m_start, [this](const std::string& line) { note(line); });
        if (m_dem) m_report->dem_step(*m_dem);
        m_quiet = false;
        if (resume) restore(*resume);
    }

    // A line for the console and the result file's run log (none while a
    // resumed run rebuilds what the run before it has logged already).
    void note(const std::string& line) {
        if (m_quiet) return;
        spdlog::info("{}", line);
        if (m_file)
            m_file->log(line);
        else
            m_setup_log.push_back(line);
    }

    // (In a surrogate phase the DEM waits: the run's time is the glacier's.)
    double now_s() const { return m_dem && !m_surrogate ? m_dem->time_s() : m_glacier->time_s(); }
    // How far before a time asked for the loop may stop: half the DEM's step
    // (it stops on its grid step nearest the time), round-off for the glacier.
    double tolerance_s() const { return m_dem ? 0.5 * m_dem->clock_step_s() : 1e-6; }
    std::size_t events() const { return m_event_times.size(); }
    bool finished(double t) const { return t >= m_cfg.run.end_time_s - (m_dem ? tolerance_s() : 0.0); }

    // Forcing that changes at t, the calving events due at t, the outflow
    // check, the releases of calved blocks and the samples an hour after an event.
    void apply_forcing(double t) {
        if (!m_dem || m_surrogate) return;
        const double tol = tolerance_s();
        m_sea_ice->apply(t, tol, *m_dem);
        if (m_calving->apply(t, tol, *m_dem) && block_moving()) {
            m_scale->event(t);
            m_dem->set_time_scale(m_scale->scale());
        }
        if (m_scale_checks && m_scale_checks->due(t, tol)) {
            evaluate_time_scale(t, m_interval.mean_buttressing_force_N_m);
            m_scale_checks->done(t, tol);
        }
        if (m_outflow && m_outflow->due(t, tol)) {
            const PastTheMouth gone = past_the_mouth(m_dem->elements(), m_outflow_x_m);
            if (!gone.ids.empty()) m_dem->remove(gone.ids);
            m_exported.icebergs += gone.ids.size();
            m_exported.volume_m3 += gone.volume_m3;
            m_outflow->done(t, tol);
        }
        release_blocks(t, tol);
        sample_after_events(t, tol);
    }

    // Each group that is due at t (all of them at the end). The rows go to
    // disk at the first output after each second of wall time (a flush per
    // row would cost a glacier-only run more than its integration), so a run
    // that stops leaves a .partial with every row up to the last flush.
    void write_due(double t) {
        const WallTimer timer(m_split.output);
        if (!write_groups(t)) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - m_last_flush >= std::chrono::seconds(1)) {
            m_file->flush();
            m_last_flush = now;
        }
    }

    // A blow-up: the elements it names and those within three radii of
    // them go into the .partial (/blow_up) before it is marked failed.
    void record_blow_up(const melange::BlowUp& b) noexcept {
        try {
            if (!m_file || !m_dem) return;
            const melange::Elements& e = m_dem->elements();
            std::vector<std::size_t> named;
            for (const ElementId id : b.elements)
                if (const std::size_t i = m_dem->index_of(id); i < e.size()) named.push_back(i);
            melange::Elements near;
            for (std::size_t k = 0; k < e.size(); ++k) {
                bool close = false;
                for (const std::size_t i : named)
                    close = close || std::hypot(e.x_m[k] - e.x_m[i], e.y_m[k] - e.y_m[i]) <= 3.0 * (e.radius_m[i] + e.radius_m[k]);
                if (!close) continue;
                near.add(e.x_m[k], e.y_m[k], e.radius_m[k], e.thickness_m[k], e.density_kg_m3[k], e.kind[k]);
                const std::size_t n = near.size() - 1;
                near.id[n] = e.id[k];
                for (auto member : {&melange::Elements::vx_m_s, &melange::Elements::vy_m_s, &melange::Elements::angle_rad,
                                    &melange::Elements::omega_rad_s, &melange::Elements::fx_N, &melange::Elements::fy_N})
                    (near.*member)[n] = (e.*member)[k];
            }
            m_file->write_blow_up(m_dem->time_s(), near, b.what());
        } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): the blow-up itself propagates
        }
    }

    // The run stopped with an error: the .partial says so (ResultFile::fail).
    // A second failure here (a full disk) must not hide the first, which
    // is the one the user has to see.
    void fail(const std::string& reason) noexcept {
        try {
            if (m_file) m_file->fail(reason);
        } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): the first error propagates
        }
    }

    // true if a row was written.
    bool write_groups(double t) {
        const bool last = finished(t);
        const double tol = tolerance_s();
        bool wrote = false;
        if (m_dem && m_surrogate) {
            for (Cadence* c : {&*m_series, &*m_profiles, &*m_snapshots}) c->done(t, tol);  // the DEM waits: no rows
        } else if (m_dem) {
            if (m_series->due(t, tol) || last) {
                io::SeriesRow row = series_row(*m_dem, m_interval, m_exported);
                row.time_scale = m_dem->time_scale();
                row.inertial_number = m_inertial_number;
                m_series_out->append(row);
                wrote = true;
            }
            if (m_profiles->due(t, tol)) {
                m_profile_out->append(t, melange::velocity_profile_m_s(m_dem->elements(), m_bins));
                wrote = true;
            }
            if (m_snapshots->due(t, tol) || (last && m_cfg.output.snapshot_interval_s > 0)) {
                const melange::BondList& b = m_dem->bonds();
                m_snapshot_out->write({t, &m_dem->elements(), m_dem->elements().id, &b, m_dem->sea_ice_thickness_m()});
                ++m_snapshot_count;
                wrote = true;
            }
            for (Cadence* c : {&*m_series, &*m_profiles, &*m_snapshots}) c->done(t, tol);
        }
        if (m_glacier) {
            if (m_glacier_rows->due(t, tol) || last) {
                m_glacier_out->append(glacier_row(*m_glacier, m_cfg.forcing));
                wrote = true;
            }
            m_glacier_rows->done(t, tol);
        }
        return wrote;
    }

    // The earliest output time, forcing change, exchange or event after t.
    double next_stop() const {
        double next = m_cfg.run.end_time_s;
        if (m_dem && !m_surrogate)
            for (const double c : {m_series->next_s(), m_profiles->next_s(), m_snapshots->next_s(),
                                   m_sea_ice->next_change_s(), m_calving->next_change_s(),
                                   m_outflow ? m_outflow->next_s() : never, m_scale_checks ? m_scale_checks->next_s() : never})
                next = std::min(next, c);
        if (m_glacier) next = std::min(next, m_glacier_rows->next_s());
        if (m_kind == RunKind::coupled) {
            next = std::min(next, m_exchange_start_s + m_dt_c.dt_c_s);
            for (const Block& b : m_blocks) next = std::min(next, b.release_s);
            for (const io::EventRow& e : m_events)
                if (std::isnan(e.bonds_after_1h)) next = std::min(next, e.time_s + one_hour_s);  // not yet sampled
        }
        return next;
    }

    // Exchange, then both models to t (the glacier may stop earlier, at a
    // calving event); returns the time reached.
    double advance_to(double t) {
        if (m_kind == RunKind::coupled) return advance_coupled(t);
        if (m_dem) {
            m_dem->set_terminus_velocity(m_front.velocity_m_s);  // glacier stand-in -> mélange
            m_interval = m_dem->advance_to(t);
            return m_dem->time_s();
        }
        const glacier::AdvanceResult r = advance_glacier(t, GlacierDrivers::stand_in, 0.0);
        if (r.event) {
            m_event_out->append({r.event->time_s, r.event->width_m, r.event->length_m, r.event->thickness_m});
            m_event_times.push_back(r.event->time_s);
        }
        return r.time_s;
    }

    void progress(double t) {
        if (m_dem)
            m_report->dem_progress(*m_dem, m_interval, t);
        else
            m_report->glacier_progress(*m_glacier, t, m_event_times.size());
    }

    // The state file, the summary, publishing.
    RunSummary finish() {
        if (m_dem && !m_cfg.output.state_path.empty()) {
            io::write_state(m_cfg.output.state_path, m_dem->state(), {m_cfg.resolved_toml, m_cfg.run.seed, FJORD_VERSION});
            note(fmt::format("state at t = {} s written to {}", m_dem->time_s(), m_cfg.output.state_path.string()));
        }
        for (const io::EventRow& e : m_events) m_event_out->append(e);
        RunSummary s = m_dem ? m_report->dem_summary(*m_dem, m_interval, m_snapshot_count, now_s())
                             : m_report->glacier_summary(*m_glacier, events_per_year(m_event_times, m_cfg.run.end_time_s));
        if (m_kind == RunKind::coupled) {
            const glacier::GlacierDiagnostics d = m_glacier->diagnostics();
            s.text += fmt::format("\ncalving      {} events; glacier front at {:.4g} km, u_g = {:.3g} m/day",
                                  m_event_times.size(), d.front_x_m / 1e3, d.u_g_m_s * units::seconds_per_day);
            s.text += fmt::format("\nexchange     {} intervals, the DEM's of {:.3g} to {:.3g} s; front offset up to {:.3g} m",
                                  m_exchanges, m_dt_c_min_s, m_dt_c_max_s, m_max_offset_m);
            const double total = m_split.dem + m_split.glacier + m_split.exchange + m_split.output;
            const auto share = [&](double x) { return total > 0 ? 100.0 * x / total : 0.0; };
            s.text += fmt::format("\nwall split   DEM {:.1f} %, glacier {:.2f} %, exchange {:.2f} %, output {:.2f} % "
                                  "(of {:.3g} s)",
                                  share(m_split.dem), share(m_split.glacier), share(m_split.exchange),
                                  share(m_split.output), total);
        }
        m_file->finish(s.text);
        // The result is complete: its checkpoint describes a run that is over.
        fs::remove(fjord::checkpoint_path_of(m_cfg.output.path));
        return s;
    }

    // The checkpoint of the run as it is between two passes (checkpoint.hpp).
    void write_checkpoint(double t) {
        const fs::path path = fjord::checkpoint_path_of(m_cfg.output.path);
        note(fmt::format("checkpoint at t = {} s: {}", t, path.string()));
        m_file->flush();
        io::write_checkpoint(path, checkpoint(t));
    }

    // The run stops at a request, its checkpoint written: the .partial says so.
    RunSummary stop(double t) {
        const fs::path path = fjord::checkpoint_path_of(m_cfg.output.path);
        m_file->suspend(fmt::format("stopped at t = {} s; resume with: fjord run --resume {}", t, path.string()));
        RunSummary s;
        s.stopped = true;
        s.simulated_s = t - m_start;
        s.text = fmt::format("stopped at t = {} s after its checkpoint {}; fjord run --resume {} goes on", t,
                             path.string(), path.string());
        return s;
    }

private:
    static constexpr double one_hour_s = 3600.0;

    // The glacier's passes since its solver's last restart (GlacierAnchor):
    // a checkpoint keeps them, and a resumed run replays them from the
    // anchor, which rebuilds CVODE's history bit for bit.
    struct GlacierCall {
        double t_s;      // where the pass ended (an event's time, when it stopped at one)
        double force_N_m;  // F_m of a dem_force pass
        GlacierDrivers drivers;
    };

    glacier::Drivers glacier_drivers(GlacierDrivers kind, double force_N_m) const {
        switch (kind) {
            case GlacierDrivers::dem_force: return force_driver(force_N_m, m_others);
            case GlacierDrivers::surrogate: return surrogate_drivers();
            case GlacierDrivers::stand_in: break;
        }
        return stand_in_drivers(m_cfg.forcing);
    }

    glacier::AdvanceResult advance_glacier(double t, GlacierDrivers kind, double force_N_m) {
        const std::uint64_t restarts = m_glacier->restarts();
        const glacier::AdvanceResult r = m_glacier->advance_to(t, glacier_drivers(kind, force_N_m));
        if (m_glacier->restarts() != restarts) m_glacier_calls.clear();
        m_glacier_calls.push_back({r.time_s, force_N_m, kind});
        return r;
    }

    // ---- Checkpoints: the loop's state as named arrays (io/checkpoint.hpp).
    io::Checkpoint checkpoint(double t) const {
        io::Checkpoint c;
        c.config = {m_cfg.resolved_toml, m_cfg.run.seed, FJORD_VERSION};
        c.time_s = t;
        c.output = m_file->position();
        auto& r = c.reals;
        auto& n = c.counts;
        r["start_s"] = {m_start};
        r["event_times"] = m_event_times;
        r["wall_split"] = {m_split.dem, m_split.glacier, m_split.exchange, m_split.output};
        const auto cadence = [&](const char* name, const std::optional<Cadence>& k) {
            if (!k) return;
            r[std::string("cadence_") + name] = {k->t0_s()};
            n[std::string("cadence_") + name] = {k->done_count()};
        };
        cadence("series", m_series);
        cadence("profiles", m_profiles);
        cadence("snapshots", m_snapshots);
        cadence("glacier", m_glacier_rows);
        cadence("outflow", m_outflow);
        cadence("time_scale", m_scale_checks);
        if (m_dem) {
            c.dem = m_dem->state();
            r["time_scale"] = {m_scale->scale(), m_scale->hold_until_s(), m_inertial_number};
            r["front"] = {m_front.start_x_m, m_front.velocity_m_s, m_front.start_s};
            r["interval"] = {m_interval.mean_buttressing_force_N_m, m_interval.terminus_width_m};
            const melange::BondCounters& b = m_interval.bonds;
            n["interval"] = {m_interval.steps, b.formed, b.broken_tension, b.broken_compression, b.broken_shear};
            r["sea_ice_next_change_s"] = {m_sea_ice->next_change_s()};
            n["sea_ice_following"] = {m_sea_ice->following()};
            std::vector<std::uint64_t> flags, sizes, blocks;
            for (const CalvingSchedule::EntryState& e : m_calving->state()) {
                flags.insert(flags.end(), {e.started, e.ended});
                sizes.push_back(e.block.size());
                blocks.insert(blocks.end(), e.block.begin(), e.block.end());
            }
            n["calving_flags"] = flags;
            n["calving_block_sizes"] = sizes;
            n["calving_blocks"] = blocks;
            n["exported"] = {m_exported.icebergs, m_snapshot_count};
            r["exported"] = {m_exported.volume_m3};
            r["logged_dt_s"] = {m_report->logged_dt_s()};
        }
        if (m_glacier) {
            const glacier::GlacierAnchor a = m_glacier->anchor();
            r["glacier_start"] = m_glacier_start;
            r["glacier_anchor"] = {a.time_s, a.last_event_s, a.calved_events_m2};
            n["glacier_anchor"] = {a.started};
            r["glacier_y"].assign(a.y.data(), a.y.data() + a.y.size());
            r["glacier_recent_events"] = a.recent_events_s;
            auto& ev = r["glacier_events"];
            for (const glacier::CalvingEventRecord& e : a.events)
                ev.insert(ev.end(), {e.time_s, e.width_m, e.length_m, e.thickness_m, e.volume_m2, e.front_x_m, e.force_N_m});
            auto& calls = r["glacier_calls"];
            auto& drivers = n["glacier_call_drivers"];
            for (const GlacierCall& call : m_glacier_calls) {
                calls.insert(calls.end(), {call.t_s, call.force_N_m});
                drivers.push_back(static_cast<std::uint64_t>(call.drivers));
            }
        }
        if (m_kind == RunKind::coupled) {
            r["coupling"] = {m_frame.offset_m, m_force_N_m,  m_impulse_N_s_m, m_exchange_start_s, m_dt_c.dt_c_s,
                             m_dt_c_min_s,     m_dt_c_max_s, m_max_offset_m,  m_last_offset_m};
            n["coupling"] = {static_cast<std::uint64_t>(m_dt_c.reason), m_exchanges, m_surrogate};
            std::vector<std::uint64_t> sizes, ids;
            auto& release = r["block_release_s"];
            for (const Block& b : m_blocks) {
                sizes.push_back(b.ids.size());
                ids.insert(ids.end(), b.ids.begin(), b.ids.end());
                release.push_back(b.release_s);
            }
            n["block_sizes"] = sizes;
            n["block_ids"] = ids;
            auto& events = r["pending_events"];
            for (const io::EventRow& e : m_events)
                events.insert(events.end(), {e.time_s, e.width_m, e.length_m, e.thickness_m, e.force_before_N_m,
                                             e.bonds_before, e.force_after_1h_N_m, e.bonds_after_1h,
                                             e.icebergs_inserted, e.volume_inserted_m3});
        }
        return c;
    }

    // The resumed run's loop state: the mirror of checkpoint(); the models
    // and the file were built from it in the constructor.
    void restore(const io::Checkpoint& c) {
        m_event_times = reals(c, "event_times", 0);
        const std::vector<double>& split = reals(c, "wall_split", 4);
        m_split = {split[0], split[1], split[2], split[3]};
        const auto cadence = [&](const char* name, std::optional<Cadence>& k, double interval_s) {
            if (k) k.emplace(reals(c, std::string("cadence_") + name, 1)[0], interval_s,
                             counts(c, std::string("cadence_") + name, 1)[0]);
        };
        const config::OutputConfig& o = m_cfg.output;
        cadence("series", m_series, o.series_interval_s);
        cadence("profiles", m_profiles, o.profile_interval_s);
        cadence("snapshots", m_snapshots, o.snapshot_interval_s);
        cadence("glacier", m_glacier_rows, o.glacier_interval_s);
        cadence("outflow", m_outflow, m_cfg.melange.outflow_interval_s);
        cadence("time_scale", m_scale_checks, m_cfg.melange.time_scale.control_interval_s);
        if (m_dem) {
            const std::vector<double>& scale = reals(c, "time_scale", 3);
            m_scale->restore(scale[0], scale[1]);
            m_inertial_number = scale[2];
            const std::vector<double>& front = reals(c, "front", 3);
            m_front = {front[0], front[1], front[2]};
            const std::vector<double>& interval = reals(c, "interval", 2);
            const std::vector<std::uint64_t>& steps = counts(c, "interval", 5);
            m_interval.mean_buttressing_force_N_m = interval[0];
            m_interval.terminus_width_m = interval[1];
            m_interval.steps = steps[0];
            m_interval.bonds = {steps[1], steps[2], steps[3], steps[4]};
            m_sea_ice->restore(reals(c, "sea_ice_next_change_s", 1)[0], counts(c, "sea_ice_following", 1)[0] != 0,
                               *m_dem);
            const std::vector<std::uint64_t>& flags = counts(c, "calving_flags", 0);
            const std::vector<std::uint64_t>& sizes = counts(c, "calving_block_sizes", flags.size() / 2);
            const std::vector<std::uint64_t>& blocks = counts(c, "calving_blocks", 0);
            std::vector<CalvingSchedule::EntryState> entries;
            std::size_t at = 0;
            for (std::size_t k = 0; k < sizes.size(); ++k) {
                if (at + sizes[k] > blocks.size()) throw InputError("the checkpoint's calving blocks are damaged");
                entries.push_back({flags[2 * k] != 0, flags[2 * k + 1] != 0,
                                   std::vector<std::size_t>(blocks.begin() + static_cast<std::ptrdiff_t>(at),
                                                            blocks.begin() + static_cast<std::ptrdiff_t>(at + sizes[k]))});
                at += sizes[k];
            }
            m_calving->restore(entries);
            const std::vector<std::uint64_t>& exported = counts(c, "exported", 2);
            m_exported = {exported[0], reals(c, "exported", 1)[0]};
            m_snapshot_count = exported[1];
            m_report->set_logged_dt_s(reals(c, "logged_dt_s", 1)[0]);
        }
        if (m_glacier) restore_glacier(c);
        if (m_kind == RunKind::coupled) {
            const std::vector<double>& x = reals(c, "coupling", 9);
            const std::vector<std::uint64_t>& k = counts(c, "coupling", 3);
            m_frame.offset_m = x[0];
            m_force_N_m = x[1];
            m_impulse_N_s_m = x[2];
            m_exchange_start_s = x[3];
            m_dt_c = {x[4], static_cast<io::ExchangeReason>(k[0])};
            m_dt_c_min_s = x[5];
            m_dt_c_max_s = x[6];
            m_max_offset_m = x[7];
            m_last_offset_m = x[8];
            m_exchanges = k[1];
            m_surrogate = k[2] != 0;
            const std::vector<std::uint64_t>& sizes = counts(c, "block_sizes", 0);
            const std::vector<std::uint64_t>& ids = counts(c, "block_ids", 0);
            const std::vector<double>& release = reals(c, "block_release_s", sizes.size());
            std::size_t at = 0;
            for (std::size_t b = 0; b < sizes.size(); ++b) {
                if (at + sizes[b] > ids.size()) throw InputError("the checkpoint's calved blocks are damaged");
                m_blocks.push_back({std::vector<ElementId>(ids.begin() + static_cast<std::ptrdiff_t>(at),
                                                           ids.begin() + static_cast<std::ptrdiff_t>(at + sizes[b])),
                                    release[b]});
                at += sizes[b];
            }
            const std::vector<double>& events = reals(c, "pending_events", 0);
            for (std::size_t e = 0; e + 10 <= events.size(); e += 10)
                m_events.push_back({events[e], events[e + 1], events[e + 2], events[e + 3], events[e + 4],
                                    events[e + 5], events[e + 6], events[e + 7], events[e + 8], events[e + 9]});
        }
        note(fmt::format("resumed at t = {} s from its checkpoint", c.time_s));
    }

    // The glacier back at its anchor, then its passes since replayed.
    void restore_glacier(const io::Checkpoint& c) {
        glacier::GlacierAnchor a;
        const std::vector<double>& x = reals(c, "glacier_anchor", 3);
        a.time_s = x[0];
        a.last_event_s = x[1];
        a.calved_events_m2 = x[2];
        a.started = counts(c, "glacier_anchor", 1)[0] != 0;
        const std::vector<double>& y = reals(c, "glacier_y", 0);
        a.y = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
        a.recent_events_s = reals(c, "glacier_recent_events", 0);
        const std::vector<double>& ev = reals(c, "glacier_events", 0);
        for (std::size_t k = 0; k + 7 <= ev.size(); k += 7)
            a.events.push_back({ev[k], ev[k + 1], ev[k + 2], ev[k + 3], ev[k + 4], ev[k + 5], ev[k + 6]});
        m_glacier->restore(a);
        const std::vector<double>& calls = reals(c, "glacier_calls", 0);
        const std::vector<std::uint64_t>& drivers = counts(c, "glacier_call_drivers", calls.size() / 2);
        for (std::size_t k = 0; k < drivers.size(); ++k) {
            if (drivers[k] > static_cast<std::uint64_t>(GlacierDrivers::surrogate))
                throw InputError("the checkpoint's glacier passes are damaged");
            advance_glacier(calls[2 * k], static_cast<GlacierDrivers>(drivers[k]), calls[2 * k + 1]);
        }
    }

    // A calved block in the DEM: calving elements until release_s.
    struct Block {
        std::vector<ElementId> ids;
        double release_s;
    };

    // One coupled pass, glacier first (the file's header).
    double advance_coupled(double t) {
        if (m_surrogate) return advance_surrogate(t);
        const double t0_dem = m_dem->time_s();
        glacier::AdvanceResult r;
        {
            const WallTimer timer(m_split.glacier);
            r = advance_glacier(t, GlacierDrivers::dem_force, m_force_N_m);
        }
        // The line moves from where the DEM has it, at the DEM's time, to
        // the glacier's front at the piece's end: no jump of the line, and
        // the DEM's time grid leaves an offset of at most v dt/2, which the
        // next piece takes up. A piece shorter than half a DEM step (an
        // event right at the DEM's last stop) takes no step: v = 0.
        const double front0 = melange::terminus_x_m(m_dem->elements());
        const double front1 = m_frame.to_dem_x_m(r.event ? r.event->front_x_m : m_glacier->diagnostics().front_x_m);
        const double span = r.time_s - t0_dem;
        const double v = span > tolerance_s() ? terminus_velocity_m_s(front0, front1, span) : 0.0;
        m_dem->set_terminus(front0, v);
        {
            const WallTimer timer(m_split.dem);
            m_interval = m_dem->advance_to(r.time_s);
        }
        const WallTimer timer(m_split.exchange);
        m_impulse_N_s_m += m_interval.mean_buttressing_force_N_m * (m_dem->time_s() - t0_dem);
        const double offset = melange::terminus_x_m(m_dem->elements()) - front1;
        m_last_offset_m = offset;
        m_max_offset_m = std::max(m_max_offset_m, std::abs(offset));
        if (!(std::abs(offset) <= m_cfg.coupling.front_tolerance_m))
            throw NumericalError(fmt::format(
                "at t = {} s the DEM's terminus line is {} m from the glacier's front (coupling.front_tolerance_m = "
                "{} m): the terminus did not follow the glacier; check for a terminus element caught on a wall",
                m_dem->time_s(), offset, m_cfg.coupling.front_tolerance_m));
        if (r.event) apply_event(*r.event, v);
        const double tol = tolerance_s();
        if (r.event || m_dem->time_s() >= m_exchange_start_s + m_dt_c.dt_c_s - tol) end_exchange(r.event.has_value());
        return m_dem->time_s();
    }

    // The interval's mean force becomes F_m; the next interval is chosen.
    void end_exchange(bool at_event) {
        const double t = m_dem->time_s(), length = t - m_exchange_start_s;
        if (length > 0) m_force_N_m = m_impulse_N_s_m / length;
        m_coupling_out->append(
            {t, length, at_event ? io::ExchangeReason::event : m_dt_c.reason, m_force_N_m, m_last_offset_m, 0.0});
        ++m_exchanges;
        if (length > 0) m_dt_c_min_s = std::min(m_dt_c_min_s, length);
        m_dt_c_max_s = std::max(m_dt_c_max_s, length);
        const double since_event = m_event_times.empty() ? never : t - m_event_times.back();
        // (The speeds of a scaled scene are S times those of the quasi-static
        // motion they stand for: the exchange follows the latter.)
        m_dt_c = next_exchange_interval(m_cfg.coupling, m_dt_c.dt_c_s, since_event,
                                        melange::max_speed_m_s(m_dem->elements()) / m_dem->time_scale());
        if (m_cfg.melange.time_scale.mode != config::TimeScaleMode::off) evaluate_time_scale(t, m_force_N_m);
        m_exchange_start_s = t;
        m_impulse_N_s_m = 0.0;
        const config::CouplingConfig& c = m_cfg.coupling;
        const double h = forcing::sea_ice_thickness_m(m_cfg.forcing.sea_ice, t);
        if (c.surrogate_phases && m_blocks.empty() && since_event >= c.surrogate_quiet_s &&
            sea_ice_allows_surrogate(c, h)) {
            m_surrogate = true;
            m_dt_c = {c.dt_max_s, io::ExchangeReason::quiescent};
            sample_after_events(never, 0.0);  // the waiting mélange is what an hour after an event finds
            note(fmt::format("t = {:.6g} s: the surrogate stands in for the DEM (sea ice {:.3g} m, outside {:.3g} to "
                             "{:.3g} m; no event for {:.3g} s); the DEM waits at its state",
                             t, h, c.surrogate_below_thickness_m, c.surrogate_above_thickness_m, since_event));
        }
    }

    // A pass of a surrogate phase: the glacier alone under the surrogate law;
    // at an event, or at an exchange where the ice has entered the band
    // between the two thresholds, the DEM takes over again (resume_dem).
    double advance_surrogate(double t) {
        glacier::AdvanceResult r;
        {
            const WallTimer timer(m_split.glacier);
            r = advance_glacier(t, GlacierDrivers::surrogate, 0.0);
        }
        const double now = r.time_s;
        const bool exchange = r.event || now >= m_exchange_start_s + m_dt_c.dt_c_s - tolerance_s();
        if (!exchange) return now;
        const double F = surrogate_drivers().melange_force_N_m(now);
        m_coupling_out->append({now, now - m_exchange_start_s,
                                r.event ? io::ExchangeReason::event : io::ExchangeReason::quiescent, F, 0.0, 1.0});
        ++m_exchanges;
        m_exchange_start_s = now;
        const double h = forcing::sea_ice_thickness_m(m_cfg.forcing.sea_ice, now);
        if (r.event || !sea_ice_allows_surrogate(m_cfg.coupling, h)) {
            // At an event the mélange meets the front as it was just before it.
            const double front = r.event ? r.event->front_x_m : m_glacier->diagnostics().front_x_m;
            resume_dem(now, m_frame.to_dem_x_m(front),
                       r.event ? "a calving event" : fmt::format("the sea ice is {:.3g} m", h));
            if (r.event) {
                // The event's front is the glacier's; the DEM's line was set on the front before it.
                apply_event(*r.event, 0.0);
                end_exchange(true);
            }
        }
        return now;
    }

    glacier::Drivers surrogate_drivers() const {
        forcing::MelangeStandIn law = m_cfg.forcing.stand_in;
        law.kind = forcing::StandInKind::surrogate;
        glacier::Drivers d = m_others;
        const forcing::SeaIceThickness ice = m_cfg.forcing.sea_ice;
        const glacier::Drivers others = m_others;
        d.melange_force_N_m = [law, ice](double t) { return forcing::stand_in_force_N_m(law, ice, t); };
        d.next_change_s = [law, ice, others](double t) {
            const double a = forcing::next_stand_in_change_s(law, ice, t);
            return others.next_change_s ? std::min(a, others.next_change_s(t)) : a;
        };
        return d;
    }

    // The handover back to the DEM at t. The mélange waited, frozen in thick
    // ice, while the glacier's front moved on: it is carried along the fjord
    // with the front, rigidly (the walls stay; a straight channel, checked at
    // load), at rest, its bonds keeping their loads; the sea ice refreezes at
    // once (the ice went on freezing while it waited) and the DEM restarts
    // its integrator at t. The glacier's event, if that is what ends the
    // phase, then applies as in a DEM phase.
    void resume_dem(double t, double front, const std::string& why) {
        melange::MelangeState s = m_dem->state();
        const double shift = front - melange::terminus_x_m(s.elements);
        melange::Elements& e = s.elements;
        for (std::size_t i = 0; i < e.size(); ++i) {
            if (e.kind[i] == melange::Kind::wall) continue;
            e.x_m[i] += shift;
            e.vx_m_s[i] = e.vy_m_s[i] = e.omega_rad_s[i] = 0.0;
        }
        const double waited = t - s.time_s;
        s.time_s = s.grid_origin_s = t;
        s.grid_steps = 0;
        s.dt_s = 0.0;
        s.next_refreeze_s = t;
        s.half_vx_m_s.clear();
        s.half_vy_m_s.clear();
        s.half_omega_rad_s.clear();
        s.time_scale = 1.0;  // (at rest: nothing to rescale)
        m_scale->event(t);
        m_dem.emplace(std::move(s), m_cfg.melange.dem, m_cfg.run.threads, false);
        m_sea_ice.emplace(m_cfg.forcing.sea_ice);
        m_sea_ice->apply(t, tolerance_s(), *m_dem);
        if (m_outflow) m_outflow.emplace(t, m_cfg.melange.outflow_interval_s);
        m_surrogate = false;
        m_dt_c = {m_cfg.coupling.dt_min_s, io::ExchangeReason::quiescent};
        m_exchange_start_s = t;
        m_impulse_N_s_m = 0.0;
        m_force_N_m = melange::buttressing_force_N_m(m_dem->elements(), m_dem->terminus_width_m());
        note(fmt::format("t = {:.6g} s: the DEM takes over again ({}), after waiting {:.4g} s; the mélange is carried "
                         "{:.4g} m down-fjord with the front",
                         t, why, waited, shift));
    }

    // GLACIER.md §3 "Event map", the mélange's side: the glacier has applied
    // it (V_e lost f_w l_b h_g, the front stepped back by f_w l_b); the
    // terminus line steps back to the new front and the block enters as
    // icebergs (calved_block: over the whole width, f_w l_b long).
    void apply_event(const glacier::CalvingEventRecord& ev, double v) {
        const melange::Elements& e = m_dem->elements();
        io::EventRow row{ev.time_s, ev.width_m, ev.length_m, ev.thickness_m};
        row.force_before_N_m = melange::buttressing_force_N_m(e, m_dem->terminus_width_m());
        row.bonds_before = static_cast<double>(m_dem->bonds().size());
        m_scale->event(ev.time_s);  // before the block enters: its speed is not slow forcing
        m_dem->set_time_scale(m_scale->scale());
        const double front = m_frame.to_dem_x_m(m_glacier->diagnostics().front_x_m);
        m_dem->set_terminus(front, v);
        const CalvedBlock calved = calved_block(ev, front, m_dem->terminus_width_m(), m_cfg.melange.ice_density_kg_m3,
                                                m_cfg.coupling.calving_speed_m_s);
        const CalvedIcebergs ice = calved_icebergs(calved, m_dem->elements(), m_cfg.melange.dem.skin_m);
        Block block{m_dem->insert(ice.elements), ev.time_s + m_cfg.coupling.calving_duration_s};
        row.icebergs_inserted = static_cast<double>(block.ids.size());
        row.volume_inserted_m3 = ice.inserted_volume_m3;
        note(fmt::format("calving event at t = {:.6g} s: block {:.4g} m x {:.4g} m x {:.4g} m ({:.4g} m^3), {} icebergs "
                         "({:.4g} m^3) inserted at x = {:.6g} m; force before {:.4g} N/m, {} bonds",
                         ev.time_s, calved.length_m, calved.width_m, ev.thickness_m, ice.block_volume_m3,
                         block.ids.size(), ice.inserted_volume_m3, front, row.force_before_N_m, m_dem->bonds().size()));
        m_blocks.push_back(std::move(block));
        m_events.push_back(row);
        m_event_times.push_back(ev.time_s);
    }

    bool block_moving() const {
        const melange::Elements& e = m_dem->elements();
        return std::find(e.kind.begin(), e.kind.end(), melange::Kind::calving) != e.kind.end();
    }

    // The controller's evaluation at t (coupling/time_scale.hpp), with the
    // mean force of the last interval (DEM pass or exchange) as the pressure.
    void evaluate_time_scale(double t, double force_N_m) {
        const melange::InertialNumber I = melange::inertial_number(m_dem->elements(), m_bins, force_N_m);
        m_inertial_number = I.value;
        const double before = m_dem->time_scale();
        const double scale = m_scale->evaluate(t, I.value, block_moving());
        if (scale == before) return;
        // A fixed S rises only back from 1 after a calving block: the
        // mélange then moves from the event, not with the forcing, and its
        // velocities stay (times S they blow up: 20 m icebergs at 7 m/s in
        // the spring cascade at S = 30). The controller raises S only while
        // the mélange is quasi-static.
        const bool after_block = !m_scale->automatic() && scale > before;
        m_dem->set_time_scale(scale, after_block ? melange::Melange::VelocityRescale::keep
                                                 : melange::Melange::VelocityRescale::quasi_static);
        note(fmt::format("t = {:.6g} s: time scale S = {:.4g} (was {:.4g}; inertial number {:.3g}: shear rate {:.3g} "
                         "/s, diameter {:.3g} m, pressure {:.3g} Pa)",
                         t, scale, before, I.value, I.shear_rate_per_s, I.diameter_m, I.pressure_Pa));
    }

    // Calved blocks whose entry time is over become free icebergs.
    void release_blocks(double t, double tol) {
        bool changed = false;
        for (auto b = m_blocks.begin(); b != m_blocks.end();) {
            if (t < b->release_s - tol) {
                ++b;
                continue;
            }
            melange::Elements& e = m_dem->elements();
            for (const ElementId id : b->ids)
                if (const std::size_t i = m_dem->index_of(id); i < e.size()) e.set_kind(i, melange::Kind::iceberg);
            b = m_blocks.erase(b);
            changed = true;
        }
        if (changed) m_dem->changed();
    }

    void sample_after_events(double t, double tol) {
        for (io::EventRow& e : m_events)
            if (std::isnan(e.bonds_after_1h) && t >= e.time_s + one_hour_s - tol) {
                e.force_after_1h_N_m = melange::buttressing_force_N_m(m_dem->elements(), m_dem->terminus_width_m());
                e.bonds_after_1h = static_cast<double>(m_dem->bonds().size());
            }
    }

    const ScenarioConfig& m_cfg;
    RunKind m_kind;
    bool m_quiet;  // note() writes nothing (a resumed run's constructor)
    std::optional<io::ResultFile> m_file;
    std::optional<melange::Melange> m_dem;
    std::unique_ptr<glacier::GlacierModel> m_glacier;
    PrescribedFront m_front;
    double m_start = 0.0;
    melange::IntervalDiagnostics m_interval;
    std::optional<SeaIceSchedule> m_sea_ice;
    std::optional<CalvingSchedule> m_calving;
    std::optional<TimeScaleControl> m_scale;
    std::optional<Cadence> m_scale_checks;  // mélange-only runs: the controller's evaluations
    double m_inertial_number = std::numeric_limits<double>::quiet_NaN();  // at the last evaluation
    std::optional<Cadence> m_outflow;
    double m_outflow_x_m = 0.0;
    Exported m_exported;
    melange::ProfileBins m_bins;
    io::SeriesWriter* m_series_out = nullptr;
    io::ProfileWriter* m_profile_out = nullptr;
    io::SnapshotWriter* m_snapshot_out = nullptr;
    io::GlacierWriter* m_glacier_out = nullptr;
    io::EventWriter* m_event_out = nullptr;
    io::CouplingWriter* m_coupling_out = nullptr;
    std::optional<Cadence> m_series, m_profiles, m_snapshots, m_glacier_rows;
    std::optional<Report> m_report;
    std::vector<double> m_event_times;
    std::size_t m_snapshot_count = 0;
    std::vector<std::string> m_setup_log;  // lines noted before the result file exists
    // The coupled run's exchange (advance_coupled).
    Frame m_frame;
    glacier::Drivers m_others;  // the glacier's drivers besides F_m (frontal melt)
    double m_force_N_m = 0.0;   // F_m handed to the glacier: the DEM's mean over the last interval
    double m_impulse_N_s_m = 0.0, m_exchange_start_s = 0.0;
    ExchangeInterval m_dt_c{0.0, io::ExchangeReason::quiescent};
    std::size_t m_exchanges = 0;
    double m_dt_c_min_s = never, m_dt_c_max_s = 0.0, m_max_offset_m = 0.0, m_last_offset_m = 0.0;
    std::vector<Block> m_blocks;
    std::vector<io::EventRow> m_events;  // coupled: written at the end, once each has its sample an hour later
    bool m_surrogate = false;            // a surrogate phase: the DEM waits
    std::vector<double> m_glacier_start;  // coupled: the glacier's initial F_m and time (make_glacier)
    std::vector<GlacierCall> m_glacier_calls;
    WallSplit m_split;
    std::chrono::steady_clock::time_point m_last_flush = std::chrono::steady_clock::now();
};

}  // namespace

// When the loop writes a checkpoint: every so much wall time, every so
// much simulated time (on multiples of it), and when asked.
class CheckpointClock {
public:
    CheckpointClock(const RunOptions& o, double t_s)
        : m_options(o), m_next_wall(std::chrono::steady_clock::now() + wall(o.checkpoint_every_wall_s)) {
        if (o.checkpoint_every_simulated_s > 0) m_next_simulated_s = next_multiple(t_s);
    }
    // After a pass ending at t: none, a checkpoint, or a checkpoint and a stop.
    Request due(double t_s) {
        Request r = m_options.requests ? m_options.requests(t_s) : Request::none;
        const auto now = std::chrono::steady_clock::now();
        if (m_options.checkpoint_every_wall_s > 0 && now >= m_next_wall) {
            m_next_wall = now + wall(m_options.checkpoint_every_wall_s);
            if (r == Request::none) r = Request::checkpoint;
        }
        if (t_s >= m_next_simulated_s) {
            m_next_simulated_s = next_multiple(t_s);
            if (r == Request::none) r = Request::checkpoint;
        }
        return r;
    }

private:
    static std::chrono::steady_clock::duration wall(double s) {
        return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
    }
    double next_multiple(double t_s) const {
        const double every = m_options.checkpoint_every_simulated_s;
        return (std::floor(t_s / every) + 1.0) * every;
    }
    const RunOptions& m_options;
    std::chrono::steady_clock::time_point m_next_wall;
    double m_next_simulated_s = never;
};

RunSummary run_scenario(const ScenarioConfig& cfg, const RunOptions& options) {
    Run run(cfg, options.resume);
    try {
        double t = run.now_s();
        CheckpointClock clock(options, t);
        // A resumed run starts where its checkpoint was taken: after a pass's
        // forcing and output, before the next advance.
        bool resumed = options.resume != nullptr;
        if (!resumed) run.advance_to(t);  // what falls due at the start (a built mélange freezes at once)
        while (true) {
            if (!resumed) {
                run.apply_forcing(t);
                run.write_due(t);
                if (run.finished(t)) break;
            }
            resumed = false;
            if (const Request r = clock.due(t); r != Request::none) {
                run.write_checkpoint(t);
                if (r == Request::checkpoint_and_stop) return run.stop(t);
            }
            const double before = t;
            const std::size_t events = run.events();
            t = run.advance_to(run.next_stop());
            // A pass may end where it began when it applies a calving event: the
            // glacier's root can fall on the DEM's last stop, within its half step.
            if (!(t > before) && run.events() == events)
                throw std::logic_error("the run loop made no progress at t = " + std::to_string(t) + " s");
            run.progress(t);
        }
    } catch (const melange::BlowUp& e) {
        run.record_blow_up(e);
        run.fail(e.what());
        throw;
    } catch (const std::exception& e) {
        run.fail(e.what());  // the .partial keeps its rows and says why it stopped
        throw;
    }
    return run.finish();
}

config::ScenarioConfig scenario_of(const io::Checkpoint& c, const fs::path& checkpoint_path) {
    const std::string name = "checkpoint " + checkpoint_path.string();
    if (c.config.version != FJORD_VERSION)
        throw InputError(name + " was written by fjord " + c.config.version + ", this is fjord " + FJORD_VERSION +
                         ": only the program that wrote a checkpoint continues it bit for bit; resume it with that "
                         "version, or run the scenario again");
    ScenarioConfig cfg = config::load_scenario_text(c.config.scenario_toml, fs::current_path(), {});
    if (cfg.resolved_toml != c.config.scenario_toml)
        throw InputError(name + ": its scenario does not reload to itself in this program; run the scenario again");
    const fs::path expected = fjord::checkpoint_path_of(cfg.output.path);
    std::error_code ec;
    if (!fs::equivalent(expected, checkpoint_path, ec))
        throw InputError(name + " belongs to the run writing " + cfg.output.path.string() +
                         " (output.path, relative to the directory the run was started in), whose checkpoint is " +
                         expected.string() + " from there; resume it from that directory");
    return cfg;
}

Rerun rerun(const fs::path& result, const fs::path& out) {
    const io::ConfigRecord record = io::read_config_record(result);
    Rerun r;
    if (record.version != FJORD_VERSION)
        r.note = result.string() + " was written by fjord " + record.version + ", this is fjord " + FJORD_VERSION +
                 ": a difference may come from the program\n";
    const ScenarioConfig cfg = config::load_scenario_text(
        record.scenario_toml, fs::current_path(), {"output.path=" + config::toml_string(out.string()), "output.state_path=\"\""});
    r.summary = run_scenario(cfg);
    // The scenarios differ in their output paths only.
    r.comparison = io::compare_results(result, out, {"/config/scenario_toml"});
    return r;
}

std::vector<std::size_t> events_per_year(const std::vector<double>& event_times_s, double end_time_s) {
    const double year = units::seconds_per_year;
    std::vector<std::size_t> out(static_cast<std::size_t>(std::max(1.0, std::ceil(end_time_s / year - 1e-9))), 0);
    for (const double t : event_times_s)
        ++out[std::min(out.size() - 1, static_cast<std::size_t>(std::max(0.0, t / year)))];
    return out;
}

std::string BenchResult::line() const {
    std::ostringstream o;
    o << "particle_steps_per_s=" << particle_steps_per_s << " elements=" << elements << " contacts=" << contacts
      << " bonds=" << bonds << " threads=" << threads << " steps=" << steps << " dt_s=" << dt_s
      << " simulated_s_per_wall_s=" << simulated_s_per_wall_s << " step_changes=" << step_changes
      << " build_s=" << build_s << " bytes_per_element=" << bytes_per_element
      << " peak_rss_bytes=" << peak_resident_bytes << " time_scale=" << time_scale;
    return o.str();
}

BenchResult bench_scenario(const ScenarioConfig& cfg, std::size_t steps) {
    BenchResult r;
    const std::uint64_t resident0 = resident_bytes();
    const auto built0 = std::chrono::steady_clock::now();
    melange::Melange model = make_melange(cfg, [](const std::string& line) { spdlog::info("{}", line); });
    r.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - built0).count();
    // A fixed time scale is what a run with it steps at; the automatic
    // controller lives in the run loop, which bench leaves out.
    if (cfg.melange.time_scale.mode == config::TimeScaleMode::automatic)
        throw InputError("fjord bench: melange.time_scale.mode = \"auto\" needs the run loop's controller; bench a "
                         "fixed time scale (melange.time_scale.mode = \"fixed\") or none");
    if (cfg.melange.time_scale.mode == config::TimeScaleMode::fixed) model.set_time_scale(cfg.melange.time_scale.value);
    r.time_scale = model.time_scale();
    model.advance(std::min<std::size_t>(steps / 10 + 1, 2000));  // warm-up: caches, thread pool
    const double sim0 = model.time_s();
    const std::uint64_t changes0 = model.counters().step_changes;
    const auto t0 = std::chrono::steady_clock::now();
    model.advance(steps);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.dt_s = model.dt_s();
    r.simulated_s_per_wall_s = (model.time_s() - sim0) / r.wall_s;
    r.step_changes = model.counters().step_changes - changes0;
    r.step_limit = fmt::format("{:.4g} s: {}", model.max_timestep().value_s, model.max_timestep().reason);
    r.elements = model.elements().size();
    r.contacts = model.counters().contacts;
    r.bonds = model.bonds().size();
    r.threads = model.threads();
    r.steps = steps;
    r.particle_steps_per_s = static_cast<double>(steps * r.elements) / r.wall_s;
    // After the timed steps, so the neighbour and contact lists are at their working size.
    r.bytes_per_element = (static_cast<double>(resident_bytes()) - static_cast<double>(resident0)) /
                          static_cast<double>(std::max<std::size_t>(r.elements, 1));
    r.peak_resident_bytes = peak_resident_bytes();
    return r;
}

}  // namespace fjord::coupling
