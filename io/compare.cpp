#include "io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>

#include "fjord/error.hpp"
#include "io/h5.hpp"

namespace fjord::io {
namespace {

namespace fs = std::filesystem;

herr_t record_dataset(hid_t, const char* name, const H5O_info_t* info, void* out) {
    try {
        if (info->type != H5O_TYPE_DATASET) return 0;
        std::string path(1, '/');  // (built up: "/" + string trips GCC 12's -Wrestrict)
        path += name;
        static_cast<std::set<std::string>*>(out)->insert(std::move(path));
        return 0;
    } catch (...) {
        return -1;
    }
}

std::set<std::string> datasets_of(const h5::File& f) {
    std::set<std::string> out;
    h5::check(H5Ovisit(f.id(), H5_INDEX_NAME, H5_ITER_INC, record_dataset, &out), "H5Ovisit");
    return out;
}

std::string shape_text(const std::vector<hsize_t>& s) {
    std::string out;
    for (const hsize_t d : s) {
        if (!out.empty()) out += 'x';
        out += std::to_string(d);
    }
    return out.empty() ? "scalar" : out;
}

// The raw values of a dataset in its native memory type; variable-length strings as their text.
std::vector<unsigned char> raw_values(hid_t dataset, bool& floating) {
    h5::Datatype file_type(h5::check(H5Dget_type(dataset), "H5Dget_type"));
    floating = H5Tget_class(file_type.id()) == H5T_FLOAT && H5Tget_size(file_type.id()) == sizeof(double);
    std::vector<unsigned char> out;
    if (H5Tget_class(file_type.id()) == H5T_STRING) {
        const std::vector<hsize_t> s = h5::shape(dataset);
        const std::string text = s.empty() ? h5::read_string(dataset)
                                           : [&] {
                                                 std::string all;
                                                 for (const std::string& line : h5::read_strings(dataset, 0, s.at(0)))
                                                     all += line + '\n';
                                                 return all;
                                             }();
        out.assign(text.begin(), text.end());
        return out;
    }
    if (floating) {
        const std::vector<double> v = h5::read_doubles(dataset);
        out.resize(v.size() * sizeof(double));
        if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
        return out;
    }
    h5::Datatype memory(h5::check(H5Tget_native_type(file_type.id(), H5T_DIR_ASCEND), "H5Tget_native_type"));
    h5::Dataspace space(h5::check(H5Dget_space(dataset), "H5Dget_space"));
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    out.resize(static_cast<std::size_t>(std::max<hssize_t>(n, 0)) * H5Tget_size(memory.id()));
    if (!out.empty())
        h5::check(H5Dread(dataset, memory.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "H5Dread");
    return out;
}

double max_relative_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
    double worst = 0.0;
    for (std::size_t k = 0; k + sizeof(double) <= a.size(); k += sizeof(double)) {
        double x = 0, y = 0;
        std::memcpy(&x, a.data() + k, sizeof x);
        std::memcpy(&y, b.data() + k, sizeof y);
        if (std::isnan(x) && std::isnan(y)) continue;
        const double scale = std::max(std::fabs(x), std::fabs(y));
        const double d = x == y ? 0.0 : std::fabs(x - y) / (scale > 0 ? scale : 1.0);
        worst = std::max(worst, std::isnan(d) ? std::numeric_limits<double>::infinity() : d);
    }
    return worst;
}

h5::File open_result(const fs::path& p) {
    if (!h5::is_hdf5_file(p)) throw InputError(p.string() + " is not an HDF5 file (a fjord result file?)");
    return h5::open_file_read_only(p);
}

}  // namespace

std::string Comparison::text() const {
    std::ostringstream o;
    for (const DatasetDifference& d : differences) {
        o << d.path << ": " << d.what;
        if (std::isfinite(d.max_relative_difference)) o << " (largest relative difference " << d.max_relative_difference << ")";
        o << "\n";
    }
    o << datasets << " datasets compared, " << differences.size() << " differ"
      << (identical() ? " (identical apart from the run log and summary)" : "") << "\n";
    return o.str();
}

Comparison compare_results(const fs::path& a, const fs::path& b, const std::vector<std::string>& skip) {
    const h5::File fa = open_result(a), fb = open_result(b);
    std::set<std::string> ignored{"/config/run_log", "/config/line", "/config/summary"};
    ignored.insert(skip.begin(), skip.end());
    const std::set<std::string> in_a = datasets_of(fa), in_b = datasets_of(fb);
    Comparison c;
    const double inf = std::numeric_limits<double>::infinity();
    for (const std::string& path : in_b)
        if (!in_a.contains(path) && !ignored.contains(path)) c.differences.push_back({path, "only in the second file", inf});
    for (const std::string& path : in_a) {
        if (ignored.contains(path)) continue;
        if (!in_b.contains(path)) {
            c.differences.push_back({path, "only in the first file", inf});
            continue;
        }
        ++c.datasets;
        const h5::Dataset da = h5::open_dataset(fa.id(), path), db = h5::open_dataset(fb.id(), path);
        const std::vector<hsize_t> sa = h5::shape(da.id()), sb = h5::shape(db.id());
        if (sa != sb) {
            c.differences.push_back({path, "shape " + shape_text(sa) + " vs " + shape_text(sb), inf});
            continue;
        }
        bool float_a = false, float_b = false;
        const std::vector<unsigned char> va = raw_values(da.id(), float_a), vb = raw_values(db.id(), float_b);
        if (va != vb)
            c.differences.push_back(
                {path, "values", float_a && float_b && va.size() == vb.size() ? max_relative_difference(va, vb) : inf});
    }
    std::sort(c.differences.begin(), c.differences.end(),
              [](const DatasetDifference& x, const DatasetDifference& y) { return x.path < y.path; });
    return c;
}

}  // namespace fjord::io
