// Checkpoint files (checkpoint.hpp).
#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/bounded_array.hpp"
#include "io/h5.hpp"
#include "io/h5_global_heap.hpp"
#include "io/state_group.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t format_version = 1;
constexpr hsize_t user_block_bytes = checkpoint_user_block_bytes;
constexpr const char* magic = "fjord checkpoint";

// A file descriptor that closes itself.
class Fd {
public:
    Fd(const fs::path& path, int flags) : m_fd(::open(path.c_str(), flags | O_CLOEXEC)) {}
    ~Fd() {
        if (m_fd >= 0) ::close(m_fd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return m_fd; }

private:
    int m_fd;
};

struct Digest {
    std::uint64_t hash = 0;
    std::uint64_t bytes = 0;
};

// FNV-1a (64 bit) of every byte after the user block: a damaged checkpoint
// is caught whatever part of it changed, attributes and metadata included.
Digest digest_after_user_block(const Fd& fd, const fs::path& path) {
    Digest d{fnv1a64_offset_basis, 0};
    std::array<unsigned char, 1 << 16> buffer{};
    off_t offset = static_cast<off_t>(user_block_bytes);
    while (true) {
        const ssize_t got = ::pread(fd.get(), buffer.data(), buffer.size(), offset);
        if (got < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error("checkpoint " + path.string() + ": read failed: " + std::strerror(errno));
        }
        if (got == 0) break;
        d.hash = fnv1a64(std::span<const unsigned char>(buffer.data(), static_cast<std::size_t>(got)), d.hash);
        offset += got;
        d.bytes += static_cast<std::uint64_t>(got);
    }
    return d;
}

std::string header_text(const Digest& d) { return checkpoint_header(d.hash, d.bytes); }

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) {
        out += n;
        out += '\n';
    }
    return out;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (std::size_t k = 0; k < text.size(); ++k)
        if (text[k] == '\n') {
            out.push_back(text.substr(start, k - start));
            start = k + 1;
        }
    return out;
}

// A map of named arrays as names, offsets (n + 1) and the values end to end.
template <class T>
void write_named(hid_t group, const std::string& prefix, const std::map<std::string, std::vector<T>>& arrays) {
    std::vector<std::string> names;
    std::vector<std::uint64_t> offsets{0};
    std::vector<T> values;
    for (const auto& [name, array] : arrays) {
        if (name.empty() || name.find('\n') != std::string::npos)
            throw std::invalid_argument("write_checkpoint: array name '" + name + "' is empty or has a newline");
        names.push_back(name);
        values.insert(values.end(), array.begin(), array.end());
        offsets.push_back(values.size());
    }
    h5::write_string(group, prefix + "_names", joined(names));
    h5::write_array(group, prefix + "_offsets", std::span<const std::uint64_t>(offsets));
    h5::write_array(group, prefix + "_values", std::span<const T>(values));
}

class Reader {
public:
    explicit Reader(const fs::path& path) : m_path(path) {
        std::error_code ec;  // a file that cannot be sized is reported by the opening that follows
        m_file_bytes = fs::file_size(path, ec);
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError("checkpoint " + m_path.string() + ": " + what);
    }

    // One 1-D array (io/bounded_array.hpp); read is h5::read_doubles or read_uint64s.
    template <class Read>
    auto array(hid_t group, const std::string& where, const std::string& name, Read read) const {
        return read_bounded_array(h5::open_dataset(group, name), m_file_bytes, where + "/" + name, read,
                                  [this](const std::string& what) { fail(what); });
    }

    template <class T, class Read>
    std::map<std::string, std::vector<T>> named(hid_t group, const std::string& prefix, Read read) const {
        for (const std::string suffix : {"_names", "_offsets", "_values"})
            if (!h5::link_exists(group, prefix + suffix)) fail("it has no /run/" + prefix + suffix);
        const std::vector<std::string> names = split_lines(h5::read_string(h5::open_dataset(group, prefix + "_names").id()));
        const std::vector<std::uint64_t> offsets = array(group, "/run", prefix + "_offsets", h5::read_uint64s);
        const std::vector<T> values = array(group, "/run", prefix + "_values", read);
        if (offsets.size() != names.size() + 1 || offsets.front() != 0 || offsets.back() != values.size())
            fail("/run/" + prefix + "_offsets does not match its names and values");
        std::map<std::string, std::vector<T>> out;
        for (std::size_t k = 0; k < names.size(); ++k) {
            if (offsets[k] > offsets[k + 1]) fail("/run/" + prefix + "_offsets decreases");
            out[names[k]].assign(values.begin() + static_cast<std::ptrdiff_t>(offsets[k]),
                                 values.begin() + static_cast<std::ptrdiff_t>(offsets[k + 1]));
        }
        return out;
    }

private:
    fs::path m_path;
    std::uintmax_t m_file_bytes = 0;
};

}  // namespace

std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t hash) {
    for (const unsigned char b : bytes) {
        hash ^= b;
        hash *= 1099511628211ull;  // the 64-bit FNV prime
    }
    return hash;
}

std::string checkpoint_header(std::uint64_t hash, std::uint64_t bytes) {
    std::ostringstream o;
    o << magic << "\nfnv1a64 " << std::hex << hash << std::dec << "\nbytes " << bytes << "\n";
    return o.str();
}

void write_checkpoint(const fs::path& path, const Checkpoint& c) {
    const fs::path partial = fjord::partial_path_of(path);
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    fs::remove(partial);  // a checkpoint this run was killed writing (checkpoint.hpp)
    {
        h5::File file = h5::create_file_with_user_block(partial, user_block_bytes);
        h5::Group config = h5::write_config(file.id(), c.config);
        {
            const h5::Group meta = h5::create_group(file.id(), "checkpoint");
            h5::set_attribute(meta.id(), "format_version", format_version);
            h5::set_attribute(meta.id(), "time_s", c.time_s);
            if (c.dem) detail::write_state_group(file.id(), *c.dem);
            const h5::Group run = h5::create_group(file.id(), "run");
            write_named(run.id(), "real", c.reals);
            write_named(run.id(), "count", c.counts);
            const h5::Group output = h5::create_group(file.id(), "output");
            std::vector<std::string> paths;
            std::vector<std::uint64_t> lengths;
            for (const auto& [dataset, rows] : c.output.lengths) {
                paths.push_back(dataset);
                lengths.push_back(rows);
            }
            h5::write_string(output.id(), "paths", joined(paths));
            h5::write_array(output.id(), "lengths", std::span<const std::uint64_t>(lengths));
        }
        h5::close_complete(file, config);
    }
    const Fd fd(partial, O_RDWR);
    if (fd.get() < 0) throw std::runtime_error("checkpoint " + partial.string() + ": " + std::strerror(errno));
    const std::string header = header_text(digest_after_user_block(fd, partial));
    if (::pwrite(fd.get(), header.data(), header.size(), 0) != static_cast<ssize_t>(header.size()) ||
        ::fsync(fd.get()) != 0)
        throw std::runtime_error("checkpoint " + partial.string() + ": writing failed: " + std::strerror(errno));
    fs::rename(partial, path);
}

Checkpoint read_checkpoint(const fs::path& path) {
    const Reader reader(path);
    if (!fs::exists(path)) {
        if (fs::exists(fjord::partial_path_of(path)))
            reader.fail("no such file, only its .partial (the run was stopped while writing its first checkpoint)");
        reader.fail("no such file");
    }
    {
        const Fd fd(path, O_RDONLY);
        if (fd.get() < 0) reader.fail(std::string("cannot be opened: ") + std::strerror(errno));
        std::array<char, user_block_bytes> block{};
        const ssize_t got = ::pread(fd.get(), block.data(), block.size(), 0);
        const std::string text(block.data(), got > 0 ? std::strlen(block.data()) : 0);
        if (got != static_cast<ssize_t>(block.size()) || text.rfind(magic, 0) != 0)
            reader.fail("not a fjord checkpoint (no checkpoint header; result and state files are not checkpoints)");
        if (text != header_text(digest_after_user_block(fd, path)))
            reader.fail("damaged: its checksum does not match its contents (a disk error or a copy cut short); "
                        "resume from another copy, or run the scenario again");
    }
    // Before HDF5 reads it: on some damaged global heaps (where the
    // scenario's text and the names are stored) HDF5 1.10 loops forever
    // (h5_global_heap.hpp). A checkpoint whose checksum holds is damaged only
    // if it was written so; the fuzzer re-seals damaged files to get here.
    if (const std::string problem = h5::global_heap_problem(path); !problem.empty()) reader.fail("damaged: " + problem);
    try {
        const h5::File file = h5::open_file_read_only(path);
        Checkpoint c;
        for (const char* group : {"config", "checkpoint", "run", "output"})
            if (!h5::link_exists(file.id(), group)) reader.fail(std::string("it has no /") + group);
        const h5::Group config = h5::open_group(file.id(), "config");
        c.config.scenario_toml = h5::read_string(h5::open_dataset(config.id(), "scenario_toml").id());
        c.config.seed = h5::read_uint64_attribute(config.id(), "seed");
        c.config.version = h5::read_string_attribute(config.id(), "version");
        const h5::Group meta = h5::open_group(file.id(), "checkpoint");
        const std::uint64_t version = h5::read_uint64_attribute(meta.id(), "format_version");
        if (version != format_version)
            reader.fail("checkpoint format " + std::to_string(version) + ", this program reads format " +
                        std::to_string(format_version));
        c.time_s = h5::read_double_attribute(meta.id(), "time_s");
        if (h5::link_exists(file.id(), "state")) c.dem = detail::read_state_group(file.id(), path);
        const h5::Group run = h5::open_group(file.id(), "run");
        c.reals = reader.named<double>(run.id(), "real", h5::read_doubles);
        c.counts = reader.named<std::uint64_t>(run.id(), "count", h5::read_uint64s);
        const h5::Group output = h5::open_group(file.id(), "output");
        const std::vector<std::string> paths = split_lines(h5::read_string(h5::open_dataset(output.id(), "paths").id()));
        const std::vector<std::uint64_t> lengths = reader.array(output.id(), "/output", "lengths", h5::read_uint64s);
        if (paths.size() != lengths.size()) reader.fail("/output/paths and /output/lengths differ in length");
        for (std::size_t k = 0; k < paths.size(); ++k) c.output.lengths.emplace_back(paths[k], lengths[k]);
        return c;
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {
        reader.fail(std::string("cannot be read (") + e.what() + ")");
    }
}

}  // namespace fjord::io
