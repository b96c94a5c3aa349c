#include "bench/errbench_runs.hpp"

#include <fmt/format.h>

#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "fjord/output_names.hpp"
#include "fjord_version.hpp"

namespace fjord::bench {

namespace fs = std::filesystem;

std::string toml_real(double x) { return fmt::format("{:.17g}", x); }

PointRun run_point(const fs::path& scenario, std::vector<std::string> sets, const fs::path& out, std::ostream& log) {
    sets.push_back("output.path=" + config::toml_string(out.string()));
    std::string wanted = std::string("fjord ") + FJORD_VERSION + "\n" + scenario.string();
    for (const std::string& s : sets) wanted += "\n" + s;
    const fs::path note = fs::path(out).replace_extension(".wall");
    if (fs::exists(out) && fs::exists(note)) {
        std::ifstream in(note);
        PointRun d;
        std::string line;
        if (in >> d.wall_s >> d.steps && std::getline(in, line)) {
            std::ostringstream rest;
            rest << in.rdbuf();
            if (rest.str() == wanted + "\n") {
                log << "kept " << out.string() << " (" << d.wall_s << " s wall)\n";
                return d;
            }
            log << "not kept " << out.string() << ": another program version or other settings made it\n";
        }
    }
    fs::remove(note);
    fs::remove(out);
    log << "running " << out.string() << "\n";
    log.flush();
    const coupling::RunSummary s = coupling::run_scenario(config::load_scenario(scenario, sets));
    std::ofstream(note) << fmt::format("{:.17g} {}\n{}\n", s.wall_s, s.steps, wanted);
    return {s.wall_s, static_cast<double>(s.steps)};
}

void write_csv(const fs::path& path, const std::string& header, const std::vector<std::string>& lines) {
    {
        std::ofstream f(fjord::partial_path_of(path));
        f << header << "\n";
        for (const std::string& l : lines) f << l << "\n";
        f.close();
        if (!f) throw std::runtime_error("errbench: writing " + path.string() + " failed");
    }
    fs::rename(fjord::partial_path_of(path), path);
}

}  // namespace fjord::bench
