// Glacier result files; layout in glacier_writer.hpp.
#include "coupling/h5/glacier_writer.hpp"

#include <array>

#include "coupling/h5/columns.hpp"
#include "coupling/h5/h5.hpp"

namespace fjord::coupling {
namespace {

template <class Row>
using Column = h5::Column<Row, double>;

constexpr std::array<Column<GlacierRow>, 12> glacier_columns{{
    {"time_s", "s", "simulated time since the start of the run", &GlacierRow::time_s},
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

constexpr std::array<Column<EventRow>, 4> event_columns{{
    {"time_s", "s", "time of the calving event", &EventRow::time_s},
    {"width_m", "m", "across-fjord width of the calved iceberg, f_w W_t", &EventRow::width_m},
    {"length_m", "m", "along-flow size of the calved iceberg, l_b = E h_g", &EventRow::length_m},
    {"thickness_m", "m", "thickness of the calved iceberg, h_g", &EventRow::thickness_m},
}};

template <class Row, std::size_t N>
std::array<h5::Dataset, N> create(hid_t file, const char* group_name, const std::array<Column<Row>, N>& columns) {
    h5::Group group = h5::create_group(file, group_name);
    return h5::create_columns(group.id(), columns);
}

}  // namespace

struct GlacierWriter::Impl {
    std::filesystem::path final_path;
    h5::File file;  // closed after the objects below
    h5::Group config;
    std::array<h5::Dataset, glacier_columns.size()> glacier;
    std::array<h5::Dataset, event_columns.size()> events;
};

GlacierWriter::GlacierWriter(const std::filesystem::path& path, const ConfigRecord& config)
    : m(std::make_unique<Impl>()) {
    m->final_path = path;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    m->file = h5::create_file(h5::partial_path_of(path));
    m->config = h5::write_config(m->file.id(), config);
    m->glacier = create(m->file.id(), "glacier", glacier_columns);
    m->events = create(m->file.id(), "events", event_columns);
}

GlacierWriter::~GlacierWriter() = default;

void GlacierWriter::append(const GlacierRow& row) { h5::append_columns(m->glacier, glacier_columns, row); }
void GlacierWriter::append(const EventRow& row) { h5::append_columns(m->events, event_columns, row); }

void GlacierWriter::finish(const std::string& summary) {
    {
        h5::Dataset text = h5::write_string(m->config.id(), "summary", summary);
        h5::describe(text.id(), "text", "end-of-run summary");
    }
    m->glacier = {};
    m->events = {};
    h5::publish(m->file, m->config, m->final_path);
}

}  // namespace fjord::coupling
