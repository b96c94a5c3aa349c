// Result files: what ResultFile and its group writers write, read back with
// the HDF5 C API; the .partial / rename protocol; misuse; the wrapper's
// error reporting.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/result_file.hpp"
#include "tests/io/h5_read.hpp"
#include "tests/io/sample_result.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::io;
using namespace fjord::io::testing;
using fjord::testing::TempDir;

namespace {

// Temporaries of a sidecar (io/atomic_file.hpp: "<name>.tmp-XXXXXX") left in dir.
int sidecar_temporaries(const fs::path& dir) {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename().string().find(".xdmf.tmp-") != std::string::npos) ++n;
    return n;
}

}  // namespace

TEST_CASE("ResultFile writes series, profiles, snapshots and config", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "nested" / "run.h5";
    write_reference(path, 42, true);
    REQUIRE(fs::exists(path));
    REQUIRE_FALSE(fs::exists(partial_of(path)));

    const auto file = open_read_only(path);
    CHECK(read_doubles(file.id(), "/series/time_s") == std::vector<double>{0.0, 10.0, 20.0});
    CHECK(read_doubles(file.id(), "/series/buttressing_force_N_m") == std::vector<double>{1000.0, 1010.0, 1020.0});
    CHECK(read_doubles(file.id(), "/series/mean_buttressing_force_N_m") == std::vector<double>{900.0, 910.0, 920.0});
    CHECK(read_doubles(file.id(), "/series/max_speed_m_s") == std::vector<double>{0.0, 5.0, 10.0});
    CHECK(read_doubles(file.id(), "/series/dt_s") == std::vector<double>{0.002, 0.002, 0.002});
    CHECK(read_vlen_attribute(file.id(), "/series/time_s", "units") == "s");
    CHECK(read_vlen_attribute(file.id(), "/series/buttressing_force_N_m", "units") == "N/m");
    CHECK(read_vlen_attribute(file.id(), "/series/mean_buttressing_force_N_m", "units") == "N/m");
    CHECK(read_vlen_attribute(file.id(), "/series/kinetic_energy_J", "units") == "J");
    CHECK(read_vlen_attribute(file.id(), "/series/packing_fraction", "units") == "1");
    CHECK(read_vlen_attribute(file.id(), "/series/terminus_x_m", "units") == "m");
    CHECK(read_vlen_attribute(file.id(), "/series/max_speed_m_s", "units") == "m/s");
    CHECK(read_vlen_attribute(file.id(), "/series/dt_s", "units") == "s");
    CHECK_FALSE(read_vlen_attribute(file.id(), "/series/time_s", "description").empty());
    CHECK_THAT(read_vlen_attribute(file.id(), "/series/mean_buttressing_force_N_m", "long_name"),
               Catch::Contains("time mean"));

    CHECK(read_doubles(file.id(), "/profiles/x_m") == profile_x);
    CHECK(read_doubles(file.id(), "/profiles/time_s") == std::vector<double>{0.0, 20.0});
    CHECK(dims_of(file.id(), "/profiles/vx_m_s") == std::vector<hsize_t>{2, 3});
    const auto vx = read_doubles(file.id(), "/profiles/vx_m_s");
    CHECK(vx[0] == 0.1);
    CHECK(std::isnan(vx[2]));
    CHECK(vx[5] == 0.5);
    CHECK(read_vlen_attribute(file.id(), "/profiles/vx_m_s", "units") == "m/s");

    CHECK(read_doubles(file.id(), "/snapshots/time_s") == std::vector<double>{0.0, 20.0});
    CHECK(read_double_attribute(file.id(), "/snapshots/000001", "time_s") == 20.0);
    CHECK(read_doubles(file.id(), "/snapshots/000001/x_m") == std::vector<double>{10.0, 11.0});
    CHECK(read_doubles(file.id(), "/snapshots/000001/fy_N") == std::vector<double>{20.0, 22.0});
    CHECK(read_doubles(file.id(), "/snapshots/000001/radius_m") == std::vector<double>{10.0, 11.0});
    CHECK(read_doubles(file.id(), "/snapshots/000000/kind") == std::vector<double>{0.0, 1.0, 2.0});
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/omega_rad_s", "units") == "rad/s");
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/fx_N", "units") == "N");
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/kind", "codes") ==
          "0 iceberg, 1 wall, 2 terminus, 3 calving");

    CHECK(read_double_attribute(file.id(), "/config", "complete") == 1.0);
    CHECK(read_double_attribute(file.id(), "/config", "seed") == 42.0);
    CHECK(read_vlen_attribute(file.id(), "/config", "version") == "test-1.0");
    const h5::Dataset log = h5::open_dataset(file.id(), "/config/run_log");
    CHECK(h5::read_strings(log.id(), 0, 2) == std::vector<std::string>{"started", "dt = 0.002 s (contact stiffness)"});
}

TEST_CASE("Snapshots store the element ids they are given, as uint64", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    write_reference(path, 42, true);
    const auto file = open_read_only(path);
    CHECK(is_unsigned_integer(file.id(), "/snapshots/000000/id", 8));
    CHECK(read_uint64s(file.id(), "/snapshots/000000/id") == std::vector<std::uint64_t>{1000, 1007, 1014});
    CHECK(read_uint64s(file.id(), "/snapshots/000001/id") == std::vector<std::uint64_t>{1070, 1077});
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/id", "units") == "1");

    SECTION("an empty id span takes the elements' own ids") {
        SnapshotData data(3, 0.0, 0.0);
        data.elements.id = {5, 9, (std::uint64_t{1} << 60) + 1};
        SnapshotView view = data.view();
        view.id = {};
        const fs::path own = dir.path() / "own.h5";
        ResultFile result(own, test_config(1));
        result.snapshots().write(view);
        result.finish("");
        CHECK(read_uint64s(open_read_only(own).id(), "/snapshots/000000/id") ==
              std::vector<std::uint64_t>{5, 9, (std::uint64_t{1} << 60) + 1});
    }
}

TEST_CASE("Glacier rows and calving events go to /glacier and /events", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "glacier.h5";
    write_glacier(path);
    const auto file = open_read_only(path);
    constexpr double year_s = 365.0 * 86400.0;
    CHECK(read_doubles(file.id(), "/glacier/time_s") == std::vector<double>{0.0, year_s, 2 * year_s, 3 * year_s});
    CHECK(read_doubles(file.id(), "/glacier/H_m") == std::vector<double>(4, 800.0));
    CHECK(read_vlen_attribute(file.id(), "/glacier/frontal_melt_m_per_day", "units") == "m/day");
    CHECK(read_vlen_attribute(file.id(), "/glacier/theta", "units") == "1");
    CHECK(read_doubles(file.id(), "/events/time_s") == std::vector<double>{0.5 * year_s, 2.25 * year_s});
    CHECK(read_doubles(file.id(), "/events/width_m") == std::vector<double>{2000.0, 1500.0});
    CHECK(read_vlen_attribute(file.id(), "/events/thickness_m", "units") == "m");
    // Model years are 365 days; h5py still reads plain seconds.
    CHECK(read_vlen_attribute(file.id(), "/glacier/time", "calendar") == "365_day");
    CHECK(read_vlen_attribute(file.id(), "/events/time", "calendar") == "365_day");
    CHECK(read_vlen_attribute(file.id(), "/glacier/time", "units") == "s");
    CHECK_FALSE(fs::exists(dir.path() / "glacier.xdmf"));  // no snapshots, no sidecar
}

TEST_CASE("A file destroyed without finish() leaves only the .partial file", "[io]") {
    TempDir dir;
    const fs::path fresh = dir.path() / "fresh.h5";
    write_reference(fresh, 7, false);
    CHECK_FALSE(fs::exists(fresh));
    CHECK_FALSE(fs::exists(dir.path() / "fresh.xdmf"));
    CHECK(sidecar_temporaries(dir.path()) == 0);
    REQUIRE(fs::exists(partial_of(fresh)));
    {
        const auto partial = open_read_only(partial_of(fresh));
        CHECK(read_double_attribute(partial.id(), "/config", "complete") == 0.0);
        // The log is written as the run goes: a run that stopped early still has it.
        const h5::Dataset log = h5::open_dataset(partial.id(), "/config/run_log");
        CHECK(h5::read_strings(log.id(), 1, 1) == std::vector<std::string>{"dt = 0.002 s (contact stiffness)"});
    }

    SECTION("and never touches a good result or its sidecar at the final path") {
        const fs::path good = dir.path() / "good.h5";
        write_reference(good, 1, true);
        const std::string sidecar = read_text_file(dir.path() / "good.xdmf");
        write_reference(good, 2, false);
        const auto file = open_read_only(good);
        CHECK(read_double_attribute(file.id(), "/config", "seed") == 1.0);
        CHECK(read_double_attribute(file.id(), "/config", "complete") == 1.0);
        CHECK(fs::exists(partial_of(good)));
        CHECK(read_text_file(dir.path() / "good.xdmf") == sidecar);
    }
    SECTION("a rerun is refused while the stale .partial is there, and never touches it") {
        const auto before = fs::last_write_time(partial_of(fresh));
        REQUIRE_THROWS_WITH(write_reference(fresh, 8, true),
                            Catch::Matchers::Contains("fresh.h5.partial' exists") &&
                                Catch::Matchers::Contains("move it away, or write this run elsewhere"));
        CHECK(fs::last_write_time(partial_of(fresh)) == before);
        CHECK(read_double_attribute(open_read_only(partial_of(fresh)).id(), "/config", "complete") == 0.0);
    }
    SECTION("an output name that is a link (even a dangling one) is refused, the link's target untouched") {
        fs::remove(partial_of(fresh));
        const fs::path target = dir.path() / "precious.txt";
        fs::create_symlink(target, partial_of(fresh));
        REQUIRE_THROWS_WITH(write_reference(fresh, 8, true), Catch::Matchers::Contains("exists"));
        CHECK_FALSE(fs::exists(target));
    }
    SECTION("once the stale .partial is moved away, a finished rerun replaces the old result") {
        fs::remove(partial_of(fresh));
        write_reference(fresh, 8, true);
        CHECK(read_double_attribute(open_read_only(fresh).id(), "/config", "seed") == 8.0);
        CHECK_FALSE(fs::exists(partial_of(fresh)));
        CHECK(fs::exists(dir.path() / "fresh.xdmf"));
        CHECK(sidecar_temporaries(dir.path()) == 0);
    }
}

TEST_CASE("A finished result without snapshots removes the sidecar of the result it replaces", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    write_reference(path, 1, true);
    REQUIRE(fs::exists(dir.path() / "run.xdmf"));
    {
        ResultFile file(path, test_config(2));
        file.series().append(series_row(0.0));
        file.finish("no snapshots");
    }
    CHECK(read_double_attribute(open_read_only(path).id(), "/config", "seed") == 2.0);
    CHECK_FALSE(fs::exists(dir.path() / "run.xdmf"));
}

TEST_CASE("ResultFile rejects malformed input, a group with other arguments and use after finish()", "[io]") {
    TempDir dir;
    ResultFile file(dir.path() / "run.h5", test_config(1));
    ProfileWriter& profiles = file.profiles(profile_x);
    CHECK_THROWS_AS(profiles.append(0.0, std::vector<double>{1.0}), std::invalid_argument);
    SnapshotWriter& snapshots = file.snapshots();
    SnapshotData bad(3, 0.0, 0.0);
    bad.elements.fx_N.pop_back();
    CHECK_THROWS_WITH(snapshots.write(bad.view()), Catch::Contains("fx_N"));
    SnapshotData short_ids(3, 0.0, 0.0);
    short_ids.id.pop_back();
    CHECK_THROWS_WITH(snapshots.write(short_ids.view()), Catch::Contains("id has 2 values, x_m has 3"));
    CHECK_THROWS_WITH(snapshots.write(SnapshotView{}), Catch::Contains("elements is null"));
    SeriesWriter& series = file.series();
    CHECK(&file.series() == &series);  // one group, one writer
    CHECK(&file.snapshots() == &snapshots);
    CHECK(&file.profiles(profile_x) == &profiles);
    CHECK_THROWS_AS(file.profiles({1.0, 2.0}), std::logic_error);
    CHECK(&file.glacier(true) == &file.glacier(true));
    CHECK_THROWS_AS(file.glacier(false), std::logic_error);
    file.finish("");
    CHECK_THROWS_AS(series.append({}), std::logic_error);
    CHECK_THROWS_AS(snapshots.write(SnapshotData(1, 0.0, 0.0).view()), std::logic_error);
    CHECK_THROWS_AS(file.log("late"), std::logic_error);
    CHECK_THROWS_AS(file.glacier(false), std::logic_error);
    CHECK_THROWS_AS(file.finish(""), std::logic_error);

    ResultFile other(dir.path() / "empty.h5", test_config(1));
    CHECK_THROWS_AS(other.profiles({}), std::invalid_argument);
}

TEST_CASE("The h5 wrapper throws naming the failed call", "[io]") {
    TempDir dir;
    auto file = h5::create_file(dir.path() / "wrapper.h5");
    CHECK_THROWS_WITH(h5::open_dataset(file.id(), "absent"), Catch::Contains("H5Dopen2"));
    auto series = h5::create_extendible_2d(file.id(), "rows", 3, 16);
    CHECK_THROWS_AS(h5::append(series, std::vector<double>{1.0, 2.0}), std::invalid_argument);
    h5::append(series, std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(h5::shape(series.id()) == std::vector<hsize_t>{2, 3});
}

TEST_CASE("Sea-ice series are stored with units, counts as exact uint64", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "bonded.h5";
    write_bonded(path);
    const auto file = open_read_only(path);
    CHECK(read_doubles(file.id(), "/series/sea_ice_thickness_m") == std::vector<double>{1.5});
    CHECK(read_vlen_attribute(file.id(), "/series/sea_ice_thickness_m", "units") == "m");
    CHECK(read_uint64s(file.id(), "/series/bond_count") == std::vector<std::uint64_t>{2});
    CHECK(read_uint64s(file.id(), "/series/bonds_broken_tension") == std::vector<std::uint64_t>{3});
    CHECK(read_uint64s(file.id(), "/series/bonds_broken_compression") == std::vector<std::uint64_t>{4});
    CHECK(read_uint64s(file.id(), "/series/bonds_broken_shear") == std::vector<std::uint64_t>{5});
    CHECK(read_uint64s(file.id(), "/series/bonds_formed") == std::vector<std::uint64_t>{(std::uint64_t{1} << 53) + 1});
    for (const char* name : {"/series/bond_count", "/series/bonds_broken_tension", "/series/bonds_broken_compression",
                             "/series/bonds_broken_shear", "/series/bonds_formed"}) {
        INFO(name);
        CHECK(is_unsigned_integer(file.id(), name, 8));
        CHECK(read_vlen_attribute(file.id(), name, "units") == "1");
    }
    CHECK_THAT(read_vlen_attribute(file.id(), "/series/bonds_formed", "description"), Catch::Contains("cumulative"));
    CHECK_THAT(read_vlen_attribute(file.id(), "/series/bonds_broken_shear", "long_name"),
               Catch::Contains("cumulative"));
    CHECK_THAT(read_vlen_attribute(file.id(), "/series/bond_count", "description"), !Catch::Contains("cumulative"));
    // A row without sea ice writes zeros, so every series keeps the length of /series/time_s.
    CHECK(dims_of(file.id(), "/series/bond_count") == dims_of(file.id(), "/series/time_s"));
}

TEST_CASE("Snapshots store bonds as B x 2 element indices with their thickness", "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "bonded.h5";
    write_bonded(path);
    const auto file = open_read_only(path);
    CHECK(dims_of(file.id(), "/snapshots/000000/bonds") == std::vector<hsize_t>{2, 2});
    CHECK(is_unsigned_integer(file.id(), "/snapshots/000000/bonds", 4));
    CHECK(read_uint32s(file.id(), "/snapshots/000000/bonds") == std::vector<std::uint32_t>{0, 1, 1, 2});
    CHECK(read_doubles(file.id(), "/snapshots/000000/bond_thickness_m") == std::vector<double>{1.5, 1.5});
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/bonds", "units") == "1");
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/bond_thickness_m", "units") == "m");
    CHECK(read_uint32s(file.id(), "/snapshots/000002/bonds") == std::vector<std::uint32_t>{2, 3});
    CHECK(read_doubles(file.id(), "/snapshots/000002/bond_thickness_m") == std::vector<double>{0.5});
    // No bonds: empty datasets of the same shape, so every group holds the same datasets.
    CHECK(dims_of(file.id(), "/snapshots/000001/bonds") == std::vector<hsize_t>{0, 2});
    CHECK(dims_of(file.id(), "/snapshots/000001/bond_thickness_m") == std::vector<hsize_t>{0});
}

TEST_CASE("SnapshotWriter rejects bonds that do not join two of its elements", "[io]") {
    TempDir dir;
    ResultFile file(dir.path() / "run.h5", test_config(1));
    SnapshotWriter& snapshots = file.snapshots();
    SnapshotData unpaired(3, 0.0, 0.0);
    unpaired.bond(0, 1, 1.0).bonds.j.pop_back();
    CHECK_THROWS_WITH(snapshots.write(unpaired.view()), Catch::Contains("bonds.i has 1 values, bonds.j has 0"));
    SnapshotData outside(3, 0.0, 0.0);
    outside.bond(1, 3, 1.0);
    CHECK_THROWS_WITH(snapshots.write(outside.view()), Catch::Contains("bond 0 joins elements 1 and 3 of 3"));
    // A view without a bond list is a snapshot without bonds.
    const SnapshotData data(2, 0.0, 0.0);
    SnapshotView no_bonds = data.view();
    no_bonds.bonds = nullptr;
    snapshots.write(no_bonds);
    file.finish("");
    CHECK(dims_of(open_read_only(dir.path() / "run.h5").id(), "/snapshots/000000/bonds") == std::vector<hsize_t>{0, 2});
}

TEST_CASE("A result's /config status: running while written, failed with its reason, complete when published",
          "[io]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5", stopped = dir.path() / "stopped.h5";
    {
        ResultFile file(stopped, test_config(1));
        file.series().append(series_row(0.0));
        file.flush();
    }  // a run that stopped without a word (the process killed): status still running
    CHECK(read_vlen_attribute(open_read_only(partial_of(stopped)).id(), "/config", "status") == "running");
    {
        ResultFile file(path, test_config(1));
        file.series().append(series_row(0.0));
        file.series().append(series_row(10.0));
        file.fail("numerical blow-up at t = 10 s");
    }
    {
        const auto partial = open_read_only(partial_of(path));
        CHECK(read_vlen_attribute(partial.id(), "/config", "status") == "failed: numerical blow-up at t = 10 s");
        CHECK(read_double_attribute(partial.id(), "/config", "complete") == 0.0);
        CHECK(read_doubles(partial.id(), "/series/time_s") == std::vector<double>{0.0, 10.0});
    }
    CHECK_FALSE(fs::exists(path));
    fs::remove(partial_of(path));
    write_reference(path, 2, true);
    CHECK(read_vlen_attribute(open_read_only(path).id(), "/config", "status") == "complete");
}
