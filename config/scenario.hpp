#pragma once
// Scenario files (TOML) -> plain, validated structs in SI units (ARCHITECTURE rule 4).
// Every key, its type, default, allowed range and meaning is declared once in
// scenario.cpp's key table; `fjord keys` prints that table. After loading no
// code sees a string key.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "forcing/frontal_melt.hpp"
#include "forcing/melange_stand_in.hpp"
#include "glacier/glacier_model.hpp"
#include "glacier/params.hpp"
#include "forcing/sea_ice.hpp"
#include "melange/scene/channel.hpp"
#include "melange/dem.hpp"
#include "melange/bonds.hpp"
#include "melange/calving.hpp"
#include "melange/scene/scene.hpp"

namespace fjord::config {

enum class InitialSource { builder, liggghts, state };
using OverlapPolicy = melange::OverlapPolicy;
// Key melange.model: the DEM, or a stand-in for it that lets the glacier run
// alone (forcing/melange_stand_in.hpp): surrogate = F_m from the sea-ice
// thickness, prescribed = an F_m(t) table, none = open water.
enum class MelangeModel { dem, surrogate, prescribed, none };
// Key glacier.model: the reduced glacier (two_stage, level0), or a front
// that advances at melange.terminus.velocity_m_per_day, the stand-in that
// lets the DEM run alone. The two keys together choose the kind of run.
enum class GlacierModel { two_stage, level0, prescribed_front };
enum class RunKind { melange_only, glacier_only, coupled };

struct RunConfig {
    double end_time_s = 10800.0;
    std::uint64_t seed = 42;
    int threads = 2;
    double progress_interval_s = 2.0;  // wall-clock seconds between progress lines
};

struct InitialConfig {
    InitialSource source = InitialSource::builder;  // liggghts when liggghts_data is set
    std::filesystem::path liggghts_data;            // resolved relative to the scenario file
    melange::ImportParams import;                   // import: groups (terminus, frozen corners), overlaps
    melange::SizeDistribution sizes;
    double melange_length_m = 12000.0;              // builder: mélange from the terminus to this distance
    double packing_fraction = 0.75;                 // builder: target area fraction
    double buffer_length_m = 0.0;                   // builder: loosely packed zone beyond the mélange
    double buffer_packing_fraction = 0.45;
    double relax_time_s = 1800.0;                   // builder: relaxation under drag after growth
    std::filesystem::path state_file;               // a state written by an earlier run (output.state_path); overrides the above
};

using SeaIceMode = forcing::SeaIceMode;
using SeasonalSeaIce = forcing::SeasonalSeaIce;
using DegreeDaySeaIce = forcing::DegreeDaySeaIce;

// What the mélange does with the sea-ice thickness forcing (ForcingConfig):
// its keys sit beside the thickness, in melange.sea_ice.*.
struct SeaIceConfig {
    melange::SeaIceParams bonds;  // landfast, max_gap_m, refreeze_on_rebuild, refreeze_interval_s
};

// Values both models must agree on, set once ([constants]). The per-model
// keys (melange.ice_density_kg_m3, melange.drag.water_density_kg_m3,
// glacier.ice.ice_density_kg_m3, glacier.ice.water_density_kg_m3) follow
// these unless set; a run with both models refuses them if they differ.
struct ConstantsConfig {
    double ice_density_kg_m3 = 917.0;    // GLACIER.md §1
    double water_density_kg_m3 = 1028.0;
};

// What drives the models from outside (forcing/); keys keep the names of the
// model they drive: melange.sea_ice.*, melange.surrogate.*, melange.prescribed.*,
// glacier.frontal_melt.*.
struct ForcingConfig {
    forcing::SeaIceThickness sea_ice;
    forcing::MelangeStandIn stand_in;  // its kind follows melange.model
    forcing::FrontalMelt melt;         // its start day follows the sea-ice cycle in use
};

// [coupling]: the exchange between the DEM and the glacier in a coupled run
// (glacier.model = two_stage or level0 with melange.model = dem; the loop is
// coupling/run.cpp, the maps coupling/exchange.hpp). The exchange interval
// dt_c is dt_min_s for after_event_s after a calving event and while the
// fastest element is faster than fast_speed_m_s; otherwise it doubles at
// each exchange up to dt_max_s.
struct CouplingConfig {
    double dt_min_s = 10.0;
    double dt_max_s = 600.0;
    double fast_speed_m_s = 0.05;    // icebergs creep at mm/s; a jamming wave moves them at dm/s to m/s
    double after_event_s = 3600.0;
    // The DEM's terminus line and the glacier's front may differ by this
    // much at an exchange (the DEM stops on its time grid) before the run
    // stops with a message.
    double front_tolerance_m = 1.0;
    // A calved block enters the mélange moving down-fjord at this speed for
    // this long, then is released (MODEL.md: spring 0.5 m/s for 1 min,
    // summer 2.5 m/s for 5 min).
    double calving_speed_m_s = 0.5;
    double calving_duration_s = 60.0;
    // Surrogate phases: while the sea ice is thicker than
    // surrogate_above_thickness_m, or thinner than
    // surrogate_below_thickness_m (open water; 0 = never), and no event
    // happened within surrogate_quiet_s, the glacier feels the surrogate law
    // (melange.surrogate.*) and the DEM waits; it resumes when the ice
    // enters the band between the two or at the next event (the handover is
    // in coupling/run.cpp).
    bool surrogate_phases = false;
    double surrogate_above_thickness_m = 1.0;
    double surrogate_below_thickness_m = 0.0;
    double surrogate_quiet_s = 86400.0;
};

// Quasi-static acceleration (coupling/time_scale.hpp): the slow forcing of
// the DEM (terminus advance, refreezing, sea-ice change, Maxwell bond
// relaxation) runs S times faster than its dynamics.
enum class TimeScaleMode { off, fixed, automatic };
struct TimeScaleConfig {
    TimeScaleMode mode = TimeScaleMode::off;
    double value = 1.0;                 // fixed: S
    double max = 100.0;                 // auto: the largest S
    // auto: S rises while the inertial number stays below this. Measured
    // (fjord errbench quasi-static, docs/performance.md): in 2 m of landfast
    // ice the window-mean force is within 2 % of S = 1 up to I = 0.023
    // (S = 100) and 41 % off at I = 0.068 (S = 300); 1e-2 keeps a margin.
    double inertial_threshold = 1e-2;
    double growth_factor = 2.0;         // auto: S grows by at most this factor per evaluation
    double control_interval_s = 600.0;  // auto, mélange-only runs: simulated time between evaluations
    double hold_after_event_s = 3600.0; // auto: S stays 1 this long after a calving event or fast motion
};

struct MelangeConfig {
    melange::DemParams dem;
    TimeScaleConfig time_scale;
    SeaIceConfig sea_ice;
    std::vector<melange::CalvingEvent> calving_events;
    melange::ChannelParams channel;
    InitialConfig initial;
    double ice_density_kg_m3 = 917.0;               // follows constants.ice_density_kg_m3 unless set
    double terminus_velocity_m_s = 40.0 / 86400.0;  // key: melange.terminus.velocity_m_per_day
    // The fjord mouth: icebergs whose disk lies wholly down-fjord of
    // outflow_x_m leave the scene, checked every outflow_interval_s.
    bool outflow = false;
    double outflow_x_m = 0.0;          // 0: the channel's end (head + length)
    double outflow_interval_s = 60.0;
    MelangeModel model = MelangeModel::dem;
};

// The glacier (glacier/params.hpp); every field starts from the preset named
// by glacier.preset and any key overrides it.
struct GlacierConfig {
    GlacierModel model = GlacierModel::prescribed_front;
    std::string preset = "jakobshavn-like";
    glacier::GlacierParams params = glacier::glacier_preset("jakobshavn-like");
    glacier::InitialGlacier initial;
    glacier::NumericsParams numerics;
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
    ConstantsConfig constants;
    MelangeConfig melange;
    GlacierConfig glacier;
    ForcingConfig forcing;
    CouplingConfig coupling;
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
// s as a TOML basic string, quoted and escaped: how a value from elsewhere
// (a command-line path) becomes part of an override.
std::string toml_string(std::string_view s);

ScenarioConfig load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// The same from TOML text; relative paths resolve against base_dir.
ScenarioConfig load_scenario_text(const std::string& toml_text, const std::filesystem::path& base_dir,
                                  const std::vector<std::string>& overrides = {});

// Human-readable table of every key: name, type, default, allowed values, meaning.
// prefix: only the keys that start with it (InputError if none does);
// markdown: the page docs/keys.md (title, intro, '|' escaped in cells; without a prefix,
// the resource limits after the table).
std::string describe_keys(std::string_view prefix = {}, bool markdown = false);

// What runs: the DEM with a prescribed front, the glacier with a mélange
// stand-in, or both (from glacier.model and melange.model).
RunKind run_kind(const ScenarioConfig& c);

}  // namespace fjord::config
