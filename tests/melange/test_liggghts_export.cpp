// liggghts_from_elements, the inverse of scene_from_liggghts: the type
// mapping, ids, the box and the bonds, on the pure function.
#include <algorithm>
#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "melange/scene/liggghts_export.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/shared_data.hpp"

using namespace fjord::melange;

TEST_CASE("liggghts_from_elements: walls are type 2, every other kind type 1, ids 1..N", "[melange][export]") {
    Elements e;
    e.add(0.0, 500.0, 100.0, 100.0, 910.0, Kind::wall);
    e.add(-40.0, 0.0, 50.0, 60.0, 910.0, Kind::terminus);
    e.add(300.0, 10.0, 20.0, 40.0, 917.0, Kind::iceberg);
    e.add(900.0, -20.0, 30.0, 250.0, 905.0, Kind::calving);
    e.update_derived();
    e.vx_m_s[2] = 0.25;
    e.vy_m_s[2] = -0.5;
    e.omega_rad_s[2] = 1e-3;
    e.id[2] = 77;  // element ids are not kept
    const std::vector<std::array<std::uint32_t, 2>> bonds{{2, 3}, {0, 2}};
    const LiggghtsData d = liggghts_from_elements(e, bonds);
    CHECK(d.type == std::vector<int>{2, 1, 1, 1});
    CHECK(d.id == std::vector<long>{1, 2, 3, 4});
    CHECK(d.diameter_m == std::vector<double>{200.0, 100.0, 40.0, 60.0});
    CHECK(d.thickness_m == std::vector<double>{100.0, 60.0, 40.0, 250.0});
    CHECK(d.density_kg_m3 == std::vector<double>{910.0, 910.0, 917.0, 905.0});
    CHECK(d.z_m == std::vector<double>(4, 0.0));
    CHECK(d.molecule == std::vector<long>(4, 1));
    CHECK(d.vx_m_s[2] == 0.25);
    CHECK(d.vy_m_s[2] == -0.5);
    CHECK(d.omega_z_rad_s[2] == 1e-3);
    CHECK(d.atom_types == 2);
    CHECK(d.bond_types == 1);
    REQUIRE(d.bonds.size() == 2);
    CHECK(d.bonds[0] == std::array<std::size_t, 2>{2, 3});
    CHECK(d.bonds[1] == std::array<std::size_t, 2>{0, 2});
    // The disks' extent in x and y; z at least +-100 m, here half the 250 m thickness.
    CHECK(d.xlo_m == -100.0);
    CHECK(d.xhi_m == 930.0);
    CHECK(d.ylo_m == -50.0);
    CHECK(d.yhi_m == 600.0);
    CHECK(d.zlo_m == -125.0);
    CHECK(d.zhi_m == 125.0);
}

TEST_CASE("liggghts_from_elements: z box +-100 m for thin ice, no elements and bad bonds refused",
          "[melange][export]") {
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.add(30.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.update_derived();
    const LiggghtsData d = liggghts_from_elements(e, {});
    CHECK(d.zlo_m == -100.0);
    CHECK(d.zhi_m == 100.0);
    CHECK(d.bonds.empty());
    const std::vector<std::array<std::uint32_t, 2>> bad{{0, 2}};
    CHECK_THROWS_AS(liggghts_from_elements(e, bad), std::invalid_argument);
    CHECK_THROWS_AS(liggghts_from_elements(Elements{}, {}), std::invalid_argument);
}

TEST_CASE("liggghts_from_elements gives the shared file's box and types back from its scene", "[melange][export]") {
    const auto path = fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init");
    if (!path) return;
    const LiggghtsData original = read_liggghts_data(*path);
    // keep: every element stays, so the export has the file's atoms in the file's order
    ImportParams keep;
    keep.overlap_policy = OverlapPolicy::keep;
    const Scene scene = scene_from_liggghts(original, keep);
    const LiggghtsData d = liggghts_from_elements(scene.elements, scene.bonds);
    // The file's box is its walls' and terminus disks' extent, written with 3 decimals.
    CHECK(d.xlo_m == Approx(original.xlo_m).margin(0.01));
    CHECK(d.xhi_m == Approx(original.xhi_m).margin(0.01));
    CHECK(d.ylo_m == Approx(original.ylo_m).margin(0.01));
    CHECK(d.yhi_m == Approx(original.yhi_m).margin(0.01));
    // z: the file keeps +-100 m with icebergs up to 970 m thick; the export holds half the thickest.
    const double thickest = *std::max_element(original.thickness_m.begin(), original.thickness_m.end());
    CHECK(thickest > 2.0 * original.zhi_m);
    CHECK(d.zhi_m == 0.5 * thickest);
    CHECK(d.zlo_m == -0.5 * thickest);
    CHECK(d.type == original.type);
    CHECK(d.bonds == original.bonds);
}
