// /glacier (the glacier model's state, one row per output interval) and
// /events (one row per calving event), each on its own time dimension.
#include <array>

#include "io/columns.hpp"
#include "io/group_writers.hpp"
#include "io/netcdf.hpp"

namespace fjord::io::detail {
namespace {

template <class Row>
using Column = h5::Column<Row, double>;

constexpr std::array<Column<GlacierRow>, 11> glacier_columns{{
    {"H_m", "m", "mean thickness of the grounded glacier", &GlacierRow::H_m},
    {"L_m", "m", "grounding-line position from the ice divide", &GlacierRow::L_m},
    {"front_x_m", "m", "calving-front position from the ice divide, L + extension", &GlacierRow::front_x_m},
    {"extension_m", "m", "length of the floating extension in front of the grounding line", &GlacierRow::extension_m},
    {"theta", "1", "buttressing factor of the grounding-line flux", &GlacierRow::theta},
    {"F_filtered_N_m", "N/m", "filtered melange force per unit terminus width, as it enters theta",
     &GlacierRow::F_filtered_N_m},
    {"u_g_m_s", "m/s", "ice speed at the grounding line, Q_g / h_g", &GlacierRow::u_g_m_s},
    {"F_melange_N_m", "N/m", "melange force before filtering (the stand-in's F_m)", &GlacierRow::F_melange_N_m},
    {"critical_force_N_m", "N/m", "force that holds a detached iceberg against rotation, F_crit",
     &GlacierRow::critical_force_N_m},
    {"sea_ice_thickness_m", "m", "sea-ice thickness forcing", &GlacierRow::sea_ice_thickness_m},
    {"frontal_melt_m_per_day", "m/day", "frontal melt rate", &GlacierRow::frontal_melt_m_per_day},
}};

constexpr std::array<Column<EventRow>, 9> event_columns{{
    {"width_m", "m", "across-fjord width of the calved iceberg, f_w W_t", &EventRow::width_m},
    {"length_m", "m", "along-flow size of the calved iceberg, l_b = E h_g", &EventRow::length_m},
    {"thickness_m", "m", "thickness of the calved iceberg, h_g", &EventRow::thickness_m},
    {"force_before_N_m", "N/m", "DEM buttressing force just before the event (NaN without the DEM)",
     &EventRow::force_before_N_m},
    {"bonds_before", "1", "intact sea-ice bonds just before the event (NaN without the DEM)", &EventRow::bonds_before},
    {"force_after_1h_N_m", "N/m", "DEM buttressing force one hour after the event (NaN if the run ended before)",
     &EventRow::force_after_1h_N_m},
    {"bonds_after_1h", "1", "intact sea-ice bonds one hour after the event (NaN if the run ended before)",
     &EventRow::bonds_after_1h},
    {"icebergs_inserted", "1", "iceberg elements the calved block became in the DEM (NaN without the DEM)",
     &EventRow::icebergs_inserted},
    {"volume_inserted_m3", "m^3", "ice volume of those elements (pi/4 of the block's: disks in a row)",
     &EventRow::volume_inserted_m3},
}};

// The reason is stored as its code (the description lists them).
struct CouplingColumns {
    double dt_c_s, reason, melange_model, melange_force_N_m, front_offset_m;
};
constexpr std::array<Column<CouplingColumns>, 5> coupling_columns{{
    {"dt_c_s", "s", "exchange interval that ended at this time", &CouplingColumns::dt_c_s},
    {"dt_c_reason", "1",
     "why the interval was that long: 0 quiescent (doubling up to coupling.dt_max_s), 1 the melange moved fast, "
     "2 within coupling.after_event_s of an event, 3 ended early at a calving event",
     &CouplingColumns::reason},
    {"melange_model", "1", "the melange model over the interval: 0 dem, 1 surrogate (coupling.surrogate_phases)",
     &CouplingColumns::melange_model},
    {"melange_force_N_m", "N/m",
     "force handed to the glacier over the interval: the DEM's time mean, or the surrogate's at its end",
     &CouplingColumns::melange_force_N_m},
    {"front_offset_m", "m", "DEM terminus line minus glacier front at the interval's end (the next piece takes it up)",
     &CouplingColumns::front_offset_m},
}};

// One group of rows on a time dimension: the glacier's state or its events.
template <class Row, std::size_t N>
struct RowGroup {
    h5::Group group;
    nc::TimeAxis time;
    std::array<h5::Dataset, N> columns;

    RowGroup(hid_t file, const char* name, const char* time_description, bool years,
             const std::array<Column<Row>, N>& table)
        : group(h5::create_group(file, name)), time(group.id(), h5::column_chunk, time_description, years) {
        columns = h5::create_columns(group.id(), table, time);
    }
    RowGroup(h5::Group existing, const std::array<Column<Row>, N>& table)
        : group(std::move(existing)), time(nc::TimeAxis::reopen(group.id())), columns(h5::open_columns(group.id(), table)) {}
    void append(const Row& row, const std::array<Column<Row>, N>& table) {
        time.append(row.time_s);
        h5::append_columns(columns, table, row);
    }
};

}  // namespace

struct GlacierGroup::Open : RowGroup<GlacierRow, glacier_columns.size()> {
    Open(hid_t file, bool reopen, bool years)
        : RowGroup(reopen ? RowGroup(h5::open_group(file, "glacier"), glacier_columns)
                          : RowGroup(file, "glacier", "simulated time since the start of the run", years,
                                     glacier_columns)) {}
};

GlacierGroup::GlacierGroup(hid_t file, bool reopen, bool years) : m(std::make_unique<Open>(file, reopen, years)) {}
GlacierGroup::~GlacierGroup() = default;
void GlacierGroup::append(const GlacierRow& row) { open_or_throw(m, "/glacier").append(row, glacier_columns); }
void GlacierGroup::close() { m.reset(); }

struct CouplingGroup::Open {
    h5::Group group;
    nc::TimeAxis time;
    std::array<h5::Dataset, coupling_columns.size()> columns;
    explicit Open(hid_t file)
        : group(h5::create_group(file, "coupling")),
          time(group.id(), h5::column_chunk, "end of each exchange interval of the coupled run", false) {
        columns = h5::create_columns(group.id(), coupling_columns, time);
    }
    explicit Open(h5::Group existing)
        : group(std::move(existing)),
          time(nc::TimeAxis::reopen(group.id())),
          columns(h5::open_columns(group.id(), coupling_columns)) {}
};

CouplingGroup::CouplingGroup(hid_t file, bool reopen)
    : m(reopen ? std::make_unique<Open>(h5::open_group(file, "coupling")) : std::make_unique<Open>(file)) {}
CouplingGroup::~CouplingGroup() = default;
void CouplingGroup::append(const CouplingRow& row) {
    Open& o = open_or_throw(m, "/coupling");
    o.time.append(row.time_s);
    h5::append_columns(o.columns, coupling_columns,
                       CouplingColumns{row.dt_c_s, static_cast<double>(row.reason), row.melange_model,
                                       row.melange_force_N_m, row.front_offset_m});
}
void CouplingGroup::close() { m.reset(); }

// Events are indexed by their time, like every other group: xarray's
// ds.sel(time=...) then works on events and glacier rows alike.
struct EventGroup::Open : RowGroup<EventRow, event_columns.size()> {
    Open(hid_t file, bool reopen, bool years)
        : RowGroup(reopen ? RowGroup(h5::open_group(file, "events"), event_columns)
                          : RowGroup(file, "events", "time of the calving event", years, event_columns)) {}
};

EventGroup::EventGroup(hid_t file, bool reopen, bool years) : m(std::make_unique<Open>(file, reopen, years)) {}
EventGroup::~EventGroup() = default;
void EventGroup::append(const EventRow& row) { open_or_throw(m, "/events").append(row, event_columns); }
void EventGroup::close() { m.reset(); }

}  // namespace fjord::io::detail
