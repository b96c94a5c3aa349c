#include "io/xdmf.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace fjord::io::detail {
namespace {

// Shortest text that reads back as the same double.
std::string exact_text(double value) {
    std::array<char, 32> buffer{};
    const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value).ptr;
    return std::string(buffer.data(), end);
}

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

}  // namespace

std::string xdmf_text(const std::string& h5_name, const std::vector<SnapshotEntry>& snapshots) {
    // An empty snapshot has nothing to show, and a grid of zero points trips up readers.
    const auto shown = [](const SnapshotEntry& e) { return e.elements > 0; };
    const bool bonded_run = std::any_of(snapshots.begin(), snapshots.end(),
                                        [&](const SnapshotEntry& e) { return shown(e) && e.bonds > 0; });
    std::ostringstream out;
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
        << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < snapshots.size(); ++i)
        if (shown(snapshots[i])) write_xdmf_step(out, h5_name, i, snapshots[i], bonded_run);
    out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    return out.str();
}

}  // namespace fjord::io::detail
