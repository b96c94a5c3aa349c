#pragma once
// Small result files with known contents, written with ResultFile, for the io tests.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/result_file.hpp"

namespace fjord::io::testing {

inline ConfigRecord test_config(std::uint64_t seed) {
    return {"[run]\nseed = " + std::to_string(seed) + "\n", seed, "test-1.0"};
}

// Owns the arrays a SnapshotView points into; element i has x = offset + i,
// y = 2 x, ..., kind i % 4 and id 1000 + 7 (offset + i) (not its index: the
// file must hold the ids it was given), and no bonds unless bond() adds some.
struct SnapshotData {
    melange::Elements elements;
    std::vector<ElementId> id;
    melange::BondList bonds;
    double time_s;
    double bond_thickness_m = 0.0;

    SnapshotData(std::size_t n, double offset, double time) : time_s(time) {
        for (std::size_t i = 0; i < n; ++i) {
            const double xi = offset + static_cast<double>(i);
            elements.add(xi, 2 * xi, xi, xi, 917.0, static_cast<melange::Kind>(i % 4));
            for (auto member : {&melange::Elements::vx_m_s, &melange::Elements::angle_rad,
                                &melange::Elements::omega_rad_s, &melange::Elements::fx_N})
                (elements.*member).back() = xi;
            for (auto member : {&melange::Elements::vy_m_s, &melange::Elements::fy_N})
                (elements.*member).back() = 2 * xi;
            id.push_back(1000 + 7 * static_cast<ElementId>(xi));
        }
    }
    SnapshotData& bond(std::uint32_t i, std::uint32_t j, double thickness_m) {
        bonds.add(i, j);
        bond_thickness_m = thickness_m;
        return *this;
    }
    SnapshotView view() const { return {time_s, &elements, id, &bonds, bond_thickness_m}; }
};

inline const std::vector<double> profile_x{50.0, 150.0, 250.0};
inline constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

inline SeriesRow series_row(double t) {
    SeriesRow row;
    row.time_s = t;
    row.buttressing_force_N_m = 1000.0 + t;
    row.mean_buttressing_force_N_m = 900.0 + t;
    row.kinetic_energy_J = 5.0 * t;
    row.packing_fraction = 0.75;
    row.terminus_x_m = 100.0 + t;
    row.max_speed_m_s = 0.5 * t;
    row.dt_s = 0.002;
    return row;
}

// The reference result: three series rows, two profiles, two snapshots, two log lines.
inline void write_reference(const std::filesystem::path& path, std::uint64_t seed, bool finish) {
    ResultFile file(path, test_config(seed));
    SeriesWriter& series = file.series();
    for (int i = 0; i < 3; ++i) series.append(series_row(10.0 * i));
    ProfileWriter& profiles = file.profiles(profile_x);
    profiles.append(0.0, std::vector<double>{0.1, 0.2, not_a_number});
    profiles.append(20.0, std::vector<double>{0.3, 0.4, 0.5});
    SnapshotWriter& snapshots = file.snapshots();
    snapshots.write(SnapshotData(3, 0.0, 0.0).view());
    snapshots.write(SnapshotData(2, 10.0, 20.0).view());
    file.log("started");
    file.log("dt = 0.002 s (contact stiffness)");
    if (finish) file.finish("3 rows, 2 snapshots");
}

// Two snapshots with bonds and one without in between, the series of a run with sea ice.
inline void write_bonded(const std::filesystem::path& path) {
    ResultFile file(path, test_config(5));
    SeriesRow row;
    row.time_s = 10.0;
    row.sea_ice_thickness_m = 1.5;
    row.bond_count = 2;
    row.bonds_broken_tension = 3;
    row.bonds_broken_compression = 4;
    row.bonds_broken_shear = 5;
    row.bonds_formed = (std::uint64_t{1} << 53) + 1;  // not a double: the count must survive exactly
    file.series().append(row);
    SnapshotWriter& snapshots = file.snapshots();
    snapshots.write(SnapshotData(3, 0.0, 0.0).bond(0, 1, 1.5).bond(1, 2, 1.5).view());
    snapshots.write(SnapshotData(2, 0.0, 10.0).view());
    snapshots.write(SnapshotData(4, 0.0, 20.0).bond(2, 3, 0.5).view());
    file.finish("bonded");
}

inline GlacierRow glacier_row(double t) {
    GlacierRow row;
    row.time_s = t;
    row.H_m = 800.0;
    row.L_m = 5e4 + t * 1e-6;
    row.front_x_m = row.L_m + 100.0;
    row.extension_m = 100.0;
    row.theta = 0.9;
    row.F_filtered_N_m = 1e7;
    row.u_g_m_s = 1e-4;
    row.F_melange_N_m = 1.1e7;
    row.critical_force_N_m = 2e7;
    row.sea_ice_thickness_m = 1.0;
    row.frontal_melt_m_per_day = 2.0;
    return row;
}

// A glacier run over three model years: yearly rows, two calving events.
inline void write_glacier(const std::filesystem::path& path) {
    constexpr double year_s = 365.0 * 86400.0;
    ResultFile file(path, test_config(11));
    GlacierWriter& glacier = file.glacier(true);
    for (int y = 0; y <= 3; ++y) glacier.append(glacier_row(y * year_s));
    EventWriter& events = file.events(true);
    events.append({0.5 * year_s, 2000.0, 400.0, 800.0});
    events.append({2.25 * year_s, 1500.0, 380.0, 760.0});
    file.finish("3 years, 2 events");
}

}  // namespace fjord::io::testing
