#include "io/netcdf.hpp"

#include <hdf5_hl.h>

#include <array>
#include <span>
#include <string>

namespace fjord::io::nc {
namespace {

// netCDF-C's marker for a dimension without a variable (h5netcdf tests for it as a substring of NAME).
constexpr const char* not_a_variable = "This is a netCDF dimension but not a netCDF variable.";

// The last component of the dataset's path.
std::string base_name(hid_t dataset) {
    const ssize_t length = h5::check(static_cast<hid_t>(H5Iget_name(dataset, nullptr, 0)), "H5Iget_name");
    std::string path(static_cast<std::size_t>(length) + 1, '\0');
    h5::check(static_cast<hid_t>(H5Iget_name(dataset, path.data(), path.size())), "H5Iget_name");
    path.resize(static_cast<std::size_t>(length));
    return path.substr(path.rfind('/') + 1);
}

}  // namespace

void make_coordinate(const h5::Dataset& dataset) {
    // NAME = the dataset's own name, as netCDF-C writes it for a coordinate variable.
    h5::check(H5DSset_scale(dataset.id(), base_name(dataset.id()).c_str()), "H5DSset_scale");
}

h5::Dataset create_dimension(hid_t loc, const std::string& name, hsize_t size, bool unlimited) {
    const hsize_t max_size = unlimited ? H5S_UNLIMITED : size;
    h5::Dataspace space(h5::check(H5Screate_simple(1, &size, &max_size), "H5Screate_simple"));
    h5::PropertyList create(h5::check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
    if (unlimited) {
        const hsize_t chunk = 1024;
        h5::check(H5Pset_chunk(create.id(), 1, &chunk), "H5Pset_chunk");
    }
    // Never written, so HDF5 allocates no storage for it; float32 as netCDF-C makes them.
    h5::Dataset dimension(
        h5::check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F32LE, space.id(), H5P_DEFAULT, create.id(), H5P_DEFAULT),
                  "H5Dcreate2"));
    h5::check(H5DSset_scale(dimension.id(), not_a_variable), "H5DSset_scale");
    return dimension;
}

void extend_dimension(const h5::Dataset& dimension, hsize_t size) {
    h5::check(H5Dset_extent(dimension.id(), &size), "H5Dset_extent");
}

bool is_bare_dimension(hid_t dataset) {
    if (h5::check(H5DSis_scale(dataset), "H5DSis_scale") <= 0 || !h5::attribute_exists(dataset, "NAME")) return false;
    return h5::read_string_attribute(dataset, "NAME").find(not_a_variable) != std::string::npos;
}

void attach(const h5::Dataset& variable, std::initializer_list<hid_t> dimensions) {
    unsigned axis = 0;
    for (const hid_t dimension : dimensions) attach(variable, dimension, axis++);
}

void attach(const h5::Dataset& variable, hid_t dimension, unsigned axis) {
    h5::check(H5DSattach_scale(variable.id(), dimension, axis), "H5DSattach_scale");
}

void describe_kind(hid_t dataset) {
    h5::describe(dataset, "1", "element kind code");
    h5::set_attribute(dataset, "codes", kind_codes);
    constexpr std::array<std::uint8_t, 4> values{0, 1, 2, 3};
    h5::set_attribute(dataset, "flag_values", std::span<const std::uint8_t>(values));
    h5::set_attribute(dataset, "flag_meanings", "iceberg wall terminus calving");
}

TimeAxis::TimeAxis(hid_t group, hsize_t chunk, const std::string& description, bool years)
    : m_time(h5::create_extendible_1d(group, "time", chunk)),
      m_time_s(h5::create_extendible_1d(group, "time_s", chunk)) {
    make_coordinate(m_time);
    h5::describe(m_time.id(), "s", description);
    if (years) h5::set_attribute(m_time.id(), "calendar", "365_day");
    h5::describe(m_time_s.id(), "s", description);
    attach(m_time_s);
}

TimeAxis TimeAxis::reopen(hid_t group) {
    return TimeAxis(h5::open_dataset(group, "time"), h5::open_dataset(group, "time_s"));
}

void TimeAxis::append(double time_s) {
    h5::append(m_time, std::span(&time_s, 1));
    h5::append(m_time_s, std::span(&time_s, 1));
}

void TimeAxis::attach(const h5::Dataset& variable) const { nc::attach(variable, {m_time.id()}); }

}  // namespace fjord::io::nc
