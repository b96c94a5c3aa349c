#pragma once
// Result files (ARCHITECTURE "Result files"): one ResultFile per run owns
// the HDF5 file, /config (resolved scenario, seed, version), the run log and
// publishing; the group writers it hands out each fill one group at their
// own interval. HDF5 headers are included only in io/*.cpp.
//
// Crash safety: the file is written as "<path>.partial"; finish() writes the
// summary and the run log, marks /config complete = 1, writes the XDMF
// sidecar "<stem>.xdmf" when there are snapshots, and renames the file to
// <path>. A run that stops early leaves only the .partial file, never a file
// at <path> that looks complete, and never overwrites a good result. The
// sidecar is written as "<stem>.xdmf.partial" and renamed right after the
// result; the sidecar of an earlier result at <path> is removed first, so a
// sidecar never describes another result than the one beside it. The run
// log is appended as log() is called, so a .partial file holds it too.
//
// Conventions (netCDF-4 on HDF5, so xarray opens each group with
// engine="h5netcdf"): every variable has `units` and `long_name`; time is a
// dimension scale in seconds since the run's start (with calendar =
// "365_day" in groups whose runs span years); `kind` carries
// flag_values / flag_meanings; snapshots are compressed. h5py access by the
// names below is unchanged. Layout and reasons in io/netcdf.hpp: each group
// has a dimension scale `time` and, beside it, `time_s` with the same values
// (a plain variable along time); both are plain seconds for h5py and xarray
// alike (no CF reference date). Snapshot groups have the dimensions element,
// bond, bond_end (2) and xyz (3, the XDMF vector views), without values;
// /profiles has x (the bin centres, also as x_m); /config/run_log is on `line`.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fjord/ids.hpp"
#include "melange/bonds.hpp"
#include "melange/elements.hpp"

namespace fjord::io {

struct ConfigRecord {
    std::string scenario_toml;  // fully resolved scenario
    std::uint64_t seed = 0;
    std::string version;        // program version + git hash
};

// One /series row: the mélange's diagnostics at time_s.
struct SeriesRow {
    double time_s = 0;
    double buttressing_force_N_m = 0;       // at time_s
    double mean_buttressing_force_N_m = 0;  // time mean over the DEM steps since the previous row
    double kinetic_energy_J = 0;
    double packing_fraction = 0;
    double terminus_x_m = 0;
    double max_speed_m_s = 0;
    double sea_ice_thickness_m = 0;
    double dt_s = 0;                         // the DEM step in use
    double dt_limit_s = 0;                   // the stable step at the last check
    std::uint64_t dt_limit_element_id = 0;   // the element that sets it (2^64 - 1: none)
    std::uint64_t dt_limit_partner_id = 0;   // the partner of its strongest interaction (2^64 - 1: none)
    std::uint64_t bond_count = 0;
    std::uint64_t bonds_broken_tension = 0;  // cumulative since the start of the run
    std::uint64_t bonds_broken_compression = 0;
    std::uint64_t bonds_broken_shear = 0;
    std::uint64_t bonds_formed = 0;          // cumulative
    std::uint64_t icebergs_exported = 0;     // cumulative: icebergs that left through the fjord mouth
    double volume_exported_m3 = 0;           // cumulative: their ice volume
    double time_scale = 1;                   // the quasi-static time scale S in use
    double inertial_number = 0;              // the mélange's, at the controller's last evaluation (NaN: none)
};

// One /glacier row.
struct GlacierRow {
    double time_s = 0, H_m = 0, L_m = 0, front_x_m = 0, extension_m = 0, theta = 0;
    double F_filtered_N_m = 0, u_g_m_s = 0;
    double F_melange_N_m = 0, critical_force_N_m = 0, sea_ice_thickness_m = 0, frontal_melt_m_per_day = 0;
};

// One /events row. The mélange columns are NaN in a run without the DEM
// (and the "after" ones when the run ends within the hour).
struct EventRow {
    double time_s = 0, width_m = 0, length_m = 0, thickness_m = 0;
    double force_before_N_m = nan, bonds_before = nan, force_after_1h_N_m = nan, bonds_after_1h = nan;
    double icebergs_inserted = nan, volume_inserted_m3 = nan;
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
};

// One /coupling row: an exchange of a coupled run, at its end.
enum class ExchangeReason : std::uint8_t { quiescent = 0, fast = 1, after_event = 2, event = 3 };
struct CouplingRow {
    double time_s = 0;
    double dt_c_s = 0;  // the interval that ended here (an event ends one early)
    ExchangeReason reason = ExchangeReason::quiescent;  // why the interval was that long
    double melange_force_N_m = 0;  // the mean force over it handed to the glacier (DEM or surrogate)
    double front_offset_m = 0;     // DEM terminus line - glacier front at its end (the next piece takes it up)
    double melange_model = 0;      // 0 the DEM, 1 the surrogate (coupling.surrogate_phases)
};

// Element state at one time, read straight from the DEM's arrays.
struct SnapshotView {
    double time_s = 0;
    const melange::Elements* elements = nullptr;
    std::span<const ElementId> id;   // one per element; empty: elements->id
    const melange::BondList* bonds = nullptr;  // element index pairs into the arrays; may be null
    double bond_thickness_m = 0;
};

class SeriesWriter {
public:
    virtual ~SeriesWriter() = default;
    virtual void append(const SeriesRow& row) = 0;  // /series/*
};
class ProfileWriter {
public:
    virtual ~ProfileWriter() = default;
    virtual void append(double time_s, std::span<const double> vx_m_s) = 0;  // /profiles/*
};
class SnapshotWriter {
public:
    virtual ~SnapshotWriter() = default;
    virtual void write(const SnapshotView& s) = 0;  // /snapshots/NNNNNN/*
};
class GlacierWriter {
public:
    virtual ~GlacierWriter() = default;
    virtual void append(const GlacierRow& row) = 0;  // /glacier/*
};
class EventWriter {
public:
    virtual ~EventWriter() = default;
    virtual void append(const EventRow& row) = 0;  // /events/*
};
class CouplingWriter {
public:
    virtual ~CouplingWriter() = default;
    virtual void append(const CouplingRow& row) = 0;  // /coupling/*
};

// Where a run's output stands: the length of every extendible dataset (the
// rows of each group, the snapshot times, the run log's lines) by absolute
// path. A checkpoint records it; a resumed run cuts its file back to it.
struct OutputPosition {
    std::vector<std::pair<std::string, std::uint64_t>> lengths;
};

class ResultFile {
public:
    // Creates the parent directory if needed and "<path>.partial".
    // Throws std::runtime_error on HDF5 failure.
    ResultFile(const std::filesystem::path& path, const ConfigRecord& config);
    // The result of an interrupted run, resumed at a checkpoint: reopens
    // "<path>.partial", which must hold config's scenario and version and at
    // least the rows of `at`, cuts every extendible dataset back to its
    // length there (and removes later snapshots), and appends from there on;
    // the group writers open the groups the file holds. InputError naming
    // the file and the mismatch otherwise (nothing is changed then).
    ResultFile(const std::filesystem::path& path, const ConfigRecord& config, const OutputPosition& at);
    ~ResultFile();
    ResultFile(const ResultFile&) = delete;
    ResultFile& operator=(const ResultFile&) = delete;

    // Group writers, owned by the file (valid until finish(); used after it,
    // they throw std::logic_error). Each group exists once: the first call
    // creates its writer, later calls return the same one; a later call with
    // other arguments (other bins, another years flag) throws std::logic_error.
    SeriesWriter& series();
    ProfileWriter& profiles(std::vector<double> x_m);  // bin centres
    SnapshotWriter& snapshots();
    // years: the run spans model years (calendar = "365_day" on the time axis).
    GlacierWriter& glacier(bool years);
    EventWriter& events(bool years);
    CouplingWriter& coupling();

    // A line of the run log (/config/run_log, one string per line).
    void log(const std::string& line);
    // Stores the summary and the log, publishes the file (and its XDMF sidecar).
    void finish(const std::string& summary);
    // Writes the records so far to disk (the .partial then holds them all).
    void flush();
    // Where the output stands (after flush(), what a checkpoint records).
    OutputPosition position() const;
    // The run stopped: /config status "failed: <reason>", the reason in the
    // log, flushed; the file stays "<path>.partial".
    void fail(const std::string& reason);
    // A numerical blow-up: /blow_up holds the elements involved and their
    // neighbours (every field of a snapshot, with id and kind) at time_s,
    // and the diagnosis as its attribute `reason`; flushed.
    void write_blow_up(double time_s, const melange::Elements& elements, const std::string& reason);
    // The run stopped at a request after its checkpoint: /config status
    // "stopped: <note>", the note in the log, flushed; a resumed run sets
    // it back to "running".
    void suspend(const std::string& note);

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

// Text for `fjord info FILE.h5` (InputError for a missing or foreign file): what it holds first (every dataset with
// shape and units, the time span of each group), then version, seed,
// completeness and summary, the scenario last.
std::string describe_result(const std::filesystem::path& path);

// To be called first in main, before any HDF5 call: HDF5's own clean-up at
// process exit closes again a file whose close failed (its last flush hit a
// full disk) and crashes in doing so; without it the process ends with its
// error status and message. Files the program closed are complete either way.
void disable_hdf5_exit_cleanup();

// The /config record of a result (or state) file: what `fjord rerun` runs
// again. InputError for a missing or foreign file.
ConfigRecord read_config_record(const std::filesystem::path& path);

}  // namespace fjord::io
