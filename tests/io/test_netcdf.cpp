// netCDF-4 conventions of result files (io/netcdf.hpp): the structure seen
// with the HDF5 C API, and xarray opening every group (open_with_xarray.py).
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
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

constexpr const char* python = "/usr/bin/python3";

// A file with every group: series, profiles, bonded snapshots, glacier and events over model years, coupling.
void write_everything(const fs::path& path) {
    ResultFile file(path, test_config(3));
    for (int i = 0; i < 3; ++i) file.series().append(series_row(10.0 * i));
    ProfileWriter& profiles = file.profiles(profile_x);
    profiles.append(0.0, std::vector<double>{0.1, 0.2, not_a_number});
    profiles.append(20.0, std::vector<double>{0.3, 0.4, 0.5});
    SnapshotWriter& snapshots = file.snapshots();
    snapshots.write(SnapshotData(3, 0.0, 0.0).bond(0, 1, 1.5).bond(1, 2, 1.5).view());
    snapshots.write(SnapshotData(4, 10.0, 20.0).view());
    constexpr double year_s = 365.0 * 86400.0;
    GlacierWriter& glacier = file.glacier(true);
    for (int y = 0; y < 3; ++y) glacier.append(glacier_row(y * year_s));
    file.events(true).append({0.5 * year_s, 2000.0, 400.0, 800.0});
    file.coupling().append({10.0, 10.0, fjord::io::ExchangeReason::quiescent, 1.0e4, 1e-6, 0.0});
    file.log("started");
    file.finish("everything");
}

// The exit status of a shell command, its output in output_file.
int run(const std::string& command, const fs::path& output_file) {
    const int status = std::system((command + " > '" + output_file.string() + "' 2>&1").c_str());
    return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string attribute_text(hid_t file, const char* object, const char* name) {
    return h5::read_string_attribute(h5::open_dataset(file, object).id(), name);
}

bool is_compressed(hid_t file, const char* path) {
    const h5::Dataset dataset = h5::open_dataset(file, path);
    const h5::PropertyList create(H5Dget_create_plist(dataset.id()));
    unsigned flags = 0;
    std::size_t count = 0;
    unsigned config = 0;
    return H5Pget_filter_by_id2(create.id(), H5Z_FILTER_DEFLATE, &flags, &count, nullptr, 0, nullptr, &config) >= 0;
}

}  // namespace

TEST_CASE("Time is a dimension scale with time_s beside it, attached to every row variable", "[io][netcdf]") {
    TempDir dir;
    const fs::path path = dir.path() / "all.h5";
    write_everything(path);
    const auto file = open_read_only(path);
    for (const char* group : {"/series", "/profiles", "/snapshots", "/glacier", "/events", "/coupling"}) {
        INFO(group);
        const std::string time = std::string(group) + "/time";
        const std::string time_s = std::string(group) + "/time_s";
        CHECK(attribute_text(file.id(), time.c_str(), "CLASS") == "DIMENSION_SCALE");
        CHECK(read_doubles(file.id(), time.c_str()) == read_doubles(file.id(), time_s.c_str()));
        // time_s is a variable along time, not a second scale (h5netcdf would see a second dimension).
        CHECK_FALSE(has_attribute(file.id(), time_s.c_str(), "CLASS"));
        CHECK(has_attribute(file.id(), time_s.c_str(), "DIMENSION_LIST"));
    }
    for (const char* variable :
         {"/series/buttressing_force_N_m", "/series/bond_count", "/profiles/vx_m_s", "/glacier/H_m", "/events/width_m",
          "/snapshots/000000/x_m", "/snapshots/000000/bonds", "/snapshots/000000/position_m", "/config/run_log"}) {
        INFO(variable);
        CHECK(has_attribute(file.id(), variable, "DIMENSION_LIST"));
        CHECK(has_attribute(file.id(), variable, "long_name"));
    }
    CHECK_FALSE(has_attribute(file.id(), "/series/time", "calendar"));
    CHECK(attribute_text(file.id(), "/glacier/time", "calendar") == "365_day");
    CHECK_THAT(attribute_text(file.id(), "/snapshots/000000/element", "NAME"),
               Catch::Contains("This is a netCDF dimension but not a netCDF variable."));
}

TEST_CASE("Snapshot datasets are compressed, kind carries CF flags", "[io][netcdf]") {
    TempDir dir;
    const fs::path path = dir.path() / "all.h5";
    write_everything(path);
    const auto file = open_read_only(path);
    for (const char* name : {"/snapshots/000000/x_m", "/snapshots/000000/kind", "/snapshots/000000/id",
                             "/snapshots/000000/bonds", "/snapshots/000001/fy_N", "/snapshots/000001/vertex_index"}) {
        INFO(name);
        CHECK(is_compressed(file.id(), name));
    }
    const h5::Dataset kind = h5::open_dataset(file.id(), "/snapshots/000000/kind");
    CHECK(h5::read_string_attribute(kind.id(), "flag_meanings") == "iceberg wall terminus calving");
    const h5::Attribute flags(H5Aopen(kind.id(), "flag_values", H5P_DEFAULT));
    REQUIRE(flags.is_open());
    std::vector<std::uint8_t> values(4);
    const h5::Datatype type(H5Aget_type(flags.id()));
    CHECK(H5Tget_size(type.id()) == 1);
    REQUIRE(H5Aread(flags.id(), H5T_NATIVE_UINT8, values.data()) >= 0);
    CHECK(values == std::vector<std::uint8_t>{0, 1, 2, 3});
}

TEST_CASE("xarray opens every group with engine h5netcdf", "[io][netcdf]") {
    TempDir dir;
    const fs::path path = dir.path() / "all.h5";
    write_everything(path);
    const fs::path output = dir.path() / "python.txt";
    const int imports = run(std::string(python) + " -c 'import xarray, h5netcdf'", output);
    if (imports != 0)
        FAIL(python << " cannot import xarray and h5netcdf: install python3-xarray python3-h5netcdf "
                    << "(make deps installs them)\n"
                    << read_text_file(output));
    const fs::path script = fs::path(FJORD_SOURCE_DIR) / "tests" / "io" / "open_with_xarray.py";
    const int status = run(std::string(python) + " '" + script.string() + "' '" + path.string() + "'", output);
    INFO(read_text_file(output));
    CHECK(status == 0);
}
