// read_liggghts_data on small fixture files written by the tests themselves,
// on every error the reader must name, and on the shared reference file.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/shared_data.hpp"
#include "tests/support/temp_dir.hpp"
#include "fjord/error.hpp"
#include "melange/scene/liggghts_import.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fjord::melange::LiggghtsData;
using fjord::melange::read_liggghts_data;

using fjord::testing::TempDir;

namespace {


// Same layout as the shared file. Line numbers: Atoms on 14, atom lines 16-19, Bonds 21, bond lines 23-24.
const std::string k_header =
    " LIGGGHTS test file\n"                    // 1
    "\n"                                       // 2
    " 4 atoms\n"                               // 3
    "    2 atom types\n"                       // 4
    "   -100.0   100.0 xlo xhi\n"              // 5
    "    -50.0    50.0 ylo yhi\n"              // 6
    "     -1.0     1.0 zlo zhi\n"              // 7
    " 2 bonds\n"                               // 8
    "    1 bond types\n"                       // 9
    "   40 extra bond per atom\n"              // 10
    "    3 extra special per atom\n"           // 11
    "  0.0 0.0 0.0 xy xz yz # tilt, unused\n"  // 12
    "\n";                                      // 13
const std::string k_atoms =
    " Atoms # sphere\n"                                   // 14
    "\n"                                                  // 15
    "    10 1   1.5   -2.5  0.0   20.0  20.0  910.0 1\n"  // 16
    "    20 1  30.25  12.0  0.0   40.0  40.0  910.0 1\n"  // 17
    "    30 2 -60.0   45.0  0.0  200.0 200.0  910.0 1\n"  // 18
    "     5 1  +7.0  -1e1   0.0   2.5E1 25.0  900.0 2\n"  // 19
    "\n";                                                 // 20
const std::string k_bonds =
    " Bonds\n"                // 21
    "\n"                      // 22
    "     1  1   10   30\n"   // 23
    "     2  1    5   20\n";  // 24
const std::string k_velocities =
    "\n"
    " Velocities\n"
    "\n"
    "    20  0.5 -0.25 0.0  0.0 0.0  0.01\n"
    "    10  1.0  2.0  0.0  0.0 0.0 -0.02\n"
    "     5  0.0  0.0  0.0  0.0 0.0  0.0\n"
    "    30  0.0  0.0  0.0  0.0 0.0  0.0\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

// The InputError message of reading `text` as a data file named `name`.
std::string error_of(const std::string& name, const std::string& text) {
    TempDir dir;
    const fs::path p = dir.write(name, text);
    try {
        read_liggghts_data(p);
    } catch (const fjord::InputError& e) {
        return e.what();
    }
    FAIL("no InputError for " << name);
    return {};
}

}  // namespace

TEST_CASE("importer reads header, atoms and bonds", "[melange][import]") {
    TempDir dir;
    const LiggghtsData d = read_liggghts_data(dir.write("basic.init", k_header + k_atoms + k_bonds));
    REQUIRE(d.id.size() == 4);
    CHECK(d.atom_types == 2);
    CHECK(d.bond_types == 1);
    CHECK(d.xlo_m == -100.0);
    CHECK(d.xhi_m == 100.0);
    CHECK(d.ylo_m == -50.0);
    CHECK(d.yhi_m == 50.0);
    CHECK(d.zlo_m == -1.0);
    CHECK(d.zhi_m == 1.0);
    CHECK(d.id == std::vector<long>{10, 20, 30, 5});
    CHECK(d.type == std::vector<int>{1, 1, 2, 1});
    CHECK(d.x_m == std::vector<double>{1.5, 30.25, -60.0, 7.0});
    CHECK(d.y_m == std::vector<double>{-2.5, 12.0, 45.0, -10.0});
    CHECK(d.diameter_m == std::vector<double>{20.0, 40.0, 200.0, 25.0});
    CHECK(d.thickness_m == std::vector<double>{20.0, 40.0, 200.0, 25.0});
    CHECK(d.density_kg_m3 == std::vector<double>{910.0, 910.0, 910.0, 900.0});
    CHECK(d.molecule == std::vector<long>{1, 1, 1, 2});
    CHECK(d.vx_m_s.empty());
    CHECK(d.omega_z_rad_s.empty());
    // atom ids 10 30 and 5 20 as indices into the file order
    REQUIRE(d.bonds.size() == 2);
    CHECK(d.bonds[0] == std::array<std::size_t, 2>{0, 2});
    CHECK(d.bonds[1] == std::array<std::size_t, 2>{3, 1});
}

TEST_CASE("importer reads velocities by atom id", "[melange][import]") {
    TempDir dir;
    SECTION("vx vy vz wx wy wz") {
        const LiggghtsData d = read_liggghts_data(dir.write("vel.init", k_header + k_atoms + k_bonds + k_velocities));
        REQUIRE(d.vx_m_s.size() == 4);
        CHECK(d.vx_m_s == std::vector<double>{1.0, 0.5, 0.0, 0.0});
        CHECK(d.vy_m_s == std::vector<double>{2.0, -0.25, 0.0, 0.0});
        CHECK(d.omega_z_rad_s == std::vector<double>{-0.02, 0.01, 0.0, 0.0});
        CHECK(d.bonds.size() == 2);
    }
    SECTION("vx vy vz only, section before Bonds") {
        const std::string vel = "\n Velocities\n\n 5 0 0 0\n 30 0 0 0\n 20 3.0 4.0 0\n 10 0 -1 0\n\n";
        const LiggghtsData d = read_liggghts_data(dir.write("vel4.init", k_header + k_atoms + vel + k_bonds));
        CHECK(d.vx_m_s == std::vector<double>{0.0, 3.0, 0.0, 0.0});
        CHECK(d.vy_m_s == std::vector<double>{-1.0, 4.0, 0.0, 0.0});
        CHECK(d.omega_z_rad_s == std::vector<double>{0.0, 0.0, 0.0, 0.0});
    }
}

TEST_CASE("importer tolerates image flags, CRLF line ends, unused sections and no bonds", "[melange][import]") {
    TempDir dir;
    std::string text = replaced(k_header, " 2 bonds\n", "") + " Masses\n\n 1 1.0\n 2 1.0\n\n" + k_atoms;
    text = replaced(text, "910.0 1\n", "910.0 1 0 0 0\n");
    std::string crlf;
    for (const char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
    const LiggghtsData d = read_liggghts_data(dir.write("crlf.init", crlf));
    CHECK(d.id.size() == 4);
    CHECK(d.molecule == std::vector<long>{1, 1, 1, 2});
    CHECK(d.bonds.empty());
}

TEST_CASE("importer errors name the file, the line and the fix", "[melange][import]") {
    const std::string good = k_header + k_atoms + k_bonds;
    SECTION("missing file") {
        const fs::path p = fs::temp_directory_path() / "fjord_no_such_dir" / "absent.init";
        REQUIRE_THROWS_MATCHES(read_liggghts_data(p), fjord::InputError,
                               Catch::Matchers::Message("cannot open data file '" + p.string() +
                                                        "': No such file or directory; check "
                                                        "melange.initial.liggghts_data"));
    }
    SECTION("bad number") {
        const auto msg = error_of("badnum.init", replaced(good, "30.25", "30.2x5"));
        CHECK_THAT(msg, Contains("badnum.init") && Contains("line 17") && Contains("(x)") && Contains("'30.2x5'"));
    }
    SECTION("missing number") {
        const auto msg = error_of("short.init", replaced(good, "  40.0  910.0 1\n", "  910.0 1\n"));
        CHECK_THAT(msg, Contains("short.init") && Contains("line 17") && Contains("has 8 fields, expected 9"));
    }
    SECTION("fewer atoms than declared, next section follows") {
        const auto msg = error_of("fewer.init", replaced(good, " 4 atoms", " 5 atoms"));
        CHECK_THAT(msg, Contains("fewer.init") && Contains("line 21") && Contains("4 of the 5 atoms") &&
                            Contains("truncated"));
    }
    SECTION("file cut inside Atoms") {
        const std::string cut = good.substr(0, good.find("    30 2"));
        const auto msg = error_of("cut.init", cut);
        CHECK_THAT(msg, Contains("cut.init") && Contains("line 17") && Contains("end of the file") &&
                            Contains("2 of the 4 atoms") && Contains("truncated"));
    }
    SECTION("a header that claims 1e12 atoms is refused, nothing allocated by the count") {
        const auto msg = error_of("huge.init", replaced(good, " 4 atoms", " 1000000000000 atoms"));
        CHECK_THAT(msg, Contains("huge.init") && Contains("4 of the 1000000000000 atoms") && Contains("truncated"));
    }
    SECTION("fewer bonds than declared") {
        const auto msg = error_of("fewbonds.init", replaced(good, " 2 bonds", " 3 bonds"));
        CHECK_THAT(msg, Contains("fewbonds.init") && Contains("line 24") && Contains("2 of the 3 bonds"));
    }
    SECTION("more atoms than declared") {
        const auto msg = error_of("more.init", replaced(good, " 4 atoms", " 3 atoms"));
        CHECK_THAT(msg, Contains("more.init") && Contains("line 19") && Contains("more Atoms lines than the 3 atoms"));
    }
    SECTION("duplicate atom id") {
        const auto msg = error_of("dup.init", replaced(good, "    30 2", "    10 2"));
        CHECK_THAT(msg, Contains("dup.init") && Contains("line 18") && Contains("duplicate atom id 10") &&
                            Contains("first on line 16"));
    }
    SECTION("bond to an unknown atom") {
        const auto msg = error_of("unknown.init", replaced(good, "5   20\n", "5   99\n"));
        CHECK_THAT(msg, Contains("unknown.init") && Contains("line 24") && Contains("atom id 99"));
    }
    SECTION("no Atoms section") {
        const auto msg = error_of("noatoms.init", k_header);
        CHECK_THAT(msg, Contains("noatoms.init") && Contains("no Atoms section"));
    }
    SECTION("declared bonds but no Bonds section") {
        const auto msg = error_of("nobonds.init", k_header + k_atoms);
        CHECK_THAT(msg, Contains("nobonds.init") && Contains("2 bonds") && Contains("no Bonds section"));
    }
    SECTION("non-positive diameter, thickness, density") {
        const auto d = error_of("diam.init", replaced(good, "  20.0  20.0  910.0", "   0.0  20.0  910.0"));
        CHECK_THAT(d, Contains("diam.init") && Contains("line 16") && Contains("positive diameter"));
        const auto t = error_of("thick.init", replaced(good, "  20.0  20.0  910.0", "  20.0 -20.0  910.0"));
        CHECK_THAT(t, Contains("thick.init") && Contains("line 16") && Contains("positive thickness"));
        const auto r = error_of("dens.init", replaced(good, "  20.0  20.0  910.0", "  20.0  20.0   -0.0"));
        CHECK_THAT(r, Contains("dens.init") && Contains("line 16") && Contains("positive density"));
    }
    SECTION("bad header count") {
        const auto msg = error_of("header.init", replaced(good, " 4 atoms", " 4x atoms"));
        CHECK_THAT(msg, Contains("header.init") && Contains("line 3") && Contains("atoms"));
    }
    SECTION("atom type beyond the declared types") {
        const auto msg = error_of("type.init", replaced(good, "    30 2", "    30 3"));
        CHECK_THAT(msg, Contains("type.init") && Contains("line 18") && Contains("atom type 3"));
    }
    SECTION("an atom type too large to store, in a file without an atom-types line") {
        // Read as a long and stored as an int, 2^32 + 2 was kept as type 2 (a wall).
        const std::string untyped = replaced(good, "    2 atom types\n", "");
        const auto msg = error_of("bigtype.init", replaced(untyped, "    30 2", "    30 4294967298"));
        CHECK_THAT(msg, Contains("bigtype.init") && Contains("line 17") &&
                            Contains("atom type 4294967298 is outside 1..2147483647"));
        CHECK(read_liggghts_data(TempDir().write("t.init", replaced(untyped, "    30 2", "    30 2147483647")))
                  .type[2] == 2147483647);
    }
    SECTION("velocity for an unknown atom") {
        const auto msg = error_of("velid.init", replaced(good + k_velocities, "    30  0.0", "    31  0.0"));
        CHECK_THAT(msg, Contains("velid.init") && Contains("line 31") && Contains("atom id 31"));
    }
}

TEST_CASE("importer reads the shared reference file", "[melange][import]") {
    const auto p = fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init");
    if (!p) return;
    const LiggghtsData d = read_liggghts_data(*p);
    REQUIRE(d.id.size() == 1363);
    CHECK(d.atom_types == 2);
    CHECK(d.bond_types == 1);
    CHECK(d.bonds.size() == 2275);
    CHECK(d.xlo_m == -10099.930);
    CHECK(d.xhi_m == 10099.930);
    CHECK(d.ylo_m == -2699.999);
    CHECK(d.yhi_m == 2699.999);
    CHECK(d.zlo_m == -100.0);
    CHECK(d.zhi_m == 100.0);
    CHECK(d.vx_m_s.empty());
    CHECK(std::count(d.type.begin(), d.type.end(), 2) == 202);
    // first atom and last bond (ids 1360-1361, i.e. indices 1359-1360: ids run 1..1363 in order)
    CHECK(d.id[0] == 1);
    CHECK(d.x_m[0] == 1331.071);
    CHECK(d.diameter_m[0] == 970.664);
    CHECK(d.bonds.back() == std::array<std::size_t, 2>{1359, 1360});
    // the terminus group: type 1 within 310 m of the up-fjord end, two rows of 25 disks of about 200 m
    std::size_t terminus = 0;
    for (std::size_t i = 0; i < d.id.size(); ++i) {
        if (d.type[i] != 1 || d.x_m[i] >= d.xlo_m + 310.0) continue;
        ++terminus;
        CHECK(d.diameter_m[i] == Approx(199.892));
        CHECK(std::abs(d.y_m[i]) <= 2400.0);
    }
    CHECK(terminus == 50);
}
