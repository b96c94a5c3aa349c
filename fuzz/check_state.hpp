#pragma once
// What a reader of mélange states (state files, checkpoints) must never
// accept: a state a run could not use (arrays of unequal length, pairs of
// elements that do not exist, ids not below next_id). Such a state aborts
// the fuzz target, naming what is wrong: a finding.
#include <cstddef>
#include <cstdio>
#include <cstdlib>

#include "melange/dem.hpp"

namespace fjord::fuzz {

[[noreturn]] inline void finding(const char* target, const char* what) {
    std::fprintf(stderr, "%s finding: %s\n", target, what);
    std::abort();
}

template <class Pairs>
void check_pairs(const Pairs& p, std::size_t n, const char* target) {
    if (p.j.size() != p.i.size()) finding(target, "pair lists of unequal length");
    for (std::size_t k = 0; k < p.i.size(); ++k)
        if (p.i[k] >= n || p.j[k] >= n || p.i[k] == p.j[k]) finding(target, "a pair of elements that do not exist");
}

inline void check_state(const melange::MelangeState& s, const char* target) {
    const auto& e = s.elements;
    const std::size_t n = e.size();
    if (n == 0) finding(target, "a state without elements");
    for (const auto* v :
         {&e.y_m, &e.vx_m_s, &e.vy_m_s, &e.angle_rad, &e.omega_rad_s, &e.radius_m, &e.thickness_m, &e.density_kg_m3,
          &e.fx_N, &e.fy_N, &e.torque_N_m, &e.mass_kg, &e.inv_mass_per_kg, &e.inv_inertia_per_kg_m2})
        if (v->size() != n) finding(target, "element arrays of unequal length");
    if (e.kind.size() != n || e.id.size() != n) finding(target, "kind or id of another length");
    for (const auto id : e.id)
        if (id >= s.next_id) finding(target, "an id not below next_id");
    for (const auto* v : {&s.half_vx_m_s, &s.half_vy_m_s, &s.half_omega_rad_s})
        if (!v->empty() && v->size() != n) finding(target, "half-step velocities neither empty nor one per element");
    check_pairs(s.bonds, n, target);
    check_pairs(s.contacts, n, target);
    if (s.bonds.normal_N.size() != s.bonds.size() || s.contacts.tangential_m.size() != s.contacts.size())
        finding(target, "pair loads of another length than the pairs");
}

}  // namespace fjord::fuzz
