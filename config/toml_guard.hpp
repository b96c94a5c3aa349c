#pragma once
// Internal to the TOML readers (config/, and ensemble/ for sweep files): a
// look at TOML text before toml++ parses it.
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
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fjord::config::detail {

struct TextProblem {
    std::size_t line, column;  // 1-based; the column counts characters, as toml++'s messages do
    std::string what;
};

// The first place toml++ 3.3.0 could not read safely, or nullopt.
std::optional<TextProblem> toml_parser_hazard(std::string_view text);

// Whether text is well-formed UTF-8 (no overlong forms, surrogates or code
// points past U+10FFFF): what a TOML string can hold, so what can be
// echoed as one. A TOML file is checked by toml++; a --set value taken as a
// bare string is not.
bool is_utf8(std::string_view text);

}  // namespace fjord::config::detail
