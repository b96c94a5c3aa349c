#include "ensemble/toml_text.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "config/scenario.hpp"

namespace fjord::ensemble {

std::string number_text(double x) {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
    return std::string(buf.data(), r.ptr);
}

std::string toml_quoted(std::string_view s) { return config::toml_string(s); }

std::string toml_value_text(const toml::node& n) {
    if (const auto* s = n.as_string()) return toml_quoted(s->get());
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* f = n.as_floating_point()) {
        const double x = f->get();
        if (std::isnan(x)) return "nan";
        if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
        std::string t = number_text(x);
        if (t.find_first_of(".e") == std::string::npos) t += ".0";
        return t;
    }
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k) {
            if (k) out += ", ";
            out += toml_value_text(*a->get(k));
        }
        return out + "]";
    }
    if (n.is_table()) return "a table";
    return "a date or time";
}

}  // namespace fjord::ensemble
