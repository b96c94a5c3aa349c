#include "io/h5.hpp"

#include <algorithm>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace fjord::io::h5 {
namespace {

// Memory and file datatypes per C++ type; files are little-endian whatever the host.
template <class T>
struct TypeOf;
template <>
struct TypeOf<double> {
    static hid_t memory() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct TypeOf<std::uint8_t> {
    static hid_t memory() { return H5T_NATIVE_UINT8; }
    static hid_t file() { return H5T_STD_U8LE; }
};
template <>
struct TypeOf<std::uint32_t> {
    static hid_t memory() { return H5T_NATIVE_UINT32; }
    static hid_t file() { return H5T_STD_U32LE; }
};
template <>
struct TypeOf<std::uint64_t> {
    static hid_t memory() { return H5T_NATIVE_UINT64; }
    static hid_t file() { return H5T_STD_U64LE; }
};

// H5Ewalk2 callback: one line per stack entry. No exception may cross a C callback.
herr_t append_error_entry(unsigned, const H5E_error2_t* entry, void* text) {
    try {
        auto& out = *static_cast<std::string*>(text);
        out += "\n  ";
        out += entry->func_name ? entry->func_name : "?";
        out += "(): ";
        out += entry->desc ? entry->desc : "";
        return 0;
    } catch (...) {
        return -1;
    }
}

[[noreturn]] void fail(const char* call) {
    std::string message = std::string(call) + " failed";
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, append_error_entry, &message);
    H5Eclear2(H5E_DEFAULT);
    throw std::runtime_error(message);
}

// HDF5 prints its error stack to stderr by default; the wrapper reports it in
// the exception instead, so callers decide what the user sees.
void silence_error_printing() { check(H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), "H5Eset_auto2"); }

Dataspace scalar_space() { return Dataspace(check(H5Screate(H5S_SCALAR), "H5Screate")); }

Dataspace simple_space(const std::vector<hsize_t>& dims, const hsize_t* max_dims) {
    return Dataspace(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims), "H5Screate_simple"));
}

Datatype utf8_string_type() {
    Datatype type(check(H5Tcopy(H5T_C_S1), "H5Tcopy"));
    check(H5Tset_size(type.id(), H5T_VARIABLE), "H5Tset_size");
    check(H5Tset_cset(type.id(), H5T_CSET_UTF8), "H5Tset_cset");
    return type;
}

Dataset create_chunked(hid_t loc, const std::string& name, hid_t file_type, const std::vector<hsize_t>& dims,
                       const std::vector<hsize_t>& max_dims, const std::vector<hsize_t>& chunk) {
    Dataspace space = simple_space(dims, max_dims.data());
    PropertyList create(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
    check(H5Pset_chunk(create.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
    return Dataset(check(H5Dcreate2(loc, name.c_str(), file_type, space.id(), H5P_DEFAULT, create.id(), H5P_DEFAULT),
                         "H5Dcreate2"));
}

// Appends count values (whole rows) of memory_type at data to an extendible dataset.
void append_rows(const Dataset& dataset, hid_t memory_type, const void* data, std::size_t count_values) {
    std::vector<hsize_t> dims = shape(dataset.id());
    const hsize_t width = dims.size() == 2 ? dims[1] : 1;
    if (dims.empty() || dims.size() > 2 || width == 0 || count_values % width != 0)
        throw std::invalid_argument("h5::append: " + std::to_string(count_values) +
                                    " values do not fill whole rows of the dataset");
    if (count_values == 0) return;
    std::vector<hsize_t> start(dims.size(), 0);
    std::vector<hsize_t> count = dims;
    start[0] = dims[0];
    count[0] = count_values / width;
    dims[0] += count[0];
    check(H5Dset_extent(dataset.id(), dims.data()), "H5Dset_extent");
    Dataspace file_space(check(H5Dget_space(dataset.id()), "H5Dget_space"));
    check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
          "H5Sselect_hyperslab");
    Dataspace memory_space = simple_space(count, nullptr);
    check(H5Dwrite(dataset.id(), memory_type, memory_space.id(), file_space.id(), H5P_DEFAULT, data), "H5Dwrite");
}

template <class T>
void append_values(const Dataset& dataset, std::span<const T> values) {
    append_rows(dataset, TypeOf<T>::memory(), values.data(), values.size());
}

// Chunks of at most this many values: 128 KiB of doubles, large enough for
// deflate to pay off and small enough that reading one field of a few
// elements does not inflate the whole snapshot.
constexpr hsize_t compressed_chunk_values = 16384;
constexpr unsigned deflate_level = 4;  // most of level 9's gain on particle data, at a fraction of its time

// Creation properties of a fixed rows x columns dataset (columns = 1 for 1-D).
PropertyList fixed_creation(Layout layout, const std::vector<hsize_t>& dims) {
    PropertyList create(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
    if (layout == Layout::contiguous || dims[0] == 0) return create;
    std::vector<hsize_t> chunk = dims;
    const hsize_t columns = dims.size() == 2 ? dims[1] : 1;
    chunk[0] = std::min(dims[0], std::max<hsize_t>(1, compressed_chunk_values / std::max<hsize_t>(1, columns)));
    check(H5Pset_chunk(create.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
    check(H5Pset_shuffle(create.id()), "H5Pset_shuffle");
    check(H5Pset_deflate(create.id(), deflate_level), "H5Pset_deflate");
    return create;
}

template <class T>
std::vector<T> read_values(hid_t dataset) {
    // The extents come from the file: a product that overflowed would size
    // the buffer below what H5Dread then writes into it.
    const std::size_t most = std::vector<T>().max_size();
    std::size_t count = 1;
    for (hsize_t d : shape(dataset)) {
        if (d != 0 && count > most / d)
            throw std::runtime_error("dataset has more values than memory can hold (a damaged dataspace?)");
        count *= d;
    }
    std::vector<T> values(count);
    if (count > 0)
        check(H5Dread(dataset, TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dread");
    return values;
}

template <class T>
std::vector<T> read_integers(hid_t dataset) {
    Datatype type(check(H5Dget_type(dataset), "H5Dget_type"));
    if (H5Tget_class(type.id()) != H5T_INTEGER)
        throw std::runtime_error("dataset holds no integers (HDF5 type class " +
                                 std::to_string(static_cast<int>(H5Tget_class(type.id()))) + ")");
    return read_values<T>(dataset);
}

template <class T>
Dataset write_fixed_array(hid_t loc, const std::string& name, std::span<const T> values,
                          const std::vector<hsize_t>& dims, Layout layout) {
    Dataspace space = simple_space(dims, nullptr);
    PropertyList create = fixed_creation(layout, dims);
    Dataset dataset(
        check(H5Dcreate2(loc, name.c_str(), TypeOf<T>::file(), space.id(), H5P_DEFAULT, create.id(), H5P_DEFAULT),
              "H5Dcreate2"));
    // An empty span may carry a null pointer, which H5Dwrite rejects.
    if (!values.empty())
        check(H5Dwrite(dataset.id(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dwrite");
    return dataset;
}

void write_scalar_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t memory_type, const void* value) {
    if (attribute_exists(obj, name)) check(H5Adelete(obj, name.c_str()), "H5Adelete");
    Dataspace space = scalar_space();
    Attribute attribute(
        check(H5Acreate2(obj, name.c_str(), file_type, space.id(), H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2"));
    check(H5Awrite(attribute.id(), memory_type, value), "H5Awrite");
}

// Reads one string, fixed or variable length; read(memory_type, buffer) does the H5Aread/H5Dread.
template <class Read>
std::string read_text(hid_t type, hid_t space, const std::string& what, Read read) {
    if (H5Tget_class(type) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1)
        throw std::runtime_error(what + " is not a single string");
    if (check(H5Tis_variable_str(type), "H5Tis_variable_str") > 0) {
        char* raw = nullptr;
        read(type, static_cast<void*>(&raw));
        std::unique_ptr<char, decltype(&H5free_memory)> owner(raw, &H5free_memory);
        return raw ? std::string(raw) : std::string();
    }
    std::string text(H5Tget_size(type), '\0');
    read(type, static_cast<void*>(text.data()));
    return text.substr(0, text.find('\0'));  // null-terminated or null-padded
}

template <class T>
T read_scalar_attribute(hid_t obj, const std::string& name) {
    Attribute attribute(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen"));
    Dataspace space(check(H5Aget_space(attribute.id()), "H5Aget_space"));
    if (H5Sget_simple_extent_npoints(space.id()) != 1)
        throw std::runtime_error("attribute " + name + " is not a single value");
    T value{};
    check(H5Aread(attribute.id(), TypeOf<T>::memory(), &value), "H5Aread");
    return value;
}

File with_path_in_error(const std::filesystem::path& path, hid_t (*open)(const std::filesystem::path&)) {
    try {
        return File(open(path));
    } catch (const std::runtime_error& e) {
        throw std::runtime_error("HDF5 file " + path.string() + ": " + e.what());
    }
}

}  // namespace

hid_t check(hid_t id, const char* call) {
    if (id < 0) fail(call);
    return id;
}

herr_t check(herr_t status, const char* call) {
    if (status < 0) fail(call);
    return status;
}

File create_file(const std::filesystem::path& path) {
    silence_error_printing();
    // Exclusive: never truncating another run's file nor following a link
    // (H5F_ACC_EXCL creates with O_EXCL); the check first, for the message.
    io::require_new_file(path);
    return with_path_in_error(path, [](const std::filesystem::path& p) {
        PropertyList access(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
        // SEMI: closing the file while objects are still open fails instead of
        // silently deferring the close, so a checked close means "on disk".
        check(H5Pset_fclose_degree(access.id(), H5F_CLOSE_SEMI), "H5Pset_fclose_degree");
        return check(H5Fcreate(p.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, access.id()), "H5Fcreate");
    });
}

File open_file_read_only(const std::filesystem::path& path) {
    silence_error_printing();
    return with_path_in_error(path, [](const std::filesystem::path& p) {
        // Without file locking: a reader (fjord info on a running run's
        // .partial) must not be refused, nor block the writer.
        PropertyList access(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
        check(H5Pset_file_locking(access.id(), false, true), "H5Pset_file_locking");
        return check(H5Fopen(p.c_str(), H5F_ACC_RDONLY, access.id()), "H5Fopen");
    });
}

File open_file_read_write(const std::filesystem::path& path) {
    silence_error_printing();
    return with_path_in_error(path, [](const std::filesystem::path& p) {
        PropertyList access(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
        check(H5Pset_fclose_degree(access.id(), H5F_CLOSE_SEMI), "H5Pset_fclose_degree");
        return check(H5Fopen(p.c_str(), H5F_ACC_RDWR, access.id()), "H5Fopen");
    });
}

File create_file_with_user_block(const std::filesystem::path& path, hsize_t bytes) {
    silence_error_printing();
    io::require_new_file(path);
    PropertyList creation(check(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate"));
    check(H5Pset_userblock(creation.id(), bytes), "H5Pset_userblock");
    PropertyList access(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
    check(H5Pset_fclose_degree(access.id(), H5F_CLOSE_SEMI), "H5Pset_fclose_degree");
    try {
        return File(check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, creation.id(), access.id()), "H5Fcreate"));
    } catch (const std::runtime_error& e) {
        throw std::runtime_error("HDF5 file " + path.string() + ": " + e.what());
    }
}

void flush(const File& file) { check(H5Fflush(file.id(), H5F_SCOPE_GLOBAL), "H5Fflush"); }

bool is_hdf5_file(const std::filesystem::path& path) {
    silence_error_printing();
    const htri_t answer = H5Fis_hdf5(path.c_str());
    if (answer < 0) H5Eclear2(H5E_DEFAULT);  // the question has an answer: "no"
    return answer > 0;
}

Group create_group(hid_t loc, const std::string& name) {
    return Group(check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2"));
}

Group open_group(hid_t loc, const std::string& name) {
    return Group(check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "H5Gopen2"));
}

Dataset open_dataset(hid_t loc, const std::string& name) {
    return Dataset(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "H5Dopen2"));
}

bool link_exists(hid_t loc, const std::string& name) {
    return check(H5Lexists(loc, name.c_str(), H5P_DEFAULT), "H5Lexists") > 0;
}

void delete_link(hid_t loc, const std::string& name) { check(H5Ldelete(loc, name.c_str(), H5P_DEFAULT), "H5Ldelete"); }

namespace {
// H5Ovisit callback: records each dataset whose first axis is unlimited.
herr_t record_extendible(hid_t root, const char* name, const H5O_info_t* info, void* out) {
    try {
        if (info->type != H5O_TYPE_DATASET) return 0;
        const Dataset dataset = open_dataset(root, name);
        const Dataspace space(check(H5Dget_space(dataset.id()), "H5Dget_space"));
        const int rank = check(H5Sget_simple_extent_ndims(space.id()), "H5Sget_simple_extent_ndims");
        if (rank < 1) return 0;
        std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), max_dims(dims.size());
        check(H5Sget_simple_extent_dims(space.id(), dims.data(), max_dims.data()), "H5Sget_simple_extent_dims");
        if (max_dims[0] == H5S_UNLIMITED) {
            std::string path(1, '/');  // (built up: "/" + string trips GCC 12's -Wrestrict)
            path += name;
            static_cast<std::vector<std::pair<std::string, hsize_t>>*>(out)->emplace_back(std::move(path), dims[0]);
        }
        return 0;
    } catch (...) {
        return -1;
    }
}
}  // namespace

std::vector<std::pair<std::string, hsize_t>> extendible_lengths(hid_t file) {
    std::vector<std::pair<std::string, hsize_t>> out;
    check(H5Ovisit(file, H5_INDEX_NAME, H5_ITER_INC, record_extendible, &out), "H5Ovisit");
    return out;
}

void set_length(const Dataset& dataset, hsize_t rows) {
    std::vector<hsize_t> dims = shape(dataset.id());
    if (dims.empty()) throw std::invalid_argument("h5::set_length: a scalar dataset has no rows");
    dims[0] = rows;
    check(H5Dset_extent(dataset.id(), dims.data()), "H5Dset_extent");
}

Dataset create_extendible_1d(hid_t loc, const std::string& name, hsize_t chunk, ElementType type) {
    if (type == ElementType::text)
        return create_chunked(loc, name, utf8_string_type().id(), {0}, {H5S_UNLIMITED}, {chunk});
    const hid_t file_type = type == ElementType::uint64 ? TypeOf<std::uint64_t>::file() : TypeOf<double>::file();
    return create_chunked(loc, name, file_type, {0}, {H5S_UNLIMITED}, {chunk});
}

Dataset create_extendible_2d(hid_t loc, const std::string& name, hsize_t width, hsize_t chunk_rows) {
    return create_chunked(loc, name, TypeOf<double>::file(), {0, width}, {H5S_UNLIMITED, width}, {chunk_rows, width});
}

void append(const Dataset& dataset, std::span<const double> values) { append_values(dataset, values); }

void append(const Dataset& dataset, std::span<const std::uint64_t> values) { append_values(dataset, values); }

void append(const Dataset& dataset, std::span<const std::string> values) {
    std::vector<const char*> pointers;
    pointers.reserve(values.size());
    for (const auto& v : values) pointers.push_back(v.c_str());
    append_rows(dataset, utf8_string_type().id(), pointers.data(), pointers.size());
}

Dataset create_column_view(hid_t loc, const std::string& name, hsize_t rows, hsize_t columns,
                           const std::vector<std::string>& sources) {
    if (rows == 0 || sources.size() > columns)
        throw std::invalid_argument("h5::create_column_view: " + name + " needs rows > 0 and sources <= columns");
    Dataspace view_space = simple_space({rows, columns}, nullptr);
    Dataspace source_space = simple_space({rows}, nullptr);
    PropertyList create(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
    const double zero = 0.0;  // what unmapped columns read
    check(H5Pset_fill_value(create.id(), H5T_NATIVE_DOUBLE, &zero), "H5Pset_fill_value");
    for (hsize_t j = 0; j < sources.size(); ++j) {
        const std::vector<hsize_t> start{0, j};
        const std::vector<hsize_t> count{rows, 1};
        check(H5Sselect_hyperslab(view_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
              "H5Sselect_hyperslab");
        // "." is HDF5's name for "the file that holds the virtual dataset", whatever it is renamed to.
        check(H5Pset_virtual(create.id(), view_space.id(), ".", sources[j].c_str(), source_space.id()),
              "H5Pset_virtual");
    }
    check(H5Sselect_all(view_space.id()), "H5Sselect_all");
    return Dataset(
        check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, view_space.id(), H5P_DEFAULT, create.id(), H5P_DEFAULT),
              "H5Dcreate2"));
}

Dataset write_array(hid_t loc, const std::string& name, std::span<const double> values, Layout layout) {
    return write_fixed_array(loc, name, values, {values.size()}, layout);
}

Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint8_t> values, Layout layout) {
    return write_fixed_array(loc, name, values, {values.size()}, layout);
}

Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint32_t> values, Layout layout) {
    return write_fixed_array(loc, name, values, {values.size()}, layout);
}

Dataset write_array(hid_t loc, const std::string& name, std::span<const std::uint64_t> values, Layout layout) {
    return write_fixed_array(loc, name, values, {values.size()}, layout);
}

Dataset write_table(hid_t loc, const std::string& name, std::span<const std::uint32_t> values, hsize_t columns,
                    Layout layout) {
    if (columns == 0 || values.size() % columns != 0)
        throw std::invalid_argument("h5::write_table: " + std::to_string(values.size()) +
                                    " values do not fill rows of " + std::to_string(columns) + " for " + name);
    return write_fixed_array(loc, name, values, {values.size() / columns, columns}, layout);
}

Dataset write_string(hid_t loc, const std::string& name, const std::string& text) {
    Datatype type = utf8_string_type();
    Dataspace space = scalar_space();
    Dataset dataset(check(H5Dcreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          "H5Dcreate2"));
    const char* data = text.c_str();
    check(H5Dwrite(dataset.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &data), "H5Dwrite");
    return dataset;
}

void set_attribute(hid_t obj, const std::string& name, const std::string& value) {
    Datatype type = utf8_string_type();
    const char* data = value.c_str();
    write_scalar_attribute(obj, name, type.id(), type.id(), &data);
}

void set_attribute(hid_t obj, const std::string& name, double value) {
    write_scalar_attribute(obj, name, TypeOf<double>::file(), TypeOf<double>::memory(), &value);
}

void set_attribute(hid_t obj, const std::string& name, std::uint64_t value) {
    write_scalar_attribute(obj, name, TypeOf<std::uint64_t>::file(), TypeOf<std::uint64_t>::memory(), &value);
}

void set_attribute(hid_t obj, const std::string& name, std::span<const std::uint8_t> values) {
    if (attribute_exists(obj, name)) check(H5Adelete(obj, name.c_str()), "H5Adelete");
    Dataspace space = simple_space({values.size()}, nullptr);
    Attribute attribute(
        check(H5Acreate2(obj, name.c_str(), TypeOf<std::uint8_t>::file(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
              "H5Acreate2"));
    if (!values.empty()) check(H5Awrite(attribute.id(), TypeOf<std::uint8_t>::memory(), values.data()), "H5Awrite");
}

bool attribute_exists(hid_t obj, const std::string& name) {
    return check(H5Aexists(obj, name.c_str()), "H5Aexists") > 0;
}

std::string read_string_attribute(hid_t obj, const std::string& name) {
    Attribute attribute(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen"));
    Datatype type(check(H5Aget_type(attribute.id()), "H5Aget_type"));
    Dataspace space(check(H5Aget_space(attribute.id()), "H5Aget_space"));
    return read_text(type.id(), space.id(), "attribute " + name, [&](hid_t memory_type, void* buffer) {
        check(H5Aread(attribute.id(), memory_type, buffer), "H5Aread");
    });
}

std::uint64_t read_uint64_attribute(hid_t obj, const std::string& name) {
    return read_scalar_attribute<std::uint64_t>(obj, name);
}

double read_double_attribute(hid_t obj, const std::string& name) { return read_scalar_attribute<double>(obj, name); }

namespace {

// HDF5 1.10.8 allocates and clears as many bytes as a variable-length
// string's raw data says it has (a 4-byte length before the string's global
// heap ID) before it reads the string from the heap, so a damaged length
// costs up to 4 GB and seconds inside H5Dread (found by
// fuzz/fuzz_checkpoint.cpp). A string longer than the whole file is damaged:
// refused here, from the file's bytes, when the dataset's raw data lies in
// the file (contiguous layout; a compact dataset's lies in its header).
void check_variable_string_length(hid_t dataset) {
    const haddr_t offset = H5Dget_offset(dataset);  // from the file's start, user block included
    if (offset == HADDR_UNDEF) return;
    const File file(check(H5Iget_file_id(dataset), "H5Iget_file_id"));
    hsize_t file_bytes = 0;
    check(H5Fget_filesize(file.id(), &file_bytes), "H5Fget_filesize");
    const ssize_t name_length = H5Fget_name(file.id(), nullptr, 0);
    if (name_length <= 0) return;
    std::string name(static_cast<std::size_t>(name_length) + 1, '\0');
    if (H5Fget_name(file.id(), name.data(), name.size()) != name_length) return;
    name.resize(static_cast<std::size_t>(name_length));
    std::ifstream in(name, std::ios::binary);
    unsigned char length[4] = {};
    if (!in.seekg(static_cast<std::streamoff>(offset)) || !in.read(reinterpret_cast<char*>(length), sizeof length))
        return;  // past the end: H5Dread says so
    const std::uint64_t claimed = std::uint64_t{length[0]} | std::uint64_t{length[1]} << 8 |
                                  std::uint64_t{length[2]} << 16 | std::uint64_t{length[3]} << 24;
    if (claimed > file_bytes)
        throw std::runtime_error("dataset's string claims " + std::to_string(claimed) + " bytes, more than the file's " +
                                 std::to_string(file_bytes) + " (damaged)");
}

}  // namespace

std::string read_string(hid_t dataset) {
    Datatype type(check(H5Dget_type(dataset), "H5Dget_type"));
    Dataspace space(check(H5Dget_space(dataset), "H5Dget_space"));
    if (H5Tget_class(type.id()) == H5T_STRING && H5Tis_variable_str(type.id()) > 0) check_variable_string_length(dataset);
    return read_text(type.id(), space.id(), "dataset", [&](hid_t memory_type, void* buffer) {
        check(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer), "H5Dread");
    });
}

std::vector<std::string> read_strings(hid_t dataset, std::size_t first, std::size_t count) {
    std::vector<std::string> strings;
    if (count == 0) return strings;
    Dataspace file_space(check(H5Dget_space(dataset), "H5Dget_space"));
    const hsize_t start = first, rows = count;
    check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, &start, nullptr, &rows, nullptr), "H5Sselect_hyperslab");
    Dataspace memory_space = simple_space({rows}, nullptr);
    Datatype type = utf8_string_type();
    std::vector<char*> raw(count, nullptr);
    check(H5Dread(dataset, type.id(), memory_space.id(), file_space.id(), H5P_DEFAULT, raw.data()), "H5Dread");
    for (const char* s : raw) strings.emplace_back(s ? s : "");
    check(H5Dvlen_reclaim(type.id(), memory_space.id(), H5P_DEFAULT, raw.data()), "H5Dvlen_reclaim");
    return strings;
}

std::vector<hsize_t> shape(hid_t dataset) {
    Dataspace space(check(H5Dget_space(dataset), "H5Dget_space"));
    const int rank = check(H5Sget_simple_extent_ndims(space.id()), "H5Sget_simple_extent_ndims");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    check(H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr), "H5Sget_simple_extent_dims");
    return dims;
}

std::vector<double> read_doubles(hid_t dataset) { return read_values<double>(dataset); }

std::vector<std::uint8_t> read_uint8s(hid_t dataset) { return read_integers<std::uint8_t>(dataset); }

std::vector<std::uint32_t> read_uint32s(hid_t dataset) { return read_integers<std::uint32_t>(dataset); }

std::vector<std::uint64_t> read_uint64s(hid_t dataset) { return read_integers<std::uint64_t>(dataset); }

}  // namespace fjord::io::h5
