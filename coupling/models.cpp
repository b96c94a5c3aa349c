// Model construction; what each function gives is in models.hpp.
#include "coupling/models.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "forcing/frontal_melt.hpp"
#include "forcing/melange_stand_in.hpp"
#include "forcing/sea_ice.hpp"
#include "io/state_file.hpp"
#include "melange/scene/liggghts_import.hpp"

namespace fjord::coupling {
namespace {

using config::InitialSource;
using config::ScenarioConfig;

melange::Scene initial_scene(const ScenarioConfig& cfg) {
    const config::MelangeConfig& m = cfg.melange;
    const config::InitialConfig& in = m.initial;
    if (in.source == InitialSource::liggghts) {
        melange::ImportParams ip = in.import;
        ip.formation_gap_m = m.sea_ice.bonds.max_gap_m;
        return melange::scene_from_liggghts(melange::read_liggghts_data(in.liggghts_data), ip);
    }
    melange::BuildParams b;
    b.channel = m.channel;
    b.sizes = in.sizes;
    b.density_kg_m3 = m.ice_density_kg_m3;
    b.melange_length_m = in.melange_length_m;
    b.packing_fraction = in.packing_fraction;
    b.buffer_length_m = in.buffer_length_m;
    b.buffer_packing_fraction = in.buffer_packing_fraction;
    b.relax_time_s = in.relax_time_s;
    b.seed = cfg.run.seed;
    b.progress = [](const std::string& stage) { spdlog::info("building the mélange: {}", stage); };
    return melange::build_scene(b, m.dem, cfg.run.threads);
}

// A fresh start from the scene at t = 0.
melange::MelangeState fresh_state(const ScenarioConfig& cfg, const RunLog& log) {
    melange::Scene scene = make_scene(cfg);
    log(scene.log);
    melange::MelangeState s;
    s.elements = std::move(scene.elements);
    for (const auto& b : scene.bonds) s.bonds.add(b[0], b[1]);
    sort_bonds(s.bonds);
    s.sea_ice_thickness_m = forcing::sea_ice_thickness_m(cfg.forcing.sea_ice, 0.0);
    s.channel = scene.channel;
    s.terminus_width_m = scene.terminus_width_m;
    // A built mélange freezes at once; imported bonds are the initial sea ice
    // and refreezing starts one interval later.
    s.next_refreeze_s = scene.bonds.empty() ? 0.0 : cfg.melange.sea_ice.bonds.refreeze_interval_s;
    return s;
}

void set_terminus_velocity(melange::Elements& e, double velocity_m_s) {
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == melange::Kind::terminus) {
            e.vx_m_s[i] = velocity_m_s;
            e.vy_m_s[i] = 0.0;
        }
}

}  // namespace

melange::Scene make_scene(const ScenarioConfig& cfg) {
    melange::Scene s = initial_scene(cfg);
    melange::sort_along_fjord(s);
    return s;
}

melange::Melange make_melange(const ScenarioConfig& cfg, const RunLog& log) {
    const bool resume = cfg.melange.initial.source == InitialSource::state;
    melange::MelangeState s = resume ? io::read_state(cfg.melange.initial.state_file) : fresh_state(cfg, log);
    // Before the first force evaluation: the damping sees the terminus move.
    set_terminus_velocity(s.elements, cfg.melange.terminus_velocity_m_s);
    if (!resume && !(s.sea_ice_thickness_m > 0)) s.bonds = {};
    if (resume) log("continuing the state of " + cfg.melange.initial.state_file.string());
    return melange::Melange(std::move(s), cfg.melange.dem, cfg.run.threads, resume);
}

glacier::Drivers stand_in_drivers(const config::ForcingConfig& f) {
    glacier::Drivers d;
    d.melange_force_N_m = [f](double t) { return forcing::stand_in_force_N_m(f.stand_in, f.sea_ice, t); };
    if (f.melt.peak_m_per_day != 0.0) d.frontal_melt_m_s = [f](double t) { return forcing::frontal_melt_m_s(f.melt, t); };
    d.next_change_s = [f](double t) {
        return std::min(forcing::next_stand_in_change_s(f.stand_in, f.sea_ice, t), forcing::next_melt_change_s(f.melt, t));
    };
    return d;
}

std::unique_ptr<glacier::GlacierModel> make_glacier(const ScenarioConfig& cfg, std::optional<double> initial_force_N_m,
                                                    double t0_s) {
    const double F0 = initial_force_N_m ? *initial_force_N_m
                                        : forcing::stand_in_force_N_m(cfg.forcing.stand_in, cfg.forcing.sea_ice, 0.0);
    const glacier::GlacierState s0 = glacier::initial_state(cfg.glacier.params, F0, cfg.glacier.initial);
    auto g = std::make_unique<glacier::GlacierModel>(cfg.glacier.params, cfg.glacier.numerics, s0, t0_s);
    g->set_drivers(stand_in_drivers(cfg.forcing));
    return g;
}

}  // namespace fjord::coupling
