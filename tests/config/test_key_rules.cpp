// Every key of the table, and every key of a [[melange.calving_events]]
// table, refuses a value it must not take, with a message naming the key.
// The cases are derived from the rules (config/key_rules.hpp), not listed by
// hand: a key added later gets its cases here, and this test fails unless the
// loader refuses them.
#include <catch2/catch.hpp>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "config/key_rules.hpp"
#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "tests/support/temp_dir.hpp"

using Catch::Matchers::Contains;
using fjord::config::Bound;
using fjord::config::KeyRule;
using fjord::config::KeyType;
using fjord::config::PathRole;
namespace fs = std::filesystem;

namespace {

// One invalid value: its TOML text and the words the refusal must hold
// besides the key's name.
struct Case {
    std::string value;
    std::vector<std::string> says;
};

// A TOML float (always with '.' or an exponent): "0.0", "-1e-06", "28.6".
std::string toml_float(double x) {
    std::array<char, 32> buf{};
    std::string s(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

// A value just beyond the bound, on the side it excludes (`below`: a minimum).
double beyond(const Bound& b, bool below, bool integer) {
    const double step = integer ? 1.0 : 1e-6 * std::max(1.0, std::fabs(b.value));
    return below ? b.value - step : b.value + step;
}

std::string number(double x, bool integer) {
    return integer ? std::to_string(static_cast<long long>(x)) : toml_float(x);
}

// Values beyond each finite bound, and an excluded bound itself.
void range_cases(const KeyRule& k, bool integer, std::vector<Case>& out, const std::string& says) {
    for (const bool below : {true, false}) {
        const auto& bound = below ? k.range.min : k.range.max;
        if (!bound) continue;
        out.push_back({number(beyond(*bound, below, integer), integer), {says}});
        if (!bound->inclusive) out.push_back({number(bound->value, integer), {says}});
    }
}

std::vector<Case> cases_of(const KeyRule& k, const fs::path& existing_dir) {
    std::vector<Case> out;
    switch (k.type) {
        case KeyType::real:
            range_cases(k, false, out, "is out of range");
            for (const char* v : {"nan", "inf", "-inf"}) out.push_back({v, {"is not a finite number"}});
            out.push_back({"\"1.0\"", {"must be a number"}});
            break;
        case KeyType::integer:
            range_cases(k, true, out, "is out of range");
            out.push_back({"1.5", {"must be an integer", "got float 1.5"}});
            out.push_back({"nan", {"must be an integer"}});
            break;
        case KeyType::boolean:
            out.push_back({"\"true\"", {"must be true or false", "got string"}});
            break;
        case KeyType::word: {
            Case c{"\"no_such_word\"", {"is not allowed: must be one of"}};
            for (const auto w : k.words) c.says.push_back(fjord::config::toml_string(w));  // quoted
            out.push_back(c);
            out.push_back({"1", {"must be one of"}});
            break;
        }
        case KeyType::path:
            if (k.path_role == PathRole::input)
                out.push_back({"\"no/such/file.data\"", {"does not exist"}});
            // Neither a file to read nor one to write may be a directory.
            out.push_back({fjord::config::toml_string(existing_dir.string()), {"is a directory"}});
            out.push_back({"3", {"must be a string"}});
            break;
        case KeyType::real_array: {
            for (const char* v : {"[1.0, nan]", "[inf]", "[-inf, 0.0]"})
                out.push_back({v, {"holds a number that is not finite"}});
            out.push_back({"[1.0, \"2\"]", {"must be an array of numbers", "an array holding string \"2\""}});
            out.push_back({"1.0", {"must be an array of numbers"}});
            std::vector<Case> elements;
            range_cases(k, false, elements, "every element must be");
            for (Case& c : elements) out.push_back({"[" + c.value + "]", c.says});
            break;
        }
    }
    return out;
}

// The message of the scenario's refusal, or "" if it loads.
std::string refusal(const std::string& text, const fs::path& base) {
    try {
        fjord::config::load_scenario_text(text, base);
    } catch (const fjord::InputError& e) {
        return e.what();
    }
    return {};
}

// "key 'k' = <value> is out of range" anywhere in the message.
bool says_out_of_range(const std::string& message, const std::string& key) {
    const std::string head = "key '" + key + "' = ";
    for (std::size_t at = message.find(head); at != std::string::npos; at = message.find(head, at + 1)) {
        const std::size_t end = message.find(' ', at + head.size());
        if (end != std::string::npos && message.compare(end, 16, " is out of range") == 0) return true;
    }
    return false;
}

struct Keyed {
    std::string name;  // as in messages: "run.seed", "melange.calving_events[0].start_s"
    std::string scenario_prefix;  // what goes before "name = value"
    std::string leaf;
    KeyRule rule;
};

std::vector<Keyed> every_key() {
    std::vector<Keyed> out;
    for (const KeyRule& k : fjord::config::key_rules()) out.push_back({std::string(k.key), "", std::string(k.key), k});
    for (const KeyRule& k : fjord::config::calving_event_key_rules())
        out.push_back({"melange.calving_events[0]." + std::string(k.key), "[[melange.calving_events]]\n",
                       std::string(k.key), k});
    return out;
}

}  // namespace

TEST_CASE("key_rules lists every key fjord keys describes", "[config][keys]") {
    const std::string table = fjord::config::describe_keys();
    std::size_t rows = 0;
    for (std::size_t at = table.find("\n| "); at != std::string::npos; at = table.find("\n| ", at + 1)) ++rows;
    const std::vector<Keyed> keys = every_key();
    CHECK(rows == keys.size());
    for (const Keyed& k : keys) {
        const std::string row = k.scenario_prefix.empty() ? k.name : "melange.calving_events[]." + k.leaf;
        CHECK_THAT(table, Contains("| " + row + " "));
    }
}

TEST_CASE("every key refuses a value out of its range or of the wrong kind, naming the key", "[config][keys]") {
    const fjord::testing::TempDir dir;
    REQUIRE(refusal("", dir.path()).empty());  // the defaults load: every refusal below is the key's own
    std::size_t cases = 0;
    for (const Keyed& k : every_key()) {
        const std::vector<Case> invalid = cases_of(k.rule, dir.path());
        INFO("key " << k.name);
        CHECK_FALSE(invalid.empty());
        for (const Case& c : invalid) {
            const std::string text = k.scenario_prefix + k.leaf + " = " + c.value + "\n";
            INFO("scenario:\n" << text);
            const std::string message = refusal(text, dir.path());
            CHECK_THAT(message, Contains("key '" + k.name + "'"));
            for (const std::string& s : c.says) CHECK_THAT(message, Contains(s));
            ++cases;
        }
    }
    CHECK(cases > 5 * every_key().size());
}

TEST_CASE("an inclusive bound itself is not out of range", "[config][keys]") {
    const fjord::testing::TempDir dir;
    for (const Keyed& k : every_key()) {
        if (k.rule.type != KeyType::real && k.rule.type != KeyType::integer) continue;
        const bool integer = k.rule.type == KeyType::integer;
        for (const auto& bound : {k.rule.range.min, k.rule.range.max}) {
            if (!bound || !bound->inclusive) continue;
            const std::string text = k.scenario_prefix + k.leaf + " = " + number(bound->value, integer) + "\n";
            INFO("scenario:\n" << text);
            // It may still be refused for what it implies (a cross-key check), not for its range.
            CHECK_FALSE(says_out_of_range(refusal(text, dir.path()), k.name));
        }
    }
}
