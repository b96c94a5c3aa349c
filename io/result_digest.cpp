#include "io/result_digest.hpp"

#include <unistd.h>

#include <algorithm>
#include <span>

#include "fjord/error.hpp"
#include "io/group_writers.hpp"
#include "io/h5.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;

std::vector<double> doubles_if(hid_t file, const std::string& path) {
    if (!h5::link_exists(file, path)) return {};
    return h5::read_doubles(h5::open_dataset(file, path).id());
}

bool has_group(hid_t file, const std::string& group) { return h5::link_exists(file, group); }

}  // namespace

std::vector<std::vector<double>> read_result_columns(const fs::path& result, const std::vector<std::string>& datasets) {
    if (!h5::is_hdf5_file(result))
        throw InputError(result.string() + ": no such file, or not an HDF5 file (a fjord result file?)");
    const h5::File f = h5::open_file_read_only(result);
    std::vector<std::vector<double>> out;
    for (const std::string& d : datasets) {
        if (!h5::link_exists(f.id(), d)) throw InputError(result.string() + " has no dataset " + d);
        out.push_back(h5::read_doubles(h5::open_dataset(f.id(), d).id()));
    }
    return out;
}

std::vector<std::vector<double>> read_snapshot_columns(const fs::path& result, std::size_t index,
                                                       const std::vector<std::string>& names) {
    std::vector<std::string> datasets;
    for (const std::string& n : names) datasets.push_back("/snapshots/" + detail::snapshot_name(index) + "/" + n);
    return read_result_columns(result, datasets);
}

ResultDigest read_result_digest(const fs::path& result) {
    if (!h5::is_hdf5_file(result))
        throw InputError(result.string() + ": no such file, or not an HDF5 file (a fjord result file?)");
    const h5::File f = h5::open_file_read_only(result);
    if (!h5::link_exists(f.id(), "config") || !h5::link_exists(f.id(), "config/scenario_toml"))
        throw InputError(result.string() + " is not a fjord result file: it has no /config/scenario_toml");
    ResultDigest d;
    {
        const h5::Group config = h5::open_group(f.id(), "config");
        d.complete = h5::attribute_exists(config.id(), "complete") && h5::read_uint64_attribute(config.id(), "complete") == 1;
        if (h5::attribute_exists(config.id(), "status")) d.status = h5::read_string_attribute(config.id(), "status");
        d.scenario_toml = h5::read_string(h5::open_dataset(config.id(), "scenario_toml").id());
    }
    if (has_group(f.id(), "series")) {
        d.series_time_s = doubles_if(f.id(), "series/time_s");
        d.buttressing_force_N_m = doubles_if(f.id(), "series/buttressing_force_N_m");
        if (d.buttressing_force_N_m.size() != d.series_time_s.size())
            throw InputError(result.string() + ": /series/time_s and /series/buttressing_force_N_m differ in length");
        if (h5::link_exists(f.id(), "series/mean_buttressing_force_N_m")) {
            d.mean_buttressing_force_N_m = doubles_if(f.id(), "series/mean_buttressing_force_N_m");
            if (d.mean_buttressing_force_N_m.size() != d.series_time_s.size())
                throw InputError(result.string() + ": /series/time_s and /series/mean_buttressing_force_N_m differ in length");
        }
        if (h5::link_exists(f.id(), "series/bond_count")) {
            const std::vector<std::uint64_t> bonds = h5::read_uint64s(h5::open_dataset(f.id(), "series/bond_count").id());
            if (!bonds.empty()) d.final_bond_count = bonds.back();
        }
        if (!d.series_time_s.empty()) d.end_time_s = d.series_time_s.back();
    }
    if (has_group(f.id(), "glacier")) {
        const std::vector<double> t = doubles_if(f.id(), "glacier/time_s");
        if (!t.empty()) d.end_time_s = std::max(d.end_time_s, t.back());
    }
    if (h5::link_exists(f.id(), "events") && h5::link_exists(f.id(), "events/time_s"))
        d.event_rows = h5::shape(h5::open_dataset(f.id(), "events/time_s").id()).at(0);
    return d;
}

void write_table_file(const fs::path& path, const std::vector<TableColumn>& columns, const std::string& title) {
    fs::path temporary = path;
    temporary += std::string(".tmp-") + std::to_string(::getpid());
    std::error_code ignored;
    fs::remove(temporary, ignored);
    try {
        h5::File file = h5::create_file(temporary);
        h5::set_attribute(file.id(), "title", title);
        for (const TableColumn& c : columns) {
            hid_t loc = file.id();
            h5::Group group;
            std::string name = c.name;
            if (const auto slash = name.find('/'); slash != std::string::npos) {
                const std::string g = name.substr(0, slash);
                group = h5::link_exists(file.id(), g) ? h5::open_group(file.id(), g) : h5::create_group(file.id(), g);
                loc = group.id();
                name = name.substr(slash + 1);
            }
            h5::Dataset d;
            switch (c.kind) {
                case TableColumn::Kind::real:
                    d = h5::write_array(loc, name, std::span<const double>(c.reals));
                    break;
                case TableColumn::Kind::count:
                    d = h5::write_array(loc, name, std::span<const std::uint64_t>(c.counts));
                    break;
                case TableColumn::Kind::text:
                    d = h5::create_extendible_1d(loc, name, std::max<hsize_t>(1, c.texts.size()), h5::ElementType::text);
                    h5::append(d, std::span<const std::string>(c.texts));
                    break;
            }
            h5::describe(d.id(), c.units, c.description);
        }
        file.close();
        fs::rename(temporary, path);
    } catch (...) {
        fs::remove(temporary, ignored);
        throw;
    }
}

}  // namespace fjord::io
