// The resource limits (common/fjord/limits.hpp) where the mélange library
// first knows a count: wall and terminus disks of a channel, profile bins
// over a channel, the builder's relaxation steps. Each is refused before the
// work, with an InputError naming what to change.
#include <catch2/catch.hpp>

#include "fjord/error.hpp"
#include "melange/diagnostics.hpp"
#include "melange/dem.hpp"
#include "melange/scene/channel.hpp"
#include "melange/scene/scene.hpp"

using Catch::Matchers::Contains;
using namespace fjord::melange;

namespace {

ChannelParams straight(double length_m) {
    ChannelParams c;
    c.shape = ChannelShape::straight;
    c.length_m = length_m;
    return c;
}

}  // namespace

TEST_CASE("a channel needing more wall disks than the limit is refused before one is added", "[melange][limits]") {
    Elements e;
    CHECK_THROWS_WITH(add_channel_walls(e, straight(1e9), 910.0),
                      Contains("need 1e+07 wall disks; the limit is 1e+06: raise wall_spacing_m"));
    CHECK(e.size() == 0);
    add_channel_walls(e, straight(2000.0), 910.0);
    CHECK(e.size() == 2 * 12);  // one spacing behind the head to the end, every 200 m
}

TEST_CASE("a wall spacing lost in rounding at the channel's x stops the wall loop", "[melange][limits]") {
    ChannelParams c = straight(10.0);
    c.head_x_m = 1e17;  // x steps of 2 m are below the resolution (16 m) there
    c.wall_spacing_m = 2.0;
    c.wall_radius_m = 1.0;
    Elements e;
    CHECK_THROWS_WITH(add_channel_walls(e, c, 910.0), Contains("below the resolution of x = 1e+17 m"));
}

TEST_CASE("a terminus line needing more disks than the limit is refused", "[melange][limits]") {
    ChannelParams c = straight(2000.0);
    c.width_m = 1e9;
    c.wall_spacing_m = 1.0;
    c.wall_radius_m = 0.5;
    Elements e;
    CHECK_THROWS_WITH(add_terminus_line(e, c, 910.0), Contains("terminus line") && Contains("the limit is 1e+06"));
    CHECK(e.size() == 0);
}

TEST_CASE("profile bins beyond the limit are refused, naming output.profile_bin_m", "[melange][limits]") {
    CHECK(profile_bins_for(straight(2000.0), 250.0).count == 8);
    CHECK_THROWS_AS(profile_bins_for(straight(1e12), 1.0), fjord::InputError);
    CHECK_THROWS_WITH(profile_bins_for(straight(1e12), 1.0),
                      Contains("key 'output.profile_bin_m' = 1") && Contains("1e+12 profile bins; the limit is 1e+06"));
}

TEST_CASE("a relaxation of more DEM steps than the limit is refused before the growth", "[melange][limits]") {
    BuildParams b;
    b.channel = straight(3000.0);
    b.channel.width_m = 1500.0;
    b.melange_length_m = 600.0;
    b.relax_time_s = 1e300;
    CHECK_THROWS_WITH(build_scene(b, DemParams{}, 1),
                      Contains("key 'melange.initial.relax_time_s' = 1e+300") && Contains("the limit is 1e+12"));
}
