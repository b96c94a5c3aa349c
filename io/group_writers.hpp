#pragma once
// The group writers ResultFile hands out (result_file.hpp), internal to io/.
// Each creates its group in its constructor (or, with reopen, opens the
// group a resumed run's file already holds, cut back to the checkpoint by
// ResultFile) and fills it on request;
// close() releases its HDF5 handles, as the file can only be closed after
// every object in it (h5::create_file). A writer used after close() (after
// ResultFile::finish) throws std::logic_error.
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/result_file.hpp"

namespace fjord::io::detail {

// The name of the index-th snapshot group: six digits, "000042".
std::string snapshot_name(std::size_t index);

// What the XDMF sidecar needs to know of one snapshot.
struct SnapshotEntry {
    double time_s = 0;
    std::size_t elements = 0;
    std::size_t bonds = 0;
};

// The open state of a writer: null once closed.
template <class Open>
Open& open_or_throw(const std::unique_ptr<Open>& open, const char* group) {
    if (!open) throw std::logic_error(std::string("result file: ") + group + " written after finish()");
    return *open;
}

class SeriesGroup final : public SeriesWriter {
public:
    SeriesGroup(hid_t file, bool reopen);
    ~SeriesGroup() override;
    void append(const SeriesRow& row) override;
    void close();

private:
    struct Open;
    std::unique_ptr<Open> m;
};

class ProfileGroup final : public ProfileWriter {
public:
    ProfileGroup(hid_t file, bool reopen, std::vector<double> x_m);  // throws std::invalid_argument without bins
    ~ProfileGroup() override;
    void append(double time_s, std::span<const double> vx_m_s) override;
    void close();

private:
    struct Open;
    std::unique_ptr<Open> m;
};

class SnapshotGroup final : public SnapshotWriter {
public:
    SnapshotGroup(hid_t file, bool reopen);
    ~SnapshotGroup() override;
    void write(const SnapshotView& s) override;
    void close();
    const std::vector<SnapshotEntry>& entries() const { return m_entries; }

private:
    struct Open;
    std::unique_ptr<Open> m;
    std::vector<SnapshotEntry> m_entries;  // kept after close(), for the sidecar
};

class GlacierGroup final : public GlacierWriter {
public:
    GlacierGroup(hid_t file, bool reopen, bool years);
    ~GlacierGroup() override;
    void append(const GlacierRow& row) override;
    void close();

private:
    struct Open;
    std::unique_ptr<Open> m;
};

class CouplingGroup final : public CouplingWriter {
public:
    CouplingGroup(hid_t file, bool reopen);
    ~CouplingGroup() override;
    void append(const CouplingRow& row) override;
    void close();

private:
    struct Open;
    std::unique_ptr<Open> m;
};

class EventGroup final : public EventWriter {
public:
    EventGroup(hid_t file, bool reopen, bool years);
    ~EventGroup() override;
    void append(const EventRow& row) override;
    void close();

private:
    struct Open;
    std::unique_ptr<Open> m;
};

}  // namespace fjord::io::detail
