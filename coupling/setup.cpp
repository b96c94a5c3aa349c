#include "coupling/setup.hpp"

#include <spdlog/spdlog.h>

#include "glacier/sea_ice.hpp"
#include "melange/liggghts_import.hpp"

namespace fjord::coupling {

namespace {

melange::Scene initial_scene(const ScenarioConfig& cfg) {
    const MelangeConfig& m = cfg.melange;
    const InitialConfig& in = m.initial;
    if (in.source == InitialSource::liggghts) {
        const melange::ImportParams ip{in.terminus_distance_m, in.overlap_policy, in.overlap_tolerance_m};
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
    return melange::build_scene(b, m.dem, cfg.run.threads);
}

}  // namespace

melange::Scene make_scene(const ScenarioConfig& cfg) {
    melange::Scene s = initial_scene(cfg);
    melange::sort_along_fjord(s);
    return s;
}

RunState initial_state(const ScenarioConfig& cfg) {
    if (cfg.melange.initial.source == InitialSource::state) return read_state(cfg.melange.initial.state_file);
    melange::Scene scene = make_scene(cfg);
    spdlog::info("{}", scene.log);
    RunState s;
    s.dem.elements = std::move(scene.elements);
    for (const auto& b : scene.bonds) s.dem.bonds.add(b[0], b[1]);
    sort_bonds(s.dem.bonds);
    s.dem.sea_ice_thickness_m = sea_ice_thickness_m(cfg.melange.sea_ice, 0.0);
    s.channel = scene.channel;
    s.terminus_width_m = scene.terminus_width_m;
    // A built mélange freezes at once; imported bonds are the initial sea ice
    // and refreezing starts one interval later.
    s.next_refreeze_s = scene.bonds.empty() ? 0.0 : cfg.melange.sea_ice.refreeze_interval_s;
    return s;
}

melange::DemParams run_dem_params(const ScenarioConfig& cfg, double t0_s) {
    melange::DemParams p = cfg.melange.dem;
    p.max_sea_ice_thickness_m = max_sea_ice_thickness_m(cfg.melange.sea_ice, t0_s, cfg.run.end_time_s);
    return p;
}

melange::Melange make_melange(const ScenarioConfig& cfg, RunState& state, bool fresh) {
    set_terminus_velocity(state.dem.elements, cfg.melange.terminus_velocity_m_s);
    const melange::DemParams p = run_dem_params(cfg, state.dem.time_s);
    if (!fresh) return melange::Melange(std::move(state.dem), p, cfg.run.threads);
    const double h = state.dem.sea_ice_thickness_m;
    return melange::Melange(std::move(state.dem.elements), p, cfg.run.threads,
                            h > 0 ? std::move(state.dem.bonds) : melange::BondList{}, h);
}

void set_terminus_velocity(melange::Elements& e, double velocity_m_s) {
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == melange::Kind::terminus) {
            e.vx_m_s[i] = velocity_m_s;
            e.vy_m_s[i] = 0.0;
        }
}

}  // namespace fjord::coupling
