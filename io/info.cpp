// describe_result: the text of `fjord info FILE.h5`, for result and state
// files. What the file holds comes first (its kind, every dataset with shape
// and units, the time span of each group), then where it came from
// (version, seed, completeness, summary, run log), the scenario last: it is
// long, and a terminal shows the end of the text.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/group_writers.hpp"
#include "io/h5.hpp"
#include "io/netcdf.hpp"
#include "io/result_file.hpp"

namespace fjord::io {
namespace {

using detail::snapshot_name;

constexpr std::size_t log_lines_shown = 30;  // the end of a long log: where a run stopped

std::string indented(const std::string& text) {
    const std::string body = text.ends_with('\n') ? text.substr(0, text.size() - 1) : text;
    std::string out = "    ";
    for (const char c : body) out += c == '\n' ? std::string("\n    ") : std::string(1, c);
    return out;
}

// H5Lvisit callback: collects the path of every dataset. No exception may cross it.
herr_t collect_dataset(hid_t root, const char* name, const H5L_info_t* info, void* paths) {
    try {
        if (info->type != H5L_TYPE_HARD) return 0;
        h5::Object object(H5Oopen(root, name, H5P_DEFAULT));
        if (!object.is_open()) return -1;
        if (H5Iget_type(object.id()) == H5I_DATASET) static_cast<std::vector<std::string>*>(paths)->push_back(name);
        return 0;
    } catch (...) {
        return -1;
    }
}

// Snapshot groups all hold the same datasets: only the first group's are listed.
bool in_later_snapshot(const std::string& path) {
    return path.starts_with("snapshots/") && path.find('/', 10) != std::string::npos &&
           !path.starts_with("snapshots/" + snapshot_name(0) + "/");
}

std::string shape_text(hid_t dataset) {
    const std::vector<hsize_t> dims = h5::shape(dataset);
    if (dims.empty()) return "scalar";
    std::string text;
    for (const hsize_t d : dims) text += (text.empty() ? "" : " x ") + std::to_string(d);
    return text;
}

// Dimensions without values (netcdf.hpp) are structure, not data: not listed.
void describe_datasets(std::ostream& out, hid_t file) {
    std::vector<std::string> paths;
    h5::check(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &paths), "H5Lvisit");
    const std::size_t later_snapshot_datasets = std::erase_if(paths, in_later_snapshot);
    std::erase_if(paths, [&](const std::string& p) { return nc::is_bare_dimension(h5::open_dataset(file, p).id()); });
    std::size_t width = 0;
    for (const auto& path : paths) width = std::max(width, path.size() + 2);
    out << "datasets (shape, units):\n";
    for (const auto& path : paths) {
        const h5::Dataset dataset = h5::open_dataset(file, path);
        const std::string units =
            h5::attribute_exists(dataset.id(), "units") ? h5::read_string_attribute(dataset.id(), "units") : "?";
        out << "    /" << path << std::string(width - path.size(), ' ') << shape_text(dataset.id()) << "  " << units
            << "\n";
    }
    if (later_snapshot_datasets > 0)
        out << "    (each further /snapshots/NNNNNN group holds the same datasets as /snapshots/" << snapshot_name(0)
            << ")\n";
}

// A span in the unit a reader thinks in: hours for a mélange run, days for a season, years for a glacier.
std::string duration_text(double seconds) {
    constexpr double hour = 3600.0, day = 86400.0, year = 365.0 * day;
    std::ostringstream text;
    if (std::abs(seconds) < 2 * day)
        text << seconds / hour << " h";
    else if (std::abs(seconds) < 2 * year)
        text << seconds / day << " days";
    else
        text << seconds / year << " years";
    return text.str();
}

struct GroupTimes {
    const char* group;
    const char* label;
    const char* noun;
};

constexpr std::array<GroupTimes, 5> group_times{{
    {"series", "series:    ", "rows"},
    {"profiles", "profiles:  ", "rows"},
    {"snapshots", "snapshots: ", "groups"},
    {"glacier", "glacier:   ", "rows"},
    {"events", "events:    ", "events"},
}};

void describe_times(std::ostream& out, hid_t file, const GroupTimes& g) {
    const std::string time_s = std::string(g.group) + "/time_s";
    if (!h5::link_exists(file, g.group) || !h5::link_exists(file, time_s)) return;
    const std::vector<double> t = h5::read_doubles(h5::open_dataset(file, time_s).id());
    out << g.label << t.size() << " " << g.noun;
    if (!t.empty()) out << ", t = " << t.front() << " .. " << t.back() << " s (" << duration_text(t.back()) << ")";
    out << "\n";
}

// State files (state_file.hpp) share this layout's /config; their time and size in one line.
void describe_state(std::ostream& out, hid_t file) {
    const h5::Group state = h5::open_group(file, "state");
    const auto length = [&](const char* dataset) {
        return h5::link_exists(file, dataset) ? h5::shape(h5::open_dataset(file, dataset).id()).at(0) : hsize_t{0};
    };
    out << "state:     ";
    if (h5::attribute_exists(state.id(), "time_s"))
        out << "t = " << h5::read_double_attribute(state.id(), "time_s") << " s, ";
    out << length("state/elements/x_m") << " elements, " << length("state/bonds/i") << " bonds, "
        << length("state/contacts/i") << " neighbour pairs\n";
}

void describe_log(std::ostream& out, hid_t config) {
    if (!h5::link_exists(config, "run_log")) return;
    const h5::Dataset log = h5::open_dataset(config, "run_log");
    const std::size_t lines = h5::shape(log.id()).at(0);
    if (lines == 0) return;
    // Strings are read one by one from the end: the log may be long.
    const std::size_t first = lines > log_lines_shown ? lines - log_lines_shown : 0;
    out << "run log:";
    if (first > 0) out << " (last " << log_lines_shown << " of " << lines << " lines)";
    out << "\n";
    std::string text;
    for (const auto& line : h5::read_strings(log.id(), first, lines - first)) text += line + "\n";
    out << indented(text) << "\n";
}

void describe_config(std::ostream& out, hid_t file) {
    const h5::Group config = h5::open_group(file, "config");
    const bool complete = h5::read_uint64_attribute(config.id(), "complete") == 1;
    out << "version:   " << h5::read_string_attribute(config.id(), "version") << "\n"
        << "seed:      " << h5::read_uint64_attribute(config.id(), "seed") << "\n"
        << "complete:  " << (complete ? "yes" : "no (the run stopped early or is still running)") << "\n";
    // Files written before the status attribute have only "complete".
    if (h5::attribute_exists(config.id(), "status"))
        out << "status:    " << h5::read_string_attribute(config.id(), "status") << "\n";
    if (h5::link_exists(config.id(), "summary"))
        out << "summary:\n" << indented(h5::read_string(h5::open_dataset(config.id(), "summary").id())) << "\n";
    describe_log(out, config.id());
    out << "scenario:\n" << indented(h5::read_string(h5::open_dataset(config.id(), "scenario_toml").id())) << "\n";
}

}  // namespace

void disable_hdf5_exit_cleanup() { H5dont_atexit(); }

ConfigRecord read_config_record(const std::filesystem::path& path) {
    if (!h5::is_hdf5_file(path)) throw InputError(path.string() + ": no such file, or not an HDF5 file");
    const h5::File file = h5::open_file_read_only(path);
    if (!h5::link_exists(file.id(), "config") || !h5::link_exists(file.id(), "config/scenario_toml"))
        throw InputError(path.string() + " is not a fjord result file: it has no /config/scenario_toml");
    const h5::Group config = h5::open_group(file.id(), "config");
    return {h5::read_string(h5::open_dataset(config.id(), "scenario_toml").id()),
            h5::read_uint64_attribute(config.id(), "seed"), h5::read_string_attribute(config.id(), "version")};
}

std::string describe_result(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        const auto partial = fjord::partial_path_of(path);
        throw InputError(
            "no result file " + path.string() +
            (std::filesystem::exists(partial)
                 ? " (only " + partial.string() + ", from a run that is still going or stopped early)"
                 : ""));
    }
    const h5::File file = h5::open_file_read_only(path);
    if (!h5::link_exists(file.id(), "config"))
        throw InputError(path.string() + " is not a fjord result file: it has no /config group");
    const bool state = h5::link_exists(file.id(), "state");
    std::ostringstream out;
    out << (state ? "fjord state " : "fjord result ") << path.string() << "\n";
    describe_datasets(out, file.id());
    if (state) describe_state(out, file.id());
    for (const auto& g : group_times) describe_times(out, file.id(), g);
    describe_config(out, file.id());
    return out.str();
}

}  // namespace fjord::io
