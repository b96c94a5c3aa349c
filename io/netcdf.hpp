#pragma once
// netCDF-4 conventions on top of io/h5.hpp, so that xarray opens each group
// of a result file with engine="h5netcdf" (ARCHITECTURE "Data flow", 6):
//  - a dimension is an HDF5 dimension scale (H5DS, hdf5_hl): a 1-D dataset
//    named like the dimension, marked with H5DSset_scale. With values it is
//    the dimension's coordinate variable (time, x); without, a dataset that
//    is never written (no storage) whose NAME says "This is a netCDF
//    dimension but not a netCDF variable." (element, bond), as netCDF-C
//    writes it and h5netcdf recognises it.
//  - every variable has the scale of each of its axes attached
//    (H5DSattach_scale writes DIMENSION_LIST); h5netcdf refuses a variable
//    with an axis that has none.
//  - no _Netcdf4Dimid / _Netcdf4Coordinates: h5netcdf numbers dimensions
//    itself and reads _Netcdf4Coordinates only for coordinates of more than
//    one dimension (we have none); netCDF-C numbers dimensions on reading a
//    file without them. Writing ids would make them a file-wide invariant
//    for no reader that needs it.
// Only io/*.cpp include this header.
#include <initializer_list>
#include <string>

#include "io/h5.hpp"

namespace fjord::io::nc {

// Marks dataset (1-D) as the coordinate variable of the dimension named like it.
void make_coordinate(const h5::Dataset& dataset);

// A dimension without coordinate values, of size elements; unlimited ones
// grow with extend_dimension as the variables along them grow.
h5::Dataset create_dimension(hid_t loc, const std::string& name, hsize_t size, bool unlimited = false);
void extend_dimension(const h5::Dataset& dimension, hsize_t size);
// True for the datasets create_dimension makes (they are not data: `fjord info` skips them).
bool is_bare_dimension(hid_t dataset);

// Attaches dimensions[k] to axis k of variable (one per axis), or one dimension to one axis.
void attach(const h5::Dataset& variable, std::initializer_list<hid_t> dimensions);
void attach(const h5::Dataset& variable, hid_t dimension, unsigned axis);

// The element kind codes (melange::Kind) as CF flags on a uint8 dataset:
// units, long_name, flag_values 0..3, flag_meanings, and the older `codes` text.
inline constexpr const char* kind_codes = "0 iceberg, 1 wall, 2 terminus, 3 calving";
void describe_kind(hid_t dataset);

// The time axis of one group. `time` is the dimension scale (coordinate)
// that every row variable of the group is attached to; `time_s` holds the
// same values as a plain variable along it, so h5py scripts keep reading
// /<group>/time_s. A second dataset, not a link: h5netcdf names a dimension
// by the path it opened it by, so a hard or soft link named time_s turns
// into a second dimension "time_s" of the same length, with nothing
// attached to it.
//
// Units are plain "s", seconds since the run's start, on both: xarray
// leaves them as floats (it decodes only "<unit> since <date>" as dates and
// "seconds", "days", ... as durations). With years, `time` also carries
// calendar = "365_day": the model year has 365 days (fjord/units.hpp). We
// give no CF reference date, because a run starts at no calendar date and
// decoding one needs cftime, which Debian's xarray does not pull in: with
// it, open_dataset would fail outright.
class TimeAxis {
public:
    // chunk: rows per chunk of the extendible datasets; description: what a row's time is.
    TimeAxis(hid_t group, hsize_t chunk, const std::string& description, bool years = false);
    // The axis of a group written earlier (a resumed run's file).
    static TimeAxis reopen(hid_t group);
    void append(double time_s);
    // Attaches the time dimension to axis 0 of variable (a row variable of the group).
    void attach(const h5::Dataset& variable) const;

private:
    TimeAxis(h5::Dataset time, h5::Dataset time_s) : m_time(std::move(time)), m_time_s(std::move(time_s)) {}
    h5::Dataset m_time, m_time_s;
};

}  // namespace fjord::io::nc
