#pragma once
// A tiny mélange-only base scenario for sweep tests: a built mélange of
// ~110 icebergs in a 1.5 km wide straight channel, pushed for 30 simulated
// seconds at 4000 m/day on one thread (about 1.5 s a run, most of it the
// build; run.seed draws the mélange), and beside it the bonded LIGGGHTS
// scene of tests/support as scene.init.
#include <filesystem>
#include <string>

#include "tests/support/bonded_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fjord::testing {

// Writes scene.init and base.toml into dir; returns base.toml.
inline std::filesystem::path write_tiny_base(const TempDir& dir) {
    dir.write("scene.init", k_bonded_scene);
    return dir.write("base.toml",
                     "[run]\nend_time_s = 30\nthreads = 1\nprogress_interval_s = 1000\n"
                     "[melange]\nice_density_kg_m3 = 910.0\n"
                     "[melange.channel]\nshape = \"straight\"\nwidth_m = 1500\nlength_m = 3000\nnarrowing_m = 300\n"
                     "[melange.initial]\nmelange_length_m = 1500\nradius_min_m = 20\nradius_max_m = 150\n"
                     "relax_time_s = 60\n"
                     "[melange.terminus]\nvelocity_m_per_day = 4000\n"
                     "[melange.sea_ice]\nthickness_m = 0.5\n"
                     "[output]\npath = \"base.h5\"\nseries_interval_s = 0.5\nsnapshot_interval_s = 0\n");
}

}  // namespace fjord::testing
