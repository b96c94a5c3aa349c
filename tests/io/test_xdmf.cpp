// The XDMF sidecar: what it names, the views it reads, bonds as lines.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "io/result_file.hpp"
#include "tests/io/h5_read.hpp"
#include "tests/io/sample_result.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::io;
using namespace fjord::io::testing;
using fjord::testing::TempDir;

TEST_CASE("finish() writes an XDMF sidecar naming the final file and its datasets", "[io][xdmf]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    write_reference(path, 42, true);
    const fs::path xdmf = dir.path() / "run.xdmf";
    REQUIRE(fs::exists(xdmf));
    const std::string text = read_text_file(xdmf);
    CHECK(count_of(text, "CollectionType=\"Temporal\"") == 1);
    CHECK(count_of(text, "TopologyType=\"Polyvertex\"") == 2);
    CHECK(count_of(text, "<Time Value=\"20\"/>") == 1);
    CHECK(count_of(text, "NumberOfElements=\"2\"") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000000/position_m<") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000000/vertex_index<") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000001/velocity_m_s<") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000001/force_N<") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000001/radius_m<") == 1);
    CHECK(count_of(text, ">run.h5:/snapshots/000001/kind<") == 1);
    CHECK(count_of(text, "Dimensions=\"2 3\"") == 3);
    CHECK(count_of(text, ".partial") == 0);

    // The views the sidecar reads: (x, y, 0) rows over compressed sources, and point cells 0..n-1.
    const auto file = open_read_only(path);
    CHECK(dims_of(file.id(), "/snapshots/000001/position_m") == std::vector<hsize_t>{2, 3});
    CHECK(read_doubles(file.id(), "/snapshots/000001/position_m") ==
          std::vector<double>{10.0, 20.0, 0.0, 11.0, 22.0, 0.0});
    CHECK(read_doubles(file.id(), "/snapshots/000001/force_N") ==
          std::vector<double>{10.0, 20.0, 0.0, 11.0, 22.0, 0.0});
    CHECK(read_doubles(file.id(), "/snapshots/000000/vertex_index") == std::vector<double>{0.0, 1.0, 2.0});
    CHECK(read_vlen_attribute(file.id(), "/snapshots/000000/velocity_m_s", "units") == "m/s");
}

TEST_CASE("An empty snapshot is stored but left out of the XDMF sidecar", "[io][xdmf]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    {
        ResultFile file(path, test_config(1));
        SnapshotWriter& snapshots = file.snapshots();
        snapshots.write(SnapshotData(0, 0.0, 5.0).view());
        snapshots.write(SnapshotData(2, 0.0, 10.0).view());
        file.finish("");
    }
    const auto file = open_read_only(path);
    CHECK(dims_of(file.id(), "/snapshots/000000/x_m") == std::vector<hsize_t>{0});
    CHECK(read_doubles(file.id(), "/snapshots/time_s") == std::vector<double>{5.0, 10.0});
    const std::string xdmf = read_text_file(dir.path() / "run.xdmf");
    CHECK(count_of(xdmf, "/snapshots/000000/") == 0);
    CHECK(count_of(xdmf, "TopologyType=\"Polyvertex\"") == 1);
}

TEST_CASE("The XDMF sidecar draws bonds as lines over the element points", "[io][xdmf]") {
    TempDir dir;
    const fs::path path = dir.path() / "bonded.h5";
    write_bonded(path);
    const std::string text = read_text_file(dir.path() / "bonded.xdmf");
    // One spatial collection per time step: the points, and the bonds where there are any.
    CHECK(count_of(text, "CollectionType=\"Temporal\"") == 1);
    CHECK(count_of(text, "CollectionType=\"Spatial\"") == 3);
    CHECK(count_of(text, "<Time ") == 3);
    CHECK(count_of(text, "<Grid Name=\"elements\"") == 3);
    CHECK(count_of(text, "TopologyType=\"Polyvertex\"") == 3);
    CHECK(count_of(text, "<Grid Name=\"bonds\"") == 2);
    CHECK(count_of(text, "TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\"") == 1);
    CHECK(count_of(text, "TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\"2\"") == 1);
    CHECK(count_of(text,
                   "Dimensions=\"2 2\" NumberType=\"UInt\" Precision=\"4\" Format=\"HDF\">"
                   "bonded.h5:/snapshots/000000/bonds<") == 1);
    CHECK(count_of(text, ">bonded.h5:/snapshots/000001/bonds<") == 0);
    CHECK(count_of(text, ">bonded.h5:/snapshots/000002/bonds<") == 1);
    // The bond grid reads the same (x, y, 0) points as the element grid of its step.
    CHECK(count_of(text, ">bonded.h5:/snapshots/000000/position_m<") == 2);
    CHECK(count_of(text, ">bonded.h5:/snapshots/000001/position_m<") == 1);
    CHECK(count_of(text, "<Attribute Name=\"bond_thickness_m\" AttributeType=\"Scalar\" Center=\"Cell\">") == 2);
    CHECK(count_of(text, "<Grid ") == count_of(text, "</Grid>"));
}

TEST_CASE("Without bonds the XDMF sidecar keeps one point grid per time step", "[io][xdmf]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    write_reference(path, 42, true);
    const std::string text = read_text_file(dir.path() / "run.xdmf");
    CHECK(count_of(text, "Spatial") == 0);
    CHECK(count_of(text, "Polyline") == 0);
    CHECK(count_of(text, "bond") == 0);
    CHECK(count_of(text, "<Grid Name=\"snapshot_000001\" GridType=\"Uniform\">") == 1);
    CHECK(count_of(text, "<Grid ") == count_of(text, "</Grid>"));
}
