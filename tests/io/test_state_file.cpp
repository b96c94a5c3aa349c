// State files: a random state survives write_state/read_state bit for bit, and
// every way a file can be unusable is an InputError naming the file and the fix.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "io/h5.hpp"
#include "io/result_file.hpp"
#include "io/state_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::io;
using fjord::InputError;
using fjord::melange::Kind;
using fjord::melange::MelangeState;
using fjord::testing::TempDir;

namespace {

const ConfigRecord config{"[run]\nseed = 9\n", 9, "test-state"};

// A few hundred elements of every kind with random state (walls moving too:
// the file must give back what was stored, not what is plausible), ids that
// are not the indices (as after insertions and removals), bonds with loads,
// contacts with history, a non-default channel and every scalar set.
MelangeState random_state(std::size_t elements = 300) {
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(elements - 1));
    MelangeState s;
    auto& e = s.elements;
    for (std::size_t k = 0; k < elements; ++k)
        e.add(2e4 * u(rng), 2.5e3 * u(rng), 10.0 + 490.0 * (0.5 + 0.5 * u(rng)), 100.0 + 50.0 * u(rng), 917.0 + u(rng),
              static_cast<Kind>(k % 4));
    e.update_derived();
    for (auto member :
         {&fjord::melange::Elements::vx_m_s, &fjord::melange::Elements::vy_m_s, &fjord::melange::Elements::angle_rad,
          &fjord::melange::Elements::omega_rad_s, &fjord::melange::Elements::fx_N, &fjord::melange::Elements::fy_N,
          &fjord::melange::Elements::torque_N_m})
        for (double& v : e.*member) v = u(rng) * std::pow(10.0, 12.0 * u(rng));
    // Values a text format or a float conversion would not keep.
    e.fx_N[0] = -0.0;
    e.fx_N[1] = std::numeric_limits<double>::denorm_min();
    e.fx_N[2] = std::numeric_limits<double>::max();
    e.fy_N[3] = std::numeric_limits<double>::quiet_NaN();
    e.fy_N[4] = -std::numeric_limits<double>::infinity();
    // Distinct ids in no particular order, past 2^53 (a double would round them).
    for (std::size_t k = 0; k < elements; ++k) e.id[k] = (std::uint64_t{1} << 53) + 1 + 3 * ((k * 7919) % elements);
    s.next_id = (std::uint64_t{1} << 53) + 3 * elements + 5;

    // Pairs as the DEM keeps them (read_state refuses others): bonds each
    // once, in no particular order; contacts sorted by (i, j), each once.
    std::set<std::pair<std::uint32_t, std::uint32_t>> bonded;
    for (std::size_t b = 0; b < elements / 2; ++b) {
        std::uint32_t i = pick(rng), j = pick(rng);
        if (i == j || !bonded.insert({std::min(i, j), std::max(i, j)}).second) continue;
        s.bonds.add(i, j);
        s.bonds.normal_N.back() = 1e9 * u(rng);
        s.bonds.shear_N.back() = 1e8 * u(rng);
        s.bonds.moment_N_m.back() = 1e11 * u(rng);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> near;
    for (std::size_t c = 0; c < elements; ++c) {
        std::uint32_t i = pick(rng), j = pick(rng);
        if (i != j) near.insert({std::min(i, j), std::max(i, j)});
    }
    for (const auto& [i, j] : near) {
        s.contacts.i.push_back(i);
        s.contacts.j.push_back(j);
        s.contacts.tangential_m.push_back(s.contacts.size() % 3 == 0 ? 0.0 : 1e-3 * u(rng));
    }
    s.time_s = 86400.0 * 3 + 1.0 / 3.0;
    s.sea_ice_thickness_m = 1.0 / 7.0;
    s.bond_counters = {11, 22, 33, (std::uint64_t{1} << 60) + 7};
    s.channel.shape = fjord::melange::ChannelShape::straight;
    s.channel.width_m = 4321.0 + 1e-9;
    s.channel.length_m = 3e4 / 7.0;
    s.channel.head_x_m = -0.1;
    s.channel.narrowing_x_m = 1.0 / 3.0;
    s.channel.narrowing_length_m = 777.7;
    s.channel.narrowing_m = 0.0;
    s.channel.wall_radius_m = 50.5;
    s.channel.wall_spacing_m = 101.1;
    s.terminus_width_m = 4242.4242;
    s.next_refreeze_s = 3.5 * 86400.0 + 0.1;
    s.dt_s = 1.0 / 729.0;
    s.grid_origin_s = 0.1 + 1e-12;
    s.grid_steps = (std::uint64_t{1} << 53) + 3;
    s.moved_m = 0.123456789;
    return s;
}

template <class Vector>
bool same_bits(const Vector& a, const Vector& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

h5::File open_read_write(const fs::path& path) {
    h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    REQUIRE(file.is_open());
    return file;
}

// Replaces one dataset of a state file, as a damaged or hand-edited file would have it.
template <class T>
void replace_dataset(const fs::path& path, const char* group, const char* name, const std::vector<T>& values) {
    const h5::File file = open_read_write(path);
    const h5::Group g = h5::open_group(file.id(), group);
    REQUIRE(H5Ldelete(g.id(), name, H5P_DEFAULT) >= 0);
    h5::write_array(g.id(), name, std::span<const T>(values));
}

// Turns a state file into the version 1 layout: no ids, no next_id.
void make_version_1(const fs::path& path) {
    const h5::File file = open_read_write(path);
    REQUIRE(H5Ldelete(file.id(), "/state/elements/id", H5P_DEFAULT) >= 0);
    REQUIRE(H5Adelete_by_name(file.id(), "/state", "next_id", H5P_DEFAULT) >= 0);
    h5::set_attribute(h5::open_group(file.id(), "state").id(), "format_version", std::uint64_t{1});
}

}  // namespace

TEST_CASE("A state survives write_state and read_state bit for bit", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "nested" / "spinup_state.h5";
    const MelangeState s = random_state();
    REQUIRE(s.bonds.size() > 100);
    REQUIRE(s.contacts.size() > 200);
    write_state(path, s, config);
    REQUIRE(fs::exists(path));
    CHECK_FALSE(fs::exists(fs::path(path) += ".partial"));

    const MelangeState r = read_state(path);
    const auto& e = s.elements;
    const auto& f = r.elements;
    REQUIRE(f.size() == e.size());
    CHECK(same_bits(f.x_m, e.x_m));
    CHECK(same_bits(f.y_m, e.y_m));
    CHECK(same_bits(f.vx_m_s, e.vx_m_s));
    CHECK(same_bits(f.vy_m_s, e.vy_m_s));
    CHECK(same_bits(f.angle_rad, e.angle_rad));
    CHECK(same_bits(f.omega_rad_s, e.omega_rad_s));
    CHECK(same_bits(f.radius_m, e.radius_m));
    CHECK(same_bits(f.thickness_m, e.thickness_m));
    CHECK(same_bits(f.density_kg_m3, e.density_kg_m3));
    CHECK(same_bits(f.kind, e.kind));
    CHECK(same_bits(f.id, e.id));
    CHECK(r.next_id == s.next_id);
    CHECK(same_bits(f.fx_N, e.fx_N));
    CHECK(same_bits(f.fy_N, e.fy_N));
    CHECK(same_bits(f.torque_N_m, e.torque_N_m));
    // Derived state is not stored but recomputed, identically.
    CHECK(same_bits(f.mass_kg, e.mass_kg));
    CHECK(same_bits(f.inv_mass_per_kg, e.inv_mass_per_kg));
    CHECK(same_bits(f.inv_inertia_per_kg_m2, e.inv_inertia_per_kg_m2));

    CHECK(same_bits(r.bonds.i, s.bonds.i));
    CHECK(same_bits(r.bonds.j, s.bonds.j));
    CHECK(same_bits(r.bonds.normal_N, s.bonds.normal_N));
    CHECK(same_bits(r.bonds.shear_N, s.bonds.shear_N));
    CHECK(same_bits(r.bonds.moment_N_m, s.bonds.moment_N_m));
    CHECK(same_bits(r.contacts.i, s.contacts.i));
    CHECK(same_bits(r.contacts.j, s.contacts.j));
    CHECK(same_bits(r.contacts.tangential_m, s.contacts.tangential_m));

    CHECK(same_bits(r.time_s, s.time_s));
    CHECK(same_bits(r.sea_ice_thickness_m, s.sea_ice_thickness_m));
    CHECK(same_bits(r.terminus_width_m, s.terminus_width_m));
    CHECK(same_bits(r.next_refreeze_s, s.next_refreeze_s));
    CHECK(same_bits(r.dt_s, s.dt_s));
    CHECK(same_bits(r.grid_origin_s, s.grid_origin_s));
    CHECK(same_bits(r.moved_m, s.moved_m));
    CHECK(r.grid_steps == s.grid_steps);
    CHECK(r.bond_counters.formed == s.bond_counters.formed);
    CHECK(r.bond_counters.broken_tension == s.bond_counters.broken_tension);
    CHECK(r.bond_counters.broken_compression == s.bond_counters.broken_compression);
    CHECK(r.bond_counters.broken_shear == s.bond_counters.broken_shear);
    CHECK(r.channel.shape == s.channel.shape);
    for (auto member : {&fjord::melange::ChannelParams::width_m, &fjord::melange::ChannelParams::length_m,
                        &fjord::melange::ChannelParams::head_x_m, &fjord::melange::ChannelParams::narrowing_x_m,
                        &fjord::melange::ChannelParams::narrowing_length_m, &fjord::melange::ChannelParams::narrowing_m,
                        &fjord::melange::ChannelParams::wall_radius_m, &fjord::melange::ChannelParams::wall_spacing_m})
        CHECK(same_bits(r.channel.*member, s.channel.*member));
}

TEST_CASE("A state file records its config and carries units", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    write_state(path, random_state(20), config);
    const h5::File file = h5::open_file_read_only(path);
    const h5::Group c = h5::open_group(file.id(), "config");
    CHECK(h5::read_uint64_attribute(c.id(), "complete") == 1);
    CHECK(h5::read_uint64_attribute(c.id(), "seed") == 9);
    CHECK(h5::read_string(h5::open_dataset(c.id(), "scenario_toml").id()) == config.scenario_toml);
    CHECK(h5::read_string_attribute(h5::open_dataset(file.id(), "/state/elements/density_kg_m3").id(), "units") ==
          "kg/m^3");
    CHECK(h5::read_string_attribute(h5::open_dataset(file.id(), "/state/bonds/moment_N_m").id(), "units") == "N m");
    CHECK(h5::read_string_attribute(h5::open_dataset(file.id(), "/state/contacts/i").id(), "units") == "1");
    CHECK(h5::read_string_attribute(h5::open_group(file.id(), "/state/channel").id(), "shape") == "straight");
    // `fjord info` describes a state file too.
    const std::string info = describe_result(path);
    CHECK_THAT(info, Catch::StartsWith("fjord state "));
    CHECK_THAT(info, Catch::Contains("state:     t = 259200 s, 20 elements, "));
    CHECK_THAT(info, Catch::Contains("/state/elements/x_m"));
}

TEST_CASE("write_state replaces an existing state only when the new one is complete", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    write_state(path, random_state(10), config);
    MelangeState later = random_state(12);
    later.time_s = 99.0;
    write_state(path, later, config);
    CHECK(read_state(path).time_s == 99.0);
    CHECK(read_state(path).elements.size() == 12);
    CHECK_FALSE(fs::exists(fs::path(path) += ".partial"));

    // An empty mélange is no scene to continue: refused, and the state before it kept.
    MelangeState empty;
    empty.time_s = 5.0;
    CHECK_THROWS_WITH(write_state(path, empty, config), Catch::Contains("holds no elements"));
    CHECK(read_state(path).time_s == 99.0);
}

TEST_CASE("read_state names the file, the problem and the fix", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    const auto error_of = [](const fs::path& p) -> std::string {
        try {
            read_state(p);
        } catch (const InputError& e) {
            return e.what();
        }
        return "no InputError";
    };
    const auto requires_fix = [&](const std::string& message) {
        CHECK_THAT(message, Catch::Contains("state.h5"));
        CHECK_THAT(message, Catch::Contains("write a state file with output.state_path"));
    };

    SECTION("missing") {
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("no such file"));
    }
    SECTION("not a state file: a result file") {
        ResultFile(path, config).finish("");
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("not a fjord state file"));
        CHECK_THAT(message, Catch::Contains("result files, from --out or output.path, are not state files"));
    }
    SECTION("not a state file: not HDF5") {
        std::ofstream(path) << "x_m = 1\n";
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("not a fjord state file (not an HDF5 file)"));
    }
    SECTION("incomplete: only the .partial exists") {
        write_state(path, random_state(10), config);
        fs::rename(path, fs::path(path) += ".partial");
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("state.h5.partial"));
        CHECK_THAT(message, Catch::Contains("incomplete"));
    }
    SECTION("incomplete: a .partial file read directly") {
        const fs::path partial = fs::path(path) += ".partial";
        write_state(path, random_state(10), config);
        fs::rename(path, partial);
        h5::set_attribute(h5::open_group(open_read_write(partial).id(), "config").id(), "complete", std::uint64_t{0});
        const std::string message = error_of(partial);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("incomplete"));
    }
    SECTION("element arrays of unequal length") {
        write_state(path, random_state(10), config);
        replace_dataset(path, "/state/elements", "y_m", std::vector<double>(9, 1.0));
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("/state/elements/y_m has 9 values"));
        CHECK_THAT(message, Catch::Contains("unequal length"));
    }
    SECTION("bond arrays of unequal length") {
        write_state(path, random_state(10), config);
        replace_dataset(path, "/state/bonds", "shear_N", std::vector<double>{1.0});
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("/state/bonds/shear_N has 1 values"));
    }
    SECTION("contact indices of unequal length") {
        write_state(path, random_state(10), config);
        replace_dataset(path, "/state/contacts", "j", std::vector<std::uint32_t>{1, 2});
        CHECK_THAT(error_of(path), Catch::Contains("/state/contacts/j has 2 values"));
    }
    SECTION("an unknown kind code") {
        write_state(path, random_state(10), config);
        std::vector<std::uint8_t> kind(10, 0);
        kind[7] = 9;
        replace_dataset(path, "/state/elements", "kind", kind);
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("element 7 has unknown kind code 9"));
    }
    SECTION("a kind stored as floating point") {
        write_state(path, random_state(10), config);
        replace_dataset(path, "/state/elements", "kind", std::vector<double>(10, 0.5));
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("cannot be read"));
    }
    SECTION("a bond to an element that does not exist") {
        write_state(path, random_state(10), config);
        const std::size_t bonds = read_state(path).bonds.size();
        replace_dataset(path, "/state/bonds", "j", std::vector<std::uint32_t>(bonds, 10));
        CHECK_THAT(error_of(path), Catch::Contains("but the file holds 10 elements"));
    }
    SECTION("fields no run writes: a negative radius, a density that is not a number, a position at infinity") {
        write_state(path, random_state(10), config);
        const auto stored_radius = read_state(path).elements.radius_m;
        std::vector<double> radius(stored_radius.begin(), stored_radius.end());
        radius[3] = -2.0;
        replace_dataset(path, "/state/elements", "radius_m", radius);
        CHECK_THAT(error_of(path), Catch::Contains("element 3 has radius_m = -2") &&
                                       Catch::Contains("every element has a positive, finite radius_m"));
        write_state(path, random_state(10), config);
        std::vector<double> density(10, 917.0);
        density[5] = std::nan("");
        replace_dataset(path, "/state/elements", "density_kg_m3", density);
        CHECK_THAT(error_of(path), Catch::Contains("element 5 has density_kg_m3"));
        write_state(path, random_state(10), config);
        const auto stored_x = read_state(path).elements.x_m;
        std::vector<double> x(stored_x.begin(), stored_x.end());
        x[0] = std::numeric_limits<double>::infinity();
        replace_dataset(path, "/state/elements", "x_m", x);
        CHECK_THAT(error_of(path), Catch::Contains("element 0 has a position, velocity or angle that is not finite"));
    }
    SECTION("a bond of an element to itself") {
        write_state(path, random_state(10), config);
        const fjord::melange::MelangeState s = read_state(path);
        REQUIRE(!s.bonds.i.empty());
        replace_dataset(path, "/state/bonds", "j", std::vector<std::uint32_t>(s.bonds.i.begin(), s.bonds.i.end()));
        CHECK_THAT(error_of(path), Catch::Contains("/state/bonds entry 0 joins element") &&
                                       Catch::Contains("to itself"));
    }
    SECTION("pairs stored in an order no run writes") {
        write_state(path, random_state(10), config);
        const fjord::melange::MelangeState s = read_state(path);
        REQUIRE(s.contacts.size() >= 2);
        REQUIRE(s.bonds.size() >= 2);
        std::vector<std::uint32_t> ci(s.contacts.i.begin(), s.contacts.i.end());
        std::vector<std::uint32_t> cj(s.contacts.j.begin(), s.contacts.j.end());
        // The neighbour list's first two entries swapped: history would be lost at the next rebuild.
        std::swap(ci[0], ci[1]);
        std::swap(cj[0], cj[1]);
        replace_dataset(path, "/state/contacts", "i", ci);
        replace_dataset(path, "/state/contacts", "j", cj);
        CHECK_THAT(error_of(path), Catch::Contains("/state/contacts entry 1") &&
                                       Catch::Contains("sorted by i, then j, each pair once"));
        // One pair twice in the neighbour list: its force would count twice.
        write_state(path, random_state(10), config);
        ci.assign(s.contacts.i.begin(), s.contacts.i.end());
        cj.assign(s.contacts.j.begin(), s.contacts.j.end());
        ci[1] = ci[0];
        cj[1] = cj[0];
        replace_dataset(path, "/state/contacts", "i", ci);
        replace_dataset(path, "/state/contacts", "j", cj);
        CHECK_THAT(error_of(path), Catch::Contains("/state/contacts entry 1") && Catch::Contains("is not after"));
        // A bond with the larger index first, and a bond stored twice.
        write_state(path, random_state(10), config);
        std::vector<std::uint32_t> bi(s.bonds.i.begin(), s.bonds.i.end());
        std::vector<std::uint32_t> bj(s.bonds.j.begin(), s.bonds.j.end());
        replace_dataset(path, "/state/bonds", "i", bj);
        replace_dataset(path, "/state/bonds", "j", bi);
        CHECK_THAT(error_of(path), Catch::Contains("/state/bonds entry 0") && Catch::Contains("larger index first"));
        write_state(path, random_state(10), config);
        bi[1] = bi[0];
        bj[1] = bj[0];
        replace_dataset(path, "/state/bonds", "i", bi);
        replace_dataset(path, "/state/bonds", "j", bj);
        CHECK_THAT(error_of(path), Catch::Contains("/state/bonds holds the pair of elements " + std::to_string(bi[0]) +
                                                   " and " + std::to_string(bj[0]) + " more than once"));
    }
    SECTION("a missing dataset") {
        write_state(path, random_state(10), config);
        REQUIRE(H5Ldelete(open_read_write(path).id(), "/state/elements/torque_N_m", H5P_DEFAULT) >= 0);
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("no dataset /state/elements/torque_N_m"));
    }
    SECTION("a damaged HDF5 file") {
        write_state(path, random_state(10), config);
        fs::resize_file(path, fs::file_size(path) / 2);
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("cannot be read"));
    }
    SECTION("a damaged global heap, on which HDF5 1.10.8 loops forever") {
        // Found by fuzz/fuzz_state_file.cpp: the second entry of the collection
        // holding the variable-length strings turned into free space of size 0;
        // reading /state/channel shape then never returned.
        write_state(path, random_state(10), config);
        std::string bytes;
        {
            std::ifstream in(path, std::ios::binary);
            bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }
        const std::size_t gcol = bytes.find("GCOL");
        REQUIRE(gcol != std::string::npos);
        std::uint64_t first_size = 0;  // the first entry's object size, little-endian at +8
        std::memcpy(&first_size, &bytes[gcol + 16 + 8], 8);
        const std::size_t second = gcol + 16 + 16 + (first_size + 7) / 8 * 8;
        std::fill(bytes.begin() + second, bytes.begin() + second + 16, '\0');
        std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("damaged: the global heap collection at byte " + std::to_string(gcol)) &&
                                Catch::Contains("of free space of size 0"));
        // An entry longer than the rest of its collection.
        const std::uint64_t huge = 1u << 30;
        std::memcpy(&bytes[gcol + 16 + 8], &huge, 8);
        std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
        CHECK_THAT(error_of(path), Catch::Contains("of 1073741824 bytes, past the collection's end"));
    }
    SECTION("an array whose dataspace claims more values than the file has bytes") {
        // Found by fuzz/fuzz_state_file.cpp: a damaged extent of 3e16 values
        // was allocated before anything checked it (std::bad_alloc escaped
        // read_state). A dataset never written has no storage, as a damaged
        // extent has none behind it.
        write_state(path, random_state(10), config);
        {
            const h5::File file = open_read_write(path);
            const h5::Group g = h5::open_group(file.id(), "/state/elements");
            REQUIRE(H5Ldelete(g.id(), "x_m", H5P_DEFAULT) >= 0);
            const hsize_t claimed = 1'000'000'000'000;
            const h5::Dataspace space(H5Screate_simple(1, &claimed, nullptr));
            const h5::Dataset x(
                H5Dcreate2(g.id(), "x_m", H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
            REQUIRE(x.is_open());
        }
        REQUIRE(fs::file_size(path) < 1'000'000);
        const std::string message = error_of(path);
        requires_fix(message);
        CHECK_THAT(message, Catch::Contains("/state/elements/x_m claims 1000000000000 values, more than the file's") &&
                                Catch::Contains("bytes hold (damaged)"));
    }
    SECTION("a missing scalar") {
        write_state(path, random_state(10), config);
        REQUIRE(H5Adelete_by_name(open_read_write(path).id(), "/state", "next_refreeze_s", H5P_DEFAULT) >= 0);
        CHECK_THAT(error_of(path), Catch::Contains("/state has no attribute next_refreeze_s"));
    }
    CHECK_THROWS_AS(read_state(dir.path() / "absent.h5"), InputError);
}

TEST_CASE("write_state refuses a state it could not read back", "[io][state]") {
    TempDir dir;
    MelangeState s = random_state(10);
    s.bonds.shear_N.pop_back();
    CHECK_THROWS_WITH(write_state(dir.path() / "state.h5", s, config), Catch::Contains("bonds shear_N"));
    MelangeState reused = random_state(10);
    reused.next_id = reused.elements.id[0];  // the smallest id: every element's id would be reused
    CHECK_THROWS_WITH(write_state(dir.path() / "state.h5", reused, config),
                      Catch::Contains("element 0 has id") && Catch::Contains("below next_id"));
    MelangeState twins = random_state(10);
    twins.elements.id[8] = twins.elements.id[2];
    CHECK_THROWS_WITH(write_state(dir.path() / "state.h5", twins, config),
                      Catch::Contains("elements 2 and 8 have the same id"));
    MelangeState short_ids = random_state(10);
    short_ids.elements.id.pop_back();
    CHECK_THROWS_WITH(write_state(dir.path() / "state.h5", short_ids, config),
                      Catch::Contains("id has the wrong length"));
    CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("State files keep element ids and next_id as exact uint64", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    const MelangeState s = random_state(20);
    write_state(path, s, config);
    const h5::File file = h5::open_file_read_only(path);
    const h5::Dataset id = h5::open_dataset(file.id(), "/state/elements/id");
    CHECK(h5::read_uint64s(id.id()) == std::vector<std::uint64_t>(s.elements.id.begin(), s.elements.id.end()));
    CHECK(h5::read_string_attribute(id.id(), "units") == "1");
    const h5::Group state = h5::open_group(file.id(), "state");
    CHECK(h5::read_uint64_attribute(state.id(), "next_id") == s.next_id);
    CHECK(h5::read_uint64_attribute(state.id(), "format_version") == 4);
}

TEST_CASE("A version 1 state file is read with ids 0..n-1 and next_id = n", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    const MelangeState s = random_state(25);
    write_state(path, s, config);
    make_version_1(path);
    const MelangeState r = read_state(path);
    REQUIRE(r.elements.size() == 25);
    for (std::size_t k = 0; k < 25; ++k) CHECK(r.elements.id[k] == k);
    CHECK(r.next_id == 25);
    // Everything else as stored: version 1 differed only by the ids.
    CHECK(same_bits(r.elements.x_m, s.elements.x_m));
    CHECK(same_bits(r.elements.torque_N_m, s.elements.torque_N_m));
    CHECK(same_bits(r.next_refreeze_s, s.next_refreeze_s));
    CHECK(same_bits(r.terminus_width_m, s.terminus_width_m));
    CHECK(r.channel.shape == s.channel.shape);
    CHECK(same_bits(r.bonds.normal_N, s.bonds.normal_N));
}

TEST_CASE("read_state rejects ids that would be reused and formats it does not know", "[io][state]") {
    TempDir dir;
    const fs::path path = dir.path() / "state.h5";
    const auto error_of = [&]() -> std::string {
        try {
            read_state(path);
        } catch (const InputError& e) {
            return e.what();
        }
        return "no InputError";
    };
    write_state(path, random_state(10), config);
    const auto set_state_attribute = [&](const char* name, std::uint64_t value) {
        h5::set_attribute(h5::open_group(open_read_write(path).id(), "state").id(), name, value);
    };

    SECTION("an id not below next_id") {
        set_state_attribute("next_id", 3);
        CHECK_THAT(error_of(), Catch::Contains("state.h5") && Catch::Contains("but next_id is 3") &&
                                   Catch::Contains("write a state file with output.state_path"));
    }
    SECTION("two elements with one id") {
        replace_dataset(path, "/state/elements", "id", std::vector<double>(10, 4.0));
        CHECK_THAT(error_of(), Catch::Contains("cannot be read"));  // ids stored as floating point
        std::vector<std::uint32_t> same(10);
        for (std::size_t k = 0; k < 10; ++k) same[k] = static_cast<std::uint32_t>(k);
        same[6] = 1;
        replace_dataset(path, "/state/elements", "id", same);
        CHECK_THAT(error_of(), Catch::Contains("elements 1 and 6 have the same id 1"));
    }
    SECTION("ids missing from a version 2 file") {
        REQUIRE(H5Ldelete(open_read_write(path).id(), "/state/elements/id", H5P_DEFAULT) >= 0);
        CHECK_THAT(error_of(), Catch::Contains("no dataset /state/elements/id"));
    }
    SECTION("ids of the wrong length") {
        replace_dataset(path, "/state/elements", "id", std::vector<std::uint32_t>{1, 2, 3});
        CHECK_THAT(error_of(), Catch::Contains("/state/elements/id has 3 values"));
    }
    SECTION("a format from a newer program") {
        set_state_attribute("format_version", 5);
        CHECK_THAT(error_of(), Catch::Contains("format version 5, this program reads versions 1 to 4"));
    }
}
