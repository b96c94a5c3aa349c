#pragma once
// Internal to ensemble/: TOML values as the text a --set override takes.
#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace fjord::ensemble {

// Shortest decimal text that reads back to the same double ("0.5", "1", "1e-06").
std::string number_text(double x);
// s as a TOML basic string, quoted and escaped (config::toml_string).
std::string toml_quoted(std::string_view s);
// A value node as TOML text: strings quoted, floats always with a point or
// an exponent (so a float key does not read them back as integers), arrays
// as "[a, b]".
std::string toml_value_text(const toml::node& n);

}  // namespace fjord::ensemble
