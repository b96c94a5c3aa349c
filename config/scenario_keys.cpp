// The scenario key table (ARCHITECTURE rule 4): every key declared once, with
// name, type, range or words, meaning with unit, and an accessor to its struct
// field. Defaults are read back from a default-constructed ScenarioConfig (and
// CalvingEvent), so the struct initialisers stay the one source of truth.
#include "config/key_builders.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "fjord/units.hpp"

namespace fjord::config::detail {

std::string shortest(double x) {
    std::array<char, 32> buf{};
    return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr);
}

std::string format_real(double x) {
    std::string s = shortest(x);
    if (s.find_first_of(".en") == std::string::npos) s += ".0";  // 'n': inf, nan
    return s;
}

std::string_view table_of(std::string_view key) { return key.substr(0, key.rfind('.')); }

KeyTable key_table() {
    KeyTable t;
    for (auto section :
         {run_keys(), constants_keys(), dem_keys(), bond_keys(), sea_ice_keys(), degree_day_keys(), stand_in_keys(),
          channel_keys(), initial_keys(), glacier_keys(), coupling_keys(), output_keys()})
        for (auto& k : section) t.keys.push_back(std::move(k));
    for (const KeySpec& k : t.keys)
        for (std::size_t dot = k.key.find('.'); dot != std::string_view::npos; dot = k.key.find('.', dot + 1)) {
            const std::string table(k.key.substr(0, dot));
            if (std::find(t.tables.begin(), t.tables.end(), table) == t.tables.end()) t.tables.push_back(table);
        }
    t.tables.push_back("coupling");  // a table without keys yet: accepted empty
    t.event_keys = calving_event_keys();
    return t;
}

const KeySpec* find_key(const KeyTable& t, std::string_view key) {
    const auto it = std::find_if(t.keys.begin(), t.keys.end(), [&](const KeySpec& k) { return k.key == key; });
    return it == t.keys.end() ? nullptr : &*it;
}

const EventKeySpec* find_event_key(const KeyTable& t, std::string_view name) {
    const auto it =
        std::find_if(t.event_keys.begin(), t.event_keys.end(), [&](const EventKeySpec& k) { return k.key == name; });
    return it == t.event_keys.end() ? nullptr : &*it;
}

}  // namespace fjord::config::detail

namespace fjord::config {

std::vector<KeyRule> key_rules() {
    std::vector<KeyRule> out;
    for (const detail::KeySpec& k : detail::key_table().keys) out.push_back(static_cast<const KeyRule&>(k));
    return out;
}

std::vector<KeyRule> calving_event_key_rules() {
    std::vector<KeyRule> out;
    for (const detail::EventKeySpec& k : detail::calving_event_keys()) out.push_back(static_cast<const KeyRule&>(k));
    return out;
}

}  // namespace fjord::config
