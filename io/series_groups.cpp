// /series (the mélange's diagnostics, one row per series interval) and
// /profiles (width-averaged velocity along the fjord, time x bin).
#include <algorithm>
#include <array>

#include "io/columns.hpp"
#include "io/group_writers.hpp"
#include "io/netcdf.hpp"

namespace fjord::io::detail {
namespace {

template <class T>
using SeriesColumn = h5::Column<SeriesRow, T>;

constexpr std::array<SeriesColumn<double>, 12> series_columns{{
    {"buttressing_force_N_m", "N/m", "along-fjord force per unit terminus width exerted by the melange on the glacier",
     &SeriesRow::buttressing_force_N_m},
    {"mean_buttressing_force_N_m", "N/m",
     "buttressing force per unit terminus width, time mean over the DEM steps since the previous row",
     &SeriesRow::mean_buttressing_force_N_m},
    {"kinetic_energy_J", "J", "total kinetic energy of the melange elements", &SeriesRow::kinetic_energy_J},
    {"packing_fraction", "1", "fraction of the fjord area covered by ice", &SeriesRow::packing_fraction},
    {"terminus_x_m", "m", "along-fjord position of the glacier terminus", &SeriesRow::terminus_x_m},
    {"max_speed_m_s", "m/s", "largest element speed", &SeriesRow::max_speed_m_s},
    {"sea_ice_thickness_m", "m", "thickness of the sea ice that bonds the elements", &SeriesRow::sea_ice_thickness_m},
    {"dt_s", "s", "DEM time step in use", &SeriesRow::dt_s},
    {"dt_limit_s", "s", "stable DEM time step at its last derivation (dt_safety included)", &SeriesRow::dt_limit_s},
    {"volume_exported_m3", "m^3", "cumulative ice volume of the icebergs that left through the fjord mouth",
     &SeriesRow::volume_exported_m3},
    {"time_scale", "1",
     "quasi-static time scale S: the slow forcing ran S times faster than the DEM's dynamics (melange.time_scale.*); "
     "times are physical, the velocities and kinetic energy those of the scaled scene",
     &SeriesRow::time_scale},
    {"inertial_number", "1",
     "inertial number of the melange at the time-scale controller's last evaluation (NaN: not evaluated)",
     &SeriesRow::inertial_number},
}};

// Counts are stored as uint64: a double would round them past 2^53 and read as a measurement.
constexpr std::array<SeriesColumn<std::uint64_t>, 8> series_count_columns{{
    {"dt_limit_element_id", "1", "id of the element whose interactions set the stable step (2^64-1: none)",
     &SeriesRow::dt_limit_element_id},
    {"dt_limit_partner_id", "1",
     "id of the partner of that element's strongest contact or bond (2^64-1: none)", &SeriesRow::dt_limit_partner_id},
    {"bond_count", "1", "number of intact sea-ice bonds", &SeriesRow::bond_count},
    {"bonds_broken_tension", "1", "cumulative number of bonds broken in tension since the start of the run",
     &SeriesRow::bonds_broken_tension},
    {"bonds_broken_compression", "1", "cumulative number of bonds broken in compression since the start of the run",
     &SeriesRow::bonds_broken_compression},
    {"bonds_broken_shear", "1", "cumulative number of bonds broken in shear since the start of the run",
     &SeriesRow::bonds_broken_shear},
    {"bonds_formed", "1", "cumulative number of bonds formed by refreezing since the start of the run",
     &SeriesRow::bonds_formed},
    {"icebergs_exported", "1", "cumulative number of icebergs that left through the fjord mouth (melange.outflow.*)",
     &SeriesRow::icebergs_exported},
}};

constexpr hsize_t profile_chunk_values = 8192;  // 64 KiB chunks whatever the bin count

}  // namespace

struct SeriesGroup::Open {
    h5::Group group;
    nc::TimeAxis time;
    std::array<h5::Dataset, series_columns.size()> values;
    std::array<h5::Dataset, series_count_columns.size()> counts;

    explicit Open(hid_t file)
        : group(h5::create_group(file, "series")),
          time(group.id(), h5::column_chunk, "simulated time since the start of the run") {
        values = h5::create_columns(group.id(), series_columns, time);
        counts = h5::create_columns(group.id(), series_count_columns, time, h5::ElementType::uint64);
    }
    explicit Open(h5::Group existing)
        : group(std::move(existing)),
          time(nc::TimeAxis::reopen(group.id())),
          values(h5::open_columns(group.id(), series_columns)),
          counts(h5::open_columns(group.id(), series_count_columns)) {}
};

SeriesGroup::SeriesGroup(hid_t file, bool reopen)
    : m(reopen ? std::make_unique<Open>(h5::open_group(file, "series")) : std::make_unique<Open>(file)) {}
SeriesGroup::~SeriesGroup() = default;

void SeriesGroup::append(const SeriesRow& row) {
    Open& open = open_or_throw(m, "/series");
    open.time.append(row.time_s);
    h5::append_columns(open.values, series_columns, row);
    h5::append_columns(open.counts, series_count_columns, row);
}

void SeriesGroup::close() { m.reset(); }

struct ProfileGroup::Open {
    h5::Group group;
    nc::TimeAxis time;
    h5::Dataset vx;
    std::size_t bins;

    Open(hid_t file, std::span<const double> x_m)
        : group(h5::create_group(file, "profiles")),
          time(group.id(), h5::column_chunk, "time of each profile row"),
          bins(x_m.size()) {
        // The bin centres twice, like time and time_s (nc::TimeAxis): x is the
        // dimension, x_m the dataset scripts read.
        const h5::Dataset x = h5::write_array(group.id(), "x", x_m);
        nc::make_coordinate(x);
        h5::describe(x.id(), "m", "centre of each along-fjord profile bin");
        const h5::Dataset named = h5::write_array(group.id(), "x_m", x_m);
        h5::describe(named.id(), "m", "centre of each along-fjord profile bin");
        nc::attach(named, {x.id()});
        const hsize_t rows = std::max<hsize_t>(1, profile_chunk_values / bins);
        vx = h5::create_extendible_2d(group.id(), "vx_m_s", bins, rows);
        h5::describe(vx.id(), "m/s",
                     "width-averaged along-fjord velocity, time_s x x_m; NaN where a bin holds no element");
        time.attach(vx);
        nc::attach(vx, x.id(), 1);
    }
    Open(h5::Group existing, std::size_t bins)
        : group(std::move(existing)),
          time(nc::TimeAxis::reopen(group.id())),
          vx(h5::open_dataset(group.id(), "vx_m_s")),
          bins(bins) {
        const std::vector<hsize_t> dims = h5::shape(vx.id());
        if (dims.size() != 2 || dims[1] != bins)
            throw std::invalid_argument("ResultFile::profiles: the resumed file's /profiles/vx_m_s is not " +
                                        std::to_string(bins) + " bins wide");
    }
};

ProfileGroup::ProfileGroup(hid_t file, bool reopen, std::vector<double> x_m) {
    if (x_m.empty()) throw std::invalid_argument("ResultFile::profiles: x_m needs at least one bin centre");
    if (reopen)
        m = std::make_unique<Open>(h5::open_group(file, "profiles"), x_m.size());
    else
        m = std::make_unique<Open>(file, x_m);
}
ProfileGroup::~ProfileGroup() = default;

void ProfileGroup::append(double time_s, std::span<const double> vx_m_s) {
    Open& open = open_or_throw(m, "/profiles");
    if (vx_m_s.size() != open.bins)
        throw std::invalid_argument("ProfileWriter::append: " + std::to_string(vx_m_s.size()) + " values for " +
                                    std::to_string(open.bins) + " bins");
    h5::append(open.vx, vx_m_s);
    open.time.append(time_s);
}

void ProfileGroup::close() { m.reset(); }

}  // namespace fjord::io::detail
