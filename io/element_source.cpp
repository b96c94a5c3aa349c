#include "io/element_source.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fjord/error.hpp"
#include "fjord/toml_guard.hpp"
#include "io/element_fields.hpp"
#include "io/group_writers.hpp"
#include "io/h5.hpp"
#include "io/netcdf.hpp"
#include "io/state_file.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;
using melange::Elements;

class SnapshotReader {
public:
    explicit SnapshotReader(const fs::path& path) : m_path(path) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError("result file " + m_path.string() + ": " + what);
    }

    h5::Dataset dataset(hid_t group, const std::string& where, const char* name) const {
        if (!h5::link_exists(group, name)) fail("it has no dataset " + where + "/" + name);
        return h5::open_dataset(group, name);
    }

    // A 1-D array of `length` values; read is h5::read_doubles, read_uint8s, ...
    template <class Read>
    auto array(hid_t group, const std::string& where, const char* name, std::size_t length, Read read) const {
        const h5::Dataset d = dataset(group, where, name);
        const auto values = read(d.id());
        if (h5::shape(d.id()).size() != 1 || values.size() != length)
            fail(where + "/" + name + " has " + std::to_string(values.size()) + " values, but the snapshot has " +
                 std::to_string(length) + " elements");
        return values;
    }

    std::size_t count(hid_t snapshots) const {
        return h5::shape(dataset(snapshots, "/snapshots", "time_s").id()).at(0);
    }
    double config_density(hid_t file) const;
    ElementSource read(hid_t file, std::optional<std::size_t> index) const;

private:
    Elements elements(hid_t group, const std::string& where, double fallback_density, bool has_density) const;
    fs::path m_path;
};

// /config/scenario_toml is the resolved scenario: melange.ice_density_kg_m3
// is written there unless it follows constants.ice_density_kg_m3 (then
// commented out, and the constant holds the value).
double SnapshotReader::config_density(hid_t file) const {
    const char* why = " (the snapshots of this file predate density_kg_m3, and the density of the run is unknown)";
    if (!h5::link_exists(file, "config") || !h5::link_exists(file, "config/scenario_toml"))
        fail(std::string("it has no /config/scenario_toml") + why);
    const h5::Dataset toml_text = h5::open_dataset(file, "config/scenario_toml");
    const std::string text = h5::read_string(toml_text.id());
    // A damaged or hostile file's text must not reach toml++ 3.3 where it misreads (toml_guard.hpp).
    if (const auto hazard = toml_guard::toml_parser_hazard(text))
        fail("/config/scenario_toml is not TOML the reader can take (line " + std::to_string(hazard->line) +
             ", column " + std::to_string(hazard->column) + ": " + hazard->what + ")" + why);
    toml::table table;
    try {
        table = toml::parse(text);
    } catch (const toml::parse_error& e) {
        fail(std::string("/config/scenario_toml is not valid TOML (") + std::string(e.description()) + ")" + why);
    }
    for (const char* key : {"melange.ice_density_kg_m3", "constants.ice_density_kg_m3"}) {
        const std::optional<double> v = table.at_path(key).value<double>();
        if (v) {
            if (!(*v > 0) || !std::isfinite(*v))
                fail(std::string("/config has ") + key + " = " + std::to_string(*v) + why);
            return *v;
        }
    }
    fail(std::string("/config/scenario_toml has neither melange.ice_density_kg_m3 nor constants.ice_density_kg_m3") +
         why);
}

Elements SnapshotReader::elements(hid_t group, const std::string& where, double fallback_density,
                                  bool has_density) const {
    const std::vector<std::uint8_t> kind = h5::read_uint8s(dataset(group, where, "kind").id());
    const std::size_t n = kind.size();
    Elements stored;
    for (const auto& field : element_fields) {
        const std::vector<double> values = array(group, where, field.name, n, h5::read_doubles);
        (stored.*field.member).assign(values.begin(), values.end());
    }
    const std::vector<double> density = has_density ? array(group, where, "density_kg_m3", n, h5::read_doubles)
                                                    : std::vector<double>(n, fallback_density);
    const std::vector<std::uint64_t> id = array(group, where, "id", n, h5::read_uint64s);
    Elements e;
    for (std::size_t k = 0; k < n; ++k) {
        if (kind[k] > static_cast<std::uint8_t>(melange::Kind::calving))
            fail(where + ": element " + std::to_string(k) + " has unknown kind code " + std::to_string(kind[k]) +
                 " (known: " + nc::kind_codes + ")");
        e.add(stored.x_m[k], stored.y_m[k], stored.radius_m[k], stored.thickness_m[k], density[k],
              static_cast<melange::Kind>(kind[k]));
    }
    e.update_derived();
    // After update_derived, which zeroes wall velocities: the snapshot's values are what the run had.
    for (auto member : {&Elements::vx_m_s, &Elements::vy_m_s, &Elements::angle_rad, &Elements::omega_rad_s,
                        &Elements::fx_N, &Elements::fy_N})
        e.*member = std::move(stored.*member);
    e.id.assign(id.begin(), id.end());
    return e;
}

ElementSource SnapshotReader::read(hid_t file, std::optional<std::size_t> index) const {
    const h5::Group snapshots = h5::open_group(file, "snapshots");
    const std::size_t n = count(snapshots.id());
    if (n == 0) fail("it has no snapshots (/snapshots is empty)");
    const std::size_t k = index.value_or(n - 1);
    if (k >= n)
        fail("there is no snapshot " + std::to_string(k) + ": it has " + std::to_string(n) +
             " snapshots (--snapshot 0 to " + std::to_string(n - 1) + ")");
    const std::string name = detail::snapshot_name(k);
    const std::string where = "/snapshots/" + name;
    if (!h5::link_exists(snapshots.id(), name)) fail("it has no group " + where);
    const h5::Group group = h5::open_group(snapshots.id(), name);
    ElementSource s;
    s.kind = SourceKind::snapshot;
    s.snapshot_index = k;
    s.snapshot_count = n;
    if (!h5::attribute_exists(group.id(), "time_s")) fail(where + " has no attribute time_s");
    s.time_s = h5::read_double_attribute(group.id(), "time_s");
    const bool has_density = h5::link_exists(group.id(), "density_kg_m3");
    s.density_from_config = !has_density;
    s.elements = elements(group.id(), where, has_density ? 0.0 : config_density(file), has_density);
    const h5::Dataset bonds = dataset(group.id(), where, "bonds");
    const std::vector<hsize_t> shape = h5::shape(bonds.id());
    if (shape.size() != 2 || shape[1] != 2) fail(where + "/bonds is not a B x 2 table");
    const std::vector<std::uint32_t> pairs = h5::read_uint32s(bonds.id());
    const std::size_t size = s.elements.size();
    for (std::size_t b = 0; b < shape[0]; ++b) {
        const std::uint32_t i = pairs[2 * b], j = pairs[2 * b + 1];
        if (i >= size || j >= size)
            fail(where + "/bonds row " + std::to_string(b) + " joins elements " + std::to_string(i) + " and " +
                 std::to_string(j) + ", but the snapshot has " + std::to_string(size));
        s.bonds.push_back({i, j});
    }
    return s;
}

ElementSource from_state(const fs::path& path) {
    melange::MelangeState state = read_state(path);
    ElementSource s;
    s.kind = SourceKind::state;
    s.time_s = state.time_s;
    s.elements = std::move(state.elements);
    for (std::size_t b = 0; b < state.bonds.size(); ++b) s.bonds.push_back({state.bonds.i[b], state.bonds.j[b]});
    return s;
}

constexpr const char* not_ours = "not a fjord result or state file";

}  // namespace

ElementSource read_element_source(const fs::path& path, std::optional<std::size_t> snapshot) {
    if (!fs::exists(path)) throw InputError(path.string() + ": no such file");
    if (!h5::is_hdf5_file(path)) throw InputError(path.string() + ": " + not_ours + " (not an HDF5 file)");
    bool is_state = false;
    {
        const SnapshotReader reader(path);
        try {
            const h5::File file = h5::open_file_read_only(path);
            is_state = h5::link_exists(file.id(), "state");
            if (!is_state) {
                if (!h5::link_exists(file.id(), "snapshots"))
                    throw InputError(path.string() + ": " + not_ours +
                                     " (it has neither /snapshots, as a mélange run's result, nor /state)");
                return reader.read(file.id(), snapshot);
            }
        } catch (const InputError&) {
            throw;
        } catch (const std::runtime_error& e) {  // an HDF5 call failed: a damaged or foreign file
            reader.fail(std::string("cannot be read (") + e.what() + ")");
        }
    }
    if (snapshot)
        throw InputError(path.string() + ": a state file holds one state, not snapshots; drop --snapshot " +
                         std::to_string(*snapshot));
    return from_state(path);
}

}  // namespace fjord::io
