# Benchmarks print figures; they assert nothing. `fjord bench` (the program)
# is the DEM benchmark; compare_baseline.sh runs it beside stock LAMMPS/LIGGGHTS.
# `fjord odebench` is the work-precision report of the ODE solvers on the
# glacier and on classic stiff problems (stiff_problems.*), kept out of the
# model libraries.
add_executable(fjord_stream_scaling stream_scaling.cpp)
target_link_libraries(fjord_stream_scaling PRIVATE OpenMP::OpenMP_CXX)
add_library(fjord_odebench STATIC odebench.cpp odebench_glacier.cpp stiff_problems.cpp errbench.cpp
  errbench_runs.cpp errbench_dynamic.cpp errbench_coupled.cpp)
target_include_directories(fjord_odebench PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_odebench PUBLIC fjord_coupling)
# errbench keeps a finished point only if this program version made it.
add_dependencies(fjord_odebench fjord_version)
target_include_directories(fjord_odebench PRIVATE ${CMAKE_BINARY_DIR}/generated)
