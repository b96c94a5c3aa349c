#pragma once
// The XDMF sidecar of a result file: lets ParaView open the snapshots as a
// time series of point clouds, with the sea-ice bonds drawn as lines
// between the points. It names the datasets of /snapshots/NNNNNN in the
// result file h5_name (a name relative to the sidecar, which sits beside it).
#include <filesystem>
#include <string>
#include <vector>

#include "io/group_writers.hpp"

namespace fjord::io::detail {

// The sidecar's text; snapshots without elements are left out.
std::string xdmf_text(const std::string& h5_name, const std::vector<SnapshotEntry>& snapshots);

}  // namespace fjord::io::detail
