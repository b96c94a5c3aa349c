#include "coupling/h5/output_writer.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "coupling/h5/columns.hpp"
#include "coupling/h5/h5.hpp"

namespace fjord::coupling {
namespace {

constexpr hsize_t snapshot_time_chunk = 64;
constexpr hsize_t profile_chunk_values = 8192;  // 64 KiB chunks whatever the bin count

template <class T>
using SeriesColumn = h5::Column<SeriesRow, T>;

constexpr std::array<SeriesColumn<double>, 7> series_columns{{
    {"time_s", "s", "simulated time since the start of the run", &SeriesRow::time_s},
    {"buttressing_force_N_m", "N/m", "along-fjord force per unit terminus width exerted by the melange on the glacier",
     &SeriesRow::buttressing_force_N_m},
    {"kinetic_energy_J", "J", "total kinetic energy of the melange elements", &SeriesRow::kinetic_energy_J},
    {"packing_fraction", "1", "fraction of the fjord area covered by ice", &SeriesRow::packing_fraction},
    {"terminus_x_m", "m", "along-fjord position of the glacier terminus", &SeriesRow::terminus_x_m},
    {"max_speed_m_s", "m/s", "largest element speed", &SeriesRow::max_speed_m_s},
    {"sea_ice_thickness_m", "m", "thickness of the sea ice that bonds the elements", &SeriesRow::sea_ice_thickness_m},
}};

// Counts are stored as uint64: a double would round them past 2^53 and read as a measurement.
constexpr std::array<SeriesColumn<std::uint64_t>, 5> series_count_columns{{
    {"bond_count", "1", "number of intact sea-ice bonds", &SeriesRow::bond_count},
    {"bonds_broken_tension", "1", "cumulative number of bonds broken in tension since the start of the run",
     &SeriesRow::bonds_broken_tension},
    {"bonds_broken_compression", "1", "cumulative number of bonds broken in compression since the start of the run",
     &SeriesRow::bonds_broken_compression},
    {"bonds_broken_shear", "1", "cumulative number of bonds broken in shear since the start of the run",
     &SeriesRow::bonds_broken_shear},
    {"bonds_formed", "1", "cumulative number of bonds formed by refreezing since the start of the run",
     &SeriesRow::bonds_formed},
}};

struct SnapshotField {
    const char* name;
    const char* units;
    std::span<const double> SnapshotView::*member;
};

constexpr std::array<SnapshotField, 10> snapshot_fields{{
    {"x_m", "m", &SnapshotView::x_m},
    {"y_m", "m", &SnapshotView::y_m},
    {"vx_m_s", "m/s", &SnapshotView::vx_m_s},
    {"vy_m_s", "m/s", &SnapshotView::vy_m_s},
    {"angle_rad", "rad", &SnapshotView::angle_rad},
    {"omega_rad_s", "rad/s", &SnapshotView::omega_rad_s},
    {"radius_m", "m", &SnapshotView::radius_m},
    {"thickness_m", "m", &SnapshotView::thickness_m},
    {"fx_N", "N", &SnapshotView::fx_N},
    {"fy_N", "N", &SnapshotView::fy_N},
}};

constexpr const char* kind_codes = "0 iceberg, 1 wall, 2 terminus, 3 calving";

// (x, y, 0) vectors for ParaView, as views over the x and y datasets.
struct VectorView {
    const char* name;
    const char* units;
    const char* x;
    const char* y;
};

constexpr std::array<VectorView, 3> vector_views{{
    {"position_m", "m", "x_m", "y_m"},
    {"velocity_m_s", "m/s", "vx_m_s", "vy_m_s"},
    {"force_N", "N", "fx_N", "fy_N"},
}};

// Every handle below the file; closed together before the file itself.
struct OpenObjects {
    h5::Group config;
    std::array<h5::Dataset, series_columns.size()> series;
    std::array<h5::Dataset, series_count_columns.size()> series_counts;
    h5::Dataset profile_time;
    h5::Dataset profile_vx;
    h5::Group snapshots;
    h5::Dataset snapshot_time;
};

struct SnapshotEntry {
    double time_s;
    std::size_t elements;
    std::size_t bonds;
};

using h5::describe;
using h5::partial_path_of;

std::string snapshot_name(std::size_t index) {
    std::string digits = std::to_string(index);
    return std::string(digits.size() < 6 ? 6 - digits.size() : 0, '0') + digits;
}

// Shortest text that reads back as the same double.
std::string exact_text(double value) {
    std::array<char, 32> buffer{};
    const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value).ptr;
    return std::string(buffer.data(), end);
}

void create_series(hid_t file, OpenObjects& objects) {
    h5::Group group = h5::create_group(file, "series");
    objects.series = h5::create_columns(group.id(), series_columns, h5::ElementType::float64);
    objects.series_counts = h5::create_columns(group.id(), series_count_columns, h5::ElementType::uint64);
}

void create_profiles(hid_t file, std::span<const double> x_m, OpenObjects& objects) {
    h5::Group group = h5::create_group(file, "profiles");
    describe(h5::write_array(group.id(), "x_m", x_m).id(), "m", "centre of each along-fjord profile bin");
    objects.profile_time = h5::create_extendible_1d(group.id(), "time_s", h5::column_chunk);
    describe(objects.profile_time.id(), "s", "time of each profile row");
    const hsize_t rows = std::max<hsize_t>(1, profile_chunk_values / x_m.size());
    objects.profile_vx = h5::create_extendible_2d(group.id(), "vx_m_s", x_m.size(), rows);
    describe(objects.profile_vx.id(), "m/s",
             "width-averaged along-fjord velocity, time_s x x_m; NaN where a bin holds no element");
}

// ParaView's default XDMF reader (Xdmf3) reads neither X_Y geometry nor JOIN
// functions, and shows no points without cells: it gets interleaved (x, y, 0)
// views, which cost no storage, and a point-cell index 0..n-1.
void write_xdmf_support(hid_t group, const std::string& group_path, std::size_t n) {
    for (const auto& v : vector_views) {
        h5::Dataset view = h5::create_column_view(group, v.name, n, 3, {group_path + v.x, group_path + v.y});
        describe(view.id(), v.units, "virtual (x, y, 0) view of the x and y datasets, for XDMF readers");
    }
    std::vector<std::uint32_t> index(n);
    std::iota(index.begin(), index.end(), 0u);
    describe(h5::write_array(group, "vertex_index", index).id(), "1", "point-cell connectivity, for XDMF readers");
}

void require_same_length(const SnapshotView& s) {
    const std::size_t n = s.x_m.size();
    for (const auto& field : snapshot_fields)
        if ((s.*field.member).size() != n)
            throw std::invalid_argument("write_snapshot: " + std::string(field.name) + " has " +
                                        std::to_string((s.*field.member).size()) + " values, x_m has " +
                                        std::to_string(n));
    if (s.kind.size() != n)
        throw std::invalid_argument("write_snapshot: kind has " + std::to_string(s.kind.size()) + " values, x_m has " +
                                    std::to_string(n));
    if (s.bond_i.size() != s.bond_j.size())
        throw std::invalid_argument("write_snapshot: bond_i has " + std::to_string(s.bond_i.size()) +
                                    " values, bond_j has " + std::to_string(s.bond_j.size()));
    for (std::size_t b = 0; b < s.bond_i.size(); ++b)
        if (s.bond_i[b] >= n || s.bond_j[b] >= n)
            throw std::invalid_argument("write_snapshot: bond " + std::to_string(b) + " joins elements " +
                                        std::to_string(s.bond_i[b]) + " and " + std::to_string(s.bond_j[b]) + " of " +
                                        std::to_string(n));
}

// Bonds as B x 2 element indices, the layout of an XDMF line topology, so the
// sidecar draws them straight from the file.
void write_bonds(hid_t group, const SnapshotView& s) {
    std::vector<std::uint32_t> pairs;
    pairs.reserve(2 * s.bond_i.size());
    for (std::size_t b = 0; b < s.bond_i.size(); ++b) {
        pairs.push_back(s.bond_i[b]);
        pairs.push_back(s.bond_j[b]);
    }
    describe(h5::write_table(group, "bonds", pairs, 2).id(), "1",
             "sea-ice bonds: indices (from 0) of the two bonded elements in this snapshot's arrays");
    const std::vector<double> thickness(s.bond_i.size(), s.bond_thickness_m);
    describe(h5::write_array(group, "bond_thickness_m", thickness).id(), "m", "sea-ice thickness of each bond");
}

}  // namespace

struct OutputWriter::Impl {
    std::filesystem::path final_path;
    h5::File file;  // declared before the objects so that it is closed after them
    OpenObjects objects;
    std::size_t profile_bins = 0;
    std::vector<SnapshotEntry> snapshots;  // what the XDMF sidecar lists
    bool finished = false;

    void require_open() const {
        if (finished) throw std::logic_error("OutputWriter: " + final_path.string() + " is already finished");
    }
};

OutputWriter::OutputWriter(const std::filesystem::path& path, const ConfigRecord& config,
                           std::vector<double> profile_x_m)
    : m(std::make_unique<Impl>()) {
    if (profile_x_m.empty()) throw std::invalid_argument("OutputWriter: profile_x_m needs at least one bin centre");
    m->final_path = path;
    m->profile_bins = profile_x_m.size();
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    m->file = h5::create_file(partial_path_of(path));
    m->objects.config = h5::write_config(m->file.id(), config);
    create_series(m->file.id(), m->objects);
    create_profiles(m->file.id(), profile_x_m, m->objects);
    m->objects.snapshots = h5::create_group(m->file.id(), "snapshots");
    m->objects.snapshot_time = h5::create_extendible_1d(m->objects.snapshots.id(), "time_s", snapshot_time_chunk);
    describe(m->objects.snapshot_time.id(), "s", "time of each snapshot group, in group order");
}

// Without finish() the handles close here and the file stays "<path>.partial".
OutputWriter::~OutputWriter() = default;

void OutputWriter::append_series(const SeriesRow& row) {
    m->require_open();
    h5::append_columns(m->objects.series, series_columns, row);
    h5::append_columns(m->objects.series_counts, series_count_columns, row);
}

void OutputWriter::append_profile(double time_s, std::span<const double> vx_m_s) {
    m->require_open();
    if (vx_m_s.size() != m->profile_bins)
        throw std::invalid_argument("append_profile: " + std::to_string(vx_m_s.size()) + " values for " +
                                    std::to_string(m->profile_bins) + " bins");
    h5::append(m->objects.profile_vx, vx_m_s);
    h5::append(m->objects.profile_time, std::span(&time_s, 1));
}

void OutputWriter::write_snapshot(const SnapshotView& s) {
    m->require_open();
    require_same_length(s);
    const std::string name = snapshot_name(m->snapshots.size());
    h5::Group group = h5::create_group(m->objects.snapshots.id(), name);
    h5::set_attribute(group.id(), "time_s", s.time_s);
    for (const auto& field : snapshot_fields) {
        h5::Dataset dataset = h5::write_array(group.id(), field.name, s.*field.member);
        h5::set_attribute(dataset.id(), "units", field.units);
    }
    h5::Dataset kind = h5::write_array(group.id(), "kind", s.kind);
    describe(kind.id(), "1", "element kind code");
    h5::set_attribute(kind.id(), "codes", kind_codes);
    write_bonds(group.id(), s);
    if (!s.x_m.empty()) write_xdmf_support(group.id(), "/snapshots/" + name + "/", s.x_m.size());
    h5::append(m->objects.snapshot_time, std::span(&s.time_s, 1));
    m->snapshots.push_back({s.time_s, s.x_m.size(), s.bond_i.size()});
    // Snapshots are rare; flushing here keeps a crashed run's .partial readable up to the last one.
    h5::check(H5Fflush(m->file.id(), H5F_SCOPE_LOCAL), "H5Fflush");
}

// ---- XDMF sidecar: lets ParaView open the snapshots as a time series of point
// clouds, with the sea-ice bonds drawn as lines between the points.
namespace {

std::string xml_escaped(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// Writes the grids of one snapshot, naming the datasets of its group; each
// call gets the indentation of the element it opens.
class XdmfSnapshot {
public:
    XdmfSnapshot(std::ostream& out, const std::string& h5_name, std::size_t index, const SnapshotEntry& entry)
        : m_out(out), m_source(xml_escaped(h5_name) + ":/snapshots/" + snapshot_name(index) + "/"), m_entry(entry) {}

    void time(const std::string& indent) {
        m_out << indent << "<Time Value=\"" << exact_text(m_entry.time_s) << "\"/>\n";
    }

    // The elements as point cells carrying every per-element field.
    void elements(const std::string& indent, const std::string& name, bool with_time) {
        const std::string in = indent + "  ";
        const std::string n = std::to_string(m_entry.elements);
        m_out << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
        if (with_time) time(in);
        m_out << in << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
              << "\" NodesPerElement=\"1\">\n";
        data_item(in + "  ", "vertex_index", n, "UInt", 4);
        m_out << in << "</Topology>\n";
        geometry(in);
        for (const char* vector : {"velocity_m_s", "force_N"}) attribute(in, vector, "Vector", "Node", n + " 3");
        for (const char* scalar : {"radius_m", "thickness_m", "angle_rad", "omega_rad_s"})
            attribute(in, scalar, "Scalar", "Node", n);
        attribute(in, "kind", "Scalar", "Node", n, "UChar", 1);
        m_out << indent << "</Grid>\n";
    }

    // The bonds as two-node line cells over the same points.
    void bonds(const std::string& indent) {
        const std::string in = indent + "  ";
        const std::string b = std::to_string(m_entry.bonds);
        m_out << indent << "<Grid Name=\"bonds\" GridType=\"Uniform\">\n"
              << in << "<Topology TopologyType=\"Polyline\" NumberOfElements=\"" << b << "\" NodesPerElement=\"2\">\n";
        data_item(in + "  ", "bonds", b + " 2", "UInt", 4);
        m_out << in << "</Topology>\n";
        geometry(in);
        attribute(in, "bond_thickness_m", "Scalar", "Cell", b);
        m_out << indent << "</Grid>\n";
    }

private:
    void geometry(const std::string& indent) {
        m_out << indent << "<Geometry GeometryType=\"XYZ\">\n";
        data_item(indent + "  ", "position_m", std::to_string(m_entry.elements) + " 3");
        m_out << indent << "</Geometry>\n";
    }
    void attribute(const std::string& indent, const char* dataset, const char* type, const char* center,
                   const std::string& dimensions, const char* number_type = "Float", int precision = 8) {
        m_out << indent << "<Attribute Name=\"" << dataset << "\" AttributeType=\"" << type << "\" Center=\"" << center
              << "\">\n";
        data_item(indent + "  ", dataset, dimensions, number_type, precision);
        m_out << indent << "</Attribute>\n";
    }
    void data_item(const std::string& indent, const char* dataset, const std::string& dimensions,
                   const char* number_type = "Float", int precision = 8) {
        m_out << indent << "<DataItem Dimensions=\"" << dimensions << "\" NumberType=\"" << number_type
              << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << m_source << dataset << "</DataItem>\n";
    }

    std::ostream& m_out;
    std::string m_source;
    SnapshotEntry m_entry;
};

// Without bonds a time step is one point grid, as in files written before
// bonds existed. With bonds anywhere in the run, every time step is a spatial
// collection (elements, and bonds where there are any), so every step reaches
// ParaView as the same kind of dataset (a multiblock), not points at some
// steps and blocks at others.
void write_xdmf_step(std::ostream& out, const std::string& h5_name, std::size_t index, const SnapshotEntry& entry,
                     bool bonded_run) {
    const std::string name = "snapshot_" + snapshot_name(index);
    XdmfSnapshot snapshot(out, h5_name, index, entry);
    if (!bonded_run) {
        snapshot.elements("      ", name, true);
        return;
    }
    out << "      <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    snapshot.time("        ");
    snapshot.elements("        ", "elements", false);
    // A line grid without lines has nothing to show, and zero cells trip up readers.
    if (entry.bonds > 0) snapshot.bonds("        ");
    out << "      </Grid>\n";
}

void write_xdmf(const std::filesystem::path& xdmf_path, const std::string& h5_name,
                const std::vector<SnapshotEntry>& snapshots) {
    // An empty snapshot has nothing to show, and a grid of zero points trips up readers.
    const auto shown = [](const SnapshotEntry& e) { return e.elements > 0; };
    const bool bonded_run = std::any_of(snapshots.begin(), snapshots.end(),
                                        [&](const SnapshotEntry& e) { return shown(e) && e.bonds > 0; });
    std::ofstream out(xdmf_path);
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
        << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < snapshots.size(); ++i)
        if (shown(snapshots[i])) write_xdmf_step(out, h5_name, i, snapshots[i], bonded_run);
    out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write XDMF sidecar " + xdmf_path.string());
}

}  // namespace

void OutputWriter::finish(const std::string& summary) {
    m->require_open();
    {
        h5::Dataset text = h5::write_string(m->objects.config.id(), "summary", summary);
        describe(text.id(), "text", "end-of-run summary");
    }
    h5::Group config = std::move(m->objects.config);
    m->objects = OpenObjects{};
    m->finished = true;
    // Only now is an existing result at the final path replaced.
    h5::publish(m->file, config, m->final_path);
    write_xdmf(std::filesystem::path(m->final_path).replace_extension(".xdmf"), m->final_path.filename().string(),
               m->snapshots);
}

// ---- describe_result: the text of `fjord info`.
namespace {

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

void describe_config(std::ostream& out, hid_t file) {
    h5::Group config = h5::open_group(file, "config");
    const bool complete = h5::read_uint64_attribute(config.id(), "complete") == 1;
    out << "version:   " << h5::read_string_attribute(config.id(), "version") << "\n"
        << "seed:      " << h5::read_uint64_attribute(config.id(), "seed") << "\n"
        << "complete:  " << (complete ? "yes" : "no (the run stopped early or is still running)") << "\n";
    if (h5::link_exists(config.id(), "summary"))
        out << "summary:\n" << indented(h5::read_string(h5::open_dataset(config.id(), "summary").id())) << "\n";
    out << "scenario:\n" << indented(h5::read_string(h5::open_dataset(config.id(), "scenario_toml").id())) << "\n";
}

void describe_times(std::ostream& out, hid_t file, const char* group, const char* label, const char* noun) {
    if (!h5::link_exists(file, group) || !h5::link_exists(file, std::string(group) + "/time_s")) return;
    const std::vector<double> t = h5::read_doubles(h5::open_dataset(file, std::string(group) + "/time_s").id());
    out << label << t.size() << " " << noun;
    if (!t.empty()) out << ", t = " << t.front() << " .. " << t.back() << " s (" << t.back() / 3600.0 << " h)";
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

void describe_datasets(std::ostream& out, hid_t file) {
    std::vector<std::string> paths;
    h5::check(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &paths), "H5Lvisit");
    const std::size_t later_snapshot_datasets = std::erase_if(paths, in_later_snapshot);
    std::size_t width = 0;
    for (const auto& path : paths) width = std::max(width, path.size() + 2);
    out << "datasets (shape, units):\n";
    for (const auto& path : paths) {
        h5::Dataset dataset = h5::open_dataset(file, path);
        const std::string units =
            h5::attribute_exists(dataset.id(), "units") ? h5::read_string_attribute(dataset.id(), "units") : "?";
        out << "    /" << path << std::string(width - path.size(), ' ') << shape_text(dataset.id()) << "  " << units
            << "\n";
    }
    if (later_snapshot_datasets > 0)
        out << "    (each further /snapshots/NNNNNN group holds the same datasets as /snapshots/" << snapshot_name(0)
            << ")\n";
}

}  // namespace

std::string describe_result(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        const bool partial = std::filesystem::exists(partial_path_of(path));
        throw std::runtime_error(
            "no result file " + path.string() +
            (partial ? " (only " + partial_path_of(path).string() + ", from a run that is still going or stopped early)"
                     : ""));
    }
    const h5::File file = h5::open_file_read_only(path);
    if (!h5::link_exists(file.id(), "config"))
        throw std::runtime_error(path.string() + " is not a fjord result file: it has no /config group");
    const bool state = h5::link_exists(file.id(), "state");
    std::ostringstream out;
    out << (state ? "fjord state " : "fjord result ") << path.string() << "\n";
    describe_config(out, file.id());
    if (state) describe_state(out, file.id());
    describe_times(out, file.id(), "series", "series:    ", "rows");
    describe_times(out, file.id(), "snapshots", "snapshots: ", "groups");
    describe_datasets(out, file.id());
    return out.str();
}

}  // namespace fjord::coupling
