// /snapshots: /snapshots/time_s (and its dimension time), and one group
// /snapshots/NNNNNN per snapshot with the element state on a dimension
// `element`, the bonds on a dimension `bond`, compressed, plus the views the
// XDMF sidecar reads (xdmf.cpp).
#include <numeric>
#include <stdexcept>

#include "io/element_fields.hpp"
#include "io/group_writers.hpp"
#include "io/netcdf.hpp"

namespace fjord::io::detail {
namespace {

constexpr hsize_t snapshot_time_chunk = 64;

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

// The dimensions of one snapshot group; xyz (the 3 columns of the vector views) only where there are elements.
struct SnapshotDimensions {
    h5::Dataset element, bond, bond_end, xyz;
};

std::string size_text(std::size_t n) { return std::to_string(n); }

void require_length(std::size_t length, std::size_t n, const char* what) {
    if (length != n)
        throw std::invalid_argument(std::string("SnapshotWriter::write: ") + what + " has " + size_text(length) +
                                    " values, x_m has " + size_text(n));
}

// The ids to write: SnapshotView::id, or the elements' own when it is empty.
std::span<const ElementId> ids_of(const SnapshotView& s) {
    if (!s.id.empty()) return s.id;
    return std::span<const ElementId>(s.elements->id.data(), s.elements->id.size());
}

void require_consistent(const SnapshotView& s) {
    if (s.elements == nullptr) throw std::invalid_argument("SnapshotWriter::write: SnapshotView::elements is null");
    const Elements& e = *s.elements;
    const std::size_t n = e.size();
    for (const auto& field : element_fields) require_length((e.*field.member).size(), n, field.name);
    require_length(e.density_kg_m3.size(), n, "density_kg_m3");
    require_length(e.kind.size(), n, "kind");
    require_length(ids_of(s).size(), n, "id");
    if (s.bonds == nullptr) return;
    const melange::BondList& b = *s.bonds;
    if (b.i.size() != b.j.size())
        throw std::invalid_argument("SnapshotWriter::write: bonds.i has " + size_text(b.i.size()) +
                                    " values, bonds.j has " + size_text(b.j.size()));
    for (std::size_t k = 0; k < b.i.size(); ++k)
        if (b.i[k] >= n || b.j[k] >= n)
            throw std::invalid_argument("SnapshotWriter::write: bond " + size_text(k) + " joins elements " +
                                        size_text(b.i[k]) + " and " + size_text(b.j[k]) + " of " + size_text(n));
}

SnapshotDimensions create_dimensions(hid_t group, std::size_t elements, std::size_t bonds) {
    SnapshotDimensions d;
    d.element = nc::create_dimension(group, "element", elements);
    d.bond = nc::create_dimension(group, "bond", bonds);
    d.bond_end = nc::create_dimension(group, "bond_end", 2);
    if (elements > 0) d.xyz = nc::create_dimension(group, "xyz", 3);
    return d;
}

template <class T>
void write_element_array(hid_t group, const char* name, std::span<const T> values, const SnapshotDimensions& d,
                         const char* units, const char* description) {
    const h5::Dataset dataset = h5::write_array(group, name, values, h5::Layout::compressed);
    h5::describe(dataset.id(), units, description);
    nc::attach(dataset, {d.element.id()});
}

void write_elements(hid_t group, const SnapshotView& s, const SnapshotDimensions& d) {
    const Elements& e = *s.elements;
    for (const auto& field : element_fields)
        write_element_array(group, field.name, std::span<const double>(e.*field.member), d, field.units,
                            field.description);
    // Density makes a snapshot a complete scene (mass, export to a data file); files before it fall back on /config.
    write_element_array(group, "density_kg_m3", std::span<const double>(e.density_kg_m3), d, "kg/m^3", "ice density");
    std::vector<std::uint8_t> kind(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) kind[k] = static_cast<std::uint8_t>(e.kind[k]);
    const h5::Dataset kinds =
        h5::write_array(group, "kind", std::span<const std::uint8_t>(kind), h5::Layout::compressed);
    nc::describe_kind(kinds.id());
    nc::attach(kinds, {d.element.id()});
    write_element_array(group, "id", ids_of(s), d, "1",
                        "element id: a stable name that follows one element from snapshot to snapshot");
}

// Bonds as B x 2 element indices, the layout of an XDMF line topology, so the
// sidecar draws them straight from the file.
void write_bonds(hid_t group, const SnapshotView& s, const SnapshotDimensions& d) {
    std::vector<std::uint32_t> pairs;
    const std::size_t count = s.bonds ? s.bonds->size() : 0;
    pairs.reserve(2 * count);
    for (std::size_t b = 0; b < count; ++b) {
        pairs.push_back(s.bonds->i[b]);
        pairs.push_back(s.bonds->j[b]);
    }
    const h5::Dataset bonds = h5::write_table(group, "bonds", pairs, 2, h5::Layout::compressed);
    h5::describe(bonds.id(), "1",
                 "sea-ice bonds: indices (from 0) of the two bonded elements in this snapshot's arrays");
    nc::attach(bonds, {d.bond.id(), d.bond_end.id()});
    const std::vector<double> thickness(count, s.bond_thickness_m);
    const h5::Dataset thick = h5::write_array(group, "bond_thickness_m", thickness, h5::Layout::compressed);
    h5::describe(thick.id(), "m", "sea-ice thickness of each bond");
    nc::attach(thick, {d.bond.id()});
}

// ParaView's default XDMF reader (Xdmf3) reads neither X_Y geometry nor JOIN
// functions, and shows no points without cells: it gets interleaved (x, y, 0)
// views, which cost no storage, and a point-cell index 0..n-1.
void write_xdmf_support(hid_t group, const std::string& group_path, std::size_t n, const SnapshotDimensions& d) {
    for (const auto& v : vector_views) {
        const h5::Dataset view = h5::create_column_view(group, v.name, n, 3, {group_path + v.x, group_path + v.y});
        h5::describe(view.id(), v.units, "virtual (x, y, 0) view of the x and y datasets, for XDMF readers");
        nc::attach(view, {d.element.id(), d.xyz.id()});
    }
    std::vector<std::uint32_t> index(n);
    std::iota(index.begin(), index.end(), 0u);
    const h5::Dataset vertices =
        h5::write_array(group, "vertex_index", std::span<const std::uint32_t>(index), h5::Layout::compressed);
    h5::describe(vertices.id(), "1", "point-cell connectivity, for XDMF readers");
    nc::attach(vertices, {d.element.id()});
}

}  // namespace

std::string snapshot_name(std::size_t index) {
    std::string digits = std::to_string(index);
    return std::string(digits.size() < 6 ? 6 - digits.size() : 0, '0') + digits;
}

struct SnapshotGroup::Open {
    h5::Group group;
    nc::TimeAxis time;

    explicit Open(hid_t file)
        : group(h5::create_group(file, "snapshots")),
          time(group.id(), snapshot_time_chunk, "time of each snapshot group, in group order") {}

    // The group of a resumed run's file: its snapshots up to the length of
    // its time axis (ResultFile cut that back to the checkpoint) are kept,
    // any later ones (written after the checkpoint) removed.
    explicit Open(h5::Group existing) : group(std::move(existing)), time(nc::TimeAxis::reopen(group.id())) {}
};

SnapshotGroup::SnapshotGroup(hid_t file, bool reopen) {
    if (!reopen) {
        m = std::make_unique<Open>(file);
        return;
    }
    m = std::make_unique<Open>(h5::open_group(file, "snapshots"));
    const std::vector<double> times = h5::read_doubles(h5::open_dataset(m->group.id(), "time_s").id());
    for (std::size_t k = 0; k < times.size(); ++k) {
        const h5::Group snapshot = h5::open_group(m->group.id(), snapshot_name(k));
        const auto size_of = [&](const char* dimension) {
            return static_cast<std::size_t>(h5::shape(h5::open_dataset(snapshot.id(), dimension).id()).at(0));
        };
        m_entries.push_back({times[k], size_of("element"), size_of("bond")});
    }
    for (std::size_t k = times.size(); h5::link_exists(m->group.id(), snapshot_name(k)); ++k)
        h5::delete_link(m->group.id(), snapshot_name(k));
}
SnapshotGroup::~SnapshotGroup() = default;

void SnapshotGroup::write(const SnapshotView& s) {
    Open& open = open_or_throw(m, "/snapshots");
    require_consistent(s);
    const std::size_t n = s.elements->size();
    const std::size_t bonds = s.bonds ? s.bonds->size() : 0;
    const std::string name = snapshot_name(m_entries.size());
    const h5::Group group = h5::create_group(open.group.id(), name);
    h5::set_attribute(group.id(), "time_s", s.time_s);
    const SnapshotDimensions dimensions = create_dimensions(group.id(), n, bonds);
    write_elements(group.id(), s, dimensions);
    write_bonds(group.id(), s, dimensions);
    if (n > 0) write_xdmf_support(group.id(), "/snapshots/" + name + "/", n, dimensions);
    open.time.append(s.time_s);
    m_entries.push_back({s.time_s, n, bonds});
    // Snapshots are rare; flushing here keeps a crashed run's .partial readable up to the last one.
    h5::check(H5Fflush(open.group.id(), H5F_SCOPE_LOCAL), "H5Fflush");
}

void SnapshotGroup::close() { m.reset(); }

}  // namespace fjord::io::detail
