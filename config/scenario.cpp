// Scenario loading (ARCHITECTURE rule 4). Every key is declared once, in the
// key table of scenario_keys.cpp; this file reads TOML (and --set overrides)
// against that table, derives the fields that are not keys, runs the
// cross-key checks, echoes the resolved scenario and describes the keys.
//
// Errors: every problem found is reported, in one InputError. File problems
// come first, in line order, then override problems in the order given; the
// cross-key checks run only when every key was acceptable on its own (a
// relation between two bad values says nothing useful).
#include "config/scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string_view>
#include <utility>
#include <variant>

#include "config/bounds.hpp"
#include "config/scenario_keys.hpp"
#include "fjord/toml_guard.hpp"
#include "fjord/error.hpp"
#include "fjord/limits.hpp"
#include "fjord/output_names.hpp"

namespace fjord::config {
namespace {

namespace fs = std::filesystem;
using namespace detail;
using toml_guard::is_utf8;
using toml_guard::toml_parser_hazard;
using melange::ChannelShape;

// ---- formatting: values as TOML, used in messages and in the resolved echo

}  // namespace

std::string toml_string(std::string_view s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\') {
            out += '\\';
            out += ch;
        } else if (u < 0x20 || u == 0x7f) {
            std::array<char, 8> esc{};
            std::snprintf(esc.data(), esc.size(), "\\u%04X", static_cast<unsigned>(u));
            out += esc.data();
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

namespace {

std::string format_value(const Value& v) {
    if (const auto* x = std::get_if<double>(&v)) return format_real(*x);
    if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
    if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
    if (const auto* xs = std::get_if<std::vector<double>>(&v)) {
        std::string out = "[";
        for (std::size_t i = 0; i < xs->size(); ++i) out += (i ? ", " : "") + format_real((*xs)[i]);
        return out + "]";
    }
    return toml_string(std::get<std::string>(v));
}

std::string join(const std::vector<std::string_view>& words, std::string_view separator, bool quote) {
    std::string out;
    for (const auto w : words) {
        if (!out.empty()) out += separator;
        out += quote ? toml_string(w) : std::string(w);
    }
    return out;
}

std::string range_text(const Range& r) {
    std::string out;
    if (r.min) out = (r.min->inclusive ? ">= " : "> ") + shortest(r.min->value);
    if (r.min && r.max) out += " and ";
    if (r.max) out += (r.max->inclusive ? "<= " : "< ") + shortest(r.max->value);
    return out.empty() ? "any" : out;
}

std::string allowed_text(const KeyRule& k) {
    switch (k.type) {
        case KeyType::real:
        case KeyType::integer:
            return range_text(k.range);
        case KeyType::boolean:
            return "true, false";
        case KeyType::path:
            return "file path";
        case KeyType::word:
            return join(k.words, ", ", false);
        case KeyType::real_array:
            return k.range.min || k.range.max ? "each element " + range_text(k.range) : "any";
    }
    return {};
}

std::string_view type_name(KeyType t) {
    switch (t) {
        case KeyType::real:
            return "float";
        case KeyType::integer:
            return "integer";
        case KeyType::boolean:
            return "bool";
        case KeyType::path:
            return "string";
        case KeyType::word:
            return "enum";
        case KeyType::real_array:
            return "array of float";
    }
    return {};
}

// ---- validation of one value

std::string expected_type(const KeyRule& k) {
    switch (k.type) {
        case KeyType::real:
            return "a number";
        case KeyType::integer:
            return "an integer";
        case KeyType::boolean:
            return "true or false";
        case KeyType::path:
            return "a string";
        case KeyType::word:
            return "one of " + join(k.words, ", ", true);
        case KeyType::real_array:
            return "an array of numbers";
    }
    return {};
}

bool is_number(const toml::node& n) { return n.is_floating_point() || n.is_integer(); }

std::string describe_node(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string:
            return "string " + toml_string(n.as_string()->get());
        case toml::node_type::integer:
            return "integer " + std::to_string(n.as_integer()->get());
        case toml::node_type::floating_point:
            return "float " + format_real(n.as_floating_point()->get());
        case toml::node_type::boolean:
            return std::string("boolean ") + (n.as_boolean()->get() ? "true" : "false");
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            // Name the element that is not a number: "got an array" alone would
            // not say what is wrong with `[0, "1 h"]`.
            for (const toml::node& e : *n.as_array())
                if (!is_number(e)) return "an array holding " + describe_node(e);
            return "an array";
        default:
            return "a date or time";
    }
}

double number_of(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) return f->get();
    return static_cast<double>(n.as_integer()->get());
}

// The node's value as the key's type, or nullopt when the TOML type does not fit.
std::optional<Value> value_of(const KeyRule& k, const toml::node& n) {
    switch (k.type) {
        case KeyType::real:
            if (is_number(n)) return Value{number_of(n)};
            return std::nullopt;
        case KeyType::integer:
            if (const auto* i = n.as_integer()) return Value{i->get()};
            return std::nullopt;
        case KeyType::boolean:
            if (const auto* b = n.as_boolean()) return Value{b->get()};
            return std::nullopt;
        case KeyType::path:
        case KeyType::word:
            if (const auto* s = n.as_string()) return Value{s->get()};
            return std::nullopt;
        case KeyType::real_array: {
            const auto* a = n.as_array();
            if (!a) return std::nullopt;
            std::vector<double> xs;
            for (const toml::node& e : *a) {
                if (!is_number(e)) return std::nullopt;
                xs.push_back(number_of(e));
            }
            return Value{std::move(xs)};
        }
    }
    return std::nullopt;
}

bool contains(const std::vector<std::string_view>& words, std::string_view w) {
    return std::find(words.begin(), words.end(), w) != words.end();
}

bool within(const Range& r, double x) {
    const bool above = !r.min || x > r.min->value || (r.min->inclusive && x == r.min->value);
    const bool below = !r.max || x < r.max->value || (r.max->inclusive && x == r.max->value);
    return above && below;
}

// What is wrong with a value of the right type, or nullopt if nothing.
// `name` is the key as the user wrote it (for an event: with its index).
std::optional<std::string> value_problem(const KeyRule& k, const std::string& name, const Value& v) {
    const std::string subject = "key '" + name + "' = " + format_value(v);
    switch (k.type) {
        case KeyType::path:
        case KeyType::boolean:
            return std::nullopt;
        case KeyType::word: {
            const std::string& w = std::get<std::string>(v);
            if (contains(k.words, w)) return std::nullopt;
            return subject + " is not allowed: must be one of " + join(k.words, ", ", true);
        }
        case KeyType::real_array:
            for (const double x : std::get<std::vector<double>>(v)) {
                if (!std::isfinite(x)) return subject + " holds a number that is not finite";
                if (!within(k.range, x))
                    return subject + " is out of range: every element must be " + range_text(k.range);
            }
            return std::nullopt;
        case KeyType::real:
        case KeyType::integer: {
            const double x =
                k.type == KeyType::real ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
            if (!std::isfinite(x)) return subject + " is not a finite number";
            if (!within(k.range, x)) return subject + " is out of range: must be " + range_text(k.range);
            return std::nullopt;
        }
    }
    return std::nullopt;
}

// ---- suggestions for unknown names

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
            diagonal = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
        }
    }
    return row[b.size()];
}

// The known name a typo most likely meant: the nearest by edit distance when it
// is close, else the only name with the same last part (a key in the wrong table).
// Names whose length alone puts them too far (the distance is at least the
// difference in length) are not compared: the cost of edit_distance is the
// product of the lengths: a 4 kB unknown key (the fuzzer writes such) took
// 2 s against every name in the sanitizer build, under 0.02 s now.
std::string suggestion(std::string_view unknown, const std::vector<std::string>& names) {
    const std::size_t close = std::max<std::size_t>(2, unknown.size() / 4);
    std::string nearest;
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (const auto& n : names) {
        if (std::max(n.size(), unknown.size()) - std::min(n.size(), unknown.size()) > close) continue;
        if (const std::size_t d = edit_distance(unknown, n); d < best) {
            best = d;
            nearest = n;
        }
    }
    if (best <= close) return nearest;
    const std::string_view leaf = unknown.substr(unknown.rfind('.') + 1);
    std::vector<std::string> same_leaf;
    for (const auto& n : names)
        if (std::string_view(n).substr(n.rfind('.') + 1) == leaf) same_leaf.push_back(n);
    return same_leaf.size() == 1 ? same_leaf.front() : std::string();
}

// ---- applying a TOML document or an override to the config

struct Issue {
    std::size_t line;  // for ordering file problems; 0 for overrides and checks
    std::string text;
};

struct Context {
    const KeyTable& table;
    ScenarioConfig& config;
    std::vector<Issue>& issues;
    std::set<std::string>& given;  // keys the file or an override set
    std::string origin;  // "scenario.toml" (a line is appended) or "override 'k=v'"
    bool has_lines;

    std::string where(const toml::node& n) const {
        return has_lines ? origin + ":" + std::to_string(n.source().begin.line) : origin;
    }
    void report(const toml::node& n, std::string text) const {
        issues.push_back({has_lines ? n.source().begin.line : 0, std::move(text)});
    }
};

std::string child_path(const std::string& path, std::string_view name) {
    return path.empty() ? std::string(name) : path + "." + std::string(name);
}

void apply_node(const Context& ctx, const std::string& path, const toml::node& node);

void apply_table(const Context& ctx, const std::string& path, const toml::table& table) {
    for (auto&& [name, child] : table) apply_node(ctx, child_path(path, name.str()), child);
}

void report_unknown(const Context& ctx, const std::string& path, const toml::node& node) {
    std::vector<std::string> names;
    if (node.is_table())
        names = ctx.table.tables;
    else
        for (const KeySpec& k : ctx.table.keys) names.emplace_back(k.key);
    names.emplace_back(calving_events_key);  // a table in the file, an array to toml++
    const std::string guess = suggestion(path, names);
    ctx.report(node, std::string(node.is_table() ? "unknown table '" : "unknown key '") + path + "' in " +
                         ctx.where(node) + (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
}

// The node's value for the key `name` with rule `k`, or nullopt after
// reporting why it is not acceptable.
std::optional<Value> checked_value(const Context& ctx, const KeyRule& k, const std::string& name,
                                   const toml::node& node) {
    std::optional<Value> v = value_of(k, node);
    if (!v) {
        ctx.report(node, "key '" + name + "' must be " + expected_type(k) + ", got " + describe_node(node) + " (" +
                             ctx.where(node) + ")");
    } else if (const auto problem = value_problem(k, name, *v)) {
        ctx.report(node, *problem + " (" + ctx.where(node) + ")");
        v.reset();
    }
    return v;
}

std::string event_name(std::size_t index) {
    return std::string(calving_events_key) + "[" + std::to_string(index) + "]";
}

// One [[melange.calving_events]] table; keys left out keep the CalvingEvent default.
melange::CalvingEvent read_calving_event(const Context& ctx, std::size_t index, const toml::table& table) {
    melange::CalvingEvent event;
    const std::string prefix = event_name(index) + ".";
    for (auto&& [name, child] : table) {
        const std::string full = prefix + std::string(name.str());
        if (const EventKeySpec* k = find_event_key(ctx.table, name.str())) {
            if (const auto v = checked_value(ctx, *k, full, child)) k->set(event, *v);
            continue;
        }
        std::vector<std::string> names;
        for (const EventKeySpec& k : ctx.table.event_keys) names.push_back(prefix + std::string(k.key));
        const std::string guess = suggestion(full, names);
        ctx.report(child, std::string(child.is_table() ? "unknown table '" : "unknown key '") + full + "' in " +
                              ctx.where(child) + (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
    }
    return event;
}

// The events are a list, which a single `key=value` cannot extend or edit
// in a way that reads clearly, so they come from the file only.
void apply_calving_events(const Context& ctx, const toml::node& node) {
    if (!ctx.has_lines) {
        ctx.report(node, std::string(calving_events_key) + " cannot be set by --set (" + ctx.origin +
                             "): give the events as [[melange.calving_events]] tables in the scenario file");
        return;
    }
    const auto* list = node.as_array();
    if (!list) {
        ctx.report(node, "key '" + std::string(calving_events_key) +
                             "' must be an array of tables ([[melange.calving_events]]), got " + describe_node(node) +
                             " (" + ctx.where(node) + ")");
        return;
    }
    for (std::size_t i = 0; i < list->size(); ++i) {
        const toml::node& item = *list->get(i);
        if (const auto* t = item.as_table())
            ctx.config.melange.calving_events.push_back(read_calving_event(ctx, i, *t));
        else
            ctx.report(item, "key '" + event_name(i) + "' must be a table of keys, got " + describe_node(item) + " (" +
                                 ctx.where(item) + ")");
    }
}

// `melange.calving_events`, or a path into one of its events (an override
// such as `melange.calving_events[0].start_s=5`, refused with the same reason).
bool is_calving_events_path(std::string_view path) {
    if (!path.starts_with(calving_events_key)) return false;
    const std::string_view rest = path.substr(calving_events_key.size());
    return rest.empty() || rest.front() == '[' || rest.front() == '.';
}

void apply_node(const Context& ctx, const std::string& path, const toml::node& node) {
    if (const KeySpec* k = find_key(ctx.table, path)) {
        if (const auto v = checked_value(ctx, *k, path, node)) {
            k->set(ctx.config, *v);
            ctx.given.insert(path);
        }
    } else if (is_calving_events_path(path)) {  // from a file only the list itself; --set: any of it
        apply_calving_events(ctx, node);
    } else if (std::find(ctx.table.tables.begin(), ctx.table.tables.end(), path) == ctx.table.tables.end()) {
        report_unknown(ctx, path, node);
    } else if (const auto* t = node.as_table()) {
        apply_table(ctx, path, *t);
    } else {
        ctx.report(node, "key '" + path + "' must be a table of keys, got " + describe_node(node) + " (" +
                             ctx.where(node) + ")");
    }
}

// `value` as a TOML value, or, when it is not one, as a bare string, so that
// `--set melange.channel.shape=straight` needs no shell-escaped quotes.
toml::table parse_override_value(const std::string& value) {
    const std::string text = "v = " + value;
    try {
        if (!toml_parser_hazard(text)) {  // else not TOML toml++ can read (toml_guard.hpp): a string
            toml::table t = toml::parse(text);
            if (t.size() == 1) return t;
        }
    } catch (const toml::parse_error&) {
        // not a TOML value: taken as a string below
    }
    toml::table t;
    t.insert("v", value);
    return t;
}

// "key=value" -> (key, value text); none without a key before the '='.
std::optional<std::pair<std::string, std::string>> split_override(const std::string& text) {
    const auto eq = text.find('=');
    const auto key_begin = text.find_first_not_of(" \t");
    if (eq == std::string::npos || key_begin >= eq) return std::nullopt;
    const auto key_end = text.find_last_not_of(" \t", eq - 1) + 1;  // `--set "key = value"` works too
    return std::pair{text.substr(key_begin, key_end - key_begin), text.substr(eq + 1)};
}

void apply_override(const KeyTable& table, ScenarioConfig& config, std::vector<Issue>& issues,
                    std::set<std::string>& given, const std::string& text) {
    const auto split = split_override(text);
    if (!split) {
        issues.push_back({0, "override '" + text + "' must have the form key=value"});
        return;
    }
    // A value with bytes that are not UTF-8 could be taken as a bare string,
    // but no TOML string holds it: the echo of the scenario would not load.
    if (!is_utf8(split->second)) {
        issues.push_back({0, "override '" + text + "': the value is not UTF-8 text, which a scenario holds only"});
        return;
    }
    const toml::table parsed = parse_override_value(split->second);
    const Context ctx{table, config, issues, given, "override '" + text + "'", false};
    apply_node(ctx, split->first, *parsed.get("v"));
}

// glacier.preset sets the starting value of every other glacier.* key, so it
// is applied first (the last override wins, as for any key); the key itself
// is then read again in file order like the others.
void apply_glacier_preset(const toml::table& doc, const std::vector<std::string>& overrides, ScenarioConfig& config,
                          std::vector<Issue>& issues) {
    std::optional<std::string> name;
    if (const auto* v = doc.at_path("glacier.preset").as_string()) name = v->get();
    for (const std::string& o : overrides) {
        const auto split = split_override(o);
        if (!split || split->first != "glacier.preset") continue;
        const toml::table parsed = parse_override_value(split->second);
        if (const auto* w = parsed.get("v")->as_string()) name = w->get();
    }
    if (!name) return;
    try {
        config.glacier.params = glacier::glacier_preset(*name);
    } catch (const InputError& e) {
        issues.push_back({0, e.what()});
    }
}

// ---- after all keys: derived fields and cross-key checks

// Absolute, so the echoed scenario means the same file from any directory.
void make_absolute(fs::path& p, const fs::path& base_dir) {
    if (!p.empty() && p.is_relative()) p = fs::absolute(base_dir / p).lexically_normal();
}

// The per-model keys that follow a shared constant unless given.
struct Follower {
    std::string_view key, constant;
    double& (*field)(ScenarioConfig&);
    double (*shared)(const ScenarioConfig&);
};
constexpr std::array<Follower, 4> followers{{
    {"melange.ice_density_kg_m3", "constants.ice_density_kg_m3",
     [](ScenarioConfig& c) -> double& { return c.melange.ice_density_kg_m3; },
     [](const ScenarioConfig& c) { return c.constants.ice_density_kg_m3; }},
    {"melange.drag.water_density_kg_m3", "constants.water_density_kg_m3",
     [](ScenarioConfig& c) -> double& { return c.melange.dem.drag.water_density_kg_m3; },
     [](const ScenarioConfig& c) { return c.constants.water_density_kg_m3; }},
    {"glacier.ice.ice_density_kg_m3", "constants.ice_density_kg_m3",
     [](ScenarioConfig& c) -> double& { return c.glacier.params.ice.ice_density_kg_m3; },
     [](const ScenarioConfig& c) { return c.constants.ice_density_kg_m3; }},
    {"glacier.ice.water_density_kg_m3", "constants.water_density_kg_m3",
     [](ScenarioConfig& c) -> double& { return c.glacier.params.ice.water_density_kg_m3; },
     [](const ScenarioConfig& c) { return c.constants.water_density_kg_m3; }},
}};

const Follower* follower_of(std::string_view key) {
    for (const Follower& f : followers)
        if (f.key == key) return &f;
    return nullptr;
}

// The shared constants reach each model's own key unless that key was given.
void share_constants(ScenarioConfig& c, const std::set<std::string>& given) {
    for (const Follower& f : followers)
        if (!given.contains(std::string(f.key))) f.field(c) = f.shared(c);
}

void derive(ScenarioConfig& c, const fs::path& base_dir, const std::set<std::string>& given) {
    share_constants(c, given);
    c.glacier.params.mode =
        c.glacier.model == GlacierModel::level0 ? glacier::GlacierMode::level0 : glacier::GlacierMode::two_stage;
    forcing::MelangeStandIn& stand_in = c.forcing.stand_in;
    stand_in.kind = c.melange.model == MelangeModel::surrogate    ? forcing::StandInKind::surrogate
                    : c.melange.model == MelangeModel::prescribed ? forcing::StandInKind::prescribed
                                                                  : forcing::StandInKind::none;
    c.forcing.melt.start_day_of_year = c.forcing.sea_ice.mode == SeaIceMode::degree_days
                                           ? c.forcing.sea_ice.degree_days.start_day_of_year
                                           : c.forcing.sea_ice.seasonal.start_day_of_year;
    InitialConfig& init = c.melange.initial;
    // Both set is an error (cross_key_problems); the source then does not matter.
    init.source = !init.state_file.empty()      ? InitialSource::state
                  : !init.liggghts_data.empty() ? InitialSource::liggghts
                                                : InitialSource::builder;
    make_absolute(init.liggghts_data, base_dir);
    make_absolute(init.state_file, base_dir);
    // One ice density for element masses and form drag.
    c.melange.dem.drag.ice_density_kg_m3 = c.melange.ice_density_kg_m3;
    // The DEM reads its sea-ice settings from DemParams; the scenario keeps
    // them beside the thickness forcing they belong with.
    c.melange.dem.sea_ice = c.melange.sea_ice.bonds;
}

std::string key_value(std::string_view key, double value) {
    return "key '" + std::string(key) + "' = " + format_real(value);
}

// Fraction of the untruncated log-normal inside [r_min, r_max].
double size_mass_inside(const melange::SizeDistribution& s) {
    const auto cdf = [&](double r) {
        return 0.5 * std::erfc(-(std::log(r) - s.log_radius_mean) / (s.log_radius_sd * std::sqrt(2.0)));
    };
    return cdf(s.radius_max_m) - cdf(s.radius_min_m);
}

void check_channel(const ScenarioConfig& c, std::vector<std::string>& out) {
    const melange::ChannelParams& ch = c.melange.channel;
    const double r_min = c.melange.initial.sizes.radius_min_m;
    if (ch.shape == ChannelShape::narrowed && !(ch.narrowing_m < 0.5 * ch.width_m))
        out.push_back(key_value("melange.channel.narrowing_m", ch.narrowing_m) + " must be < half of " +
                      key_value("melange.channel.width_m", ch.width_m) + ", or the narrowed channel closes");
    if (!(ch.wall_spacing_m - 2.0 * ch.wall_radius_m < 2.0 * r_min))
        out.push_back(key_value("melange.channel.wall_spacing_m", ch.wall_spacing_m) +
                      " leaves gaps between wall disks of " +
                      key_value("melange.channel.wall_radius_m", ch.wall_radius_m) + " that icebergs of " +
                      key_value("melange.initial.radius_min_m", r_min) +
                      " pass through: need wall_spacing_m < 2 (wall_radius_m + radius_min_m)");
}

void check_builder(const ScenarioConfig& c, std::vector<std::string>& out) {
    const InitialConfig& in = c.melange.initial;
    if (!(in.sizes.radius_max_m > in.sizes.radius_min_m))
        out.push_back(key_value("melange.initial.radius_max_m", in.sizes.radius_max_m) + " must be > " +
                      key_value("melange.initial.radius_min_m", in.sizes.radius_min_m));
    else if (in.source == InitialSource::builder && size_mass_inside(in.sizes) < 1e-3)
        out.push_back(key_value("melange.initial.log_radius_mean", in.sizes.log_radius_mean) + " and " +
                      key_value("melange.initial.log_radius_sd", in.sizes.log_radius_sd) +
                      " put less than 0.1% of the radii between melange.initial.radius_min_m and radius_max_m: "
                      "the radius sampler would not finish");
    if (in.source != InitialSource::builder) return;
    if (in.melange_length_m + in.buffer_length_m > c.melange.channel.length_m)
        out.push_back(key_value("melange.initial.melange_length_m", in.melange_length_m) + " plus " +
                      key_value("melange.initial.buffer_length_m", in.buffer_length_m) + " exceeds " +
                      key_value("melange.channel.length_m", c.melange.channel.length_m));
    if (in.buffer_length_m > 0 && !(in.buffer_packing_fraction < in.packing_fraction))
        out.push_back(key_value("melange.initial.buffer_packing_fraction", in.buffer_packing_fraction) + " must be < " +
                      key_value("melange.initial.packing_fraction", in.packing_fraction) +
                      ": the buffer is the loosely packed zone");
}

// Table mode: one thickness per time, the times strictly increasing (the
// interpolation looks them up by bisection). Element ranges are checked per key.
void check_sea_ice_table(const forcing::SeaIceThickness& s, std::vector<std::string>& out) {
    const std::string times = "key 'melange.sea_ice.table_time_s'",
                      thicknesses = "key 'melange.sea_ice.table_thickness_m'";
    if (s.table_time_s.empty() || s.table_thickness_m.empty()) {
        out.push_back("key 'melange.sea_ice.mode' = \"table\" needs " + times + " and " + thicknesses +
                      ", both non-empty");
        return;
    }
    if (s.table_time_s.size() != s.table_thickness_m.size()) {
        out.push_back(times + " has " + std::to_string(s.table_time_s.size()) + " values but " + thicknesses + " has " +
                      std::to_string(s.table_thickness_m.size()) + ": one thickness per time");
        return;
    }
    for (std::size_t i = 1; i < s.table_time_s.size(); ++i)
        if (!(s.table_time_s[i] > s.table_time_s[i - 1])) {
            out.push_back(times + " must be strictly increasing (the times of " + thicknesses + "): element " +
                          std::to_string(i) + " = " + format_real(s.table_time_s[i]) + " follows " +
                          format_real(s.table_time_s[i - 1]));
            return;
        }
}

void check_seasonal(const SeasonalSeaIce& s, std::vector<std::string>& out) {
    const std::string p = "melange.sea_ice.seasonal.";
    if (!(s.breakup_thickness_m < s.max_thickness_m))
        out.push_back(key_value(p + "breakup_thickness_m", s.breakup_thickness_m) + " must be < " +
                      key_value(p + "max_thickness_m", s.max_thickness_m) + ", or the ice breaks up as it forms");
    if (s.thinning_start_day == s.freeze_up_day)
        out.push_back(key_value(p + "thinning_start_day", s.thinning_start_day) + " must differ from " +
                      key_value(p + "freeze_up_day", s.freeze_up_day) + ": the ice would have no growth season");
}

void check_sea_ice(const forcing::SeaIceThickness& s, std::vector<std::string>& out) {
    // Like the narrowing of a straight channel, the rules of a mode not in use are not checked.
    if (s.mode == SeaIceMode::table) check_sea_ice_table(s, out);
    if (s.mode == SeaIceMode::seasonal) check_seasonal(s.seasonal, out);
}

// The coupler starts the events in the order given; out of order is a typo
// rather than an intent (equal start times are fine: two blocks at once).
void check_calving_events(const std::vector<melange::CalvingEvent>& events, std::vector<std::string>& out) {
    for (std::size_t i = 1; i < events.size(); ++i)
        if (events[i].start_s < events[i - 1].start_s)
            out.push_back(key_value(event_name(i) + ".start_s", events[i].start_s) + " is before " +
                          key_value(event_name(i - 1) + ".start_s", events[i - 1].start_s) +
                          ": list the calving events in order of start_s");
}

void check_files(const ScenarioConfig& c, std::vector<std::string>& out) {
    const InitialConfig& in = c.melange.initial;
    if (!in.liggghts_data.empty() && !in.state_file.empty())
        out.push_back("key 'melange.initial.liggghts_data' = " + toml_string(in.liggghts_data.string()) +
                      " and key 'melange.initial.state_file' = " + toml_string(in.state_file.string()) +
                      " are both set: a run starts from one of them");
    if (c.output.path.empty()) out.push_back("key 'output.path' must not be empty");
}

// A file the run reads must exist at load (resolved: relative to the
// scenario file), not when the run reaches it; no path names a directory.
void check_path_keys(const KeyTable& t, const ScenarioConfig& c, std::vector<std::string>& out) {
    for (const KeySpec& k : t.keys) {
        if (k.type != KeyType::path) continue;
        const fs::path p = std::get<std::string>(k.get(c));
        if (p.empty()) continue;
        std::error_code ec;
        const bool input = k.path_role == PathRole::input;
        const std::string subject = "key '" + std::string(k.key) + "' = " + toml_string(p.string());
        if (fs::is_directory(p, ec))
            out.push_back(subject + " is a directory: name the file to " + (input ? "read" : "write"));
        else if (input && !fs::exists(p, ec))
            out.push_back(subject + " does not exist (a relative path is taken from the scenario file's directory)");
    }
}

// Every file the run writes (the result, its .partial and XDMF sidecar, the
// state and its .partial) against every file it reads (the scenario, the
// data or state file it starts from) and against each other, before any
// work: a run must never write over its own input or one output over
// another. Paths are compared as the file system resolves them (links,
// "..", hard links of existing files).
void check_output_paths(const ScenarioConfig& c, const std::optional<fs::path>& scenario_file,
                        std::vector<std::string>& out) {
    struct Named {
        fs::path path;
        std::string name;
    };
    std::vector<Named> inputs, outputs;
    if (scenario_file) inputs.push_back({*scenario_file, "the scenario file"});
    const InitialConfig& in = c.melange.initial;
    if (!in.liggghts_data.empty()) inputs.push_back({in.liggghts_data, "key 'melange.initial.liggghts_data'"});
    if (!in.state_file.empty()) inputs.push_back({in.state_file, "key 'melange.initial.state_file'"});
    const auto add_output = [&](const fs::path& p, const std::string& key) {
        outputs.push_back({p, "key '" + key + "'"});
        outputs.push_back({fjord::partial_path_of(p), "the .partial of key '" + key + "'"});
    };
    add_output(c.output.path, "output.path");
    const fs::path sidecar = fjord::sidecar_path_of(c.output.path);
    outputs.push_back({sidecar, "the XDMF sidecar of key 'output.path'"});
    if (!c.output.state_path.empty()) add_output(c.output.state_path, "output.state_path");
    const auto same = [](const fs::path& a, const fs::path& b) {
        std::error_code ea, eb, ee;
        const fs::path ca = fs::weakly_canonical(fs::absolute(a), ea), cb = fs::weakly_canonical(fs::absolute(b), eb);
        if (!ea && !eb && ca == cb) return true;
        return fs::equivalent(a, b, ee) && !ee;
    };
    for (const Named& o : outputs)
        for (const Named& i : inputs)
            if (same(o.path, i.path))
                out.push_back(o.name + " (" + toml_string(o.path.string()) + ") is " + i.name +
                              ": the run would write over its own input; write the run elsewhere (--out, "
                              "output.state_path)");
    for (std::size_t a = 0; a < outputs.size(); ++a)
        for (std::size_t b = a + 1; b < outputs.size(); ++b)
            if (same(outputs[a].path, outputs[b].path))
                out.push_back(outputs[a].name + " and " + outputs[b].name + " are one file (" +
                              toml_string(outputs[a].path.string()) + "): choose names that differ");
}

void check_glacier(const ScenarioConfig& c, std::vector<std::string>& out) {
    if (c.forcing.sea_ice.mode == SeaIceMode::degree_days &&
        forcing::degree_day_ice_survives_summer(c.forcing.sea_ice.degree_days))
        out.push_back("the degree-day sea ice (melange.sea_ice.degree_days) survives the summer, which this law "
                      "does not model: raise melt_m_per_degree_day or mean_air_C, or use mode = \"seasonal\"");
    if (run_kind(c) != RunKind::glacier_only) return;
    try {
        glacier::validate(c.glacier.params);
        forcing::validate(c.forcing.stand_in);
        forcing::validate(c.forcing.melt);
    } catch (const InputError& e) {
        out.push_back(e.what());
    }
}

// The two model keys choose the run; the pairs that make no run are refused,
// and in a run with both models the values they share must agree.
void check_models(const ScenarioConfig& c, const std::set<std::string>& given, std::vector<std::string>& out) {
    const bool dem = c.melange.model == MelangeModel::dem;
    const bool front = c.glacier.model == GlacierModel::prescribed_front;
    if (!dem && front)
        out.push_back("melange.model = a stand-in with glacier.model = \"prescribed_front\" leaves nothing to "
                      "simulate: set glacier.model = \"two_stage\" or \"level0\" for a glacier run, or "
                      "melange.model = \"dem\" for a mélange run");
    if (dem && !front) {
        if (c.coupling.surrogate_phases) {
            // The handover carries the waiting mélange along with the front
            // (run.cpp): rigidly, which only a straight channel allows.
            if (c.melange.channel.shape != melange::ChannelShape::straight ||
                c.melange.initial.source != InitialSource::builder)
                out.push_back("coupling.surrogate_phases = true needs a built straight channel "
                              "(melange.channel.shape = \"straight\"): the handover moves the mélange along the fjord");
            if (!c.melange.calving_events.empty())
                out.push_back("coupling.surrogate_phases = true and [[melange.calving_events]] do not go together: "
                              "a prescribed event may fall in a surrogate phase; remove one of them");
            if (c.coupling.surrogate_quiet_s < c.coupling.calving_duration_s)
                out.push_back(key_value("coupling.surrogate_quiet_s", c.coupling.surrogate_quiet_s) + " is below " +
                              key_value("coupling.calving_duration_s", c.coupling.calving_duration_s) +
                              ": a calved block must be released before the DEM waits");
            if (c.coupling.surrogate_below_thickness_m > c.coupling.surrogate_above_thickness_m)
                out.push_back(key_value("coupling.surrogate_below_thickness_m", c.coupling.surrogate_below_thickness_m) +
                              " is above " +
                              key_value("coupling.surrogate_above_thickness_m", c.coupling.surrogate_above_thickness_m) +
                              ": the DEM would never run outside events; set below <= above");
        }
        if (c.coupling.dt_max_s < c.coupling.dt_min_s)
            out.push_back(key_value("coupling.dt_max_s", c.coupling.dt_max_s) + " is below " +
                          key_value("coupling.dt_min_s", c.coupling.dt_min_s) + ": set dt_max_s >= dt_min_s");
        const auto agree = [&](const char* a, double x, const char* b, double y) {
            if (x != y)
                out.push_back(key_value(a, x) + " contradicts " + key_value(b, y) +
                              ": both models must use one value; set constants.* instead of the per-model keys");
        };
        agree("melange.ice_density_kg_m3", c.melange.ice_density_kg_m3, "glacier.ice.ice_density_kg_m3",
              c.glacier.params.ice.ice_density_kg_m3);
        agree("melange.drag.water_density_kg_m3", c.melange.dem.drag.water_density_kg_m3,
              "glacier.ice.water_density_kg_m3", c.glacier.params.ice.water_density_kg_m3);
        // The glacier's terminus is the DEM's terminus line: one width (a
        // built scene's is the channel's width at the head; an imported one
        // is known once the scene is read).
        if (c.melange.initial.source == InitialSource::builder) {
            const double width = 2.0 * melange::half_width_m(c.melange.channel, c.melange.channel.head_x_m);
            if (std::fabs(c.glacier.params.terminus.width_m - width) > 1e-6 * width)
                out.push_back(key_value("glacier.terminus.width_m", c.glacier.params.terminus.width_m) +
                              " contradicts the channel's width at the terminus, " + format_real(width) +
                              " m (melange.channel.*): set glacier.terminus.width_m to it");
        }
        // The glacier moves the terminus: a prescribed speed would contradict it.
        if (given.contains("melange.terminus.velocity_m_per_day"))
            out.push_back("key 'melange.terminus.velocity_m_per_day' is the speed of a prescribed front; in a run "
                          "with the glacier the glacier moves the terminus: remove it");
    }
}

std::vector<std::string> cross_key_problems(const ScenarioConfig& c, const std::set<std::string>& given) {
    std::vector<std::string> out;
    check_models(c, given, out);
    check_glacier(c, out);
    check_channel(c, out);
    check_builder(c, out);
    check_sea_ice(c.forcing.sea_ice, out);
    check_calving_events(c.melange.calving_events, out);
    check_files(c, out);
    for (std::string& p : resource_problems(c)) out.push_back(std::move(p));
    return out;
}

// ---- the resolved echo and the whole load

// The calving events sit after the last melange key, in the echo and in
// `fjord keys`, so that they read as part of the melange set-up.
std::size_t calving_events_slot(const KeyTable& t) {
    std::size_t slot = 0;
    for (std::size_t i = 0; i < t.keys.size(); ++i)
        if (const std::string_view table = table_of(t.keys[i].key); table == "melange" || table.starts_with("melange."))
            slot = i + 1;
    return slot;
}

std::string echo_line(std::string_view name, const Value& v, std::string_view meaning) {
    std::string line = std::string(name) + " = " + format_value(v);
    line.resize(std::max<std::size_t>(line.size(), 44), ' ');
    return line + "  # " + std::string(meaning) + "\n";
}

std::string calving_events_toml(const KeyTable& t, const std::vector<melange::CalvingEvent>& events) {
    if (events.empty()) return "\n# no prescribed calving events ([[melange.calving_events]] tables)\n";
    std::string out;
    for (const melange::CalvingEvent& event : events) {
        out += "\n[[" + std::string(calving_events_key) + "]]\n";
        for (const EventKeySpec& k : t.event_keys) out += echo_line(k.key, k.get(event), k.meaning);
    }
    return out;
}

// Why a key is not echoed as a value in this kind of run: check_models
// refuses it when given, so as a value the echo would not reload. Empty: it is.
std::string_view refused_in_run(std::string_view key, const ScenarioConfig& c) {
    if (key == "melange.terminus.velocity_m_per_day" && run_kind(c) == RunKind::coupled)
        return "not used: in a run with the glacier the glacier moves the terminus";
    return {};
}

// A per-model key that follows a constant is echoed as a comment unless it
// was given, so the echo reloaded with another constant still follows it;
// so is a key this kind of run refuses (refused_in_run).
std::string resolved_toml(const KeyTable& t, const ScenarioConfig& c, const std::set<std::string>& given) {
    std::string out = "# fjord scenario, resolved: every key with the value used (defaults included)\n";
    const std::size_t events_slot = calving_events_slot(t);
    std::string_view current;
    for (std::size_t i = 0; i < t.keys.size(); ++i) {
        if (i == events_slot) out += calving_events_toml(t, c.melange.calving_events);
        const KeySpec& k = t.keys[i];
        const std::string_view table = table_of(k.key);
        // After the events a header is needed again, even for the same table.
        if (table != current || i == events_slot) out += "\n[" + std::string(table) + "]\n";
        current = table;
        const Follower* f = follower_of(k.key);
        const bool follows = f && !given.contains(std::string(k.key));
        const std::string_view refused = refused_in_run(k.key, c);
        const std::string meaning = follows            ? "follows " + std::string(f->constant)
                                    : !refused.empty() ? std::string(refused)
                                                       : std::string(k.meaning);
        out += (follows || !refused.empty() ? "# " : "") +
               echo_line(k.key.substr(table.size() + 1), k.get(c), meaning);
    }
    if (events_slot == t.keys.size()) out += calving_events_toml(t, c.melange.calving_events);
    return out;
}

toml::table parse_document(const std::string& text, const std::string& origin) {
    if (const auto hazard = toml_parser_hazard(text)) {
        throw InputError("TOML syntax error in " + origin + " at line " + std::to_string(hazard->line) + ", column " +
                         std::to_string(hazard->column) + ": " + hazard->what);
    }
    try {
        return toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw InputError("TOML syntax error in " + origin + " at line " + std::to_string(at.line) + ", column " +
                         std::to_string(at.column) + ": " + std::string(e.description()));
    }
}

[[noreturn]] void throw_issues(const std::vector<Issue>& issues) {
    if (issues.size() == 1) throw InputError(issues.front().text);
    std::string text = std::to_string(issues.size()) + " problems in the scenario:";
    for (const Issue& i : issues) text += "\n  " + i.text;
    throw InputError(text);
}

ScenarioConfig load(const std::string& text, const std::string& origin, const fs::path& base_dir,
                    const std::vector<std::string>& overrides, const std::optional<fs::path>& scenario_file) {
    const KeyTable table = key_table();
    const toml::table doc = parse_document(text, origin);
    ScenarioConfig config;
    std::vector<Issue> issues;
    std::set<std::string> given;
    apply_glacier_preset(doc, overrides, config, issues);
    apply_table(Context{table, config, issues, given, origin, true}, "", doc);
    std::stable_sort(issues.begin(), issues.end(), [](const Issue& a, const Issue& b) { return a.line < b.line; });
    for (const std::string& o : overrides) apply_override(table, config, issues, given, o);
    derive(config, base_dir, given);
    if (issues.empty()) {
        for (std::string& p : cross_key_problems(config, given)) issues.push_back({0, std::move(p)});
        std::vector<std::string> files;
        check_path_keys(table, config, files);
        for (std::string& p : files) issues.push_back({0, std::move(p)});
        if (!config.output.path.empty()) {
            std::vector<std::string> paths;
            check_output_paths(config, scenario_file, paths);
            for (std::string& p : paths) issues.push_back({0, std::move(p)});
        }
    }
    if (!issues.empty()) throw_issues(issues);
    config.resolved_toml = resolved_toml(table, config, given);
    return config;
}

std::string read_file(const fs::path& file) {
    std::error_code ec;
    if (fs::is_directory(file, ec))
        throw InputError("cannot read scenario file '" + file.string() + "': is a directory");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError("cannot read scenario file '" + file.string() + "': " + std::strerror(errno));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError("cannot read scenario file '" + file.string() + "': read failed");
    return text;
}

}  // namespace

ScenarioConfig load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    const fs::path dir = file.parent_path();
    return load(read_file(file), file.string(), dir.empty() ? fs::path(".") : dir, overrides, file);
}

ScenarioConfig load_scenario_text(const std::string& toml_text, const std::filesystem::path& base_dir,
                                  const std::vector<std::string>& overrides) {
    return load(toml_text, "scenario text", base_dir, overrides, std::nullopt);
}

RunKind run_kind(const ScenarioConfig& c) {
    const bool dem = c.melange.model == MelangeModel::dem;
    const bool front = c.glacier.model == GlacierModel::prescribed_front;
    return dem && front ? RunKind::melange_only : dem ? RunKind::coupled : RunKind::glacier_only;
}

namespace {

// The limits of common/fjord/limits.hpp, for the Markdown page.
std::string resource_limits_markdown() {
    namespace l = limits;
    const std::array<std::array<std::string, 3>, 11> rows{{
        {"DEM steps", "run.end_time_s / melange.dt_s; with melange.dt_s = 0, the stable step of the built or "
                      "imported scene (checked once it is known, before the result file); the builder's "
                      "melange.initial.relax_time_s over its step", l::text(l::dem_steps)},
        {"series rows", "run.end_time_s / output.series_interval_s", l::text(l::output_rows)},
        {"profile rows", "run.end_time_s / output.profile_interval_s", l::text(l::output_rows)},
        {"profile bins", "melange.channel.length_m (or an imported channel's length) / output.profile_bin_m",
         l::text(l::profile_bins)},
        {"profile values", "profile rows times bins", l::text(l::profile_values)},
        {"snapshots", "run.end_time_s / output.snapshot_interval_s", l::text(l::snapshots)},
        {"glacier rows, exchanges", "run.end_time_s / output.glacier_interval_s; coupled runs: run.end_time_s / "
                                    "coupling.dt_min_s", l::text(l::output_rows)},
        {"glacier solver steps", "run.end_time_s / glacier.numerics.max_step_s", l::text(l::glacier_steps)},
        {"outflow checks, refreezes", "run.end_time_s / melange.outflow.interval_s (outflow on); run.end_time_s / "
                                      "melange.sea_ice.refreeze_interval_s (refreeze = \"interval\")",
         l::text(l::periodic_checks)},
        {"static disks of a built channel, its extent",
         "walls: 2 (length_m + max(wall_spacing_m, head_room_m)) / wall_spacing_m; terminus line and barrier: "
         "4 width_m / max(wall_spacing_m, 2 wall_radius_m); every disk within the extent of x = 0 (melange.channel.*)",
         l::text(l::channel_disks) + " disks, " + l::text(l::scene_extent_m) + " m"},
        {"icebergs", "built: (melange_length_m packing_fraction + buffer_length_m buffer_packing_fraction) width_m "
                     "/ (pi E[r^2]) of the truncated size distribution; one calving event: the block's width over "
                     "its length (glacier.calving.width_fraction aspect_ratio h_g)",
         l::text(l::icebergs) + " built, " + l::text(l::calved_icebergs) + " per event"},
    }};
    std::string out =
        "\n## Resource limits\n\n"
        "Keys that are each in range can still ask for a run that never ends or fills the disk. Each count below "
        "is checked against its limit before the work it counts starts (at load where the keys alone give it), "
        "and a scenario above one is refused with a message naming the keys, the count, the limit and the fix. "
        "The limits are far above the runs the models are meant for (a year of DEM at 2 ms is 1.6e10 steps); "
        "run.end_time_s itself is at most 1e14 s. Only the counts of the models a run uses are checked.\n\n"
        "| count | from | limit |\n|---|---|---|\n";
    for (const auto& r : rows) out += "| " + r[0] + " | " + r[1] + " | " + r[2] + " |\n";
    return out;
}

}  // namespace

std::string describe_keys(std::string_view prefix, bool markdown) {
    const KeyTable table = key_table();
    const ScenarioConfig defaults;
    using Row = std::array<std::string, 5>;
    std::vector<Row> rows{{"key", "type", "default", "allowed", "meaning"}};
    const auto add_events = [&] {
        const melange::CalvingEvent event_defaults;
        for (const EventKeySpec& k : table.event_keys)
            rows.push_back({std::string(calving_events_key) + "[]." + std::string(k.key),
                            std::string(type_name(k.type)), format_value(k.get(event_defaults)), allowed_text(k),
                            std::string(k.meaning)});
    };
    const std::size_t events_slot = calving_events_slot(table);
    for (std::size_t i = 0; i < table.keys.size(); ++i) {
        if (i == events_slot) add_events();
        const KeySpec& k = table.keys[i];
        rows.push_back({std::string(k.key), std::string(type_name(k.type)), format_value(k.get(defaults)),
                        allowed_text(k), std::string(k.meaning)});
    }
    if (events_slot == table.keys.size()) add_events();
    std::erase_if(rows, [&](const Row& r) { return &r != &rows.front() && !r[0].starts_with(prefix); });
    if (rows.size() == 1) throw InputError("no scenario key starts with '" + std::string(prefix) + "'");
    if (markdown)  // a '|' inside a cell would end it
        for (Row& row : rows)
            for (std::string& cell : row)
                for (std::size_t at = cell.find('|'); at != std::string::npos; at = cell.find('|', at + 2))
                    cell.replace(at, 1, "\\|");
    std::array<std::size_t, 5> width{};
    for (const auto& row : rows)
        for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    std::string out;
    const auto add_row = [&](const Row& row) {
        for (std::size_t i = 0; i < row.size(); ++i)
            out.append("| ").append(row[i]).append(width[i] - row[i].size() + 1, ' ');
        out += "|\n";
    };
    add_row(rows.front());
    for (std::size_t i = 0; i < width.size(); ++i) out.append("|").append(width[i] + 2, '-');
    out += "|\n";
    for (std::size_t r = 1; r < rows.size(); ++r) add_row(rows[r]);
    if (!markdown) return out;
    return "# Scenario keys\n\n"
           "Every key of a scenario file, as `fjord keys --markdown` prints it (a test keeps this page equal to "
           "the program). Keys are `section.subsection.name_unit`; `--set key=value` takes the same names. "
           "Values in SI units unless the name says otherwise.\n\n" +
           out + (prefix.empty() ? resource_limits_markdown() : std::string());  // the whole page only
}

}  // namespace fjord::config
