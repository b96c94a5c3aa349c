// libFuzzer target: the scenario loader (config/scenario.hpp) on arbitrary
// TOML text and --set overrides.
//
// Input layout: TOML text, then optionally a line "--set" followed by one
// override ("key=value") per line, as `fjord run S.toml --set k=v ...` would
// pass them. An InputError is the loader's answer to bad input and is
// ignored; anything else (a crash, a sanitizer report, another exception)
// is a finding. A scenario that loads must also reload from its own echo
// (resolved_toml) to the same echo: every result file stores that echo as
// the scenario to rerun, so an echo that does not load is a bug as well.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "config/scenario.hpp"
#include "fjord/error.hpp"

namespace {

// A directory that does not exist: relative paths in the scenario resolve
// against it, the same on every machine, and nothing is read from it.
constexpr const char* base_dir = "/nonexistent/fjord-fuzz";
constexpr std::string_view separator = "\n--set\n";

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz_scenario finding: %s\n", what.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::size_t at = input.find(separator);
    const std::string text(input.substr(0, at));
    std::vector<std::string> overrides;
    if (at != std::string_view::npos) {
        std::string_view rest = input.substr(at + separator.size());
        while (!rest.empty()) {
            const std::size_t end = rest.find('\n');
            overrides.emplace_back(rest.substr(0, end));
            rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
        }
    }
    fjord::config::ScenarioConfig config;
    try {
        config = fjord::config::load_scenario_text(text, base_dir, overrides);
    } catch (const fjord::InputError&) {
        return 0;
    }
    try {
        const auto again = fjord::config::load_scenario_text(config.resolved_toml, base_dir);
        if (again.resolved_toml != config.resolved_toml)
            finding("the echo reloads to a different echo:\n" + config.resolved_toml + "\n---\n" + again.resolved_toml);
    } catch (const fjord::InputError& e) {
        finding(std::string("the echo of a valid scenario does not load: ") + e.what() + "\n" + config.resolved_toml);
    }
    return 0;
}
