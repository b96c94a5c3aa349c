#pragma once
// Time series stored one extendible 1-D dataset per field of a row struct:
// the column table (name, units, description, member) is data, and one
// create and one append serve every writer. Only coupling/h5/*.cpp include it.
#include <array>
#include <span>

#include "coupling/h5/h5.hpp"

namespace fjord::coupling::h5 {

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
                                      ElementType type = ElementType::float64) {
    std::array<Dataset, N> datasets;
    for (std::size_t i = 0; i < N; ++i) {
        datasets[i] = create_extendible_1d(group, columns[i].name, column_chunk, type);
        describe(datasets[i].id(), columns[i].units, columns[i].description);
    }
    return datasets;
}

template <class Row, class T, std::size_t N>
void append_columns(const std::array<Dataset, N>& datasets, const std::array<Column<Row, T>, N>& columns,
                    const Row& row) {
    for (std::size_t i = 0; i < N; ++i) append(datasets[i], std::span(&(row.*columns[i].member), 1));
}

}  // namespace fjord::coupling::h5
