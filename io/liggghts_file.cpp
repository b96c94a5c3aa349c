#include "io/liggghts_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>
#include <vector>

#include "fjord/error.hpp"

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

std::string system_cause(const char* call) { return std::string(call) + ": " + std::strerror(errno); }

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

// Appends text to a buffer and writes it to an open descriptor in large pieces.
class FdWriter {
public:
    FdWriter(int fd, const fs::path& target) : m_fd(fd), m_target(target) {}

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
        if (ec != std::errc{}) fail(m_target, "std::to_chars failed on a number");
        m_buffer.append(text, end);
        return maybe_flush();
    }
    template <class Int>
    requires std::is_integral_v<Int> FdWriter& operator<<(Int v) {
        m_buffer += std::to_string(v);
        return maybe_flush();
    }
    void flush() {
        const char* p = m_buffer.data();
        std::size_t left = m_buffer.size();
        while (left > 0) {
            const ssize_t written = ::write(m_fd, p, left);
            if (written < 0 && errno == EINTR) continue;
            if (written <= 0) throw std::system_error(errno, std::generic_category(), "write");
            p += written;
            left -= static_cast<std::size_t>(written);
        }
        m_buffer.clear();
    }

private:
    FdWriter& maybe_flush() {
        if (m_buffer.size() >= flush_bytes) flush();
        return *this;
    }
    int m_fd;
    const fs::path& m_target;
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

// Owns the temporary until it is renamed: removed on every other way out.
class Temporary {
public:
    explicit Temporary(const fs::path& target) : m_target(target) {
        std::string name = target.string() + ".tmp-XXXXXX";
        // mkstemp opens with O_CREAT | O_EXCL: a new file, never an existing one or a symlink's target.
        m_fd = ::mkstemp(name.data());
        if (m_fd < 0) fail(target, "cannot create a temporary file beside it (" + system_cause("mkstemp") + ")");
        m_path = name;
        // mkstemp's 0600 would make the exported file private; a data file is as readable as any output
        // (0644: reading the umask would mean setting it, process-wide state a library should not touch).
        if (::fchmod(m_fd, 0644) != 0) {
            const std::string cause = system_cause("fchmod");
            ::close(m_fd);
            ::unlink(m_path.c_str());  // the destructor does not run for a constructor that throws
            fail(target, "cannot set the permissions of the temporary file (" + cause + ")");
        }
    }
    ~Temporary() {
        if (m_fd >= 0) ::close(m_fd);
        if (!m_path.empty()) ::unlink(m_path.c_str());
    }
    Temporary(const Temporary&) = delete;
    Temporary& operator=(const Temporary&) = delete;

    int fd() const { return m_fd; }
    // Syncs, closes and renames over the target; the temporary is gone after it.
    void publish() {
        if (::fsync(m_fd) != 0) fail(m_target, "cannot sync the temporary file (" + system_cause("fsync") + ")");
        const int fd = m_fd;
        m_fd = -1;
        if (::close(fd) != 0) fail(m_target, "cannot close the temporary file (" + system_cause("close") + ")");
        std::error_code ec;
        fs::rename(m_path, m_target, ec);
        if (ec) fail(m_target, "cannot rename " + m_path.string() + " over it (" + ec.message() + ")");
        m_path.clear();
    }

private:
    const fs::path& m_target;
    fs::path m_path;
    int m_fd = -1;
};

}  // namespace

void write_liggghts_data(const fs::path& path, const LiggghtsData& data, const std::string& title) {
    require_writable(path, data);
    Temporary tmp(path);
    try {
        FdWriter out(tmp.fd(), path);
        write_text(out, data, title);
    } catch (const std::system_error& e) {
        fail(path, std::string("cannot write the temporary file (") + e.what() + ")");
    }
    tmp.publish();
}

}  // namespace fjord::io
