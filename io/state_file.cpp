#include "io/state_file.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/element_fields.hpp"
#include "io/bounded_array.hpp"
#include "io/h5.hpp"
#include "io/h5_global_heap.hpp"
#include "io/netcdf.hpp"
#include "io/state_group.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;
using melange::Elements;
using melange::MelangeState;

// Raised with format_version when the layout changes incompatibly, so an old
// reader refuses a new file instead of misreading it. Version 2 added the
// element ids and next_id; version 1 files are read with ids 0..n-1.
// Version 3 added the DEM step, its time grid and the neighbour list's
// displacement bound (dt_s, grid_origin_s, grid_steps, moved_m); older
// files derive the step anew. Version 4 added the stable step at its last
// derivation (step_limit_*), the ice it covers (limit_thickness_m) and the
// DEM's counters (counter_*): a continued run keeps its neighbour list and
// changes its step where the uninterrupted one would.
constexpr std::uint64_t format_version = 4;
constexpr std::uint64_t oldest_format_version = 1;

// Every double of an element that is state, not derived (mass and inertia are
// recomputed by update_derived on reading): the fields snapshots store too
// (element_fields.hpp), and these; kind and id are stored apart as integers.
constexpr std::array<DoubleArray<Elements>, 2> element_state_arrays{{
    {"density_kg_m3", "kg/m^3", "ice density", &Elements::density_kg_m3},
    {"torque_N_m", "N m", "torque at the last evaluation", &Elements::torque_N_m},
}};

// Half-step velocities (present when the run had them): they let a continued
// run resume the integrator exactly.
constexpr std::array<DoubleArray<MelangeState>, 3> half_step_arrays{{
    {"half_vx_m_s", "m/s", "velocity along the fjord half a step back", &MelangeState::half_vx_m_s},
    {"half_vy_m_s", "m/s", "velocity across the fjord half a step back", &MelangeState::half_vy_m_s},
    {"half_omega_rad_s", "rad/s", "angular velocity half a step back", &MelangeState::half_omega_rad_s},
}};

constexpr std::array<DoubleArray<melange::BondList>, 3> bond_arrays{{
    {"normal_N", "N", "stored normal force, compression positive", &melange::BondList::normal_N},
    {"shear_N", "N", "stored shear force", &melange::BondList::shear_N},
    {"moment_N_m", "N m", "stored bending moment", &melange::BondList::moment_N_m},
}};

constexpr std::array<DoubleArray<melange::PairList>, 1> contact_arrays{{
    {"tangential_m", "m", "tangential contact history (0 when not in contact)", &melange::PairList::tangential_m},
}};

struct ChannelField {
    const char* name;
    double melange::ChannelParams::*member;
};

constexpr std::array<ChannelField, 8> channel_fields{{
    {"width_m", &melange::ChannelParams::width_m},
    {"length_m", &melange::ChannelParams::length_m},
    {"head_x_m", &melange::ChannelParams::head_x_m},
    {"narrowing_x_m", &melange::ChannelParams::narrowing_x_m},
    {"narrowing_length_m", &melange::ChannelParams::narrowing_length_m},
    {"narrowing_m", &melange::ChannelParams::narrowing_m},
    {"wall_radius_m", &melange::ChannelParams::wall_radius_m},
    {"wall_spacing_m", &melange::ChannelParams::wall_spacing_m},
}};

struct CounterField {
    const char* name;
    std::uint64_t melange::BondCounters::*member;
};

constexpr std::array<CounterField, 4> counter_fields{{
    {"bonds_formed", &melange::BondCounters::formed},
    {"bonds_broken_tension", &melange::BondCounters::broken_tension},
    {"bonds_broken_compression", &melange::BondCounters::broken_compression},
    {"bonds_broken_shear", &melange::BondCounters::broken_shear},
}};

struct DemCounterField {
    const char* name;
    std::uint64_t melange::DemCounters::*member;
};

constexpr std::array<DemCounterField, 3> dem_counter_fields{{
    {"counter_steps", &melange::DemCounters::steps},
    {"counter_rebuilds", &melange::DemCounters::rebuilds},
    {"counter_step_changes", &melange::DemCounters::step_changes},
}};

// The double scalars of /state (version 1 had the same four).
struct ScalarField {
    const char* name;
    double MelangeState::*member;
};

constexpr std::array<ScalarField, 4> scalar_fields{{
    {"time_s", &MelangeState::time_s},
    {"sea_ice_thickness_m", &MelangeState::sea_ice_thickness_m},
    {"next_refreeze_s", &MelangeState::next_refreeze_s},
    {"terminus_width_m", &MelangeState::terminus_width_m},
}};

using nc::kind_codes;
constexpr const char* how_to_fix = "; write a state file with output.state_path in the run that should provide it";

const char* shape_name(melange::ChannelShape shape) {
    return shape == melange::ChannelShape::straight ? "straight" : "narrowed";
}

// ---- Writing.

template <class Owner, std::size_t N>
void write_arrays(hid_t group, const Owner& owner, const std::array<DoubleArray<Owner>, N>& arrays) {
    for (const auto& a : arrays)
        h5::describe(h5::write_array(group, a.name, owner.*a.member).id(), a.units, a.description);
}

void write_pairs(hid_t group, std::span<const std::uint32_t> i, std::span<const std::uint32_t> j, const char* what) {
    h5::describe(h5::write_array(group, "i", i).id(), "1", std::string("first element index of each ") + what);
    h5::describe(h5::write_array(group, "j", j).id(), "1", std::string("second element index of each ") + what);
}

void write_elements(hid_t state, const Elements& e) {
    h5::Group group = h5::create_group(state, "elements");
    write_arrays(group.id(), e, element_fields);
    write_arrays(group.id(), e, element_state_arrays);
    std::vector<std::uint8_t> kind(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) kind[k] = static_cast<std::uint8_t>(e.kind[k]);
    nc::describe_kind(h5::write_array(group.id(), "kind", std::span<const std::uint8_t>(kind)).id());
    h5::describe(h5::write_array(group.id(), "id", std::span<const ElementId>(e.id.data(), e.id.size())).id(), "1",
                 "element id: a stable name that travels with the element");
}

void write_scalars(hid_t state, const MelangeState& s) {
    h5::set_attribute(state, "format_version", format_version);
    for (const auto& f : scalar_fields) h5::set_attribute(state, f.name, s.*f.member);
    h5::set_attribute(state, "next_id", std::uint64_t{s.next_id});
    h5::set_attribute(state, "dt_s", s.dt_s);
    h5::set_attribute(state, "grid_origin_s", s.grid_origin_s);
    h5::set_attribute(state, "grid_steps", s.grid_steps);
    h5::set_attribute(state, "moved_m", s.moved_m);
    h5::set_attribute(state, "time_scale", s.time_scale);
    for (const auto& f : counter_fields) h5::set_attribute(state, f.name, s.bond_counters.*f.member);
    if (s.has_step_limit) {
        h5::set_attribute(state, "step_limit_s", s.step_limit.value_s);
        h5::set_attribute(state, "step_limit_reason", s.step_limit.reason);
        h5::set_attribute(state, "step_limit_element", std::uint64_t{s.step_limit.element});
        h5::set_attribute(state, "step_limit_partner", std::uint64_t{s.step_limit.partner});
        h5::set_attribute(state, "step_limit_hypothetical", std::uint64_t{s.step_limit.hypothetical});
        h5::set_attribute(state, "limit_thickness_m", s.limit_thickness_m);
        for (const auto& f : dem_counter_fields) h5::set_attribute(state, f.name, std::uint64_t{s.counters.*f.member});
    }
    h5::Group channel = h5::create_group(state, "channel");
    h5::set_attribute(channel.id(), "shape", shape_name(s.channel.shape));
    for (const auto& f : channel_fields) h5::set_attribute(channel.id(), f.name, s.channel.*f.member);
}

// A state that read_state would reject is a bug in the caller: refuse it before any file exists.
template <class Owner, std::size_t N>
void require_length(const Owner& owner, const std::array<DoubleArray<Owner>, N>& arrays, std::size_t length,
                    const char* what) {
    for (const auto& a : arrays)
        if ((owner.*a.member).size() != length)
            throw std::invalid_argument(std::string("write_state: ") + what + " " + a.name + " has " +
                                        std::to_string((owner.*a.member).size()) + " values, expected " +
                                        std::to_string(length));
}

// The first problem with the ids (one per element, distinct, below next_id), or "".
std::string id_problem(std::span<const ElementId> id, ElementId next_id) {
    for (std::size_t k = 0; k < id.size(); ++k)
        if (id[k] >= next_id)
            return "element " + std::to_string(k) + " has id " + std::to_string(id[k]) + ", but next_id is " +
                   std::to_string(next_id) + " (every id must be below next_id, or ids would be reused)";
    std::vector<std::size_t> order(id.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    for (std::size_t k = 1; k < order.size(); ++k)
        if (id[order[k]] == id[order[k - 1]])
            return "elements " + std::to_string(std::min(order[k - 1], order[k])) + " and " +
                   std::to_string(std::max(order[k - 1], order[k])) + " have the same id " +
                   std::to_string(id[order[k]]);
    return "";
}

void require_consistent(const MelangeState& dem) {
    const std::size_t n = dem.elements.size();
    require_length(dem.elements, element_fields, n, "elements");
    require_length(dem.elements, element_state_arrays, n, "elements");
    if (dem.elements.kind.size() != n) throw std::invalid_argument("write_state: elements kind has the wrong length");
    if (dem.elements.id.size() != n) throw std::invalid_argument("write_state: elements id has the wrong length");
    if (const std::string problem = id_problem(dem.elements.id, dem.next_id); !problem.empty())
        throw std::invalid_argument("write_state: " + problem);
    require_length(dem.bonds, bond_arrays, dem.bonds.size(), "bonds");
    require_length(dem.contacts, contact_arrays, dem.contacts.size(), "contacts");
    if (dem.bonds.j.size() != dem.bonds.size() || dem.contacts.j.size() != dem.contacts.size())
        throw std::invalid_argument("write_state: bond or contact i and j differ in length");
}

// ---- Reading: every problem is an InputError naming the file, what is wrong and the fix.

class StateReader {
public:
    // fix: what the message ends with (how to get a good file).
    explicit StateReader(const fs::path& path, std::string fix = how_to_fix) : m_path(path), m_fix(std::move(fix)) {
        std::error_code ec;  // a file that cannot be sized is reported by the opening that follows
        m_file_bytes = fs::file_size(path, ec);
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError("state file " + m_path.string() + ": " + what + m_fix);
    }

    h5::Dataset dataset(hid_t group, const std::string& where, const char* name) const {
        if (!h5::link_exists(group, name)) fail("it has no dataset " + where + "/" + name);
        return h5::open_dataset(group, name);
    }
    h5::Group group(hid_t parent, const std::string& where, const char* name) const {
        if (!h5::link_exists(parent, name)) fail("it has no group " + where + "/" + name);
        return h5::open_group(parent, name);
    }
    void require_attribute(hid_t obj, const std::string& where, const char* name) const {
        if (!h5::attribute_exists(obj, name)) fail(where + " has no attribute " + name);
    }
    double double_attribute(hid_t obj, const std::string& where, const char* name) const {
        require_attribute(obj, where, name);
        return h5::read_double_attribute(obj, name);
    }
    std::uint64_t uint64_attribute(hid_t obj, const std::string& where, const char* name) const {
        require_attribute(obj, where, name);
        return h5::read_uint64_attribute(obj, name);
    }

    // One 1-D array (io/bounded_array.hpp); read is h5::read_doubles, read_uint8s or read_uint32s.
    template <class Read>
    auto read_array(hid_t group, const std::string& where, const char* name, Read read) const {
        return read_bounded_array(dataset(group, where, name), m_file_bytes, where + "/" + name, read,
                                  [this](const std::string& what) { fail(what); });
    }

    // Reads one array into a member, checking that it has the group's common length.
    template <class Target, class Read>
    void read_into(Target& target, hid_t group, const std::string& where, const char* name, std::size_t length,
                   Read read) const {
        const auto values = read_array(group, where, name, read);
        if (values.size() != length)
            fail(where + "/" + name + " has " + std::to_string(values.size()) + " values, but " + where + " has " +
                 std::to_string(length) + " entries (arrays of unequal length)");
        target.assign(values.begin(), values.end());
    }

    template <class Owner, std::size_t N>
    void read_arrays(Owner& owner, hid_t group, const std::string& where, std::size_t length,
                     const std::array<DoubleArray<Owner>, N>& arrays) const {
        for (const auto& a : arrays) read_into(owner.*a.member, group, where, a.name, length, h5::read_doubles);
    }

    // i and j of bonds or contacts: equal length, and indices of elements that exist.
    template <class Pairs>
    std::size_t read_pairs(Pairs& pairs, hid_t group, const std::string& where, std::size_t elements) const {
        const std::vector<std::uint32_t> i = read_array(group, where, "i", h5::read_uint32s);
        pairs.i.assign(i.begin(), i.end());
        const std::size_t length = i.size();
        read_into(pairs.j, group, where, "j", length, h5::read_uint32s);
        for (std::size_t k = 0; k < length; ++k) {
            if (pairs.i[k] >= elements || pairs.j[k] >= elements)
                fail(where + " entry " + std::to_string(k) + " joins elements " + std::to_string(pairs.i[k]) + " and " +
                     std::to_string(pairs.j[k]) + ", but the file holds " + std::to_string(elements) + " elements");
            if (pairs.i[k] == pairs.j[k])
                fail(where + " entry " + std::to_string(k) + " joins element " + std::to_string(pairs.i[k]) +
                     " to itself");
            // Written as the DEM keeps them: the smaller index first. A bond's
            // stored loads are signed from i to j, so a swapped pair is not the same bond.
            if (pairs.i[k] > pairs.j[k])
                fail(where + " entry " + std::to_string(k) + " joins elements " + std::to_string(pairs.i[k]) +
                     " and " + std::to_string(pairs.j[k]) + " with the larger index first, which no run writes");
        }
        return length;
    }

    // The neighbour list in the order the DEM builds it, (i, j) strictly
    // increasing: its threads take ranges of i and a rebuild carries the
    // tangential history over by merging (melange/neighbour.cpp), so a pair
    // out of order would lose its history and a repeated one count twice.
    // Bonds need no order (the DEM sorts them) but each pair once.
    void require_ordered(std::span<const std::uint32_t> i, std::span<const std::uint32_t> j,
                         const std::string& where, bool sorted) const {
        const auto key = [&](std::size_t k) { return std::uint64_t{i[k]} << 32 | j[k]; };
        std::vector<std::uint64_t> keys(i.size());
        for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = key(k);
        if (sorted) {
            for (std::size_t k = 1; k < keys.size(); ++k)
                if (keys[k] <= keys[k - 1])
                    fail(where + " entry " + std::to_string(k) + " (elements " + std::to_string(i[k]) + " and " +
                         std::to_string(j[k]) + ") is not after entry " + std::to_string(k - 1) + " (elements " +
                         std::to_string(i[k - 1]) + " and " + std::to_string(j[k - 1]) +
                         "): the neighbour list is stored sorted by i, then j, each pair once");
            return;
        }
        std::sort(keys.begin(), keys.end());
        if (const auto twice = std::adjacent_find(keys.begin(), keys.end()); twice != keys.end())
            fail(where + " holds the pair of elements " + std::to_string(*twice >> 32) + " and " +
                 std::to_string(*twice & 0xFFFFFFFFu) + " more than once");
    }

    Elements elements(hid_t state, std::uint64_t version) const;
    void scalars(hid_t state, std::uint64_t version, MelangeState& s) const;

private:
    fs::path m_path;
    std::string m_fix;
    std::uintmax_t m_file_bytes = 0;
};

Elements StateReader::elements(hid_t state, std::uint64_t version) const {
    const std::string where = "/state/elements";
    h5::Group group = this->group(state, "/state", "elements");
    const std::vector<std::uint8_t> kind = read_array(group.id(), where, "kind", h5::read_uint8s);
    Elements stored;  // the file's arrays, before they are rebuilt element by element
    read_arrays(stored, group.id(), where, kind.size(), element_fields);
    read_arrays(stored, group.id(), where, kind.size(), element_state_arrays);
    if (version >= 2) read_into(stored.id, group.id(), where, "id", kind.size(), h5::read_uint64s);
    if (kind.empty()) fail(where + " holds no elements: there is no scene to continue");
    Elements e;
    for (std::size_t k = 0; k < kind.size(); ++k) {
        if (kind[k] > static_cast<std::uint8_t>(melange::Kind::calving))
            fail("element " + std::to_string(k) + " has unknown kind code " + std::to_string(kind[k]) +
                 " (known: " + kind_codes + ")");
        // What no run writes: a scene of such elements has no stable step or mass.
        const auto positive = [&](double v, const char* name) {
            if (!(v > 0.0) || !std::isfinite(v))
                fail("element " + std::to_string(k) + " has " + name + " = " + std::to_string(v) +
                     "; every element has a positive, finite " + name);
        };
        positive(stored.radius_m[k], "radius_m");
        positive(stored.thickness_m[k], "thickness_m");
        positive(stored.density_kg_m3[k], "density_kg_m3");
        for (const double v : {stored.x_m[k], stored.y_m[k], stored.vx_m_s[k], stored.vy_m_s[k], stored.angle_rad[k],
                               stored.omega_rad_s[k]})
            if (!std::isfinite(v))
                fail("element " + std::to_string(k) + " has a position, velocity or angle that is not finite");
        e.add(stored.x_m[k], stored.y_m[k], stored.radius_m[k], stored.thickness_m[k], stored.density_kg_m3[k],
              static_cast<melange::Kind>(kind[k]));
    }
    e.update_derived();
    // After update_derived, which zeroes wall velocities: the stored values are
    // what the run had, and a continued run must start from exactly those.
    for (auto member : {&Elements::vx_m_s, &Elements::vy_m_s, &Elements::angle_rad, &Elements::omega_rad_s,
                        &Elements::fx_N, &Elements::fy_N, &Elements::torque_N_m})
        e.*member = std::move(stored.*member);
    // Version 1 had no ids: add() numbered the elements 0..n-1, as a run starting from them would.
    if (version >= 2) e.id = std::move(stored.id);
    return e;
}

void StateReader::scalars(hid_t state, std::uint64_t version, MelangeState& s) const {
    for (const auto& f : scalar_fields) s.*f.member = double_attribute(state, "/state", f.name);
    if (version >= 2) s.next_id = uint64_attribute(state, "/state", "next_id");
    if (version >= 3) {
        s.dt_s = double_attribute(state, "/state", "dt_s");
        s.grid_origin_s = double_attribute(state, "/state", "grid_origin_s");
        s.grid_steps = uint64_attribute(state, "/state", "grid_steps");
        s.moved_m = double_attribute(state, "/state", "moved_m");
        if (!(s.dt_s >= 0.0) || !std::isfinite(s.grid_origin_s) || !(s.moved_m >= 0.0))
            fail("/state has a step dt_s, grid_origin_s or moved_m that is negative or not finite");
    }
    // (Files before quasi-static scaling have no time_scale: they ran at 1.)
    if (h5::attribute_exists(state, "time_scale")) {
        s.time_scale = double_attribute(state, "/state", "time_scale");
        if (!(s.time_scale >= 1.0) || !std::isfinite(s.time_scale))
            fail("/state has a time_scale that is below 1 or not finite");
    }
    for (const auto& f : counter_fields) s.bond_counters.*f.member = uint64_attribute(state, "/state", f.name);
    if (version >= 4 && h5::attribute_exists(state, "step_limit_s")) {
        s.has_step_limit = true;
        s.step_limit.value_s = double_attribute(state, "/state", "step_limit_s");
        require_attribute(state, "/state", "step_limit_reason");
        s.step_limit.reason = h5::read_string_attribute(state, "step_limit_reason");
        s.step_limit.element = uint64_attribute(state, "/state", "step_limit_element");
        s.step_limit.partner = uint64_attribute(state, "/state", "step_limit_partner");
        s.step_limit.hypothetical = uint64_attribute(state, "/state", "step_limit_hypothetical") != 0;
        s.limit_thickness_m = double_attribute(state, "/state", "limit_thickness_m");
        for (const auto& f : dem_counter_fields) s.counters.*f.member = uint64_attribute(state, "/state", f.name);
        if (!(s.step_limit.value_s > 0.0) || !(s.limit_thickness_m >= 0.0) || !std::isfinite(s.limit_thickness_m))
            fail("/state has a step_limit_s or limit_thickness_m that is not positive and finite");
    }
    h5::Group channel = group(state, "/state", "channel");
    require_attribute(channel.id(), "/state/channel", "shape");
    const std::string shape = h5::read_string_attribute(channel.id(), "shape");
    if (shape != "straight" && shape != "narrowed")
        fail("/state/channel has unknown shape \"" + shape + "\" (known: straight, narrowed)");
    s.channel.shape = shape == "straight" ? melange::ChannelShape::straight : melange::ChannelShape::narrowed;
    for (const auto& f : channel_fields) s.channel.*f.member = double_attribute(channel.id(), "/state/channel", f.name);
}

MelangeState read_state_group(hid_t file, const StateReader& reader);

h5::File open_state_file(const StateReader& reader, const fs::path& path) {
    if (!fs::exists(path)) {
        if (fs::exists(fjord::partial_path_of(path)))
            reader.fail("it does not exist, only " + fjord::partial_path_of(path).string() +
                        " (incomplete: the run that wrote it stopped before the state was complete)");
        reader.fail("no such file");
    }
    if (!h5::is_hdf5_file(path)) reader.fail("not a fjord state file (not an HDF5 file)");
    // Before HDF5 reads it: on some damaged global heaps HDF5 1.10 loops forever (h5_global_heap.hpp).
    if (const std::string problem = h5::global_heap_problem(path); !problem.empty()) reader.fail("damaged: " + problem);
    h5::File file = h5::open_file_read_only(path);
    if (!h5::link_exists(file.id(), "state"))
        reader.fail(
            "not a fjord state file (it has no /state group; result files, from --out or output.path, are "
            "not state files)");
    return file;
}

}  // namespace

void write_state(const fs::path& path, const MelangeState& dem, const ConfigRecord& config) {
    require_consistent(dem);
    if (dem.elements.size() == 0)
        throw std::invalid_argument("state file " + path.string() +
                                    ": the state holds no elements, no scene to continue; nothing written");
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    h5::File file = h5::create_file(fjord::partial_path_of(path));
    h5::Group config_group = h5::write_config(file.id(), config);
    detail::write_state_group(file.id(), dem);
    // Last, so that a file cut short anywhere above reads as incomplete;
    // <path> is either the old state or the whole new one.
    h5::publish(file, config_group, path);
}

void detail::write_state_group(hid_t file, const MelangeState& dem) {
    require_consistent(dem);
    {
        h5::Group group = h5::create_group(file, "state");
        write_scalars(group.id(), dem);
        write_elements(group.id(), dem.elements);
        if (!dem.half_vx_m_s.empty()) {
            h5::Group half = h5::create_group(group.id(), "half_step");
            write_arrays(half.id(), dem, half_step_arrays);
        }
        h5::Group bonds = h5::create_group(group.id(), "bonds");
        write_pairs(bonds.id(), dem.bonds.i, dem.bonds.j, "sea-ice bond");
        write_arrays(bonds.id(), dem.bonds, bond_arrays);
        h5::Group contacts = h5::create_group(group.id(), "contacts");
        write_pairs(contacts.id(), dem.contacts.i, dem.contacts.j, "neighbour pair");
        write_arrays(contacts.id(), dem.contacts, contact_arrays);
    }
}

MelangeState read_state(const fs::path& path) {
    const StateReader reader(path);
    try {
        const h5::File file = open_state_file(reader, path);
        h5::Group config = reader.group(file.id(), "", "config");
        if (reader.uint64_attribute(config.id(), "/config", "complete") != 1)
            reader.fail(
                "incomplete (/config complete = 0: the run that wrote it stopped before the state was complete)");
        return read_state_group(file.id(), reader);
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {  // an HDF5 call failed: a damaged or foreign file
        reader.fail(std::string("cannot be read (") + e.what() + ")");
    }
}

MelangeState detail::read_state_group(hid_t file, const fs::path& path) {
    const StateReader reader(path, "");
    try {
        return read_state_group(file, reader);
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {
        reader.fail(std::string("cannot be read (") + e.what() + ")");
    }
}

namespace {

MelangeState read_state_group(hid_t file, const StateReader& reader) {
    h5::Group state = reader.group(file, "", "state");
    const std::uint64_t version = reader.uint64_attribute(state.id(), "/state", "format_version");
    if (version < oldest_format_version || version > format_version)
        reader.fail("format version " + std::to_string(version) + ", this program reads versions " +
                    std::to_string(oldest_format_version) + " to " + std::to_string(format_version));
    MelangeState s;
    reader.scalars(state.id(), version, s);
    s.elements = reader.elements(state.id(), version);
    const std::size_t n = s.elements.size();
    if (version < 2) s.next_id = n;
    if (const std::string problem = id_problem(s.elements.id, s.next_id); !problem.empty()) reader.fail(problem);
    h5::Group bonds = reader.group(state.id(), "/state", "bonds");
    const std::size_t b = reader.read_pairs(s.bonds, bonds.id(), "/state/bonds", n);
    reader.require_ordered(s.bonds.i, s.bonds.j, "/state/bonds", false);
    reader.read_arrays(s.bonds, bonds.id(), "/state/bonds", b, bond_arrays);
    h5::Group contacts = reader.group(state.id(), "/state", "contacts");
    const std::size_t c = reader.read_pairs(s.contacts, contacts.id(), "/state/contacts", n);
    reader.require_ordered(s.contacts.i, s.contacts.j, "/state/contacts", true);
    reader.read_arrays(s.contacts, contacts.id(), "/state/contacts", c, contact_arrays);
    if (h5::link_exists(state.id(), "half_step")) {
        h5::Group half = reader.group(state.id(), "/state", "half_step");
        reader.read_arrays(s, half.id(), "/state/half_step", n, half_step_arrays);
    }
    return s;
}

}  // namespace

}  // namespace fjord::io
