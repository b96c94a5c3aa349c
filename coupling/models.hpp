#pragma once
// From a validated scenario to the models of a run: the mélange (built,
// imported or read from a state file) and the glacier, each ready to advance.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "config/scenario.hpp"
#include "glacier/glacier_model.hpp"
#include "melange/dem.hpp"
#include "melange/scene/scene.hpp"

namespace fjord::coupling {

// Where a run's messages go: the console and the result file's run log.
using RunLog = std::function<void(const std::string& line)>;

// The initial scene, elements ordered along the fjord (builder or import).
// Building prints its stages (to the console only).
melange::Scene make_scene(const config::ScenarioConfig& cfg);

// The mélange at the start of a run: a state file continued exactly, or a
// fresh start from make_scene at t = 0 with the scene's bonds (imported sea
// ice) unloaded; the first refreeze is due at once, or one interval later
// for imported bonds. The terminus moves at its prescribed velocity.
melange::Melange make_melange(const config::ScenarioConfig& cfg, const RunLog& log);

// The glacier of a scenario, ready to advance under glacier_drivers.
// initial_force_N_m: F_m at the start (the filtered force's initial value);
// empty: the stand-in's F_m(0). t0_s: the time it starts at (a coupled run
// continuing a mélange state starts its glacier there).
std::unique_ptr<glacier::GlacierModel> make_glacier(const config::ScenarioConfig& cfg,
                                                    std::optional<double> initial_force_N_m = {}, double t0_s = 0.0);

// The glacier's drivers from the scenario's forcing: the mélange stand-in's
// F_m(t) (from the sea-ice thickness for the surrogate) and frontal melt.
glacier::Drivers stand_in_drivers(const config::ForcingConfig& f);

}  // namespace fjord::coupling
