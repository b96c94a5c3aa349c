// The neighbour half-list against brute force, on scenes where radii span
// 10 m to 500 m side by side.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "melange/neighbour.hpp"

using namespace fjord::melange;

namespace {

Elements polydisperse(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Elements e;
    for (int k = 0; k < 600; ++k) {
        const double r = 10.0 * std::pow(50.0, u(rng) * u(rng));  // mostly small, some up to 500 m
        const Kind kind = k % 10 == 0 ? Kind::wall : Kind::iceberg;
        e.add(6000.0 * u(rng), 3000.0 * u(rng), r, 2 * r, 910.0, kind);
    }
    e.add(3000.0, 1500.0, 500.0, 1000.0, 910.0, Kind::iceberg);  // a 1000 m disk beside 20 m ones
    e.add(3000.0, 2010.5, 10.0, 20.0, 910.0, Kind::iceberg);
    e.update_derived();
    return e;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const Elements& e, double skin) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::uint32_t i = 0; i < e.size(); ++i)
        for (std::uint32_t j = i + 1; j < e.size(); ++j) {
            if (!is_free(e.kind[i]) && !is_free(e.kind[j])) continue;
            const double reach = e.radius_m[i] + e.radius_m[j] + skin;
            if (std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]) < reach) out.insert({i, j});
        }
    return out;
}

}  // namespace

TEST_CASE("neighbour list: every pair within reach, once, sorted", "[melange][neighbour]") {
    for (double cell : {100.0, 37.0, 1000.0}) {
        for (std::uint64_t seed : {1u, 2u}) {
            const Elements e = polydisperse(seed);
            const PairList list = build_pair_list(e, {1.0, cell}, {});
            const auto expected = brute_force(e, 1.0);
            std::set<std::pair<std::uint32_t, std::uint32_t>> got;
            for (std::size_t k = 0; k < list.size(); ++k) {
                CHECK(list.i[k] < list.j[k]);
                if (k > 0) CHECK((list.i[k - 1] < list.i[k] || (list.i[k - 1] == list.i[k] && list.j[k - 1] < list.j[k])));
                got.insert({list.i[k], list.j[k]});
            }
            CHECK(got.size() == list.size());  // no pair twice
            CHECK(got == expected);
            CHECK(got.count({600, 601}) == 1);  // the big and the small disk 0.5 m apart
        }
    }
}

TEST_CASE("neighbour list: contact history carries over a rebuild", "[melange][neighbour]") {
    Elements e = polydisperse(3);
    PairList first = build_pair_list(e, {1.0, 100.0}, {});
    REQUIRE(first.size() > 10);
    for (std::size_t k = 0; k < first.size(); ++k) first.tangential_m[k] = static_cast<double>(first.i[k]) + 1e-3 * first.j[k];
    e.x_m[first.i[0]] += 2000.0;  // one element leaves its neighbours: its pairs end
    const PairList second = build_pair_list(e, {1.0, 100.0}, first);
    std::size_t carried = 0;
    for (std::size_t k = 0; k < second.size(); ++k) {
        if (second.tangential_m[k] == 0.0) continue;
        CHECK(second.tangential_m[k] == static_cast<double>(second.i[k]) + 1e-3 * second.j[k]);
        ++carried;
    }
    CHECK(carried + 10 > first.size());
}

TEST_CASE("neighbour list: an element far away coarsens the grid instead of exhausting memory", "[melange][neighbour]") {
    // A 100 m cell over 1e12 m x 1e9 m would be 1e17 cells; the grid grows its
    // cells instead and still finds exactly the pairs within reach.
    Elements e = polydisperse(3);
    e.add(1.0e12, 1.0e9, 50.0, 100.0, 910.0, Kind::iceberg);
    e.add(1.0e12 + 99.0, 1.0e9, 50.0, 100.0, 910.0, Kind::iceberg);  // 1 m gap: a pair out there too
    e.update_derived();
    const PairList list = build_pair_list(e, {1.0, 100.0}, {});
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (std::size_t k = 0; k < list.size(); ++k) got.insert({list.i[k], list.j[k]});
    CHECK(got == brute_force(e, 1.0));
    CHECK(got.count({602, 603}) == 1);
    // A position that is not finite (a blown-up run, which the step reports
    // with the element's id) neither crashes the build nor hides the others' pairs.
    e.x_m[602] = std::nan("");
    const PairList blown = build_pair_list(e, {1.0, 100.0}, {});
    std::set<std::pair<std::uint32_t, std::uint32_t>> rest;
    for (std::size_t k = 0; k < blown.size(); ++k) rest.insert({blown.i[k], blown.j[k]});
    CHECK(rest == brute_force(e, 1.0));  // every pair but none with 602 (NaN distances are never in reach)
}
