#include "ensemble/collect.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/atomic_file.hpp"
#include "io/result_digest.hpp"

namespace fjord::ensemble {
namespace {

namespace fs = std::filesystem;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Attempts {
    std::optional<int> last_exit;
    double wall_s = nan;
};

// <name>.attempts.tsv: "fresh|resume<TAB>status<TAB>wall_s" per attempt.
Attempts read_attempts(const fs::path& file) {
    Attempts a;
    std::ifstream in(file);
    std::string kind;
    int status = 0;
    double wall = 0;
    while (in >> kind >> status >> wall) {
        if (kind == "fresh" || std::isnan(a.wall_s)) a.wall_s = 0;
        a.wall_s += wall;
        a.last_exit = status;
    }
    return a;
}

// Prescribed calving events (melange.calving_events) that began by end_s,
// from the resolved scenario a mélange-only result records.
double prescribed_events(const std::string& scenario_toml, double end_s) {
    try {
        const toml::table t = toml::parse(scenario_toml);
        const auto* events = t["melange"]["calving_events"].as_array();
        if (!events) return 0;
        double n = 0;
        for (const toml::node& e : *events)
            if (const auto* table = e.as_table())
                if ((*table)["start_s"].value_or(0.0) <= end_s) ++n;
        return n;
    } catch (const toml::parse_error&) {
        return nan;
    }
}

// A swept value as plain text: a TOML string's content, other values as written.
std::string plain(const std::string& toml_value) {
    if (toml_value.empty() || toml_value.front() != '"') return toml_value;
    try {
        std::string doc = "v = ";
        doc += toml_value;
        const toml::table t = toml::parse(doc);
        return std::string(t["v"].value_or(std::string_view(toml_value)));
    } catch (const toml::parse_error&) {
        return toml_value;
    }
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (const char ch : s) {
        if (ch == '"') out += '"';
        out += ch;
    }
    out += '"';
    return out;
}

std::string real_text(double x) {
    if (std::isnan(x)) return "";
    std::ostringstream s;
    s << std::setprecision(10) << x;
    return s.str();
}

// The force averaged: the interval means (/series/mean_buttressing_force_N_m,
// each the time mean over the DEM steps since the previous row, so their
// mean over a window is its exact time mean whatever the row spacing) where
// the result has them, else the instantaneous rows; over the sweep's window
// (sweep.average_from_s) or the last half of the run.
BlockMean force_mean(const io::ResultDigest& d, const std::optional<double>& average_from_s) {
    const std::vector<double>& f = d.mean_buttressing_force_N_m.empty() ? d.buttressing_force_N_m : d.mean_buttressing_force_N_m;
    if (average_from_s) return window_block_mean(d.series_time_s, f, *average_from_s);
    return last_half_block_mean(d.series_time_s, f);
}

SummaryRow summarise_member(const Member& m, const fs::path& dir, const std::optional<double>& average_from_s) {
    SummaryRow r;
    r.member = &m;
    r.force = last_half_block_mean({}, {});
    r.final_bond_count = r.calving_events = r.simulated_time_s = nan;
    const Attempts attempts = read_attempts(attempts_path(dir, m));
    r.last_exit_status = attempts.last_exit;
    r.wall_time_s = attempts.wall_s;
    const fs::path result = result_path(dir, m);
    const fs::path partial = partial_path_of(result);
    if (fs::exists(result)) {
        const io::ResultDigest d = io::read_result_digest(result);
        if (!d.complete)
            throw InputError(result.string() + " has /config complete = 0: not a result fjord run published; move it away");
        r.status = MemberStatus::complete;
        r.force = force_mean(d, average_from_s);
        if (d.final_bond_count) r.final_bond_count = static_cast<double>(*d.final_bond_count);
        r.simulated_time_s = d.end_time_s;
        r.calving_events = d.event_rows ? static_cast<double>(*d.event_rows) : prescribed_events(d.scenario_toml, d.end_time_s);
        return r;
    }
    if (attempts.last_exit && *attempts.last_exit != 0 && *attempts.last_exit != 75)
        r.status = MemberStatus::failed;
    else if (fs::exists(partial) || fs::exists(checkpoint_path_of(result)))
        r.status = MemberStatus::incomplete;
    if (fs::exists(partial)) {
        try {  // how far it got; a .partial being written may be unreadable for a moment
            r.simulated_time_s = io::read_result_digest(partial).end_time_s;
        } catch (const std::exception&) {
        }
    }
    return r;
}

}  // namespace

const char* status_name(MemberStatus s) {
    switch (s) {
        case MemberStatus::complete:
            return "complete";
        case MemberStatus::incomplete:
            return "incomplete";
        case MemberStatus::missing:
            return "missing";
        case MemberStatus::failed:
            return "failed";
    }
    return "?";
}

std::size_t Summary::count(MemberStatus s) const {
    std::size_t n = 0;
    for (const SummaryRow& r : rows) n += r.status == s;
    return n;
}

Summary summarise(const fs::path& dir) {
    Summary s;
    s.list = read_members_tsv(dir / "members.tsv");
    for (const Member& m : s.list.members) s.rows.push_back(summarise_member(m, dir, s.list.average_from_s));
    return s;
}

std::string Summary::csv() const {
    // Built with += (GCC 12 warns falsely on std::string("literal") + std::string).
    std::string out = "index,member";
    const auto cell = [&out](const std::string& text) {
        out += ',';
        out += text;
    };
    for (const SweptKey& k : list.keys) cell(csv_field(k.key));
    out += ",seed,status,last_exit_status,buttressing_force_mean_N_m,buttressing_force_stderr_N_m,force_blocks,"
           "block_length_s,force_window_start_s,force_trend_N_m,force_trend_stderr_N_m,steady_state,final_bond_count,"
           "calving_events,simulated_time_s,wall_time_s,force_outlier_g,force_outlier_g_critical\n";
    for (const SummaryRow& r : rows) {
        const Member& m = *r.member;
        out += std::to_string(m.index);
        cell(csv_field(m.name));
        for (const std::string& v : m.values) cell(csv_field(plain(v)));
        cell(std::to_string(m.seed));
        cell(status_name(r.status));
        cell(r.last_exit_status ? std::to_string(*r.last_exit_status) : std::string());
        cell(real_text(r.force.mean));
        cell(real_text(r.force.standard_error));
        cell(std::to_string(r.force.blocks));
        cell(real_text(r.force.block_length_s));
        cell(real_text(r.status == MemberStatus::complete ? r.force.window_start_s : nan));
        cell(real_text(r.force.trend));
        cell(real_text(r.force.trend_standard_error));
        cell(r.status == MemberStatus::complete ? (r.force.steady() ? "1" : "0") : "");
        cell(real_text(r.final_bond_count));
        cell(real_text(r.calving_events));
        cell(real_text(r.simulated_time_s));
        cell(real_text(r.wall_time_s));
        cell(real_text(r.force.outlier_g));
        cell(real_text(r.force.outlier_g_critical));
        out += '\n';
    }
    return out;
}

std::string Summary::text() const {
    std::ostringstream out;
    std::size_t width = 6;
    for (const SummaryRow& r : rows) width = std::max(width, r.member->name.size());
    out << std::left << std::setw(static_cast<int>(width)) << "member" << "  " << std::setw(10) << "status"
        << "  force mean +- stderr [N/m]   bonds  events  simulated [s]  wall [s]\n";
    for (const SummaryRow& r : rows) {
        out << std::left << std::setw(static_cast<int>(width)) << r.member->name << "  " << std::setw(10)
            << status_name(r.status) << "  ";
        std::ostringstream f;
        if (!std::isnan(r.force.mean)) f << std::setprecision(4) << r.force.mean << " +- " << r.force.standard_error;
        out << std::setw(27) << f.str() << "  " << std::right << std::setw(5) << real_text(r.final_bond_count) << "  "
            << std::setw(6) << real_text(r.calving_events) << "  " << std::setw(13) << real_text(r.simulated_time_s)
            << "  " << std::setw(8) << real_text(std::round(r.wall_time_s * 10) / 10) << "\n";
    }
    out << rows.size() << " members: " << count(MemberStatus::complete) << " complete, "
        << count(MemberStatus::incomplete) << " incomplete, " << count(MemberStatus::missing) << " missing, "
        << count(MemberStatus::failed) << " failed\n";
    return out.str();
}

void write_summary(const Summary& s, const fs::path& dir) {
    using Kind = io::TableColumn::Kind;
    std::vector<io::TableColumn> cols;
    const auto reals = [&](std::string name, std::string units, std::string description, auto get) {
        io::TableColumn c{std::move(name), std::move(units), std::move(description), {}, {}, {}, Kind::real};
        for (const SummaryRow& r : s.rows) c.reals.push_back(get(r));
        cols.push_back(std::move(c));
    };
    const auto texts = [&](std::string name, std::string description, auto get) {
        io::TableColumn c{std::move(name), "text", std::move(description), {}, {}, {}, Kind::text};
        for (const SummaryRow& r : s.rows) c.texts.push_back(get(r));
        cols.push_back(std::move(c));
    };
    io::TableColumn index{"index", "1", "member index (the job-array task id)", {}, {}, {}, Kind::count};
    io::TableColumn seed{"seed", "1", "run.seed of the member", {}, {}, {}, Kind::count};
    for (const SummaryRow& r : s.rows) {
        index.counts.push_back(r.member->index);
        seed.counts.push_back(r.member->seed);
    }
    cols.push_back(std::move(index));
    texts("member", "member name (its files are <member>.h5, .log, .attempts.tsv)", [](const SummaryRow& r) { return r.member->name; });
    for (std::size_t k = 0; k < s.list.keys.size(); ++k) {
        const SweptKey& key = s.list.keys[k];
        std::string what = "swept scenario key ";
        what += key.key;
        std::string name = "swept/";
        name += key.key;
        if (key.numeric)
            reals(name, key.units, what, [k](const SummaryRow& r) { return std::stod(r.member->values[k]); });
        else
            texts(name, what + " (its TOML value)", [k](const SummaryRow& r) { return plain(r.member->values[k]); });
    }
    cols.push_back(std::move(seed));
    texts("status", "complete, incomplete (a .partial or checkpoint), missing, or failed", [](const SummaryRow& r) {
        return std::string(status_name(r.status));
    });
    reals("last_exit_status", "1", "exit status of the member's last attempt (NaN: none recorded)",
          [](const SummaryRow& r) { return r.last_exit_status ? double(*r.last_exit_status) : nan; });
    reals("buttressing_force_mean_N_m", "N/m",
          "time mean of the buttressing force over the window (/series/mean_buttressing_force_N_m, the interval "
          "means, else /series/buttressing_force_N_m) from sweep.average_from_s, or over the last half of the run",
          [](const SummaryRow& r) { return r.force.mean; });
    reals("buttressing_force_stderr_N_m", "N/m",
          "standard error of that mean from block averages (ensemble/block_mean.hpp)",
          [](const SummaryRow& r) { return r.force.standard_error; });
    reals("force_blocks", "1", "number of blocks of the standard error (0: too few rows)",
          [](const SummaryRow& r) { return double(r.force.blocks); });
    reals("block_length_s", "s", "time one block spans", [](const SummaryRow& r) { return r.force.block_length_s; });
    reals("force_window_start_s", "s", "start of the averaging window (sweep.average_from_s, else half-way through the series)",
          [](const SummaryRow& r) { return r.status == MemberStatus::complete ? r.force.window_start_s : nan; });
    reals("force_trend_N_m", "N/m", "change across the window of the line fitted to the block means (NaN below 3 blocks)",
          [](const SummaryRow& r) { return r.force.trend; });
    reals("force_trend_stderr_N_m", "N/m", "standard error of that trend",
          [](const SummaryRow& r) { return r.force.trend_standard_error; });
    reals("steady_state", "1",
          "1 when the trend is within twice its standard error (no detectable drift) and no block mean is an "
          "outlier by Grubbs' test at 5 % (ensemble/block_mean.hpp), 0 when not, NaN for members not complete",
          [](const SummaryRow& r) { return r.status == MemberStatus::complete ? (r.force.steady() ? 1.0 : 0.0) : nan; });
    reals("final_bond_count", "1", "sea-ice bonds at the end (last /series/bond_count)",
          [](const SummaryRow& r) { return r.final_bond_count; });
    reals("calving_events", "1", "calving events: /events rows, or the prescribed events begun (mélange runs)",
          [](const SummaryRow& r) { return r.calving_events; });
    reals("simulated_time_s", "s", "simulated time reached (the latest /series or /glacier time)",
          [](const SummaryRow& r) { return r.simulated_time_s; });
    reals("wall_time_s", "s", "wall time of the attempts since the member's last fresh start",
          [](const SummaryRow& r) { return r.wall_time_s; });
    reals("force_outlier_g", "1",
          "Grubbs' G of the block means: the largest distance of one from their mean, in their standard deviations "
          "(NaN below 3 blocks)",
          [](const SummaryRow& r) { return r.force.outlier_g; });
    reals("force_outlier_g_critical", "1", "the 5 % critical value of G for that many blocks",
          [](const SummaryRow& r) { return r.force.outlier_g_critical; });
    io::write_file_atomically(dir / "summary.csv", s.csv(), "sweep summary");
    std::string title = "fjord sweep summary of ";
    title += (dir / "members.tsv").string();
    io::write_table_file(dir / "summary.h5", cols, title);
}

}  // namespace fjord::ensemble
