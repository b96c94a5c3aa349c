#pragma once
// For every reader of TOML text (config/ for scenarios, ensemble/ for sweep
// files, io/ for the scenario echo of a result file read as a start state):
// a look at the text before toml++ parses it.
//
// Debian 12's toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour:
// __builtin_unreachable in the shared library) when it asks whether a
// non-ASCII character in U+00A1..U+0499 or U+2D8E..U+3187 is whitespace
// (upstream marzer/tomlplusplus issues #190 and #295, fixed after 3.3.0).
// It asks that of a character outside strings and comments, of the
// character after a backslash in a multi-line basic string ("""), and of
// the first character after a line-ending backslash there. Found by
// fuzz/fuzz_scenario.cpp.
//
// Outside strings and comments TOML allows only ASCII, so refusing every
// non-ASCII character there first changes no valid document. After a
// backslash in a multi-line basic string it refuses valid text (a
// continued line that starts with such a character), with a message that
// says how to write it instead.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace fjord::toml_guard {

struct TextProblem {
    std::size_t line, column;  // 1-based; the column counts characters, as toml++'s messages do
    std::string what;
};

namespace detail {

// Where the scan is; each of TOML's four kinds of string, and comments, is
// read by toml++ without asking what is whitespace, except as noted.
enum class In { value, comment, basic, literal, multi_basic, multi_literal, after_line_end_backslash };

inline bool is_ascii(char ch) { return static_cast<unsigned char>(ch) < 0x80; }

// The character starting at text[k] as the user sees it, and as the
// \u escape that writes it (for a byte that starts no UTF-8 character: the byte).
inline std::string describe_character(std::string_view text, std::size_t k) {
    const auto lead = static_cast<unsigned char>(text[k]);
    const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 0;
    std::array<char, 32> out{};
    if (length == 0 || k + length > text.size()) {
        std::snprintf(out.data(), out.size(), "the byte 0x%02X", static_cast<unsigned>(lead));
        return out.data();
    }
    char32_t cp = lead & (0x7F >> length);
    for (std::size_t i = 1; i < length; ++i) cp = cp << 6 | (static_cast<unsigned char>(text[k + i]) & 0x3F);
    std::snprintf(out.data(), out.size(), cp > 0xFFFF ? "\\U%08X" : "\\u%04X", static_cast<unsigned>(cp));
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the operator+ chain.
    std::string described = "'";
    described.append(text.substr(k, length));
    described.append("' (").append(out.data()).append(")");
    return described;
}

// How many quote characters q start at text[k].
inline std::size_t run_of(std::string_view text, std::size_t k, char q) {
    std::size_t n = 0;
    while (k + n < text.size() && text[k + n] == q) ++n;
    return n;
}

}  // namespace detail

// The first place toml++ 3.3.0 could not read safely, or nullopt.
inline std::optional<TextProblem> toml_parser_hazard(std::string_view text) {
    using namespace detail;
    In in = In::value;
    std::size_t line = 1, line_start = 0;
    const auto problem = [&](std::size_t k, const std::string& what) {
        std::size_t column = 1;
        for (std::size_t i = line_start; i < k; ++i) column += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
        return TextProblem{line, column, describe_character(text, k) + " " + what};
    };
    for (std::size_t k = 0; k < text.size(); ++k) {
        const char ch = text[k];
        if (ch == '\n') {
            ++line;
            line_start = k + 1;
            // A comment ends here; a one-line string too (toml++ refuses the newline in it).
            if (in == In::comment || in == In::basic || in == In::literal) in = In::value;
            continue;
        }
        switch (in) {
            case In::value:
                if (!is_ascii(ch))
                    return problem(k,
                                   "outside a string or comment: TOML allows only ASCII there (text belongs in "
                                   "a quoted string or after a #)");
                if (ch == '#') {
                    in = In::comment;
                } else if (ch == '"' || ch == '\'') {
                    const bool multi = run_of(text, k, ch) >= 3;
                    in = ch == '"' ? (multi ? In::multi_basic : In::basic) : (multi ? In::multi_literal : In::literal);
                    if (multi) k += 2;
                }
                break;
            case In::comment:
                break;
            case In::basic:
                if (ch == '\\' && k + 1 < text.size() && text[k + 1] != '\n') {
                    ++k;  // the escaped character
                } else if (ch == '"') {
                    in = In::value;
                }
                break;
            case In::literal:
                if (ch == '\'') in = In::value;
                break;
            case In::multi_basic:
            case In::multi_literal: {
                const char quote = in == In::multi_basic ? '"' : '\'';
                if (in == In::multi_basic && ch == '\\') {
                    const char next = k + 1 < text.size() ? text[k + 1] : ' ';
                    if (!is_ascii(next))
                        return problem(k + 1,
                                       "right after a backslash in a multi-line string, which the TOML "
                                       "library (toml++ 3.3) cannot read safely; no escape starts so");
                    if (next == ' ' || next == '\t' || next == '\r' || next == '\n') {
                        in = In::after_line_end_backslash;
                    } else {
                        ++k;  // the escaped character
                    }
                } else if (ch == quote && run_of(text, k, quote) >= 3) {
                    // Up to two more quotes belong to the string: """"" ends with "".
                    k += std::min<std::size_t>(run_of(text, k, quote), 5) - 1;
                    in = In::value;
                }
                break;
            }
            case In::after_line_end_backslash:
                if (ch == ' ' || ch == '\t' || ch == '\r') break;
                if (!is_ascii(ch))
                    return problem(k,
                                   "starts the text after a line-ending backslash in a multi-line string, which "
                                   "the TOML library (toml++ 3.3) cannot read safely: write it as that \\u "
                                   "escape, or end the line before without a backslash");
                in = In::multi_basic;
                --k;  // read it again as string content
                break;
        }
    }
    return std::nullopt;
}

// Whether text is well-formed UTF-8 (no overlong forms, surrogates or code
// points past U+10FFFF): what a TOML string can hold, so what can be
// echoed as one. A TOML file is checked by toml++; a --set value taken as a
// bare string is not.
inline bool is_utf8(std::string_view text) {
    for (std::size_t k = 0; k < text.size();) {
        const auto lead = static_cast<unsigned char>(text[k]);
        if (lead < 0x80) {
            ++k;
            continue;
        }
        const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 0;
        if (length == 0 || lead > 0xF4 || k + length > text.size()) return false;
        char32_t cp = lead & (0x7F >> length);
        for (std::size_t i = 1; i < length; ++i) {
            const auto next = static_cast<unsigned char>(text[k + i]);
            if ((next & 0xC0) != 0x80) return false;
            cp = cp << 6 | (next & 0x3F);
        }
        constexpr char32_t least[] = {0, 0, 0x80, 0x800, 0x10000};  // below: an overlong form
        if (cp < least[length] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) return false;
        k += length;
    }
    return true;
}

}  // namespace fjord::toml_guard
