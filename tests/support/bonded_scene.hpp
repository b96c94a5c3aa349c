#pragma once
// A small bonded scene in the LIGGGHTS data format, shared by the run-loop
// and checkpoint tests (tests/coupling).
namespace fjord::testing {

// Walls, a terminus of two disks (#3, #4) and free icebergs: #5-#6 bonded
// (10 m gap), #6-#7 bonded (49 m), #7-#9 9 m apart and not bonded, so the
// first refreeze bonds them; #8 is thrown at #7 and hits it near t = 20 s;
// #6 creeps towards #5, loading their bond.
inline constexpr const char* k_bonded_scene =
    "small bonded scene\n\n"
    " 9 atoms\n 2 atom types\n -700 2000 xlo xhi\n -400 400 ylo yhi\n -100 100 zlo zhi\n"
    " 2 bonds\n 1 bond types\n\n"
    " Atoms\n\n"
    " 1 2    0.0  350.0 0 200.0 200.0 910 1\n"
    " 2 2    0.0 -350.0 0 200.0 200.0 910 1\n"
    " 3 1 -600.0  100.0 0 200.0 200.0 910 1\n"
    " 4 1 -600.0 -100.0 0 200.0 200.0 910 1\n"
    " 5 1 -400.0    0.0 0 100.0 100.0 910 1\n"
    " 6 1 -290.0    0.0 0 100.0 100.0 910 1\n"
    " 7 1 -161.0    0.0 0  60.0  60.0 910 1\n"
    " 8 1 -130.0   60.0 0  40.0  40.0 910 1\n"
    " 9 1  -97.0    0.0 0  50.0  50.0 910 1\n\n"
    " Velocities\n\n"
    " 1 0 0 0\n 2 0 0 0\n 3 0 0 0\n 4 0 0 0\n 5 0 0 0\n 6 -1e-5 0 0\n 7 0 0 0\n 8 0 -1.0 0\n 9 0 0 0\n\n"
    " Bonds\n\n"
    " 1 1 5 6\n"
    " 2 1 6 7\n";

}  // namespace fjord::testing
