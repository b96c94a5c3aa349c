// libFuzzer target: the LIGGGHTS data-file importer
// (melange/scene/liggghts_import.hpp) on arbitrary bytes, written to a file
// as the importer reads one. An InputError is its answer to a bad file and
// is ignored; anything else is a finding, and so is a file it accepts whose
// arrays disagree with what the header documents (one entry per atom,
// velocities for every atom or none, bonds between distinct existing atoms).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fjord/error.hpp"
#include "fuzz/input_file.hpp"
#include "melange/scene/liggghts_import.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
    std::fprintf(stderr, "fuzz_liggghts finding: %s\n", what);
    std::abort();
}

void check(const fjord::melange::LiggghtsData& d) {
    const std::size_t n = d.id.size();
    for (const auto* v : {&d.x_m, &d.y_m, &d.z_m, &d.diameter_m, &d.thickness_m, &d.density_kg_m3})
        if (v->size() != n) finding("an atom array has another length than id");
    if (d.type.size() != n || d.molecule.size() != n) finding("type or molecule has another length than id");
    for (const auto* v : {&d.vx_m_s, &d.vy_m_s, &d.omega_z_rad_s})
        if (!v->empty() && v->size() != n) finding("a velocity array is neither empty nor one per atom");
    for (const auto& b : d.bonds)
        if (b[0] >= n || b[1] >= n || b[0] == b[1]) finding("a bond joins atoms that do not exist, or one to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fjord::fuzz::InputFile file("liggghts.init");
    try {
        check(fjord::melange::read_liggghts_data(file.write(data, size)));
    } catch (const fjord::InputError&) {
    }
    return 0;
}
