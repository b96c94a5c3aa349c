#pragma once
// What each scenario key accepts: name, type, range or words, and for a path
// whether the run reads or writes it. The loader (scenario.cpp) applies these
// rules; key_rules() lists them so that a test can cover every key, including
// keys added later, without a hand-kept list. The fields that hold the values
// and their accessors stay internal (scenario_keys.hpp).
#include <optional>
#include <string_view>
#include <vector>

namespace fjord::config {

enum class KeyType { real, integer, boolean, path, word, real_array };

// A path key names a file the run reads (it must exist when set) or writes.
enum class PathRole { none, input, output };

struct Bound {
    double value;
    bool inclusive;
};

struct Range {
    std::optional<Bound> min, max;
};

struct KeyRule {
    std::string_view key;  // dotted path, as in the file and in --set; an event key: its name in the event
    KeyType type;
    Range range;                                 // real and integer keys; every element of an array key
    std::string_view meaning;                    // one line, unit in brackets
    std::vector<std::string_view> words = {};    // word keys: accepted values
    PathRole path_role = PathRole::none;         // path keys: read or written by the run
};

// The rules of every key, in file order (the names are static strings).
std::vector<KeyRule> key_rules();
// The rules of the keys of one [[melange.calving_events]] table.
std::vector<KeyRule> calving_event_key_rules();

}  // namespace fjord::config
