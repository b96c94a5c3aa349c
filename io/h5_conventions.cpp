// The conventions result and state files share (h5.hpp, "Conventions"):
// the .partial name, the attributes of every dataset, /config, publishing.
#include <filesystem>

#include "fjord/output_names.hpp"
#include "io/h5.hpp"
#include "io/result_file.hpp"

namespace fjord::io::h5 {

void describe(hid_t obj, const std::string& units, const std::string& description) {
    set_attribute(obj, "units", units);
    set_attribute(obj, "long_name", description);
    set_attribute(obj, "description", description);
}

Group write_config(hid_t file, const ConfigRecord& config) {
    Group group = create_group(file, "config");
    Dataset toml = write_string(group.id(), "scenario_toml", config.scenario_toml);
    describe(toml.id(), "text", "fully resolved scenario (TOML)");
    set_attribute(group.id(), "seed", config.seed);
    set_attribute(group.id(), "version", config.version);
    set_attribute(group.id(), "complete", std::uint64_t{0});
    set_attribute(group.id(), "status", std::string("running"));
    return group;
}

void close_complete(File& file, Group& config) {
    set_attribute(config.id(), "status", std::string("complete"));
    set_attribute(config.id(), "complete", std::uint64_t{1});
    config.close();
    file.close();
}

void publish(File& file, Group& config, const std::filesystem::path& final_path) {
    close_complete(file, config);
    std::filesystem::rename(partial_path_of(final_path), final_path);
}

}  // namespace fjord::io::h5
