// Sweep-file loading: every problem found is reported in one InputError,
// in line order, like the scenario loader's.
#include "ensemble/sweep_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>

#include "config/key_rules.hpp"
#include "config/scenario.hpp"
#include "fjord/toml_guard.hpp"
#include "ensemble/toml_text.hpp"
#include "fjord/error.hpp"

namespace fjord::ensemble {
namespace {

namespace fs = std::filesystem;

struct Issue {
    std::size_t line;
    std::string text;
};

class Issues {
public:
    explicit Issues(std::string origin) : m_origin(std::move(origin)) {}
    void add(const toml::node& at, const std::string& text) { add(at.source().begin.line, text); }
    void add(std::size_t line, const std::string& text) {
        std::string t = m_origin;
        if (line > 0) t += std::string(":") + std::to_string(line);
        t += ": ";
        t += text;
        m_issues.push_back({line, std::move(t)});
    }
    bool empty() const { return m_issues.empty(); }
    [[noreturn]] void raise() {
        std::stable_sort(m_issues.begin(), m_issues.end(), [](const Issue& a, const Issue& b) { return a.line < b.line; });
        if (m_issues.size() == 1) throw InputError(m_issues.front().text);
        std::string text = std::to_string(m_issues.size()) + " problems in the sweep file:";
        for (const Issue& i : m_issues) text += std::string("\n  ") + i.text;
        throw InputError(text);
    }

private:
    std::string m_origin;
    std::vector<Issue> m_issues;
};

std::string range_text(const config::Range& r) {
    std::string out;
    if (r.min) out = (r.min->inclusive ? ">= " : "> ") + number_text(r.min->value);
    if (r.min && r.max) out += " and ";
    if (r.max) out += (r.max->inclusive ? "<= " : "< ") + number_text(r.max->value);
    return out.empty() ? "any" : out;
}

bool in_range(const config::Range& r, double x) {
    if (!std::isfinite(x)) return false;
    if (r.min && (r.min->inclusive ? x < r.min->value : x <= r.min->value)) return false;
    if (r.max && (r.max->inclusive ? x > r.max->value : x >= r.max->value)) return false;
    return true;
}

bool is_number(const toml::node& n) { return n.is_floating_point() || n.is_integer(); }
double number_of(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) return f->get();
    return static_cast<double>(n.as_integer()->get());
}

// The unit in brackets at the end of a key's meaning ("... [m]"), or "1".
std::string unit_of(std::string_view meaning) {
    const auto open = meaning.rfind('[');
    const auto close = meaning.rfind(']');
    if (open == std::string_view::npos || close == std::string_view::npos || close < open + 2 ||
        close + 1 != meaning.size())
        return "1";
    std::string u(meaning.substr(open + 1, close - open - 1));
    return u == "-" ? "1" : u;
}

// What a value must be for the key, or empty when v is acceptable.
std::string value_problem(const config::KeyRule& k, const toml::node& v) {
    using config::KeyType;
    switch (k.type) {
        case KeyType::real:
            if (!is_number(v)) return "a number";
            if (!in_range(k.range, number_of(v))) return std::string("a number ") + range_text(k.range);
            return {};
        case KeyType::integer:
            if (!v.is_integer()) return "an integer";
            if (!in_range(k.range, number_of(v))) return std::string("an integer ") + range_text(k.range);
            return {};
        case KeyType::boolean:
            return v.is_boolean() ? std::string() : "true or false";
        case KeyType::path:
            if (!v.is_string()) return "a string (a file path)";
            if (v.as_string()->get().empty()) return "a non-empty file path";
            return {};
        case KeyType::word: {
            std::string words;
            for (const auto w : k.words) words += (words.empty() ? "" : ", ") + toml_quoted(w);
            if (!v.is_string()) return std::string("one of ") + words;
            const std::string& s = v.as_string()->get();
            if (std::find(k.words.begin(), k.words.end(), s) == k.words.end()) return std::string("one of ") + words;
            return {};
        }
        case KeyType::real_array: {
            const auto* a = v.as_array();
            if (!a) return "an array of numbers";
            for (const toml::node& e : *a)
                if (!is_number(e) || !in_range(k.range, number_of(e)))
                    return std::string("an array of numbers, each ") + range_text(k.range);
            return {};
        }
    }
    return {};
}

// Keys the sweep sets itself, or that no member may share.
std::string reserved_key_problem(std::string_view key) {
    if (key == "run.seed") return "run.seed is set per member from sweep.seeds: list the seeds there";
    if (key == "output.path") return "output.path is set per member (<out_dir>/<member>.h5): remove it";
    if (key == "output.state_path")
        return "output.state_path is set per member when the base scenario writes a state file: remove it";
    return {};
}

// Flattens [values] into (dotted key, list node) in file order: a quoted
// "a.b.c" key and a dotted a.b.c key (nested tables in TOML) read the same.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
    for (const auto& [k, v] : t) {
        std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const auto* sub = v.as_table())
            flatten(*sub, key, out);
        else
            out.emplace_back(std::move(key), &v);
    }
}

// A table of scenario keys ([values], [set]): its entries in file order,
// each with its key's rule, those that are no scenario key or one the sweep
// sets itself reported and left out. `table` names it in the messages;
// keys_given counts the entries before that.
struct KeyEntry {
    std::string key, where;  // where: table."key"
    const toml::node* node;
    config::KeyRule rule;
};

std::vector<KeyEntry> scenario_key_entries(const toml::table& t, const std::string& table, const std::string& not_a_key,
                                           Issues& issues, std::size_t* keys_given = nullptr) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    flatten(t, "", entries);
    if (keys_given) *keys_given = entries.size();
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        const auto& x = a.second->source().begin;
        const auto& y = b.second->source().begin;
        return x.line != y.line ? x.line < y.line : x.column < y.column;
    });
    const std::vector<config::KeyRule> rules = config::key_rules();
    std::vector<KeyEntry> out;
    for (const auto& entry : entries) {
        // (Not a structured binding: clang 14, the ThreadSanitizer build's
        // compiler, cannot capture one in the lambda below.)
        const std::string& key = entry.first;
        const toml::node& node = *entry.second;
        const std::string where = table + ".\"" + key + "\"";
        const auto rule = std::find_if(rules.begin(), rules.end(), [&](const config::KeyRule& r) { return r.key == key; });
        if (rule == rules.end()) {
            issues.add(node, where + ": " + key + " is not a scenario key (fjord keys lists them" + not_a_key + ")");
            continue;
        }
        if (const std::string r = reserved_key_problem(key); !r.empty()) {
            issues.add(node, where + ": " + r);
            continue;
        }
        out.push_back({key, where, &node, *rule});
    }
    return out;
}

void read_values(const toml::table& values, Issues& issues, SweepConfig& c) {
    std::size_t given = 0;
    const std::vector<KeyEntry> entries =
        scenario_key_entries(values, "values", "; [[melange.calving_events]] cannot be swept", issues, &given);
    for (const KeyEntry& entry : entries) {
        const std::string& key = entry.key;
        const std::string& where = entry.where;
        const toml::node* node = entry.node;
        const config::KeyRule& rule = entry.rule;
        const auto* list = node->as_array();
        if (!list || list->empty()) {
            issues.add(*node, where + ": give a non-empty list of values, e.g. " + key + " = [a, b]");
            continue;
        }
        SweptKey s{key, {}, unit_of(rule.meaning), true};
        std::set<std::string> seen;
        for (std::size_t i = 0; i < list->size(); ++i) {
            const toml::node& v = *list->get(i);
            const std::string text = toml_value_text(v);
            if (const std::string want = value_problem(rule, v); !want.empty()) {
                issues.add(v, where + "[" + std::to_string(i) + "] = " + text + ": " + key + " takes " + want);
                continue;
            }
            if (!seen.insert(text).second) {
                issues.add(v, where + "[" + std::to_string(i) + "] = " + text + ": listed twice; each value once");
                continue;
            }
            if (!is_number(v)) s.numeric = false;
            s.values.push_back(text);
        }
        if (!s.numeric) s.units = "text";
        c.keys.push_back(std::move(s));
    }
    if (given == 0) issues.add(values.source().begin.line, "[values] is empty: list at least one scenario key");
}

// [set]: one value per key, checked like a swept value; a key may not be
// both fixed and swept.
void read_fixed(const toml::table& set, Issues& issues, SweepConfig& c) {
    for (const KeyEntry& entry : scenario_key_entries(set, "set", "", issues)) {
        const toml::node& node = *entry.node;
        if (std::any_of(c.keys.begin(), c.keys.end(), [&](const SweptKey& k) { return k.key == entry.key; })) {
            issues.add(node, entry.where + ": " + entry.key + " is also in [values]: fix it or sweep it, not both");
            continue;
        }
        const std::string text = toml_value_text(node);
        if (const std::string want = value_problem(entry.rule, node); !want.empty()) {
            issues.add(node, entry.where + " = " + text + ": " + entry.key + " takes " + want);
            continue;
        }
        c.fixed.push_back(entry.key + "=" + text);
    }
}

// "30min", "2h", "90s", "2d": fjord run's --checkpoint-every.
bool is_duration(const std::string& text) {
    static const std::regex pattern(R"(([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?(s|min|h|d))");
    std::smatch m;
    if (!std::regex_match(text, m, pattern)) return false;
    return std::stod(text) > 0.0;
}

// SLURM's --time: minutes, minutes:seconds, hours:minutes:seconds,
// days-hours, days-hours:minutes, days-hours:minutes:seconds. [s]
std::optional<double> slurm_seconds(const std::string& text) {
    static const std::regex d_hms(R"((?:([0-9]+)-)?([0-9]+):([0-9]+):([0-9]+))");
    static const std::regex d_hm(R"(([0-9]+)-([0-9]+)(?::([0-9]+))?)");
    static const std::regex ms(R"(([0-9]+)(?::([0-9]+))?)");
    std::smatch m;
    const auto num = [&](std::size_t i) { return m[i].matched ? std::stod(m[i].str()) : 0.0; };
    if (std::regex_match(text, m, d_hms)) return num(1) * 86400 + num(2) * 3600 + num(3) * 60 + num(4);
    if (std::regex_match(text, m, d_hm)) return num(1) * 86400 + num(2) * 3600 + num(3) * 60;
    if (std::regex_match(text, m, ms)) return num(1) * 60 + num(2);
    return std::nullopt;
}

// Lead time of the SIGTERM before the time limit (sweep.sbatch: --signal=B:TERM@300).
constexpr double k_signal_lead_s = 300.0;

const toml::node* string_node(const toml::table& t, std::string_view key, const std::string& where, Issues& issues,
                              std::string* into) {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_string()) {
        issues.add(*n, where + " = " + toml_value_text(*n) + ": give a string");
        return nullptr;
    }
    *into = n->as_string()->get();
    return n;
}

void read_slurm(const toml::table& t, Issues& issues, SlurmResources& s) {
    static const std::regex name_chars(R"([A-Za-z0-9._+-]+)");
    static const std::regex mem_size(R"([0-9]+[KMGT]?)");
    for (const auto& [k, v] : t) {
        const std::string key(k.str());
        if (key != "time" && key != "cpus_per_task" && key != "mem" && key != "partition" && key != "job_name")
            issues.add(v, std::string("slurm.") + key + ": unknown key; [slurm] takes time, cpus_per_task, mem, partition, job_name");
    }
    if (const toml::node* n = string_node(t, "time", "slurm.time", issues, &s.time)) {
        const auto seconds = slurm_seconds(s.time);
        if (!seconds)
            issues.add(*n, std::string("slurm.time = ") + toml_quoted(s.time) +
                               ": give SLURM's --time, minutes or [days-]hours:minutes:seconds (e.g. \"04:00:00\")");
        else if (*seconds <= k_signal_lead_s)
            issues.add(*n, std::string("slurm.time = ") + toml_quoted(s.time) +
                               ": must be longer than 5 min, the warning before the limit at which a member "
                               "writes its checkpoint (--signal=B:TERM@300)");
    }
    if (const toml::node* n = t.get("cpus_per_task")) {
        const auto* i = n->as_integer();
        if (!i || i->get() < 1 || i->get() > 1024)
            issues.add(*n, std::string("slurm.cpus_per_task = ") + toml_value_text(*n) + ": give an integer >= 1 and <= 1024");
        else
            s.cpus_per_task = static_cast<int>(i->get());
    }
    if (const toml::node* n = string_node(t, "mem", "slurm.mem", issues, &s.mem); n && !std::regex_match(s.mem, mem_size))
        issues.add(*n, std::string("slurm.mem = ") + toml_quoted(s.mem) + ": give a size in MB or with K, M, G or T (e.g. \"4G\")");
    for (const auto& [key, into] : {std::pair<const char*, std::string*>{"partition", &s.partition},
                                    std::pair<const char*, std::string*>{"job_name", &s.job_name}}) {
        const std::string where = std::string("slurm.") + key;
        if (const toml::node* n = string_node(t, key, where, issues, into); n && !std::regex_match(*into, name_chars))
            issues.add(*n, where + " = " + toml_quoted(*into) +
                               ": give a name of letters, digits and . _ + - only (it goes into the script)");
    }
}

void read_sweep_table(const toml::table& t, const fs::path& file, Issues& issues, SweepConfig& c) {
    for (const auto& [k, v] : t) {
        const std::string key(k.str());
        if (key != "base" && key != "out_dir" && key != "seeds" && key != "checkpoint_every" && key != "average_from_s")
            issues.add(v, std::string("sweep.") + key +
                              ": unknown key; [sweep] takes base, out_dir, seeds, checkpoint_every, average_from_s");
    }
    if (const toml::node* n = t.get("average_from_s")) {
        if (!is_number(*n) || !(number_of(*n) >= 0.0) || !std::isfinite(number_of(*n)))
            issues.add(*n, std::string("sweep.average_from_s = ") + toml_value_text(*n) +
                               ": give a simulated time >= 0 [s], where collect's averaging window starts");
        else
            c.average_from_s = number_of(*n);
    }
    std::string base;
    if (const toml::node* n = string_node(t, "base", "sweep.base", issues, &base)) {
        const fs::path p = fs::absolute(file).parent_path() / base;
        std::error_code ec;
        if (base.empty() || !fs::is_regular_file(p, ec))
            issues.add(*n, std::string("sweep.base = ") + toml_quoted(base) + ": no scenario file " + p.string() +
                               " (the path is relative to the sweep file)");
        else
            c.base = fs::weakly_canonical(p);
    } else if (!t.get("base")) {
        issues.add(t.source().begin.line, "sweep.base is missing: name the base scenario file (relative to this file)");
    }
    std::string out;
    if (const toml::node* n = string_node(t, "out_dir", "sweep.out_dir", issues, &out)) {
        if (out.empty()) issues.add(*n, "sweep.out_dir = \"\": give a directory, or leave the key out");
        c.out_dir = out;
    }
    if (const toml::node* n = string_node(t, "checkpoint_every", "sweep.checkpoint_every", issues, &c.checkpoint_every);
        n && !is_duration(c.checkpoint_every))
        issues.add(*n, std::string("sweep.checkpoint_every = ") + toml_quoted(c.checkpoint_every) +
                           ": give a positive duration with a unit, s, min, h or d (e.g. \"30min\", \"2d\")");
    const toml::node* seeds = t.get("seeds");
    const auto* list = seeds ? seeds->as_array() : nullptr;
    if (!seeds) {
        issues.add(t.source().begin.line, "sweep.seeds is missing: list the run.seed of the members, e.g. seeds = [1, 2, 3]");
    } else if (!list || list->empty()) {
        issues.add(*seeds, std::string("sweep.seeds = ") + toml_value_text(*seeds) + ": give a non-empty list of integers >= 0");
    } else {
        for (std::size_t i = 0; i < list->size(); ++i) {
            const toml::node& s = *list->get(i);
            const auto* v = s.as_integer();
            if (!v || v->get() < 0) {
                issues.add(s, std::string("sweep.seeds[") + std::to_string(i) + "] = " + toml_value_text(s) + ": give an integer >= 0");
                continue;
            }
            const auto seed = static_cast<std::uint64_t>(v->get());
            if (std::find(c.seeds.begin(), c.seeds.end(), seed) != c.seeds.end())
                issues.add(s, std::string("sweep.seeds[") + std::to_string(i) + "] = " + toml_value_text(s) + ": listed twice");
            else
                c.seeds.push_back(seed);
        }
    }
}

toml::table parse(const std::string& text, const std::string& origin) {
    if (const auto hazard = toml_guard::toml_parser_hazard(text))
        throw InputError(std::string("TOML syntax error in ") + origin + " at line " + std::to_string(hazard->line) + ", column " +
                         std::to_string(hazard->column) + ": " + hazard->what);
    try {
        return toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw InputError(std::string("TOML syntax error in ") + origin + " at line " + std::to_string(at.line) + ", column " +
                         std::to_string(at.column) + ": " + std::string(e.description()));
    }
}

}  // namespace

SweepConfig load_sweep_text(const std::string& toml_text, const fs::path& file) {
    const std::string origin = file.string();
    const toml::table doc = parse(toml_text, origin);
    Issues issues(origin);
    SweepConfig c;
    c.file = fs::absolute(file);
    c.slurm.job_name = file.stem().string();
    for (const auto& [k, v] : doc) {
        const std::string key(k.str());
        if (key != "sweep" && key != "values" && key != "set" && key != "slurm")
            issues.add(v, key + ": unknown key; a sweep file has the tables [sweep], [set], [values] and [slurm]");
        else if (!v.is_table())
            issues.add(v, key + ": must be a table ([" + key + "])");
    }
    if (const auto* t = doc["sweep"].as_table())
        read_sweep_table(*t, file, issues, c);
    else if (!doc.contains("sweep"))
        issues.add(0, "no [sweep] table: give base and seeds there");
    if (const auto* t = doc["values"].as_table())
        read_values(*t, issues, c);
    else if (!doc.contains("values"))
        issues.add(0, "no [values] table: list the scenario keys to sweep and their values there");
    if (const auto* t = doc["set"].as_table()) read_fixed(*t, issues, c);
    if (const auto* t = doc["slurm"].as_table()) read_slurm(*t, issues, c.slurm);
    if (!std::regex_match(c.slurm.job_name, std::regex(R"([A-Za-z0-9._+-]+)"))) c.slurm.job_name = "fjord-sweep";
    if (!issues.empty()) issues.raise();
    return c;
}

SweepConfig load_sweep(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError(std::string("no sweep file ") + file.string());
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(std::string("cannot read the sweep file ") + file.string());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return load_sweep_text(text, file);
}

}  // namespace fjord::ensemble
