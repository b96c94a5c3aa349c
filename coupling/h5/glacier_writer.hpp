#pragma once
// Result files of glacier runs (ARCHITECTURE "Result files"): /config,
// /glacier/* on /glacier/time_s, and /events/* with one row per calving
// event. Written as "<path>.partial" and renamed by finish(), like
// OutputWriter, so a failed run never replaces a good result.
#include <filesystem>
#include <memory>
#include <string>

#include "coupling/h5/output_writer.hpp"

namespace fjord::coupling {

struct GlacierRow {
    double time_s = 0, H_m = 0, L_m = 0, front_x_m = 0, extension_m = 0, theta = 0;
    double F_filtered_N_m = 0, u_g_m_s = 0;
    double F_melange_N_m = 0, critical_force_N_m = 0, sea_ice_thickness_m = 0, frontal_melt_m_per_day = 0;
};

struct EventRow {
    double time_s = 0, width_m = 0, length_m = 0, thickness_m = 0;
};

class GlacierWriter {
public:
    GlacierWriter(const std::filesystem::path& path, const ConfigRecord& config);
    ~GlacierWriter();
    GlacierWriter(const GlacierWriter&) = delete;
    GlacierWriter& operator=(const GlacierWriter&) = delete;

    void append(const GlacierRow& row);
    void append(const EventRow& row);
    void finish(const std::string& summary);

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace fjord::coupling
