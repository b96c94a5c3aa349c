#include "io/export_liggghts.hpp"

#include <algorithm>
#include <sstream>
#include <system_error>

#include "fjord/error.hpp"
#include "io/element_source.hpp"
#include "io/liggghts_file.hpp"
#include "melange/scene/liggghts_export.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;

// Both exist: the same inode (hard links, symlinks, ./a vs a). Otherwise the
// paths as they would resolve.
bool same_file(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) {
        const bool same = fs::equivalent(a, b, ec);
        if (!ec) return same;
    }
    const fs::path ca = fs::weakly_canonical(a, ec);
    if (ec) return false;
    const fs::path cb = fs::weakly_canonical(b, ec);
    return !ec && ca == cb;
}

std::string source_text(const ElementSource& s) {
    std::ostringstream out;
    if (s.kind == SourceKind::snapshot)
        out << "snapshot " << s.snapshot_index << " (of " << s.snapshot_count << ") at t = " << s.time_s << " s";
    else
        out << "the state at t = " << s.time_s << " s";
    return out.str();
}

}  // namespace

std::string export_liggghts(const fs::path& input, const fs::path& out, std::optional<std::size_t> snapshot) {
    if (same_file(input, out))
        throw InputError("export-liggghts: the output " + out.string() + " is the input file " + input.string() +
                         "; choose another output path");
    const ElementSource s = read_element_source(input, snapshot);
    if (s.elements.size() == 0)
        throw InputError(input.string() + ": " + source_text(s) + " has no elements; a data file needs at least one");
    const melange::LiggghtsData data = melange::liggghts_from_elements(s.elements, s.bonds);
    const std::string from = source_text(s);
    write_liggghts_data(out, data,
                        "LIGGGHTS data file written by fjord export-liggghts from " + input.string() + ", " + from);
    const auto walls = std::count(data.type.begin(), data.type.end(), 2);
    std::ostringstream line;
    line << "wrote " << out.string() << ": " << data.id.size() << " atoms (" << walls << " walls), "
         << data.bonds.size() << " bonds, from " << from;
    if (s.density_from_config)
        line << "; density " << data.density_kg_m3.front()
             << " kg/m^3 from /config (the file's snapshots predate density_kg_m3)";
    return line.str();
}

}  // namespace fjord::io
