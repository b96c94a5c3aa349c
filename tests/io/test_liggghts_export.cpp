// LIGGGHTS export: a state or a result snapshot written as a data file
// imports as the same scene (every double bit for bit), the data file is
// replaced only by a complete one, and every input it cannot use is an
// InputError naming the file.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fjord/error.hpp"
#include "io/element_source.hpp"
#include "io/export_liggghts.hpp"
#include "io/h5.hpp"
#include "io/liggghts_file.hpp"
#include "io/result_file.hpp"
#include "io/state_file.hpp"
#include "melange/scene/liggghts_export.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::io;
using fjord::InputError;
using fjord::melange::Elements;
using fjord::melange::Kind;
using fjord::melange::MelangeState;
using fjord::testing::TempDir;

namespace {

const ConfigRecord config{"[run]\nseed = 3\n", 3, "test-export"};

// A straight channel: walls at y = +-600 m every 200 m from x = 0, five
// terminus disks at the up-fjord end (x = -40 m, inside the importer's
// default 310 m of xlo = -100 m, the first wall's edge), and a grid of
// icebergs (one of them calving) with random radii, positions, thickness,
// density and velocities, apart by more than the importer's overlap tolerance.
MelangeState channel_state() {
    std::mt19937_64 rng(97);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MelangeState s;
    Elements& e = s.elements;
    for (int k = 0; k <= 15; ++k)
        for (const double y : {-600.0, 600.0}) e.add(200.0 * k, y, 100.0, 100.0, 910.0, Kind::wall);
    for (int k = -2; k <= 2; ++k) e.add(-40.0, 150.0 * k, 50.0, 50.0 + 1.0 / 3.0, 910.0, Kind::terminus);
    for (int ix = 0; ix < 12; ++ix)
        for (int iy = -2; iy <= 2; ++iy) {
            const double r = 50.0 + 10.0 * u(rng);
            e.add(400.0 + 200.0 * ix + 10.0 * u(rng), 150.0 * iy + 10.0 * u(rng), r, 2.0 * r + u(rng), 917.0 + u(rng),
                  ix == 11 && iy == 0 ? Kind::calving : Kind::iceberg);
        }
    e.update_derived();
    for (std::size_t k = 0; k < e.size(); ++k) {
        if (e.kind[k] == Kind::wall) continue;  // walls do not move (update_derived zeroes them on import)
        e.vx_m_s[k] = 0.1 * u(rng);
        e.vy_m_s[k] = 1e-7 * u(rng);
        e.omega_rad_s[k] = 1e-5 * u(rng);
    }
    for (std::size_t k = 0; k < e.size(); ++k) e.id[k] = 1000 + 3 * k;  // ids that are not the indices
    s.next_id = 1000 + 3 * e.size();
    // Elements 0..31 are walls, 32..36 the terminus, 37.. icebergs: a wall bond (landfast ice), iceberg bonds.
    s.bonds.add(0, 32);
    s.bonds.add(37, 38);
    s.bonds.add(38, 43);
    s.bonds.add(60, 61);
    s.time_s = 3600.0 + 1.0 / 3.0;
    return s;
}

template <class Vector>
bool same_bits(const Vector& a, const Vector& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

std::set<std::pair<std::size_t, std::size_t>> unordered(const std::vector<std::array<std::uint32_t, 2>>& bonds) {
    std::set<std::pair<std::size_t, std::size_t>> out;
    for (const auto& b : bonds) out.insert({std::min(b[0], b[1]), std::max(b[0], b[1])});
    return out;
}

std::vector<std::array<std::uint32_t, 2>> pairs_of(const fjord::melange::BondList& b) {
    std::vector<std::array<std::uint32_t, 2>> out;
    for (std::size_t k = 0; k < b.size(); ++k) out.push_back({b.i[k], b.j[k]});
    return out;
}

// Kinds as the importer gives them back: the terminus and calving kinds are
// not in a data file; the importer's region rule finds the terminus again.
Kind as_imported(Kind k) { return k == Kind::calving ? Kind::iceberg : k; }

void check_same_scene(const Elements& a, const std::vector<std::array<std::uint32_t, 2>>& a_bonds,
                      const fjord::melange::Scene& b) {
    const Elements& e = b.elements;
    REQUIRE(e.size() == a.size());
    CHECK(same_bits(e.x_m, a.x_m));
    CHECK(same_bits(e.y_m, a.y_m));
    CHECK(same_bits(e.radius_m, a.radius_m));
    CHECK(same_bits(e.thickness_m, a.thickness_m));
    CHECK(same_bits(e.density_kg_m3, a.density_kg_m3));
    CHECK(same_bits(e.vx_m_s, a.vx_m_s));
    CHECK(same_bits(e.vy_m_s, a.vy_m_s));
    CHECK(same_bits(e.omega_rad_s, a.omega_rad_s));
    for (std::size_t k = 0; k < a.size(); ++k) {
        INFO("element " << k);
        CHECK(e.kind[k] == as_imported(a.kind[k]));
    }
    CHECK(unordered(b.bonds) == unordered(a_bonds));
}

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The message of the InputError f throws (another exception escapes; none: a text no check matches).
template <class F>
std::string input_error_of(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

// Files in dir whose name holds the temporary's mark.
std::size_t temporaries_in(const fs::path& dir) {
    std::size_t n = 0;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename().string().find(".tmp-") != std::string::npos) ++n;
    return n;
}

fjord::melange::Scene import(const fs::path& path) {
    return fjord::melange::scene_from_liggghts(fjord::melange::read_liggghts_data(path), {});
}

// A result file with two snapshots of the channel state, the second later and moved.
void write_result(const fs::path& path, const MelangeState& s, const ConfigRecord& record = config) {
    ResultFile file(path, record);
    SnapshotWriter& snapshots = file.snapshots();
    snapshots.write({0.0, &s.elements, {}, &s.bonds, 1.0});
    MelangeState later = s;
    for (double& x : later.elements.x_m) x += 0.125;
    later.bonds = {};
    later.bonds.add(50, 51);
    snapshots.write({s.time_s, &later.elements, {}, &later.bonds, 1.0});
    file.finish("two snapshots");
}

}  // namespace

TEST_CASE("A state exported to a data file imports as the same scene", "[io][liggghts]") {
    TempDir dir;
    const MelangeState s = channel_state();
    write_state(dir.path() / "state.h5", s, config);
    const ElementSource source = read_element_source(dir.path() / "state.h5", std::nullopt);
    CHECK(source.kind == SourceKind::state);
    CHECK(source.time_s == s.time_s);
    const fjord::melange::LiggghtsData data = fjord::melange::liggghts_from_elements(source.elements, source.bonds);
    write_liggghts_data(dir.path() / "scene.data", data, "round trip");

    const fjord::melange::LiggghtsData back = fjord::melange::read_liggghts_data(dir.path() / "scene.data");
    CHECK(back.atom_types == 2);
    CHECK(back.bond_types == 1);
    CHECK(back.xlo_m == -100.0);  // the first wall's up-fjord edge
    CHECK(back.xhi_m == 3100.0);
    CHECK(back.ylo_m == -700.0);
    CHECK(back.yhi_m == 700.0);
    CHECK(back.zlo_m == -100.0);
    CHECK(back.zhi_m == 100.0);
    CHECK(back.id.front() == 1);
    CHECK(back.id.back() == static_cast<long>(s.elements.size()));
    check_same_scene(s.elements, pairs_of(s.bonds), fjord::melange::scene_from_liggghts(back, {}));
    CHECK_THAT(read_text(dir.path() / "scene.data"),
               Catch::StartsWith("round trip\n") && Catch::Contains("\n40 extra bond per atom\n"));
}

TEST_CASE("A result snapshot exports as that snapshot's scene, the last by default", "[io][liggghts]") {
    TempDir dir;
    const MelangeState s = channel_state();
    write_result(dir.path() / "run.h5", s);

    const std::string line = export_liggghts(dir.path() / "run.h5", dir.path() / "last.data", std::nullopt);
    CHECK_THAT(line, Catch::Contains("97 atoms (32 walls), 1 bonds") && Catch::Contains("snapshot 1 (of 2)"));
    const ElementSource last = read_element_source(dir.path() / "run.h5", std::nullopt);
    CHECK(last.kind == SourceKind::snapshot);
    CHECK(last.snapshot_index == 1);
    CHECK(last.snapshot_count == 2);
    CHECK(last.time_s == s.time_s);
    CHECK_FALSE(last.density_from_config);
    check_same_scene(last.elements, last.bonds, import(dir.path() / "last.data"));
    CHECK(unordered(last.bonds) == std::set<std::pair<std::size_t, std::size_t>>{{50, 51}});

    export_liggghts(dir.path() / "run.h5", dir.path() / "first.data", 0);
    check_same_scene(s.elements, pairs_of(s.bonds), import(dir.path() / "first.data"));

    CHECK_THAT(input_error_of([&] { export_liggghts(dir.path() / "run.h5", dir.path() / "x.data", 2); }),
               Catch::Contains("run.h5") && Catch::Contains("has 2 snapshots"));
    CHECK_FALSE(fs::exists(dir.path() / "x.data"));
}

TEST_CASE("A result file from before snapshot density takes the density of its /config", "[io][liggghts]") {
    TempDir dir;
    const MelangeState s = channel_state();
    const auto without_density = [&](const std::string& name, const std::string& toml) {
        const fs::path path = dir.path() / name;
        write_result(path, s, {toml, 3, "old"});
        const h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
        REQUIRE(file.is_open());
        for (const char* group : {"/snapshots/000000", "/snapshots/000001"}) {
            const h5::Group g = h5::open_group(file.id(), group);
            REQUIRE(H5Ldelete(g.id(), "density_kg_m3", H5P_DEFAULT) >= 0);
        }
        return path;
    };
    const fs::path set = without_density("set.h5", "[melange]\nice_density_kg_m3 = 905.25  # comment\n");
    const ElementSource a = read_element_source(set, 0);
    CHECK(a.density_from_config);
    CHECK(std::all_of(a.elements.density_kg_m3.begin(), a.elements.density_kg_m3.end(),
                      [](double d) { return d == 905.25; }));
    CHECK_THAT(export_liggghts(set, dir.path() / "set.data", std::nullopt),
               Catch::Contains("905.25 kg/m^3 from /config"));

    // melange.ice_density_kg_m3 commented out: it follows the constant.
    const fs::path follows = without_density(
        "follows.h5", "[constants]\nice_density_kg_m3 = 917.5\n[melange]\n# ice_density_kg_m3 = 917.5\n");
    CHECK(read_element_source(follows, std::nullopt).elements.density_kg_m3.front() == 917.5);

    const fs::path none = without_density("none.h5", "[run]\nseed = 3\n");
    CHECK_THAT(input_error_of([&] { read_element_source(none, std::nullopt); }),
               Catch::Contains("none.h5") && Catch::Contains("ice_density_kg_m3"));

    // A damaged echo with a character toml++ 3.3 misreads (U+00E9 outside a
    // string): refused before it is parsed, naming the place.
    const fs::path damaged = without_density("damaged.h5", "[melange]\nice_density_kg_m3 = 905.25 \xC3\xA9\n");
    CHECK_THAT(input_error_of([&] { read_element_source(damaged, std::nullopt); }),
               Catch::Contains("damaged.h5") && Catch::Contains("line 2, column 28") &&
                   Catch::Contains("outside a string or comment"));
}

TEST_CASE("Snapshots store density_kg_m3 with its units", "[io][liggghts]") {
    TempDir dir;
    MelangeState s = channel_state();
    s.elements.density_kg_m3[40] = 123.5;
    write_result(dir.path() / "run.h5", s);
    const h5::File file = h5::open_file_read_only(dir.path() / "run.h5");
    const h5::Dataset d = h5::open_dataset(file.id(), "/snapshots/000000/density_kg_m3");
    CHECK(h5::read_string_attribute(d.id(), "units") == "kg/m^3");
    CHECK(h5::read_doubles(d.id())[40] == 123.5);
}

TEST_CASE("The data file replaces an existing file only when it is complete", "[io][liggghts]") {
    TempDir dir;
    const MelangeState s = channel_state();
    const fjord::melange::LiggghtsData data = fjord::melange::liggghts_from_elements(s.elements, pairs_of(s.bonds));
    const fs::path out = dir.write("scene.data", "an earlier file\n");

    // Refused before any file exists: the earlier file stays, no temporary is left.
    fjord::melange::LiggghtsData bad = data;
    bad.vx_m_s[40] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(input_error_of([&] { write_liggghts_data(out, bad, "t"); }),
               Catch::Contains("scene.data") && Catch::Contains("not finite"));
    CHECK(read_text(out) == "an earlier file\n");
    CHECK(temporaries_in(dir.path()) == 0);

    // A failing rename (the target is a directory that is not empty): the temporary is removed.
    fs::create_directories(dir.path() / "taken" / "inside");
    CHECK_THAT(input_error_of([&] { write_liggghts_data(dir.path() / "taken", data, "t"); }),
               Catch::Contains("taken") && Catch::Contains("rename"));
    CHECK(fs::is_directory(dir.path() / "taken" / "inside"));
    CHECK(temporaries_in(dir.path()) == 0);

    // A missing directory: nothing is created, the error names the path and the cause.
    CHECK_THAT(input_error_of([&] { write_liggghts_data(dir.path() / "missing" / "scene.data", data, "t"); }),
               Catch::Contains("missing/scene.data") && Catch::Contains("No such file or directory"));
    CHECK_FALSE(fs::exists(dir.path() / "missing"));

    // Success replaces the file.
    write_liggghts_data(out, data, "new");
    CHECK_THAT(read_text(out), Catch::StartsWith("new\n"));
    CHECK(temporaries_in(dir.path()) == 0);

    // A symlink at the target is replaced, not followed: the file it points to is untouched.
    const fs::path other = dir.write("other.txt", "keep me\n");
    fs::create_symlink(other, dir.path() / "link.data");
    write_liggghts_data(dir.path() / "link.data", data, "via link");
    CHECK(read_text(other) == "keep me\n");
    CHECK_FALSE(fs::is_symlink(dir.path() / "link.data"));
    CHECK_THAT(read_text(dir.path() / "link.data"), Catch::StartsWith("via link\n"));
}

TEST_CASE("extra bond per atom is 40, or the most bonds of one atom when more", "[io][liggghts]") {
    TempDir dir;
    Elements e;
    for (int k = 0; k < 50; ++k) e.add(10.0 * k, 0.0, 1.0, 1.0, 900.0, Kind::iceberg);
    e.update_derived();
    std::vector<std::array<std::uint32_t, 2>> bonds;
    for (std::uint32_t k = 1; k < 46; ++k) bonds.push_back({0, k});  // atom 1 has 45 bonds
    write_liggghts_data(dir.path() / "a.data", fjord::melange::liggghts_from_elements(e, bonds), "star");
    CHECK_THAT(read_text(dir.path() / "a.data"), Catch::Contains("\n45 extra bond per atom\n"));
    CHECK(fjord::melange::read_liggghts_data(dir.path() / "a.data").bonds.size() == 45);
}

TEST_CASE("Export refuses inputs that are not a fjord result or state file, and OUT = INPUT", "[io][liggghts]") {
    TempDir dir;
    const fs::path out = dir.path() / "out.data";
    CHECK_THAT(input_error_of([&] { export_liggghts(dir.path() / "absent.h5", out, std::nullopt); }),
               Catch::Contains("absent.h5") && Catch::Contains("no such file"));
    const fs::path text = dir.write("text.h5", "not hdf5\n");
    CHECK_THROWS_WITH(export_liggghts(text, out, std::nullopt), Catch::Contains("not a fjord result or state file"));
    const fs::path foreign = dir.path() / "foreign.h5";
    h5::create_file(foreign).close();
    CHECK_THROWS_WITH(export_liggghts(foreign, out, std::nullopt), Catch::Contains("not a fjord result or state file"));

    write_state(dir.path() / "state.h5", channel_state(), config);
    CHECK_THROWS_WITH(export_liggghts(dir.path() / "state.h5", out, 0), Catch::Contains("--snapshot"));
    CHECK_THROWS_WITH(export_liggghts(dir.path() / "state.h5", dir.path() / "." / "state.h5", std::nullopt),
                      Catch::Contains("is the input file"));
    CHECK(read_state(dir.path() / "state.h5").elements.size() == 97);  // untouched
    CHECK_FALSE(fs::exists(out));
}
