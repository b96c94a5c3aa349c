#include "io/series_window.hpp"

#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/h5.hpp"

namespace fjord::io {

SeriesWindowMean read_series_window_mean(const std::filesystem::path& result, double window_s) {
    std::string name(1, '\'');  // (built up: "'" + string trips GCC 12's -Wrestrict)
    name += result.string();
    name += '\'';
    if (!std::filesystem::exists(result)) {
        std::string message = name;
        message += ": no such file";
        if (std::filesystem::exists(fjord::partial_path_of(result))) message += " (its .partial exists: the run has not finished)";
        throw InputError(message);
    }
    if (!h5::is_hdf5_file(result)) throw InputError(name + " is not an HDF5 file (a fjord result file?)");
    const h5::File f = h5::open_file_read_only(result);
    for (const char* path : {"series/time_s", "series/sea_ice_thickness_m", "series/buttressing_force_N_m"})
        if (!h5::link_exists(f.id(), "series") || !h5::link_exists(f.id(), path))
            throw InputError(name + " has no /" + path + ": it is not a mélange run's result file");
    const std::vector<double> t = h5::read_doubles(h5::open_dataset(f.id(), "series/time_s").id());
    const std::vector<double> h = h5::read_doubles(h5::open_dataset(f.id(), "series/sea_ice_thickness_m").id());
    const std::vector<double> F = h5::read_doubles(h5::open_dataset(f.id(), "series/buttressing_force_N_m").id());
    if (t.empty() || h.size() != t.size() || F.size() != t.size())
        throw InputError(name + ": /series is empty or its columns differ in length");
    SeriesWindowMean m;
    m.end_s = t.back();
    m.start_s = m.end_s - window_s;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] > m.start_s) {
            ++m.rows;
            m.sea_ice_thickness_m += h[k];
            m.buttressing_force_N_m += F[k];
        }
    if (m.rows == 0) throw InputError(name + ": no /series row in the last " + std::to_string(window_s) + " s");
    m.sea_ice_thickness_m /= static_cast<double>(m.rows);
    m.buttressing_force_N_m /= static_cast<double>(m.rows);
    return m;
}

}  // namespace fjord::io
