#pragma once
// fjord sweep collect DIR: one row per member of DIR/members.tsv, its swept
// values and seed, its status and the headline outputs of its result, as
// DIR/summary.csv and DIR/summary.h5 (io/, every dataset with units).
//
// Status: complete (DIR/<name>.h5, which fjord run publishes only when
// complete); failed (no result, and the last attempt in
// <name>.attempts.tsv ended with an exit status other than 0 and 75);
// incomplete (a .partial or a checkpoint is there: running, stopped or
// killed); missing (nothing yet). Only complete members have outputs; an
// incomplete one shows the simulated time its .partial reached.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ensemble/block_mean.hpp"
#include "ensemble/members.hpp"

namespace fjord::ensemble {

enum class MemberStatus { complete, incomplete, missing, failed };
const char* status_name(MemberStatus s);

struct SummaryRow {
    const Member* member = nullptr;
    MemberStatus status = MemberStatus::missing;
    std::optional<int> last_exit_status;     // of the last recorded attempt
    BlockMean force;                         // /series/buttressing_force_N_m over the last half of the run
    double final_bond_count = 0;             // NaN without /series
    double calving_events = 0;               // /events rows, or the prescribed events begun (mélange runs)
    double simulated_time_s = 0;             // the latest /series or /glacier time
    double wall_time_s = 0;                  // attempts since the last fresh start, summed; NaN if none recorded
};

struct Summary {
    MemberList list;
    std::vector<SummaryRow> rows;
    std::size_t count(MemberStatus s) const;
    std::string csv() const;
    std::string text() const;  // a short table for the terminal
};

Summary summarise(const std::filesystem::path& dir);
// Writes DIR/summary.csv and DIR/summary.h5 (each replaced only when complete).
void write_summary(const Summary& summary, const std::filesystem::path& dir);

}  // namespace fjord::ensemble
