#pragma once
// Time series stored one extendible 1-D dataset per field of a row struct:
// the column table (name, units, description, member) is data, and one
// create and one append serve every writer. The row's time is not a column:
// it goes to the group's nc::TimeAxis, which every column is attached to.
// Only io/*.cpp include it.
#include <array>
#include <span>

#include "io/h5.hpp"
#include "io/netcdf.hpp"

namespace fjord::io::h5 {

template <class Row, class T>
struct Column {
    const char* name;
    const char* units;
    const char* description;
    T Row::*member;
};

// Appends happen every few simulated seconds (or days): a chunk of 1024 rows
// keeps each append a write into an already allocated chunk most of the time.
inline constexpr hsize_t column_chunk = 1024;

template <class Row, class T, std::size_t N>
std::array<Dataset, N> create_columns(hid_t group, const std::array<Column<Row, T>, N>& columns,
                                      const nc::TimeAxis& time, ElementType type = ElementType::float64) {
    std::array<Dataset, N> datasets;
    for (std::size_t i = 0; i < N; ++i) {
        datasets[i] = create_extendible_1d(group, columns[i].name, column_chunk, type);
        describe(datasets[i].id(), columns[i].units, columns[i].description);
        time.attach(datasets[i]);
    }
    return datasets;
}

// The columns of a group written earlier (a resumed run's file), by name.
template <class Row, class T, std::size_t N>
std::array<Dataset, N> open_columns(hid_t group, const std::array<Column<Row, T>, N>& columns) {
    std::array<Dataset, N> datasets;
    for (std::size_t i = 0; i < N; ++i) datasets[i] = open_dataset(group, columns[i].name);
    return datasets;
}

template <class Row, class T, std::size_t N>
void append_columns(const std::array<Dataset, N>& datasets, const std::array<Column<Row, T>, N>& columns,
                    const Row& row) {
    for (std::size_t i = 0; i < N; ++i) append(datasets[i], std::span(&(row.*columns[i].member), 1));
}

}  // namespace fjord::io::h5
