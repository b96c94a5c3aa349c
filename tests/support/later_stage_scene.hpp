#pragma once
// A synthetic later-stage data file of the study's workflow (as its
// terminus-advance chain left them after seven 5-day sub-runs): the
// terminus has advanced 1400 m from the box's up-fjord end, four corner
// blocks hold small elements by the walls, and the icebergs' bonds have
// gaps of 12 m, above the 10 m they froze at. Everything at rest and
// nothing overlapping.
//
//   box x -3000 .. 3000 m, y -1100 .. 1100 m (the walls' extent, as in
//   the study's files); walls: type 2, r = 100 m every 200 m at y = +-1000
//   (faces at +-900 m);
//   terminus: type 1, r = 100 m, two rows of 9 at x = -1500 and -1300 m
//   (xlo + 100 + 1400), |y| <= 800 m; the decks' block from xtbot = -1510 m
//   to xtermbot = -1290 m;
//   corners: type 1, r = 5 m at y = +-894 m (within 210 m of the box's
//   sides, clear of the walls), x = -2800, -2000 (up-fjord of xtermbot) and
//   2850 m (within 210 m of xhi): 6 elements;
//   icebergs: type 1, r = 50 m on a 112 m grid from x = -1138 m (12 m from
//   the terminus front), 15 along x by 15 across (|y| <= 784 m), each
//   bonded to its grid neighbours along and across (gaps 12 m).
#include <cstddef>

#include "melange/scene/liggghts_import.hpp"
#include "tests/support/liggghts_atoms.hpp"

namespace fjord::testing {

struct LaterStageCounts {
    static constexpr std::size_t walls = 2 * 30, terminus = 18, corners = 6, icebergs = 15 * 15;
    static constexpr std::size_t bonds = 2 * 15 * 14;
    static constexpr double xtbot_m = -1510.0;
};

inline melange::LiggghtsData later_stage_scene() {
    melange::LiggghtsData d = empty_data(-3000, 3000, -1100, 1100);
    const auto add = [&](int type, double x, double y, double r) { return add_atom(d, type, x, y, r); };
    for (int k = 0; k < 30; ++k)
        for (double y : {-1000.0, 1000.0}) add(2, -2900.0 + 200.0 * k, y, 100.0);
    for (double x : {-1500.0, -1300.0})
        for (int k = -4; k <= 4; ++k) add(1, x, 200.0 * k, 100.0);
    for (double x : {-2800.0, -2000.0, 2850.0})
        for (double y : {-894.0, 894.0}) add(1, x, y, 5.0);
    std::size_t grid[15][15];
    for (int a = 0; a < 15; ++a)
        for (int b = 0; b < 15; ++b) grid[a][b] = add(1, -1138.0 + 112.0 * a, -784.0 + 112.0 * b, 50.0);
    for (int a = 0; a < 15; ++a)
        for (int b = 0; b < 15; ++b) {
            if (a + 1 < 15) d.bonds.push_back({grid[a][b], grid[a + 1][b]});
            if (b + 1 < 15) d.bonds.push_back({grid[a][b], grid[a][b + 1]});
        }
    return d;
}

}  // namespace fjord::testing
