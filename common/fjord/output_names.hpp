#pragma once
// The names a run writes besides the ones a scenario gives, in one place so
// that the loader can check them against the run's inputs before any work
// (config/scenario.cpp) and the writers use the same (io/).
#include <filesystem>

namespace fjord {

// Where a file is written until it is complete and renamed to its name.
inline std::filesystem::path partial_path_of(const std::filesystem::path& path) {
    std::filesystem::path partial = path;
    partial += ".partial";
    return partial;
}

// The ParaView (XDMF) sidecar of a result file: its name with .xdmf.
inline std::filesystem::path sidecar_path_of(const std::filesystem::path& result) {
    return std::filesystem::path(result).replace_extension(".xdmf");
}

// The checkpoint of a run (fjord run --checkpoint-every, --resume) beside
// its result: "runs/x.h5" -> "runs/x.h5.ckpt".
inline std::filesystem::path checkpoint_path_of(const std::filesystem::path& result) {
    std::filesystem::path checkpoint = result;
    checkpoint += ".ckpt";
    return checkpoint;
}

}  // namespace fjord
