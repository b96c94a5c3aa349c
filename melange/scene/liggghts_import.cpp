#include "melange/scene/liggghts_import.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "fjord/error.hpp"

// Parsing is line based and locale-free (std::from_chars), so a file reads the
// same whatever the user's locale. Sections may come in any order; atom ids in
// Velocities and Bonds are resolved after the whole file is read. Blank lines
// inside a section are tolerated; a section ends where a line starting with a
// letter (the next section's name) begins.

namespace fjord::melange {
namespace {

namespace fs = std::filesystem;
using Fields = std::vector<std::string_view>;

constexpr std::string_view k_atoms_layout =
    "Atoms lines are 'id type x y z diameter thickness density molecule', optionally followed by 3 image flags";
constexpr std::string_view k_velocities_layout = "Velocities lines are 'id vx vy vz' or 'id vx vy vz wx wy wz'";
constexpr std::string_view k_bonds_layout = "Bonds lines are 'bond-id bond-type atom-i atom-j'";

bool is_blank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f'; }
bool is_letter(char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); }

// Whitespace-separated fields of a line, after a '#' comment is cut off.
Fields split_fields(std::string_view line) {
    line = line.substr(0, line.find('#'));
    Fields out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_blank(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !is_blank(line[i])) ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

std::string join(Fields::const_iterator first, Fields::const_iterator last) {
    std::string out;
    for (auto it = first; it != last; ++it) {
        if (!out.empty()) out += ' ';
        out += *it;
    }
    return out;
}

// A whole-token number: from_chars stops at the first bad character, so a
// token like "1.5q" is refused rather than read as 1.5; inf and nan are refused too.
template <class T>
std::optional<T> parse_number(std::string_view s) {
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);  // from_chars refuses a leading '+'
    T value{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(value)) return std::nullopt;
    }
    return value;
}

struct Row {
    std::size_t line_no;
    Fields fields;
};

class DataFileParser {
public:
    DataFileParser(const fs::path& path, std::vector<std::string> lines) : m_path(path), m_lines(std::move(lines)) {}
    LiggghtsData parse();

private:
    void parse_header();
    void parse_header_line(std::size_t line_no, const Fields& f);
    std::size_t header_count(std::size_t line_no, const Fields& values, const std::string& keyword) const;
    void header_bounds(std::size_t line_no, const Fields& values, const std::string& keyword, double& lo,
                       double& hi) const;
    std::vector<Row> read_rows(const std::string& section, std::size_t expected, std::string_view counted);
    void skip_rows();
    void parse_atoms(const std::vector<Row>& rows);
    void parse_velocities(const std::vector<Row>& rows);
    void parse_bonds(const std::vector<Row>& rows);
    void check_field_count(const Row& r, std::size_t n1, std::size_t n2, std::string_view layout) const;
    template <class T>
    T number(const Row& r, std::size_t i, std::string_view name, std::string_view layout) const;
    double positive(const Row& r, std::size_t i, std::string_view name, std::string_view unit) const;
    std::size_t atom_index(const Row& r, std::size_t i, std::string_view name, std::string_view layout) const;
    [[noreturn]] void fail(std::size_t line_no, const std::string& what) const;
    [[noreturn]] void fail_file(const std::string& what) const;

    const fs::path& m_path;
    std::vector<std::string> m_lines;
    std::size_t m_pos = 1;  // next line to read (0-based); line 0 is the title
    LiggghtsData m_data;
    std::optional<std::size_t> m_atoms_declared;
    std::size_t m_bonds_declared = 0;
    std::unordered_map<long, std::size_t> m_index_of_id;
};

void DataFileParser::fail(std::size_t line_no, const std::string& what) const {
    throw InputError("data file '" + m_path.string() + "', line " + std::to_string(line_no) + ": " + what);
}

void DataFileParser::fail_file(const std::string& what) const {
    throw InputError("data file '" + m_path.string() + "': " + what);
}

LiggghtsData DataFileParser::parse() {
    parse_header();
    std::optional<std::vector<Row>> atoms, velocities, bonds;
    while (m_pos < m_lines.size()) {
        const std::size_t line_no = m_pos + 1;
        const Fields f = split_fields(m_lines[m_pos++]);
        const std::string name = join(f.begin(), f.end());
        auto take = [&](std::optional<std::vector<Row>>& slot, std::size_t expected, std::string_view counted) {
            if (slot) fail(line_no, "a second '" + name + "' section; a data file holds each section once");
            slot = read_rows(name, expected, counted);
        };
        if (name == "Atoms") {
            if (!m_atoms_declared) fail(line_no, "Atoms section, but the header has no '<N> atoms' line; add it");
            take(atoms, *m_atoms_declared, "atoms");
        } else if (name == "Velocities") {
            take(velocities, m_atoms_declared.value_or(0), "atoms");
        } else if (name == "Bonds") {
            take(bonds, m_bonds_declared, "bonds");
        } else {
            skip_rows();  // Masses, coefficients and other sections this model does not use
        }
    }
    if (!atoms) fail_file("no Atoms section; the file needs an 'Atoms' section with one line per element");
    parse_atoms(*atoms);
    if (velocities) parse_velocities(*velocities);
    if (m_bonds_declared > 0 && !bonds) {
        fail_file("the header declares " + std::to_string(m_bonds_declared) +
                  " bonds but there is no Bonds section; the file looks truncated, or correct the '<N> bonds' line");
    }
    if (bonds) parse_bonds(*bonds);
    return std::move(m_data);
}

void DataFileParser::parse_header() {
    for (; m_pos < m_lines.size(); ++m_pos) {
        const Fields f = split_fields(m_lines[m_pos]);
        if (f.empty()) continue;
        if (is_letter(f[0][0])) return;  // the first section's name ends the header
        parse_header_line(m_pos + 1, f);
    }
}

// A header line is numbers followed by a keyword. Keywords this model does not
// need ("extra bond per atom", "extra special per atom", "angles", tilt
// factors, ...) only size LAMMPS's storage, so they are skipped.
void DataFileParser::parse_header_line(std::size_t line_no, const Fields& f) {
    auto first_word = f.begin();
    while (first_word != f.end() && !is_letter((*first_word)[0])) ++first_word;
    const std::string keyword = join(first_word, f.end());
    const Fields values(f.begin(), first_word);
    if (keyword == "atoms") {
        m_atoms_declared = header_count(line_no, values, keyword);
    } else if (keyword == "atom types") {
        m_data.atom_types = header_count(line_no, values, keyword);
    } else if (keyword == "bonds") {
        m_bonds_declared = header_count(line_no, values, keyword);
    } else if (keyword == "bond types") {
        m_data.bond_types = header_count(line_no, values, keyword);
    } else if (keyword == "xlo xhi") {
        header_bounds(line_no, values, keyword, m_data.xlo_m, m_data.xhi_m);
    } else if (keyword == "ylo yhi") {
        header_bounds(line_no, values, keyword, m_data.ylo_m, m_data.yhi_m);
    } else if (keyword == "zlo zhi") {
        header_bounds(line_no, values, keyword, m_data.zlo_m, m_data.zhi_m);
    }
}

std::size_t DataFileParser::header_count(std::size_t line_no, const Fields& values, const std::string& keyword) const {
    const auto n = values.size() == 1 ? parse_number<long>(values[0]) : std::nullopt;
    if (!n || *n < 0) fail(line_no, "expected '<N> " + keyword + "' with N a whole number >= 0");
    return static_cast<std::size_t>(*n);
}

void DataFileParser::header_bounds(std::size_t line_no, const Fields& values, const std::string& keyword, double& lo,
                                   double& hi) const {
    const auto a = values.size() == 2 ? parse_number<double>(values[0]) : std::nullopt;
    const auto b = values.size() == 2 ? parse_number<double>(values[1]) : std::nullopt;
    if (!a || !b || !(*a < *b)) fail(line_no, "expected '<lo> <hi> " + keyword + "' with two numbers, lo < hi (m)");
    lo = *a;
    hi = *b;
}

// The data lines of the section whose name line was just read: exactly
// `expected` of them, else the file is truncated or the header count is wrong.
std::vector<Row> DataFileParser::read_rows(const std::string& section, std::size_t expected, std::string_view counted) {
    const std::string declared = std::to_string(expected) + " " + std::string(counted);
    std::vector<Row> rows;
    while (m_pos < m_lines.size()) {
        Fields f = split_fields(m_lines[m_pos]);
        if (!f.empty() && is_letter(f[0][0])) break;
        ++m_pos;  // now the 1-based number of the line just taken
        if (f.empty()) continue;
        if (rows.size() == expected) {
            fail(m_pos, "more " + section + " lines than the " + declared +
                            " the header declares; correct the header count or remove the extra lines");
        }
        rows.push_back({m_pos, std::move(f)});
    }
    if (rows.size() < expected) {
        const bool at_end = m_pos == m_lines.size();
        const Fields next = at_end ? Fields{} : split_fields(m_lines[m_pos]);
        const std::string where =
            at_end ? "at the end of the file" : "where '" + join(next.begin(), next.end()) + "' begins";
        fail(at_end ? m_lines.size() : m_pos + 1,
             "the " + section + " section ends here, " + where + ", after " + std::to_string(rows.size()) + " of the " +
                 declared +
                 " the header declares; the file looks truncated: restore it, or correct "
                 "the header count");
    }
    return rows;
}

void DataFileParser::skip_rows() {
    while (m_pos < m_lines.size()) {
        const Fields f = split_fields(m_lines[m_pos]);
        if (!f.empty() && is_letter(f[0][0])) return;
        ++m_pos;
    }
}

void DataFileParser::check_field_count(const Row& r, std::size_t n1, std::size_t n2, std::string_view layout) const {
    const std::size_t n = r.fields.size();
    if (n == n1 || n == n2) return;
    const std::string expected = n1 == n2 ? std::to_string(n1) : std::to_string(n1) + " or " + std::to_string(n2);
    fail(r.line_no, "has " + std::to_string(n) + " fields, expected " + expected + ": " + std::string(layout));
}

template <class T>
T DataFileParser::number(const Row& r, std::size_t i, std::string_view name, std::string_view layout) const {
    if (const auto v = parse_number<T>(r.fields[i])) return *v;
    const std::string kind = std::is_integral_v<T> ? "a whole number" : "a finite number";
    fail(r.line_no, "field " + std::to_string(i + 1) + " (" + std::string(name) + ") is '" + std::string(r.fields[i]) +
                        "', not " + kind + "; " + std::string(layout));
}

double DataFileParser::positive(const Row& r, std::size_t i, std::string_view name, std::string_view unit) const {
    const double v = number<double>(r, i, name, k_atoms_layout);
    if (!(v > 0)) {
        fail(r.line_no, std::string(name) + " is " + std::string(r.fields[i]) + "; every element needs a positive " +
                            std::string(name) + " (" + std::string(unit) + ")");
    }
    return v;
}

void DataFileParser::parse_atoms(const std::vector<Row>& rows) {
    for (const Row& r : rows) {
        check_field_count(r, 9, 12, k_atoms_layout);
        const long id = number<long>(r, 0, "id", k_atoms_layout);
        const long type = number<long>(r, 1, "type", k_atoms_layout);
        const auto types = static_cast<long>(m_data.atom_types);
        // Types are stored as int: without a header count, the largest int.
        const long max_type =
            std::min<long>(types > 0 ? types : std::numeric_limits<int>::max(), std::numeric_limits<int>::max());
        if (id < 1) fail(r.line_no, "atom id " + std::to_string(id) + " is not positive; atom ids start at 1");
        if (type < 1 || type > max_type) {
            fail(r.line_no,
                 "atom type " + std::to_string(type) + " is outside 1.." + std::to_string(max_type) +
                     (types > 0 ? " (the header's '<T> atom types')" : " (atom types are whole numbers from 1)"));
        }
        const auto [it, fresh] = m_index_of_id.emplace(id, m_data.id.size());
        if (!fresh) {
            fail(r.line_no, "duplicate atom id " + std::to_string(id) + " (first on line " +
                                std::to_string(rows[it->second].line_no) + "); atom ids must be unique");
        }
        m_data.id.push_back(id);
        m_data.type.push_back(static_cast<int>(type));
        m_data.x_m.push_back(number<double>(r, 2, "x", k_atoms_layout));
        m_data.y_m.push_back(number<double>(r, 3, "y", k_atoms_layout));
        m_data.z_m.push_back(number<double>(r, 4, "z", k_atoms_layout));
        m_data.diameter_m.push_back(positive(r, 5, "diameter", "m"));
        m_data.thickness_m.push_back(positive(r, 6, "thickness", "m"));
        m_data.density_kg_m3.push_back(positive(r, 7, "density", "kg/m^3"));
        m_data.molecule.push_back(number<long>(r, 8, "molecule", k_atoms_layout));
    }
}

std::size_t DataFileParser::atom_index(const Row& r, std::size_t i, std::string_view name,
                                       std::string_view layout) const {
    const long id = number<long>(r, i, name, layout);
    const auto it = m_index_of_id.find(id);
    if (it == m_index_of_id.end()) {
        fail(r.line_no, std::string(name) + " refers to atom id " + std::to_string(id) +
                            ", which is not in the Atoms section; correct the id or add the atom");
    }
    return it->second;
}

// One line per atom, in any order; stored in the file order of Atoms.
void DataFileParser::parse_velocities(const std::vector<Row>& rows) {
    const std::size_t n = m_data.id.size();
    m_data.vx_m_s.assign(n, 0.0);
    m_data.vy_m_s.assign(n, 0.0);
    m_data.omega_z_rad_s.assign(n, 0.0);
    std::vector<std::size_t> line_of(n, 0);
    for (const Row& r : rows) {
        check_field_count(r, 4, 7, k_velocities_layout);
        const std::size_t i = atom_index(r, 0, "id", k_velocities_layout);
        if (line_of[i] != 0) {
            fail(r.line_no, "a second velocity for atom id " + std::to_string(m_data.id[i]) + " (first on line " +
                                std::to_string(line_of[i]) + "); give each atom one Velocities line");
        }
        line_of[i] = r.line_no;
        m_data.vx_m_s[i] = number<double>(r, 1, "vx", k_velocities_layout);
        m_data.vy_m_s[i] = number<double>(r, 2, "vy", k_velocities_layout);
        if (r.fields.size() == 7) m_data.omega_z_rad_s[i] = number<double>(r, 6, "wz", k_velocities_layout);
    }
}

void DataFileParser::parse_bonds(const std::vector<Row>& rows) {
    const auto types = static_cast<long>(m_data.bond_types);
    m_data.bonds.reserve(rows.size());
    for (const Row& r : rows) {
        check_field_count(r, 4, 4, k_bonds_layout);
        number<long>(r, 0, "bond-id", k_bonds_layout);  // checked for form only: bonds are kept in file order
        const long type = number<long>(r, 1, "bond-type", k_bonds_layout);
        if (type < 1 || (types > 0 && type > types)) {
            fail(r.line_no, "bond type " + std::to_string(type) + " is outside 1.." + std::to_string(types) +
                                " (the header's '<T> bond types')");
        }
        const std::size_t i = atom_index(r, 2, "atom-i", k_bonds_layout);
        const std::size_t j = atom_index(r, 3, "atom-j", k_bonds_layout);
        if (i == j) fail(r.line_no, "bond joins atom id " + std::to_string(m_data.id[i]) + " to itself");
        m_data.bonds.push_back({i, j});
    }
}

std::vector<std::string> read_lines(const fs::path& path) {
    const auto cannot_open = [&](const std::string& why) {
        throw InputError("cannot open data file '" + path.string() + "': " + why +
                         "; check melange.initial.liggghts_data");
    };
    std::error_code ec;
    if (fs::is_directory(path, ec)) cannot_open("it is a directory");
    errno = 0;
    std::ifstream in(path);
    if (!in) cannot_open(errno != 0 ? std::generic_category().message(errno) : "it cannot be read");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(std::move(line));
    if (in.bad()) cannot_open("reading failed part-way");
    return lines;
}

}  // namespace

LiggghtsData read_liggghts_data(const std::filesystem::path& path) {
    return DataFileParser(path, read_lines(path)).parse();
}

}  // namespace fjord::melange
