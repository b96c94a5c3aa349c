// ResultFile: the file, /config, the run log, the group writers it owns, and
// publishing (result_file.hpp). The groups themselves are written in
// series_groups.cpp, snapshot_group.cpp and glacier_groups.cpp.
#include "io/result_file.hpp"

#include <optional>
#include <stdexcept>
#include <utility>

#include "fjord/output_names.hpp"
#include "io/atomic_file.hpp"
#include "io/group_writers.hpp"
#include "io/h5.hpp"
#include "io/netcdf.hpp"
#include "io/xdmf.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;

constexpr hsize_t log_chunk = 64;

// A group's writer, created by the first call; later calls return the same
// writer, as the group exists once. A later call with other arguments (bins,
// the years flag) would need a second group of that name: a logic error.
template <class Group, class... Args>
Group& writer(std::unique_ptr<Group>& slot, const char* what, bool finished, bool same_arguments, Args&&... args) {
    if (finished) throw std::logic_error(std::string("ResultFile::") + what + ": the file is already finished");
    if (slot && !same_arguments)
        throw std::logic_error(std::string("ResultFile::") + what + " called again with other arguments");
    if (!slot) slot = std::make_unique<Group>(std::forward<Args>(args)...);
    return *slot;
}

// /config/run_log: one string per line on a dimension `line`, appended as the
// run goes, so a run that stops early leaves its log in the .partial file.
struct RunLog {
    h5::Dataset line;  // the dimension
    h5::Dataset text;
    hsize_t lines = 0;

    explicit RunLog(hid_t config)
        : line(nc::create_dimension(config, "line", 0, true)),
          text(h5::create_extendible_1d(config, "run_log", log_chunk, h5::ElementType::text)) {
        h5::describe(text.id(), "text", "run log, one line per entry");
        nc::attach(text, {line.id()});
    }
    void append(const std::string& entry) {
        h5::append(text, std::span(&entry, 1));
        nc::extend_dimension(line, ++lines);
    }
};

}  // namespace

struct ResultFile::Impl {
    fs::path final_path;
    h5::File file;  // declared first, so that it is closed after every object in it
    h5::Group config;
    std::unique_ptr<RunLog> log;
    std::unique_ptr<detail::SeriesGroup> series;
    std::unique_ptr<detail::ProfileGroup> profiles;
    std::unique_ptr<detail::SnapshotGroup> snapshots;
    std::unique_ptr<detail::GlacierGroup> glacier;
    std::unique_ptr<detail::EventGroup> events;
    std::unique_ptr<detail::CouplingGroup> coupling;
    std::vector<double> profile_x_m;  // the arguments the writers were created with
    bool glacier_years = false, events_years = false;
    bool finished = false;

    // Releases every handle but the file's and the config group's.
    void close_groups() {
        log.reset();
        if (series) series->close();
        if (profiles) profiles->close();
        if (snapshots) snapshots->close();
        if (glacier) glacier->close();
        if (events) events->close();
        if (coupling) coupling->close();
    }
    void publish();
};

// The result and its sidecar appear together or not at all, and never as a
// new result beside an old sidecar (or the reverse): the sidecar is written
// to an exclusively created temporary (AtomicFile) while the result is
// still .partial, the old sidecar is removed, and then both are renamed,
// result first. A crash between the steps leaves at worst a result without
// its sidecar.
void ResultFile::Impl::publish() {
    const fs::path sidecar = fjord::sidecar_path_of(final_path);
    std::optional<AtomicFile> xdmf;
    if (snapshots && !snapshots->entries().empty()) {
        xdmf.emplace(sidecar, "XDMF sidecar");
        xdmf->write(detail::xdmf_text(final_path.filename().string(), snapshots->entries()));
    }
    h5::close_complete(file, config);
    fs::remove(sidecar);
    fs::rename(fjord::partial_path_of(final_path), final_path);
    if (xdmf) xdmf->publish();
}

ResultFile::ResultFile(const fs::path& path, const ConfigRecord& config) : m(std::make_unique<Impl>()) {
    m->final_path = path;
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    m->file = h5::create_file(fjord::partial_path_of(path));
    m->config = h5::write_config(m->file.id(), config);
    m->log = std::make_unique<RunLog>(m->config.id());
}

// Without finish() the handles close here and the file stays "<path>.partial".
ResultFile::~ResultFile() = default;

SeriesWriter& ResultFile::series() { return writer(m->series, "series()", m->finished, true, m->file.id()); }

ProfileWriter& ResultFile::profiles(std::vector<double> x_m) {
    if (!m->profiles) m->profile_x_m = x_m;
    return writer(m->profiles, "profiles()", m->finished, x_m == m->profile_x_m, m->file.id(), std::move(x_m));
}

SnapshotWriter& ResultFile::snapshots() { return writer(m->snapshots, "snapshots()", m->finished, true, m->file.id()); }

GlacierWriter& ResultFile::glacier(bool years) {
    if (!m->glacier) m->glacier_years = years;
    return writer(m->glacier, "glacier()", m->finished, years == m->glacier_years, m->file.id(), years);
}

EventWriter& ResultFile::events(bool years) {
    if (!m->events) m->events_years = years;
    return writer(m->events, "events()", m->finished, years == m->events_years, m->file.id(), years);
}

CouplingWriter& ResultFile::coupling() { return writer(m->coupling, "coupling()", m->finished, true, m->file.id()); }

void ResultFile::log(const std::string& line) {
    if (m->finished) throw std::logic_error("ResultFile::log: the file is already finished");
    m->log->append(line);
}

void ResultFile::flush() {
    if (!m->finished) h5::flush(m->file);
}

void ResultFile::fail(const std::string& reason) {
    if (m->finished) return;
    h5::set_attribute(m->config.id(), "status", "failed: " + reason);
    m->log->append("failed: " + reason);
    h5::flush(m->file);
}

void ResultFile::finish(const std::string& summary) {
    if (m->finished) throw std::logic_error("ResultFile::finish: " + m->final_path.string() + " is already finished");
    m->finished = true;
    {
        const h5::Dataset text = h5::write_string(m->config.id(), "summary", summary);
        h5::describe(text.id(), "text", "end-of-run summary");
    }
    m->close_groups();
    // Only now is an existing result at the final path replaced.
    m->publish();
}

}  // namespace fjord::io
