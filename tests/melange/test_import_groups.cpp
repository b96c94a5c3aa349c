// The importer's groups (melange.initial.terminus_group, freeze_corners) on a
// synthetic later-stage file and on the shared reference file, and its
// bonds as the file gives them.
#include <catch2/catch.hpp>

#include <cmath>

#include "fjord/error.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/later_stage_scene.hpp"
#include "tests/support/shared_data.hpp"

using namespace fjord::melange;
using Catch::Matchers::Contains;
using fjord::testing::LaterStageCounts;

namespace {

struct Counts {
    std::size_t walls = 0, terminus = 0, icebergs = 0;
};
Counts count(const Scene& s) {
    Counts c;
    for (Kind k : s.elements.kind) {
        c.walls += k == Kind::wall;
        c.terminus += k == Kind::terminus;
        c.icebergs += k == Kind::iceberg;
    }
    return c;
}

// The decks' groups: the block from xtbot, 220 m long, 210 m inside the sides.
ImportParams decks(TerminusGroup g, double xtbot_m, bool corners) {
    ImportParams p;
    p.terminus_group = g;
    p.terminus_x_m = xtbot_m;
    p.freeze_corners = corners;
    return p;
}

}  // namespace

TEST_CASE("a later-stage file: the default rule misses the advanced terminus", "[melange][import]") {
    const auto d = fjord::testing::later_stage_scene();
    // x < xlo + 310 m holds only the two up-fjord corner elements by the walls.
    CHECK(count(scene_from_liggghts(d, ImportParams{})).terminus == 2);
    // With nothing in reach the import stops and says what to set.
    ImportParams shorter;
    shorter.terminus_distance_m = 150.0;
    REQUIRE_THROWS_WITH(scene_from_liggghts(d, shorter),
                        Contains("no element of the data file is in the terminus group") && Contains("front_row"));
}

TEST_CASE("a later-stage file: region and front_row find the advanced terminus, corners freeze", "[melange][import]") {
    const auto d = fjord::testing::later_stage_scene();
    for (TerminusGroup g : {TerminusGroup::region, TerminusGroup::front_row}) {
        const Scene s = scene_from_liggghts(d, decks(g, LaterStageCounts::xtbot_m, true));
        const Counts c = count(s);
        CHECK(c.terminus == LaterStageCounts::terminus);
        CHECK(c.walls == LaterStageCounts::walls + LaterStageCounts::corners);
        CHECK(c.icebergs == LaterStageCounts::icebergs);
        CHECK(s.channel.head_x_m == -1500.0);
        CHECK(s.channel.width_m == Approx(1800.0));
        CHECK_THAT(s.log, Contains("terminus 18 elements") && Contains("6 frozen corner elements"));
    }
    // Without freeze_corners the corner elements stay free icebergs.
    const Counts free = count(scene_from_liggghts(d, decks(TerminusGroup::front_row, 0.0, false)));
    CHECK(free.icebergs == LaterStageCounts::icebergs + LaterStageCounts::corners);
    CHECK(free.walls == LaterStageCounts::walls);
    // A region that misses the terminus is an error, not a scene without one.
    CHECK_THROWS_AS(scene_from_liggghts(d, decks(TerminusGroup::region, 1000.0, false)), fjord::InputError);
}

TEST_CASE("imported bonds are kept whatever their gap, and the log says so", "[melange][import]") {
    const Scene s = scene_from_liggghts(fjord::testing::later_stage_scene(),
                                        decks(TerminusGroup::front_row, 0.0, true));
    CHECK(s.bonds.size() == LaterStageCounts::bonds);
    for (const auto& b : s.bonds) {
        const Elements& e = s.elements;
        const double gap = std::hypot(e.x_m[b[1]] - e.x_m[b[0]], e.y_m[b[1]] - e.y_m[b[0]]) - e.radius_m[b[0]] -
                           e.radius_m[b[1]];
        CHECK(gap == Approx(12.0));
    }
    CHECK_THAT(s.log, Contains("zero initial loads") && Contains("420 wider than 10 m"));
}

TEST_CASE("the shared file with the decks' groups: terminus, walls and frozen corners", "[melange][import]") {
    const auto p = fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init");
    if (!p) return;
    const LiggghtsData d = read_liggghts_data(*p);
    // The deck's first sub-run: xtbot = -10010 m.
    const Scene region = scene_from_liggghts(d, decks(TerminusGroup::region, -10010.0, true));
    const Scene row = scene_from_liggghts(d, decks(TerminusGroup::front_row, 0.0, true));
    const Scene distance = scene_from_liggghts(d, ImportParams{});
    INFO(region.log);
    for (const Scene* s : {&region, &row, &distance}) CHECK(count(*s).terminus == 50);
    // Its corner blocks hold wall disks only: the type-1 elements within
    // 210 m of the box's sides (|y| > 2490 m, ids 923 to 957) all lie away
    // from the ends, the nearest (id 942) at x = -9100 m.
    CHECK(count(region).walls == 202);
    CHECK(count(region).walls == count(row).walls);
    CHECK(count(region).walls + count(region).icebergs == count(distance).walls + count(distance).icebergs);
}
