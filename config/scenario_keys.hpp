#pragma once
// Internal to the scenario loader (scenario.cpp): the key table and its
// vocabulary. Every key is declared once, in scenario_keys.cpp: name, type,
// range or words, meaning with unit, and an accessor to its struct field.
// Not part of the public interface (the rules alone are: key_rules.hpp);
// only the loader's files include it.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "config/key_rules.hpp"
#include "config/scenario.hpp"
#include "melange/calving.hpp"

namespace fjord::config::detail {

// A key's value between TOML and the struct: reals and integers stay apart so
// that `run.seed = 1.5` is refused rather than truncated.
using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

// KeyType, Range, Bound and KeyRule are public (config/key_rules.hpp); these
// spell the ranges of the table.
constexpr Bound gt(double v) { return {v, false}; }
constexpr Bound ge(double v) { return {v, true}; }
constexpr Bound lt(double v) { return {v, false}; }
constexpr Bound le(double v) { return {v, true}; }

constexpr Range unbounded{std::nullopt, std::nullopt};
constexpr Range positive{gt(0), std::nullopt};
constexpr Range non_negative{ge(0), std::nullopt};

// A rule and the accessors of its field in a Target: the scenario for
// ordinary keys, one CalvingEvent for the keys of [[melange.calving_events]].
template <class Target>
struct Spec : KeyRule {
    std::function<void(Target&, const Value&)> set;
    std::function<Value(const Target&)> get;
};
using KeySpec = Spec<ScenarioConfig>;
using EventKeySpec = Spec<melange::CalvingEvent>;

struct KeyTable {
    std::vector<KeySpec> keys;             // in file order; each table's keys are contiguous
    std::vector<std::string> tables;       // every table holding keys: "run", "melange", "melange.contact", ...
    std::vector<EventKeySpec> event_keys;  // the keys of one [[melange.calving_events]] table
};

// The array of tables of prescribed calving events: not a key of the table
// above (it holds a list), so read, echoed and described by its own code.
inline constexpr std::string_view calving_events_key = "melange.calving_events";

KeyTable key_table();
const KeySpec* find_key(const KeyTable& t, std::string_view key);
const EventKeySpec* find_event_key(const KeyTable& t, std::string_view name);
std::string_view table_of(std::string_view key);

// Shortest text that reads back to the same double.
std::string shortest(double x);
// The same, always a TOML float ("40.0", not the integer "40").
std::string format_real(double x);

}  // namespace fjord::config::detail
