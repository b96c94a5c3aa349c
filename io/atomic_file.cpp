#include "io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "fjord/error.hpp"

namespace fjord::io {
namespace fs = std::filesystem;

namespace {
std::string system_cause(const char* call) { return std::string(call) + ": " + std::strerror(errno); }
}  // namespace

AtomicFile::AtomicFile(const fs::path& target, std::string what) : m_target(target), m_what(std::move(what)) {
    std::string name = target.string() + ".tmp-XXXXXX";
    // mkstemp opens with O_CREAT | O_EXCL: a new file, never an existing one or a symlink's target.
    m_fd = ::mkstemp(name.data());
    if (m_fd < 0) fail("cannot create a temporary file beside it (" + system_cause("mkstemp") + ")");
    m_path = name;
    // mkstemp's 0600 would make the file private; an output is as readable as any other
    // (0644: reading the umask would mean setting it, process-wide state a library should not touch).
    if (::fchmod(m_fd, 0644) != 0) {
        const std::string cause = system_cause("fchmod");
        ::close(m_fd);
        ::unlink(m_path.c_str());  // the destructor does not run for a constructor that throws
        fail("cannot set the permissions of the temporary file (" + cause + ")");
    }
}

AtomicFile::~AtomicFile() {
    if (m_fd >= 0) ::close(m_fd);
    if (!m_path.empty()) ::unlink(m_path.c_str());
}

void AtomicFile::fail(const std::string& cause) const {
    throw InputError(m_what + " '" + m_target.string() + "': " + cause);
}

void AtomicFile::write(const std::string& text) {
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        const ssize_t written = ::write(m_fd, p, left);
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) fail("cannot write the temporary file (" + system_cause("write") + ")");
        p += written;
        left -= static_cast<std::size_t>(written);
    }
}

void AtomicFile::publish() {
    if (::fsync(m_fd) != 0) fail("cannot sync the temporary file (" + system_cause("fsync") + ")");
    const int fd = m_fd;
    m_fd = -1;
    if (::close(fd) != 0) fail("cannot close the temporary file (" + system_cause("close") + ")");
    std::error_code ec;
    fs::rename(m_path, m_target, ec);
    if (ec) fail("cannot rename " + m_path.string() + " over it (" + ec.message() + ")");
    m_path.clear();
}

void write_file_atomically(const fs::path& target, const std::string& text, const std::string& what) {
    AtomicFile file(target, what);
    file.write(text);
    file.publish();
}

void require_new_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found)
        throw InputError("'" + path.string() +
                         "' exists: another run is writing it, or an earlier run stopped before finishing it (its "
                         "records may be worth keeping); move it away, or write this run elsewhere (--out)");
}

}  // namespace fjord::io
