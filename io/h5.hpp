#pragma once
// A small RAII layer over the HDF5 C API (ARCHITECTURE rule 9): every handle is
// a move-only object that closes itself, and every C call goes through check(),
// which throws std::runtime_error naming the call plus HDF5's error stack.
// Only io/*.cpp and tests include this header (it pulls in hdf5.h); the
// netCDF-4 conventions on top of it (dimension scales) are in io/netcdf.hpp.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace fjord::io {
struct ConfigRecord;  // io/result_file.hpp
}

namespace fjord::io::h5 {

// hid_t and herr_t are distinct integer types, so one name serves both; the
// value is returned so a call can be wrapped in place: check(H5Dopen2(...), "H5Dopen2").
hid_t check(hid_t id, const char* call);
herr_t check(herr_t status, const char* call);

// Owns one hid_t; Kind names the matching H5*close function (see the Kind
// structs below), so a checked close can say which call failed.
template <class Kind>
class Handle {
public:
    Handle() = default;
    explicit Handle(hid_t id) : m_id(id) {}
    ~Handle() { release(); }
    Handle(Handle&& other) noexcept : m_id(std::exchange(other.m_id, H5I_INVALID_HID)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            release();
            m_id = std::exchange(other.m_id, H5I_INVALID_HID);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;

    hid_t id() const { return m_id; }
    bool is_open() const { return m_id >= 0; }
    // Checked close, for when a failure matters (a file about to be renamed);
    // the destructor cannot report one.
    void close() { check(Kind::close(std::exchange(m_id, H5I_INVALID_HID)), Kind::close_name); }

private:
    void release() noexcept {
        if (m_id >= 0) Kind::close(m_id);
        m_id = H5I_INVALID_HID;
    }
    hid_t m_id = H5I_INVALID_HID;
};

struct FileKind {
    static herr_t close(hid_t id) { return H5Fclose(id); }
    static constexpr const char* close_name = "H5Fclose";
};
struct GroupKind {
    static herr_t close(hid_t id) { return H5Gclose(id); }
    static constexpr const char* close_name = "H5Gclose";
};
struct DatasetKind {
    static herr_t close(hid_t id) { return H5Dclose(id); }
    static constexpr const char* close_name = "H5Dclose";
};
struct DataspaceKind {
    static herr_t close(hid_t id) { return H5Sclose(id); }
    static constexpr const char* close_name = "H5Sclose";
};
struct DatatypeKind {
    static herr_t close(hid_t id) { return H5Tclose(id); }
    static constexpr const char* close_name = "H5Tclose";
};
struct AttributeKind {
    static herr_t close(hid_t id) { return H5Aclose(id); }
    static constexpr const char* close_name = "H5Aclose";
};
struct ObjectKind {  // any object opened with H5Oopen
    static herr_t close(hid_t id) { return H5Oclose(id); }
    static constexpr const char* close_name = "H5Oclose";
};
struct PropertyListKind {
    static herr_t close(hid_t id) { return H5Pclose(id); }
    static constexpr const char* close_name = "H5Pclose";
};

using File = Handle<FileKind>;
using Group = Handle<GroupKind>;
using Dataset = Handle<DatasetKind>;
using Dataspace = Handle<DataspaceKind>;
using Datatype = Handle<DatatypeKind>;
using Attribute = Handle<AttributeKind>;
using Object = Handle<ObjectKind>;
using PropertyList = Handle<PropertyListKind>;

// Files. Both silence HDF5's own error printing: errors arrive only as exceptions.
// Writes what HDF5 holds in memory for the file to disk: a reader (or a
// crash) then finds every record written so far.
void flush(const File& file);
// Creates a new file; fjord::InputError if the name exists
// (io::require_new_file, atomic_file.hpp).
File create_file(const std::filesystem::path& path);
File open_file_read_only(const std::filesystem::path& path);
// An existing file for appending (a resumed run's .partial). HDF5's file
// lock stays on: a second writer of the same file is refused.
File open_file_read_write(const std::filesystem::path& path);
// create_file with a user block of `bytes` at the start of the file, which
// HDF5 leaves alone (checkpoints keep their checksum there).
File create_file_with_user_block(const std::filesystem::path& path, hsize_t bytes);
// False for a file that does not exist, cannot be read, or is not HDF5 (no exception).
bool is_hdf5_file(const std::filesystem::path& path);

Group create_group(hid_t loc, const std::string& name);
Group open_group(hid_t loc, const std::string& name);
Dataset open_dataset(hid_t loc, const std::string& name);
bool link_exists(hid_t loc, const std::string& name);
void delete_link(hid_t loc, const std::string& name);

// Every extendible dataset of a file (unlimited first axis) with its length,
// by absolute path in name order; and a length set back (rows past it dropped).
std::vector<std::pair<std::string, hsize_t>> extendible_lengths(hid_t file);
void set_length(const Dataset& dataset, hsize_t rows);

// Element type of an extendible dataset; doubles unless a count needs all 64
// bits; text: variable-length UTF-8 strings (the run log).
enum class ElementType { float64, uint64, text };

// Extendible, chunked datasets: 1-D (n) or 2-D (n x width, doubles), n starting at 0.
Dataset create_extendible_1d(hid_t loc, const std::string& name, hsize_t chunk,
                             ElementType type = ElementType::float64);
Dataset create_extendible_2d(hid_t loc, const std::string& name, hsize_t width, hsize_t chunk_rows);
// Appends values (1-D) or whole rows (2-D: values.size() must be a multiple of the width).
// HDF5 converts between the span's type and the dataset's.
void append(const Dataset& dataset, std::span<const double> values);
void append(const Dataset& dataset, std::span<const std::uint64_t> values);
void append(const Dataset& dataset, std::span<const std::string> values);  // text datasets

// A virtual rows x columns double dataset (HDF5 1.10 VDS, no storage of its own)
// whose column j reads the 1-D dataset at the absolute path sources[j] in the
// same file; columns past the sources read 0. rows must be > 0.
Dataset create_column_view(hid_t loc, const std::string& name, hsize_t rows, hsize_t columns,
                           const std::vector<std::string>& sources);

// How a fixed-size dataset is stored. compressed: chunked, shuffled and
// deflated (snapshots: most of a result file's bytes); an empty dataset is
// stored contiguous either way, as HDF5 allows no chunk of a zero extent.
enum class Layout { contiguous, compressed };

// Fixed-size 1-D datasets.
Dataset write_array(hid_t loc, const std::string& name, std::span<const double> values,
                    Layout layout = Layout::contiguous);
Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint8_t> values,
                    Layout layout = Layout::contiguous);
Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint32_t> values,
                    Layout layout = Layout::contiguous);
Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint64_t> values,
                    Layout layout = Layout::contiguous);
// A fixed rows x columns uint32 dataset from row-major values (size a multiple of columns; 0 rows allowed).
Dataset write_table(hid_t loc, const std::string& name, std::span<const std::uint32_t> values, hsize_t columns,
                    Layout layout = Layout::contiguous);
// A scalar variable-length UTF-8 string dataset (no attribute size limit).
Dataset write_string(hid_t loc, const std::string& name, const std::string& text);

// Attributes on any object; an existing attribute of the same name is replaced.
void set_attribute(hid_t obj, const std::string& name, const std::string& value);
void set_attribute(hid_t obj, const std::string& name, double value);
void set_attribute(hid_t obj, const std::string& name, std::uint64_t value);
void set_attribute(hid_t obj, const std::string& name, std::span<const std::uint8_t> values);  // 1-D array

// Reading, for describe_result, state files and tests.
bool attribute_exists(hid_t obj, const std::string& name);
std::string read_string_attribute(hid_t obj, const std::string& name);  // fixed or variable length
std::uint64_t read_uint64_attribute(hid_t obj, const std::string& name);
double read_double_attribute(hid_t obj, const std::string& name);
std::string read_string(hid_t dataset);  // scalar string dataset
// count strings from index first of a 1-D variable-length string dataset.
std::vector<std::string> read_strings(hid_t dataset, std::size_t first, std::size_t count);
std::vector<hsize_t> shape(hid_t dataset);
// Whole dataset, flattened, converted by HDF5 to the requested type. The
// integer reads throw on a dataset that does not hold integers, rather than
// let HDF5 round floating-point values.
std::vector<double> read_doubles(hid_t dataset);
std::vector<std::uint8_t> read_uint8s(hid_t dataset);
std::vector<std::uint32_t> read_uint32s(hid_t dataset);
std::vector<std::uint64_t> read_uint64s(hid_t dataset);

// ---- Conventions shared by result and state files (ARCHITECTURE "Result files").
// "<path>.partial" (fjord::partial_path_of): where a file is written until
// it is complete and renamed.
// The attributes every dataset carries: units, and the words as long_name
// (netCDF/CF, what xarray and ncview show) and as description (what earlier
// files had, kept for scripts that read it).
void describe(hid_t obj, const std::string& units, const std::string& description);
// /config: the resolved scenario, seed and version, and complete = 0, which
// the writer sets to 1 (set_attribute) just before the file is renamed.
Group write_config(hid_t file, const ConfigRecord& config);
// The end of every write: marks /config complete = 1 and closes the config
// group and the file (every other handle into it must be closed already), so
// that what is on disk is the whole file.
void close_complete(File& file, Group& config);
// close_complete, then renames "<final_path>.partial" to final_path,
// atomically on POSIX, so an existing file there is replaced only by a
// complete one.
void publish(File& file, Group& config, const std::filesystem::path& final_path);

}  // namespace fjord::io::h5
