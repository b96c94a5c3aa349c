#pragma once
// State files: the complete state of a mélange run at one time, written at
// the end of a run (output.state_path) and read to start another
// (melange.initial.state_file), so that a long spin-up is done once. A run
// continued from a state file is identical, bit for bit, to an uninterrupted
// run over the same steps with the same thread count.
//
// Layout (HDF5): /config (as in result files), /state attributes
// format_version (2), time_s, sea_ice_thickness_m, next_refreeze_s,
// terminus_width_m, next_id, bond counters (bonds_formed,
// bonds_broken_tension, bonds_broken_compression, bonds_broken_shear);
// /state/elements/* (x_m, y_m, vx_m_s, vy_m_s, angle_rad, omega_rad_s,
// radius_m, thickness_m, density_kg_m3, kind, id, fx_N, fy_N, torque_N_m);
// /state/half_step/* (half_vx_m_s, half_vy_m_s, half_omega_rad_s; when the
// run had them); /state/bonds/* (i, j, normal_N, shear_N, moment_N_m);
// /state/contacts/* (i, j, tangential_m); /state/channel attributes (every
// ChannelParams field; shape as "straight" or "narrowed"). Written to
// "<path>.partial" and renamed when complete.
//
// Version 1 files (no ids, no next_id) are still read: their elements get
// ids 0..n-1 and next_id = n, which is what a run that started from them
// would have given them.
#include <filesystem>

#include "io/result_file.hpp"
#include "melange/dem.hpp"

namespace fjord::io {

// Throws std::invalid_argument, before any file exists, for a state that
// read_state would reject (arrays of unequal length, ids not below next_id,
// no elements).
void write_state(const std::filesystem::path& path, const melange::MelangeState& state, const ConfigRecord& config);

// Throws fjord::InputError naming the file and what is wrong (missing,
// not a fjord state file, inconsistent array lengths or ids, incomplete).
melange::MelangeState read_state(const std::filesystem::path& path);

}  // namespace fjord::io
