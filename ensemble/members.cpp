#include "ensemble/members.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "ensemble/toml_text.hpp"

namespace fjord::ensemble {
namespace {

namespace fs = std::filesystem;

// A sweep larger than this is almost certainly a mistake in the lists (and
// its members.tsv and job array would be unwieldy); SLURM's default
// MaxArraySize is 1001.
constexpr std::size_t k_max_members = 100000;

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, sep)) out.push_back(field);
    if (!line.empty() && line.back() == sep) out.emplace_back();
    return out;
}

std::string sanitise(const std::string& text) {
    std::string out;
    for (const char ch : text) {
        const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                        ch == '_' || ch == '+' || ch == '-';
        out += ok ? ch : '_';
    }
    return out;
}

std::string padded(std::size_t i, std::size_t width) {
    std::string s = std::to_string(i);
    return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

}  // namespace

std::string name_part(const std::string& toml_value) {
    std::string v = toml_value;
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') {
        v = v.substr(1, v.size() - 2);
    } else if (!v.empty() && v.front() != '[' && v != "true" && v != "false") {
        // A number: the shortest text ("1.5" for 1.5, "0" for 0.0).
        try {
            std::size_t used = 0;
            const double x = std::stod(v, &used);
            if (used == v.size()) v = number_text(x);
        } catch (const std::exception&) {
            // not a plain number (inf, nan): kept as written
        }
    }
    // Long values (arrays, paths) are cut: the index keeps names distinct.
    std::string s = sanitise(v);
    if (s.size() > 40) s.resize(40);
    return s;
}

std::vector<std::string> short_key_names(const std::vector<SweptKey>& keys) {
    std::vector<std::vector<std::string>> parts;
    for (const SweptKey& k : keys) parts.push_back(split(k.key, '.'));
    std::vector<std::string> names(keys.size());
    for (std::size_t depth = 1;; ++depth) {
        for (std::size_t i = 0; i < keys.size(); ++i) {
            const auto& p = parts[i];
            const std::size_t n = std::min(depth, p.size());
            std::string name;
            for (std::size_t j = p.size() - n; j < p.size(); ++j) name += (name.empty() ? "" : ".") + p[j];
            names[i] = sanitise(name);
        }
        std::vector<std::string> sorted = names;
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) return names;
        // The keys are distinct, so at full depth the names are too.
    }
}

MemberList expand_members(const SweepConfig& sweep, const fs::path& out_dir) {
    MemberList list;
    list.base = sweep.base;
    list.checkpoint_every = sweep.checkpoint_every;
    list.average_from_s = sweep.average_from_s;
    list.keys = sweep.keys;
    std::size_t count = sweep.seeds.size();
    for (const SweptKey& k : sweep.keys) {
        count *= k.values.size();
        if (count > k_max_members)
            throw InputError(sweep.file.string() + ": the sweep has more than " + std::to_string(k_max_members) +
                             " members (the product of the [values] lists and the seeds): shorten the lists");
    }
    const std::vector<std::string> short_names = short_key_names(sweep.keys);
    const std::size_t width = std::max<std::size_t>(3, std::to_string(count - 1).size());
    std::vector<std::string> problems;
    for (std::size_t index = 0; index < count; ++index) {
        Member m;
        m.index = index;
        m.seed = sweep.seeds[index % sweep.seeds.size()];
        std::size_t rest = index / sweep.seeds.size();
        m.values.resize(sweep.keys.size());
        for (std::size_t k = sweep.keys.size(); k-- > 0;) {
            m.values[k] = sweep.keys[k].values[rest % sweep.keys[k].values.size()];
            rest /= sweep.keys[k].values.size();
        }
        m.name = std::string("m") + padded(index, width);
        m.sets = sweep.fixed;
        for (std::size_t k = 0; k < sweep.keys.size(); ++k) {
            m.name += std::string("_") + short_names[k] + "-" + name_part(m.values[k]);
            m.sets.push_back(sweep.keys[k].key + "=" + m.values[k]);
        }
        m.name += std::string("_seed-") + std::to_string(m.seed);
        m.sets.push_back(std::string("run.seed=") + std::to_string(m.seed));
        std::vector<std::string> overrides = m.sets;
        overrides.push_back(std::string("output.path=") + config::toml_string((out_dir / (m.name + ".h5")).string()));
        try {
            const config::ScenarioConfig cfg = config::load_scenario(sweep.base, overrides);
            m.threads = cfg.run.threads;
            if (!cfg.output.state_path.empty())
                m.sets.push_back(std::string("output.state_path=") +
                                 config::toml_string((out_dir / (m.name + ".state.h5")).string()));
        } catch (const InputError& e) {
            problems.push_back(m.name + " (" + std::to_string(index) + "): " + e.what());
        }
        list.members.push_back(std::move(m));
    }
    if (!problems.empty()) {
        std::string text = sweep.file.string() + ": " + std::to_string(problems.size()) + " of " + std::to_string(count) +
                           " members have a scenario the loader refuses (base " + sweep.base.string() + "):";
        const std::size_t shown = std::min<std::size_t>(problems.size(), 10);
        for (std::size_t i = 0; i < shown; ++i) text += std::string("\n  ") + problems[i];
        if (shown < problems.size()) text += std::string("\n  ... and ") + std::to_string(problems.size() - shown) + " more";
        throw InputError(text);
    }
    return list;
}

std::string members_tsv(const MemberList& list) {
    std::string out = "# fjord sweep members: index, name, then one --set argument per column\n";
    out += std::string("# base\t") + list.base.string() + "\n";
    out += std::string("# checkpoint_every\t") + list.checkpoint_every + "\n";
    if (list.average_from_s) out += std::string("# average_from_s\t") + number_text(*list.average_from_s) + "\n";
    for (const SweptKey& k : list.keys) out += std::string("# key\t") + k.key + "\t" + k.units + "\n";
    out += "index\tname\tset...\n";
    for (const Member& m : list.members) {
        out += std::to_string(m.index) + "\t" + m.name;
        for (const std::string& s : m.sets) out += std::string("\t") + s;
        out += "\n";
    }
    return out;
}

bool same_members(const MemberList& a, const MemberList& b) {
    if (a.base != b.base || a.checkpoint_every != b.checkpoint_every || a.average_from_s != b.average_from_s ||
        a.keys.size() != b.keys.size() || a.members.size() != b.members.size())
        return false;
    for (std::size_t k = 0; k < a.keys.size(); ++k)
        if (a.keys[k].key != b.keys[k].key || a.keys[k].units != b.keys[k].units) return false;
    for (std::size_t i = 0; i < a.members.size(); ++i) {
        std::vector<std::string> sa = a.members[i].sets, sb = b.members[i].sets;
        std::sort(sa.begin(), sa.end());
        std::sort(sb.begin(), sb.end());
        if (a.members[i].name != b.members[i].name || sa != sb) return false;
    }
    return true;
}

MemberList parse_members_tsv(const std::string& text, const std::string& origin) {
    MemberList list;
    std::istringstream in(text);
    std::string line;
    std::size_t n = 0;
    const auto bad = [&](const std::string& what) {
        return InputError(origin + ":" + std::to_string(n) + ": " + what +
                          " (members.tsv is written by fjord sweep; write it again with fjord sweep SWEEP.toml --slurm DIR)");
    };
    while (std::getline(in, line)) {
        ++n;
        const std::vector<std::string> f = split(line, '\t');
        if (line.empty()) continue;
        if (line[0] == '#') {
            if (f.size() == 2 && f[0] == "# base") list.base = f[1];
            if (f.size() == 2 && f[0] == "# checkpoint_every") list.checkpoint_every = f[1];
            if (f.size() == 2 && f[0] == "# average_from_s") {
                try {
                    list.average_from_s = std::stod(f[1]);
                } catch (const std::exception&) {
                    throw bad(std::string("average_from_s '") + f[1] + "' is not a number");
                }
            }
            if (f.size() == 3 && f[0] == "# key") list.keys.push_back({f[1], {}, f[2], f[2] != "text"});
            continue;
        }
        if (f[0] == "index") continue;
        if (f.size() < 3) throw bad("a member line needs index, name and at least one --set argument");
        Member m;
        try {
            std::size_t used = 0;
            m.index = std::stoul(f[0], &used);
            if (used != f[0].size()) throw std::invalid_argument(f[0]);
        } catch (const std::exception&) {
            throw bad(std::string("index '") + f[0] + "' is not a number");
        }
        if (m.index != list.members.size()) throw bad(std::string("member ") + f[0] + " is out of order");
        m.name = f[1];
        if (m.name.empty() || m.name.find('/') != std::string::npos) throw bad(std::string("member name '") + m.name + "' is not a file name");
        m.sets.assign(f.begin() + 2, f.end());
        m.values.resize(list.keys.size());
        for (const std::string& s : m.sets) {
            const auto eq = s.find('=');
            if (eq == std::string::npos) throw bad(std::string("--set argument '") + s + "' has no '='");
            const std::string key = s.substr(0, eq);
            if (key == "run.seed") m.seed = std::stoull(s.substr(eq + 1));
            for (std::size_t k = 0; k < list.keys.size(); ++k)
                if (list.keys[k].key == key) m.values[k] = s.substr(eq + 1);
        }
        list.members.push_back(std::move(m));
    }
    if (list.base.empty()) throw bad("no '# base' line");
    if (list.members.empty()) throw bad("no members");
    return list;
}

MemberList read_members_tsv(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(std::string("no member list ") + file.string() +
                         ": give the directory fjord sweep wrote (it holds members.tsv)");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parse_members_tsv(text, file.string());
}

fs::path result_path(const fs::path& dir, const Member& m) { return dir / (m.name + ".h5"); }
fs::path log_path(const fs::path& dir, const Member& m) { return dir / (m.name + ".log"); }
fs::path attempts_path(const fs::path& dir, const Member& m) { return dir / (m.name + ".attempts.tsv"); }

}  // namespace fjord::ensemble
