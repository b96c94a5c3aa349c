#pragma once
// Scenario files (TOML) -> plain, validated structs in SI units (ARCHITECTURE rule 4).
// Every key, its type, default, allowed range and meaning is declared once in
// scenario.cpp's key table; `fjord keys` prints that table. After loading no
// code sees a string key.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "glacier/forcing.hpp"
#include "glacier/glacier_model.hpp"
#include "glacier/params.hpp"
#include "glacier/sea_ice.hpp"
#include "melange/channel.hpp"
#include "melange/dem.hpp"
#include "melange/bonds.hpp"
#include "melange/calving.hpp"
#include "melange/scene.hpp"

namespace fjord::coupling {

enum class InitialSource { builder, liggghts, state };
using OverlapPolicy = melange::OverlapPolicy;
// Key melange.model: the DEM, or a stand-in for it that lets the glacier run
// alone (glacier/forcing.hpp): surrogate = F_m from the sea-ice thickness,
// prescribed = an F_m(t) table, none = open water.
enum class MelangeModel { dem, surrogate, prescribed, none };

struct RunConfig {
    double end_time_s = 10800.0;
    std::uint64_t seed = 42;
    int threads = 2;
    double progress_interval_s = 2.0;  // wall-clock seconds between progress lines
};

struct InitialConfig {
    InitialSource source = InitialSource::builder;  // liggghts when liggghts_data is set
    std::filesystem::path liggghts_data;            // resolved relative to the scenario file
    double terminus_distance_m = 310.0;             // import: type-1 elements with x < xlo + this are terminus
    OverlapPolicy overlap_policy = OverlapPolicy::remove;
    double overlap_tolerance_m = 1.0;               // import: initial overlaps above this are treated by the policy
    melange::SizeDistribution sizes;
    double melange_length_m = 12000.0;              // builder: mélange from the terminus to this distance
    double packing_fraction = 0.75;                 // builder: target area fraction
    double buffer_length_m = 0.0;                   // builder: loosely packed zone beyond the mélange
    double buffer_packing_fraction = 0.45;
    double relax_time_s = 1800.0;                   // builder: relaxation under drag after growth
    std::filesystem::path state_file;               // a state written by an earlier run (output.state_path); overrides the above
};

using SeaIceMode = glacier::SeaIceMode;
using SeasonalSeaIce = glacier::SeasonalSeaIce;
using DegreeDaySeaIce = glacier::DegreeDaySeaIce;

// The sea-ice thickness forcing (glacier/sea_ice.hpp) and what the mélange
// does with it.
struct SeaIceConfig : glacier::SeaIceThickness {
    melange::SeaIceParams bonds;             // landfast, max_gap_m, refreeze_on_rebuild
    double refreeze_interval_s = 86400.0;    // refreeze every this long (unless on rebuild)
};

struct MelangeConfig {
    melange::DemParams dem;
    SeaIceConfig sea_ice;
    std::vector<melange::CalvingEvent> calving_events;
    melange::ChannelParams channel;
    InitialConfig initial;
    double ice_density_kg_m3 = 910.0;
    double terminus_velocity_m_s = 40.0 / 86400.0;  // key: melange.terminus.velocity_m_per_day
    MelangeModel model = MelangeModel::dem;
    glacier::SurrogateMelange surrogate;  // melange.surrogate.*
    std::vector<double> prescribed_time_s;  // melange.prescribed.time_s
    std::vector<double> prescribed_force_N_m;
};

// The glacier (glacier/params.hpp); every field starts from the preset named
// by glacier.preset and any key overrides it.
struct GlacierConfig {
    std::string preset = "jakobshavn-like";
    glacier::GlacierParams params = glacier::glacier_preset("jakobshavn-like");
    glacier::InitialGlacier initial;
    glacier::NumericsParams numerics;
    glacier::FrontalMelt melt;  // its start day follows the sea-ice cycle in use
};

struct OutputConfig {
    std::filesystem::path path = "results/run.h5";
    double series_interval_s = 10.0;
    double profile_interval_s = 60.0;
    double profile_bin_m = 250.0;
    double snapshot_interval_s = 600.0;  // 0: no snapshots
    double glacier_interval_s = 86400.0;  // glacier runs: one /glacier row per this
    std::filesystem::path state_path;    // empty: none; else the final state, to start a later run from
};

struct ScenarioConfig {
    RunConfig run;
    MelangeConfig melange;
    GlacierConfig glacier;
    OutputConfig output;
    std::string resolved_toml;  // every key with its resolved value, as TOML
};

// Reads a scenario file, applies `key=value` overrides (dotted keys as in the
// file; the value is a TOML value, bare words are taken as strings), validates.
// Throws fjord::InputError naming the key, the value and what is allowed.
// Every problem is reported in one message: file problems in line order, then
// overrides in order; cross-key checks only once every key is valid alone.
// melange.initial.liggghts_data (from the file or an override) is made
// absolute against the scenario file's directory; output.path is kept as
// given (relative to the working directory). InitialConfig::source and
// DragParams::ice_density_kg_m3 are derived, not keys.
ScenarioConfig load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// The same from TOML text; relative paths resolve against base_dir.
ScenarioConfig load_scenario_text(const std::string& toml_text, const std::filesystem::path& base_dir,
                                  const std::vector<std::string>& overrides = {});

// Human-readable table of every key: name, type, default, allowed values, meaning.
std::string describe_keys();

// A glacier-only scenario: melange.model is a stand-in, not the DEM.
bool is_glacier_run(const ScenarioConfig& c);
// The glacier's forcing from the scenario's stand-in, sea-ice and melt keys.
glacier::GlacierForcing glacier_forcing(const ScenarioConfig& c);

}  // namespace fjord::coupling
