#pragma once
// Internal to config/: the factories that declare a key (name, type, range,
// meaning and the accessor of its field), used by the keys_*.cpp files, one
// per scenario section. Each factory takes `field`, a generic lambda returning
// a reference to the bound member, so one accessor serves both the setter and
// the const getter.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "config/scenario_keys.hpp"
#include "fjord/units.hpp"

namespace fjord::config::detail {

using melange::CalvingEvent;
using melange::ChannelShape;
using melange::TerminusEdge;

// The value in file units that converts back to exactly `si`, the shortest
// such decimal, so the echoed scenario reloads to a bit-identical config.
inline double to_file_units(double si, double divisor) {
    const double guess = si * divisor;
    double best = guess;
    std::size_t best_length = std::numeric_limits<std::size_t>::max();
    double candidate = guess;
    for (int i = 0; i < 4; ++i) candidate = std::nextafter(candidate, -HUGE_VAL);
    for (int i = 0; i < 9; ++i, candidate = std::nextafter(candidate, HUGE_VAL)) {
        const std::size_t length = format_real(candidate).size();
        if (candidate / divisor == si && length < best_length) {
            best = candidate;
            best_length = length;
        }
    }
    return best;
}

// Target is the struct the field lives in: the scenario, or one calving event.
template <class Target = ScenarioConfig, class Field>
Spec<Target> real(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](Target& c, const Value& v) { field(c) = std::get<double>(v); };
    const auto get = [field](const Target& c) { return Value{field(c)}; };
    return {{key, KeyType::real, range, meaning}, set, get};
}

// A real key given in file units: SI value = file value / divisor.
template <class Field>
KeySpec scaled_real(std::string_view key, Field field, double divisor, Range range, std::string_view meaning) {
    const auto set = [field, divisor](ScenarioConfig& c, const Value& v) { field(c) = std::get<double>(v) / divisor; };
    const auto get = [field, divisor](const ScenarioConfig& c) { return Value{to_file_units(field(c), divisor)}; };
    return {{key, KeyType::real, range, meaning}, set, get};
}

template <class Field>
KeySpec integer(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) {
        field(c) = static_cast<std::remove_cvref_t<decltype(field(c))>>(std::get<std::int64_t>(v));
    };
    const auto get = [field](const ScenarioConfig& c) { return Value{static_cast<std::int64_t>(field(c))}; };
    return {{key, KeyType::integer, range, meaning}, set, get};
}

template <class Field>
KeySpec boolean(std::string_view key, Field field, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<bool>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{static_cast<bool>(field(c))}; };
    return {{key, KeyType::boolean, unbounded, meaning}, set, get};
}

// An array of numbers; `range` applies to every element.
template <class Field>
KeySpec real_array(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<std::vector<double>>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{field(c)}; };
    return {{key, KeyType::real_array, range, meaning}, set, get};
}

// A file the run reads (PathRole::input: refused at load unless it exists)
// or writes (PathRole::output).
template <class Field>
KeySpec path(std::string_view key, Field field, PathRole role, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<std::string>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{field(c).string()}; };
    return {{key, KeyType::path, unbounded, meaning, {}, role}, set, get};
}

template <class Enum>
using Choices = std::vector<std::pair<std::string_view, Enum>>;

template <class Field, class Enum>
KeySpec word(std::string_view key, Field field, Choices<Enum> choices, std::string_view meaning) {
    const auto set = [field, choices](ScenarioConfig& c, const Value& v) {
        for (const auto& [name, e] : choices)
            if (name == std::get<std::string>(v)) field(c) = e;
    };
    const auto get = [field, choices](const ScenarioConfig& c) {
        for (const auto& [name, e] : choices)
            if (e == field(c)) return Value{std::string(name)};
        return Value{std::string()};  // unreachable: every enumerator has a word
    };
    std::vector<std::string_view> words;
    for (const auto& choice : choices) words.push_back(choice.first);
    return {{key, KeyType::word, unbounded, meaning, std::move(words)}, set, get};
}

inline constexpr double per_day = units::seconds_per_day;
inline constexpr double per_year = units::seconds_per_year;
inline constexpr double per_degree = 180.0 / 3.14159265358979323846;

// The sections of the key table, in file order (keys_*.cpp).
std::vector<KeySpec> run_keys();
std::vector<KeySpec> constants_keys();
std::vector<KeySpec> dem_keys();
std::vector<KeySpec> bond_keys();
std::vector<KeySpec> sea_ice_keys();
std::vector<KeySpec> degree_day_keys();
std::vector<KeySpec> stand_in_keys();
std::vector<KeySpec> channel_keys();
std::vector<KeySpec> initial_keys();
std::vector<EventKeySpec> calving_event_keys();
std::vector<KeySpec> glacier_keys();
std::vector<KeySpec> coupling_keys();
std::vector<KeySpec> output_keys();

}  // namespace fjord::config::detail
