#include "io/liggghts_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "fjord/error.hpp"
#include "io/atomic_file.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;
using melange::LiggghtsData;

// Text is gathered in memory and handed to write(2) in pieces of this size,
// so a large scene costs a buffer, not a copy of the file.
constexpr std::size_t flush_bytes = 1 << 20;

[[noreturn]] void fail(const fs::path& path, const std::string& cause) {
    throw InputError("LIGGGHTS data file '" + path.string() + "': " + cause);
}

// The checks the importer would make afterwards, made before any file exists.
void require_writable(const fs::path& path, const LiggghtsData& d) {
    const std::size_t n = d.id.size();
    // Velocities are all there or all absent (LiggghtsData: empty without a Velocities section).
    const std::size_t velocities = d.vx_m_s.empty() && d.vy_m_s.empty() && d.omega_z_rad_s.empty() ? 0 : n;
    for (const std::size_t length : {d.type.size(), d.x_m.size(), d.y_m.size(), d.z_m.size(), d.diameter_m.size(),
                                     d.thickness_m.size(), d.density_kg_m3.size(), d.molecule.size()})
        if (length != n)
            fail(path, "the atom arrays have unequal lengths (" + std::to_string(length) + " and " + std::to_string(n) +
                           "); nothing was written");
    for (const std::size_t length : {d.vx_m_s.size(), d.vy_m_s.size(), d.omega_z_rad_s.size()})
        if (length != velocities)
            fail(path, "the velocity arrays have " + std::to_string(length) + " values for " + std::to_string(n) +
                           " atoms; nothing was written");
    const auto velocity = [&](const std::vector<double>& v, std::size_t k) { return velocities ? v[k] : 0.0; };
    for (std::size_t k = 0; k < n; ++k)
        for (const double v : {d.x_m[k], d.y_m[k], d.z_m[k], d.diameter_m[k], d.thickness_m[k], d.density_kg_m3[k],
                               velocity(d.vx_m_s, k), velocity(d.vy_m_s, k), velocity(d.omega_z_rad_s, k)})
            if (!std::isfinite(v))
                fail(path, "atom " + std::to_string(d.id[k]) + " (index " + std::to_string(k) +
                               ") has a value that is not finite; a data file holds finite numbers only, "
                               "nothing was written");
    for (const double v : {d.xlo_m, d.xhi_m, d.ylo_m, d.yhi_m, d.zlo_m, d.zhi_m})
        if (!std::isfinite(v)) fail(path, "the box is not finite; nothing was written");
    for (std::size_t b = 0; b < d.bonds.size(); ++b)
        if (d.bonds[b][0] >= n || d.bonds[b][1] >= n)
            fail(path, "bond " + std::to_string(b) + " joins atoms " + std::to_string(d.bonds[b][0]) + " and " +
                           std::to_string(d.bonds[b][1]) + " of " + std::to_string(n) + "; nothing was written");
}

std::size_t extra_bonds_per_atom(const LiggghtsData& d) {
    std::vector<std::size_t> count(d.id.size(), 0);
    for (const auto& b : d.bonds) {
        ++count[b[0]];
        ++count[b[1]];
    }
    const std::size_t most = count.empty() ? 0 : *std::max_element(count.begin(), count.end());
    return std::max(liggghts_min_extra_bonds, most);
}

// Appends text to a buffer and hands it to the file in large pieces.
class FdWriter {
public:
    explicit FdWriter(AtomicFile& file) : m_file(file) {}

    FdWriter& operator<<(const std::string& s) {
        m_buffer += s;
        return maybe_flush();
    }
    FdWriter& operator<<(const char* s) {
        m_buffer += s;
        return maybe_flush();
    }
    FdWriter& operator<<(char c) {
        m_buffer += c;
        return maybe_flush();
    }
    // Shortest round-trip form: from_chars gives back the same double.
    FdWriter& operator<<(double v) {
        char text[32];
        const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
        if (ec != std::errc{}) m_file.fail("std::to_chars failed on a number");
        m_buffer.append(text, end);
        return maybe_flush();
    }
    template <class Int>
    requires std::is_integral_v<Int> FdWriter& operator<<(Int v) {
        m_buffer += std::to_string(v);
        return maybe_flush();
    }
    void flush() {
        m_file.write(m_buffer);
        m_buffer.clear();
    }

private:
    FdWriter& maybe_flush() {
        if (m_buffer.size() >= flush_bytes) flush();
        return *this;
    }
    AtomicFile& m_file;
    std::string m_buffer;
};

void write_text(FdWriter& out, const LiggghtsData& d, const std::string& title) {
    std::string line = title;
    std::replace(line.begin(), line.end(), '\n', ' ');  // the title is one line
    std::replace(line.begin(), line.end(), '\r', ' ');
    out << line << "\n\n";
    out << d.id.size() << " atoms\n" << d.atom_types << " atom types\n\n";
    out << d.xlo_m << ' ' << d.xhi_m << " xlo xhi\n";
    out << d.ylo_m << ' ' << d.yhi_m << " ylo yhi\n";
    out << d.zlo_m << ' ' << d.zhi_m << " zlo zhi\n\n";
    out << d.bonds.size() << " bonds\n" << d.bond_types << " bond types\n\n";
    out << extra_bonds_per_atom(d) << " extra bond per atom\n\n";
    out << "Atoms\n\n";
    for (std::size_t k = 0; k < d.id.size(); ++k)
        out << d.id[k] << ' ' << d.type[k] << ' ' << d.x_m[k] << ' ' << d.y_m[k] << ' ' << d.z_m[k] << ' '
            << d.diameter_m[k] << ' ' << d.thickness_m[k] << ' ' << d.density_kg_m3[k] << ' ' << d.molecule[k] << '\n';
    if (!d.vx_m_s.empty()) {
        out << "\nVelocities\n\n";
        for (std::size_t k = 0; k < d.id.size(); ++k)
            out << d.id[k] << ' ' << d.vx_m_s[k] << ' ' << d.vy_m_s[k] << " 0 0 0 " << d.omega_z_rad_s[k] << '\n';
    }
    if (!d.bonds.empty()) {
        out << "\nBonds\n\n";
        for (std::size_t b = 0; b < d.bonds.size(); ++b)
            out << b + 1 << " 1 " << d.id[d.bonds[b][0]] << ' ' << d.id[d.bonds[b][1]] << '\n';
    }
    out.flush();
}

}  // namespace

void write_liggghts_data(const fs::path& path, const LiggghtsData& data, const std::string& title) {
    require_writable(path, data);
    AtomicFile file(path, "LIGGGHTS data file");
    FdWriter out(file);
    write_text(out, data, title);
    file.publish();
}

}  // namespace fjord::io
