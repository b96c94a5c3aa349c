#pragma once
// The members of a sweep: each is one `fjord run BASE --set key=value ...
// --set run.seed=S --out DIR/<name>.h5`. Their list, DIR/members.tsv, is
// what every later step reads (the local runner, the SLURM script, collect):
//
//     # fjord sweep members: index, name, then one --set argument per column
//     # base	/abs/path/base.toml
//     # checkpoint_every	30min
//     # average_from_s	1500000        (only when the sweep file sets it)
//     # key	melange.sea_ice.thickness_m	m
//     index	name	set...
//     0	m000_thickness_m-0_seed-1	melange.sea_ice.thickness_m=0.0	run.seed=1
//
// Comment lines start with '#'; the header line starts with "index". A
// --set argument holds no tab or newline (TOML text escapes them).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ensemble/sweep_file.hpp"

namespace fjord::ensemble {

struct Member {
    std::size_t index = 0;
    std::string name;                 // stable and readable: m003_thickness_m-1.5_seed-2
    std::vector<std::string> values;  // TOML text of each swept key's value, in key order
    std::uint64_t seed = 0;
    std::vector<std::string> sets;    // the --set arguments, key=value: [set], swept keys, run.seed, (state path)
    int threads = 1;                  // run.threads of its scenario (for SLURM's cpus-per-task)
};

// What members.tsv records besides the members.
struct MemberList {
    std::filesystem::path base;        // absolute
    std::string checkpoint_every;
    std::optional<double> average_from_s;  // collect's averaging window start (sweep.average_from_s)
    std::vector<SweptKey> keys;        // key, units (values: not stored here)
    std::vector<Member> members;
};

// The cartesian product of the swept values (first key slowest) times the
// seeds (fastest). Each member's scenario is loaded with its overrides, so
// a combination the scenario loader refuses (a cross-key check) stops the
// sweep before any run, with every such member named. When the base writes
// a state file (output.state_path), each member writes its own,
// out_dir/<name>.state.h5. out_dir must be absolute.
MemberList expand_members(const SweepConfig& sweep, const std::filesystem::path& out_dir);

// A swept value as it reads in a member name: strings unquoted, numbers
// shortest ("1.5", "0"), then sanitised to letters, digits and . _ + -.
std::string name_part(const std::string& toml_value);
// The short names of the keys in member names: the last component of each
// dotted key, or as many trailing components as make them distinct.
std::vector<std::string> short_key_names(const std::vector<SweptKey>& keys);

std::string members_tsv(const MemberList& list);
// Whether two lists run the same members: the same base, checkpoint
// interval, window, keys and member names, and each member the same --set
// arguments in any order (their keys are distinct, so the order changes
// nothing: a sweep file's [set] written in another order, or a program
// that orders it differently, still resumes the sweep).
bool same_members(const MemberList& a, const MemberList& b);
MemberList parse_members_tsv(const std::string& text, const std::string& origin);
MemberList read_members_tsv(const std::filesystem::path& file);

// Where a member's files go in the sweep's directory.
std::filesystem::path result_path(const std::filesystem::path& dir, const Member& m);   // <name>.h5
std::filesystem::path log_path(const std::filesystem::path& dir, const Member& m);      // <name>.log
// One line per attempt to run the member: "fresh|resume<TAB>exit status<TAB>wall seconds".
std::filesystem::path attempts_path(const std::filesystem::path& dir, const Member& m);  // <name>.attempts.tsv

}  // namespace fjord::ensemble
