// libFuzzer target: the state-file reader (io/state_file.hpp) on arbitrary
// bytes, written to a file and opened as HDF5, as a run given
// melange.initial.state_file would. An InputError is the reader's answer to
// a bad file (it also turns every failed HDF5 call into one) and is ignored;
// anything else is a finding: a crash or sanitizer report (in our code or in
// libhdf5), std::bad_alloc, another exception, or an accepted state that a
// run could not use (arrays of unequal length, pairs of elements that do
// not exist, ids not below next_id).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fjord/error.hpp"
#include "fuzz/input_file.hpp"
#include "io/state_file.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
    std::fprintf(stderr, "fuzz_state_file finding: %s\n", what);
    std::abort();
}

template <class Pairs>
void check_pairs(const Pairs& p, std::size_t n) {
    if (p.j.size() != p.i.size()) finding("pair lists of unequal length");
    for (std::size_t k = 0; k < p.i.size(); ++k)
        if (p.i[k] >= n || p.j[k] >= n || p.i[k] == p.j[k]) finding("a pair of elements that do not exist");
}

void check(const fjord::melange::MelangeState& s) {
    const auto& e = s.elements;
    const std::size_t n = e.size();
    if (n == 0) finding("a state without elements");
    for (const auto* v :
         {&e.y_m, &e.vx_m_s, &e.vy_m_s, &e.angle_rad, &e.omega_rad_s, &e.radius_m, &e.thickness_m, &e.density_kg_m3,
          &e.fx_N, &e.fy_N, &e.torque_N_m, &e.mass_kg, &e.inv_mass_per_kg, &e.inv_inertia_per_kg_m2})
        if (v->size() != n) finding("element arrays of unequal length");
    if (e.kind.size() != n || e.id.size() != n) finding("kind or id of another length");
    for (const auto id : e.id)
        if (id >= s.next_id) finding("an id not below next_id");
    for (const auto* v : {&s.half_vx_m_s, &s.half_vy_m_s, &s.half_omega_rad_s})
        if (!v->empty() && v->size() != n) finding("half-step velocities neither empty nor one per element");
    check_pairs(s.bonds, n);
    check_pairs(s.contacts, n);
    if (s.bonds.normal_N.size() != s.bonds.size() || s.contacts.tangential_m.size() != s.contacts.size())
        finding("pair loads of another length than the pairs");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fjord::fuzz::InputFile file("state.h5");
    try {
        check(fjord::io::read_state(file.write(data, size)));
    } catch (const fjord::InputError&) {
    }
    return 0;
}
