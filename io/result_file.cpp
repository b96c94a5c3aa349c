// ResultFile: the file, /config, the run log, the group writers it owns, and
// publishing (result_file.hpp). The groups themselves are written in
// series_groups.cpp, snapshot_group.cpp and glacier_groups.cpp.
#include "io/result_file.hpp"

#include <optional>
#include <stdexcept>
#include <utility>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/atomic_file.hpp"
#include "io/element_fields.hpp"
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
    // The log of a resumed run's file.
    RunLog(hid_t config, hsize_t existing_lines)
        : line(h5::open_dataset(config, "line")), text(h5::open_dataset(config, "run_log")), lines(existing_lines) {}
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
    bool reopen = false;  // a resumed run: the writers open the groups the file holds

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

namespace {

// The first difference between a resumed file and the checkpoint, or "".
std::string resume_mismatch(hid_t file, hid_t config_group, const ConfigRecord& config, const OutputPosition& at) {
    if (h5::read_string(h5::open_dataset(config_group, "scenario_toml").id()) != config.scenario_toml)
        return "it holds another scenario than the checkpoint";
    if (h5::read_string_attribute(config_group, "version") != config.version)
        return "it was written by fjord " + h5::read_string_attribute(config_group, "version") +
               ", the checkpoint by fjord " + config.version;
    for (const auto& [path, rows] : at.lengths) {
        if (!h5::link_exists(file, path)) return "it has no " + path;
        const hsize_t have = h5::shape(h5::open_dataset(file, path).id()).at(0);
        if (have < rows)
            return "it holds " + std::to_string(have) + " rows of " + path + ", the checkpoint " + std::to_string(rows);
    }
    return "";
}

}  // namespace

ResultFile::ResultFile(const fs::path& path, const ConfigRecord& config, const OutputPosition& at)
    : m(std::make_unique<Impl>()) {
    m->final_path = path;
    m->reopen = true;
    const fs::path partial = fjord::partial_path_of(path);
    const auto refuse = [&](const std::string& why) {
        throw InputError("cannot resume into " + partial.string() + ": " + why);
    };
    if (!fs::exists(partial))
        refuse(fs::exists(path) ? "it does not exist, and " + path.string() + " is a finished result"
                                : "it does not exist (the checkpoint's result file was moved or removed)");
    try {
        m->file = h5::open_file_read_write(partial);
    } catch (const std::runtime_error& e) {
        refuse(std::string("it cannot be opened for writing (another run writing it, or damaged): ") + e.what());
    }
    try {
        if (!h5::link_exists(m->file.id(), "config")) refuse("it is not a fjord result file (no /config)");
        m->config = h5::open_group(m->file.id(), "config");
        if (const std::string why = resume_mismatch(m->file.id(), m->config.id(), config, at); !why.empty())
            refuse(why);
    } catch (const std::runtime_error& e) {
        if (dynamic_cast<const InputError*>(&e)) throw;
        refuse(std::string("it cannot be read: ") + e.what());
    }
    std::uint64_t log_lines = 0;
    for (const auto& [dataset, rows] : at.lengths) {
        h5::set_length(h5::open_dataset(m->file.id(), dataset), rows);
        if (dataset == "/config/run_log") log_lines = rows;
    }
    h5::set_attribute(m->config.id(), "status", "running");
    m->log = std::make_unique<RunLog>(m->config.id(), log_lines);
}

OutputPosition ResultFile::position() const {
    OutputPosition p;
    for (const auto& [path, rows] : h5::extendible_lengths(m->file.id())) p.lengths.emplace_back(path, rows);
    return p;
}

// Without finish() the handles close here and the file stays "<path>.partial".
ResultFile::~ResultFile() = default;

SeriesWriter& ResultFile::series() { return writer(m->series, "series()", m->finished, true, m->file.id(), m->reopen); }

ProfileWriter& ResultFile::profiles(std::vector<double> x_m) {
    if (!m->profiles) m->profile_x_m = x_m;
    return writer(m->profiles, "profiles()", m->finished, x_m == m->profile_x_m, m->file.id(), m->reopen, std::move(x_m));
}

SnapshotWriter& ResultFile::snapshots() { return writer(m->snapshots, "snapshots()", m->finished, true, m->file.id(), m->reopen); }

GlacierWriter& ResultFile::glacier(bool years) {
    if (!m->glacier) m->glacier_years = years;
    return writer(m->glacier, "glacier()", m->finished, years == m->glacier_years, m->file.id(), m->reopen, years);
}

EventWriter& ResultFile::events(bool years) {
    if (!m->events) m->events_years = years;
    return writer(m->events, "events()", m->finished, years == m->events_years, m->file.id(), m->reopen, years);
}

CouplingWriter& ResultFile::coupling() { return writer(m->coupling, "coupling()", m->finished, true, m->file.id(), m->reopen); }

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

void ResultFile::write_blow_up(double time_s, const melange::Elements& e, const std::string& reason) {
    if (m->finished) return;
    const h5::Group group = h5::create_group(m->file.id(), "blow_up");
    h5::set_attribute(group.id(), "time_s", time_s);
    h5::set_attribute(group.id(), "reason", reason);
    for (const auto& field : element_fields)
        h5::describe(h5::write_array(group.id(), field.name, std::span<const double>(e.*field.member)).id(), field.units,
                     field.description);
    h5::describe(h5::write_array(group.id(), "id", std::span<const ElementId>(e.id.data(), e.id.size())).id(), "1",
                 "element id");
    std::vector<std::uint8_t> kind(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) kind[k] = static_cast<std::uint8_t>(e.kind[k]);
    nc::describe_kind(h5::write_array(group.id(), "kind", std::span<const std::uint8_t>(kind)).id());
    h5::flush(m->file);
}

void ResultFile::suspend(const std::string& note) {
    if (m->finished) return;
    h5::set_attribute(m->config.id(), "status", "stopped: " + note);
    m->log->append("stopped: " + note);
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
