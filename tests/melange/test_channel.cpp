// Channel geometry, wall and terminus disks, the iceberg size distribution and
// random placement (MODEL.md §1 "Channel geometry", "Iceberg size distribution",
// "Building the initial mélange").
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fjord/error.hpp"
#include "melange/scene/channel.hpp"
#include "melange/scene/scene.hpp"

using namespace fjord::melange;

namespace {

ChannelParams straight_channel() {
    ChannelParams c;
    c.shape = ChannelShape::straight;
    return c;
}

ChannelParams narrowed_channel() { return ChannelParams{}; }  // the defaults: narrowed, L_n = 500 m

// Composite Simpson of the full width, as an independent check of the closed form.
double simpson_area(const ChannelParams& c, double x0, double x1, int intervals) {
    const double h = (x1 - x0) / intervals;
    double sum = 2.0 * (half_width_m(c, x0) + half_width_m(c, x1));
    for (int k = 1; k < intervals; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * 2.0 * half_width_m(c, x0 + k * h);
    return sum * h / 3.0;
}

double gap_between(double xa, double ya, double ra, double xb, double yb, double rb) {
    return std::hypot(xa - xb, ya - yb) - ra - rb;
}

// The smallest distance from (cx, cy) to the upper face y = half_width(x), sampled
// every 5 cm over the reach of a disk of radius r.
double distance_to_upper_face(const ChannelParams& c, double cx, double cy, double r) {
    double d = INFINITY;
    for (double x = cx - 2.0 * r; x <= cx + 2.0 * r; x += 0.05)
        d = std::min(d, std::hypot(x - cx, half_width_m(c, x) - cy));
    return d;
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Median of ln r ~ N(mu, sd) truncated to [r_min, r_max], by bisection on the CDF.
double truncated_lognormal_median(const SizeDistribution& d) {
    const auto cdf = [&](double r) {
        return 0.5 * std::erfc(-(std::log(r) - d.log_radius_mean) / (d.log_radius_sd * std::numbers::sqrt2));
    };
    const double target = 0.5 * (cdf(d.radius_min_m) + cdf(d.radius_max_m));
    double lo = d.radius_min_m, hi = d.radius_max_m;
    for (int i = 0; i < 100; ++i) (cdf(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
    return lo;
}

}  // namespace

TEST_CASE("half width: straight is constant, narrowed is 1 km less at the narrowing", "[melange][scene]") {
    const ChannelParams s = straight_channel();
    for (const double x : {-500.0, 0.0, 10000.0, 20000.0}) CHECK(half_width_m(s, x) == 2500.0);
    const ChannelParams n = narrowed_channel();
    CHECK(half_width_m(n, 10000.0) == 1500.0);
    CHECK(half_width_m(n, 0.0) == Approx(2500.0).margin(1e-9));
    CHECK(half_width_m(n, 20000.0) == Approx(2500.0).margin(1e-9));
    CHECK(half_width_m(n, 10500.0) == Approx(2500.0 - 1000.0 / std::exp(1.0)));
    CHECK(half_width_m(n, 9500.0) == Approx(half_width_m(n, 10500.0)));
}

TEST_CASE("channel area: closed form against the width integral", "[melange][scene]") {
    CHECK(channel_area_m2(straight_channel(), 0.0, 1000.0) == 5e6);
    ChannelParams n = narrowed_channel();
    for (const double length : {500.0, 1000.0}) {
        n.narrowing_length_m = length;
        CHECK(channel_area_m2(n, 0.0, 20000.0) == Approx(simpson_area(n, 0.0, 20000.0, 200000)).epsilon(1e-12));
        CHECK(channel_area_m2(n, 9000.0, 10300.0) == Approx(simpson_area(n, 9000.0, 10300.0, 20000)).epsilon(1e-12));
        // each side loses narrowing * L_n * sqrt(pi) over the whole narrowing
        CHECK(channel_area_m2(n, 0.0, 20000.0) ==
              Approx(5000.0 * 20000.0 - 2.0 * 1000.0 * length * std::sqrt(std::numbers::pi)));
    }
}

TEST_CASE("walls line a straight channel every 200 m outside its faces", "[melange][scene]") {
    const ChannelParams c = straight_channel();
    Elements e;
    add_channel_walls(e, c, 910.0);
    // x = -200, 0, 200, ..., 20000 on both sides
    REQUIRE(e.size() == 2 * 102);
    for (std::size_t i = 0; i < e.size(); ++i) {
        CHECK(e.kind[i] == Kind::wall);
        CHECK(std::abs(e.y_m[i]) == 2600.0);
        CHECK(e.radius_m[i] == 100.0);
        CHECK(e.thickness_m[i] == 200.0);
        CHECK(e.inv_mass_per_kg[i] == 0.0);
        CHECK(e.mass_kg[i] > 0.0);
        CHECK(e.x_m[i] == Approx(-200.0 + 200.0 * static_cast<double>(i / 2)).margin(1e-9));
    }
}

TEST_CASE("walls follow the narrowing closed and outside the faces", "[melange][scene]") {
    for (const double length : {500.0, 1000.0}) {
        ChannelParams c = narrowed_channel();
        c.narrowing_length_m = length;
        Elements e;
        add_channel_walls(e, c, 910.0);
        REQUIRE(e.size() > 2 * 102);  // the steep flanks of the narrowing take extra disks
        double prev_x = -INFINITY, prev_y = 0.0;
        for (std::size_t i = 0; i < e.size(); ++i) {
            if (e.y_m[i] < 0) {  // the lower side mirrors the upper one
                CHECK(e.x_m[i] == e.x_m[i - 1]);
                CHECK(e.y_m[i] == -e.y_m[i - 1]);
                continue;
            }
            CHECK(distance_to_upper_face(c, e.x_m[i], e.y_m[i], 100.0) >= 100.0 - 1e-6);
            if (prev_x > -INFINITY)
                CHECK(std::hypot(e.x_m[i] - prev_x, e.y_m[i] - prev_y) == Approx(200.0).margin(1e-6));
            prev_x = e.x_m[i];
            prev_y = e.y_m[i];
        }
        const double narrowest =
            *std::min_element(e.y_m.begin(), e.y_m.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
        // no centre nearer the axis than the narrowest face + radius, and one close to it
        CHECK(std::abs(narrowest) >= 1600.0 - 1e-9);
        CHECK(std::abs(narrowest) < 1650.0);
        CHECK(e.x_m.front() == Approx(-200.0));
        CHECK(e.x_m.back() <= 20000.0);
        CHECK(e.x_m.back() > 19800.0);
    }
}

TEST_CASE("terminus line spans the channel in two rows", "[melange][scene]") {
    for (const ChannelParams& c : {straight_channel(), narrowed_channel()}) {
        Elements e;
        add_channel_walls(e, c, 910.0);
        const std::size_t walls = e.size();
        REQUIRE(add_terminus_line(e, c, 910.0) == 50);
        REQUIRE(e.size() == walls + 50);
        double y_max = 0.0, min_gap = INFINITY;  // to the other terminus disks and the walls
        std::size_t front = 0;
        for (std::size_t i = walls; i < e.size(); ++i) {
            CHECK(e.kind[i] == Kind::terminus);
            CHECK(e.radius_m[i] == 100.0);
            CHECK(e.thickness_m[i] == 200.0);
            CHECK((e.x_m[i] == 0.0 || e.x_m[i] == -200.0));
            front += e.x_m[i] == 0.0 ? 1 : 0;
            y_max = std::max(y_max, std::abs(e.y_m[i]));
            for (std::size_t j = 0; j < i; ++j) {
                min_gap = std::min(min_gap, gap_between(e.x_m[i], e.y_m[i], 100.0, e.x_m[j], e.y_m[j], e.radius_m[j]));
            }
        }
        CHECK(min_gap >= -1e-9);
        CHECK(front == 25);
        CHECK(y_max == Approx(2400.0));  // outermost disks touch the faces: the line spans the channel
        CHECK(y_max + 100.0 == Approx(half_width_m(c, 0.0)));
    }
}

TEST_CASE("terminus line with its edge on the walls: outermost centres on the faces", "[melange][scene]") {
    ChannelParams c = straight_channel();
    c.terminus_edge = TerminusEdge::wall;
    Elements e;
    REQUIRE(add_terminus_line(e, c, 910.0) == 52);  // 26 per row at 200 m over 5000 m
    double y_max = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) y_max = std::max(y_max, std::abs(e.y_m[i]));
    CHECK(y_max == Approx(half_width_m(c, 0.0)));
}

TEST_CASE("radii: seeded, within the window, log-normal median", "[melange][scene]") {
    const SizeDistribution d;
    std::mt19937_64 rng_a(7), rng_b(7), rng_c(8);
    const auto a = sample_radii_to_area(d, 5e7, rng_a);
    const auto b = sample_radii_to_area(d, 5e7, rng_b);
    const auto c = sample_radii_to_area(d, 5e7, rng_c);
    CHECK(a == b);
    CHECK(a != c);
    double area = 0.0;
    for (const double r : a) area += std::numbers::pi * r * r;
    CHECK(area >= 5e7);
    CHECK(area - std::numbers::pi * a.back() * a.back() < 5e7);

    std::mt19937_64 rng(12345);
    const auto big = sample_radii_to_area(d, 2e10, rng);  // about 250 000 radii
    REQUIRE(big.size() > 100000);
    CHECK(*std::min_element(big.begin(), big.end()) >= 10.0);
    CHECK(*std::max_element(big.begin(), big.end()) <= 500.0);
    const double m = median(big);
    CHECK(m == Approx(std::exp(4.5)).epsilon(0.03));
    // truncation lowers the median slightly (to 88.9 m); the sample matches it closely
    CHECK(m == Approx(truncated_lognormal_median(d)).epsilon(0.01));
}

TEST_CASE("radii: a window holding none of the distribution is refused", "[melange][scene]") {
    SizeDistribution d;
    d.radius_min_m = 1e6;
    d.radius_max_m = 2e6;
    std::mt19937_64 rng(1);
    CHECK_THROWS_AS(sample_radii_to_area(d, 1e6, rng), fjord::InputError);
}

TEST_CASE("placement: no overlaps, inside the channel, seeded", "[melange][scene]") {
    for (const ChannelParams& c : {straight_channel(), narrowed_channel()}) {
        const double gap = 1.0, x0 = c.head_x_m + c.wall_radius_m + gap, x1 = 15000.0;
        std::mt19937_64 rng(42);
        const auto radii = sample_radii_to_area(SizeDistribution{}, 0.4 * channel_area_m2(c, x0, x1), rng);
        std::mt19937_64 rng_a(1), rng_b(1), rng_c(2);
        const Placement p = place_disks(c, radii, x0, x1, gap, rng_a);
        const Placement q = place_disks(c, radii, x0, x1, gap, rng_b);
        const Placement other = place_disks(c, radii, x0, x1, gap, rng_c);
        CHECK(p.x_m == q.x_m);
        CHECK(p.y_m == q.y_m);
        CHECK(p.radius_m == q.radius_m);
        CHECK(p.rejected == q.rejected);
        CHECK(p.x_m != other.x_m);
        REQUIRE(p.x_m.size() + p.rejected == radii.size());
        CHECK(p.x_m.size() > radii.size() * 9 / 10);
        CHECK(std::is_sorted(p.radius_m.rbegin(), p.radius_m.rend()));

        // worst cases over all pairs, so a failure reports the number rather than thousands of checks
        Elements fixed;
        add_channel_walls(fixed, c, 910.0);
        add_terminus_line(fixed, c, 910.0);
        double min_gap_disks = INFINITY, min_gap_fixed = INFINITY, min_x = INFINITY, max_x = -INFINITY;
        for (std::size_t i = 0; i < p.x_m.size(); ++i) {
            const double x = p.x_m[i], y = p.y_m[i], r = p.radius_m[i];
            min_x = std::min(min_x, x - r);
            max_x = std::max(max_x, x + r);
            for (std::size_t j = 0; j < i; ++j) {
                min_gap_disks = std::min(min_gap_disks, gap_between(x, y, r, p.x_m[j], p.y_m[j], p.radius_m[j]));
            }
            for (std::size_t j = 0; j < fixed.size(); ++j) {
                min_gap_fixed =
                    std::min(min_gap_fixed, gap_between(x, y, r, fixed.x_m[j], fixed.y_m[j], fixed.radius_m[j]));
            }
        }
        CHECK(min_x >= x0);
        CHECK(max_x <= x1);
        CHECK(min_gap_disks >= gap - 1e-9);
        CHECK(min_gap_fixed >= gap - 1e-9);
    }
}

TEST_CASE("build_scene: same seed gives the same scene, packed to the target without large overlaps", "[melange][scene]") {
    fjord::melange::BuildParams b;
    b.channel.length_m = 4000;
    b.channel.shape = fjord::melange::ChannelShape::straight;
    b.melange_length_m = 1500;
    b.packing_fraction = 0.7;
    b.relax_time_s = 60;
    const fjord::melange::DemParams dem;
    const fjord::melange::Scene a = fjord::melange::build_scene(b, dem, 1);
    const fjord::melange::Scene again = fjord::melange::build_scene(b, dem, 1);
    b.seed = 43;
    const fjord::melange::Scene other = fjord::melange::build_scene(b, dem, 1);
    INFO(a.log);
    CHECK(a.elements.x_m == again.elements.x_m);
    CHECK(a.elements.radius_m == again.elements.radius_m);
    CHECK(a.elements.x_m != other.elements.x_m);
    CHECK(a.log.find("JAMMED") == std::string::npos);
    double area = 0, worst = 0;
    const auto& e = a.elements;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.kind[i] == fjord::melange::Kind::iceberg) area += M_PI * e.radius_m[i] * e.radius_m[i];
        for (std::size_t j = i + 1; j < e.size(); ++j) {
            const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]);
            if (overlap > 0 && (fjord::melange::is_free(e.kind[i]) || fjord::melange::is_free(e.kind[j])))
                worst = std::max(worst, overlap / std::min(e.radius_m[i], e.radius_m[j]));
        }
    }
    const double target_area = 0.7 * fjord::melange::channel_area_m2(b.channel, b.channel.wall_radius_m, 1500);
    CHECK(area == Approx(target_area).epsilon(0.05));  // drawn to the target area, all placed
    CHECK(worst < 0.02);
    for (double v : e.vx_m_s) CHECK(v == 0.0);  // at rest
}
