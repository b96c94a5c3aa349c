#pragma once
// Reading result files back with the HDF5 C API directly, independent of the
// writers' code paths, and small text helpers, for the io tests.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5.hpp"

namespace fjord::io::testing {

template <class T>
std::vector<T> read_values(hid_t file, const char* path, hid_t memory_type) {
    h5::Dataset dataset(H5Dopen2(file, path, H5P_DEFAULT));
    REQUIRE(dataset.is_open());
    h5::Dataspace space(H5Dget_space(dataset.id()));
    std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id())));
    if (!values.empty()) REQUIRE(H5Dread(dataset.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    return values;
}

inline std::vector<double> read_doubles(hid_t file, const char* path) {
    return read_values<double>(file, path, H5T_NATIVE_DOUBLE);
}

inline std::vector<std::uint64_t> read_uint64s(hid_t file, const char* path) {
    return read_values<std::uint64_t>(file, path, H5T_NATIVE_UINT64);
}

inline std::vector<std::uint32_t> read_uint32s(hid_t file, const char* path) {
    return read_values<std::uint32_t>(file, path, H5T_NATIVE_UINT32);
}

// The stored type: counts and ids must be integers in the file, not doubles that happen to be whole.
inline bool is_unsigned_integer(hid_t file, const char* path, std::size_t bytes) {
    h5::Dataset dataset(H5Dopen2(file, path, H5P_DEFAULT));
    h5::Datatype type(H5Dget_type(dataset.id()));
    return H5Tget_class(type.id()) == H5T_INTEGER && H5Tget_sign(type.id()) == H5T_SGN_NONE &&
           H5Tget_size(type.id()) == bytes;
}

inline std::vector<hsize_t> dims_of(hid_t file, const char* path) {
    h5::Dataset dataset(H5Dopen2(file, path, H5P_DEFAULT));
    h5::Dataspace space(H5Dget_space(dataset.id()));
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.id())));
    H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
    return dims;
}

inline std::string read_vlen_attribute(hid_t obj, const char* object_path, const char* name) {
    h5::Attribute attribute(H5Aopen_by_name(obj, object_path, name, H5P_DEFAULT, H5P_DEFAULT));
    REQUIRE(attribute.is_open());
    h5::Datatype type(H5Aget_type(attribute.id()));
    REQUIRE(H5Tis_variable_str(type.id()) > 0);
    char* raw = nullptr;
    REQUIRE(H5Aread(attribute.id(), type.id(), &raw) >= 0);
    std::string value(raw);
    H5free_memory(raw);
    return value;
}

inline double read_double_attribute(hid_t obj, const char* object_path, const char* name) {
    h5::Attribute attribute(H5Aopen_by_name(obj, object_path, name, H5P_DEFAULT, H5P_DEFAULT));
    double value = -1;
    REQUIRE(H5Aread(attribute.id(), H5T_NATIVE_DOUBLE, &value) >= 0);
    return value;
}

inline bool has_attribute(hid_t obj, const char* object_path, const char* name) {
    return H5Aexists_by_name(obj, object_path, name, H5P_DEFAULT) > 0;
}

inline h5::File open_read_only(const std::filesystem::path& path) {
    h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    REQUIRE(file.is_open());
    return file;
}

inline std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The line of text that contains word, or "" if none does.
inline std::string line_of(const std::string& text, const std::string& word) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
        if (line.find(word) != std::string::npos) return line;
    return "";
}

inline std::size_t count_of(const std::string& text, const std::string& word) {
    std::size_t count = 0;
    for (auto pos = text.find(word); pos != std::string::npos; pos = text.find(word, pos + 1)) ++count;
    return count;
}

inline std::filesystem::path partial_of(const std::filesystem::path& path) {
    return std::filesystem::path(path) += ".partial";
}

}  // namespace fjord::io::testing
