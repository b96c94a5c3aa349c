# Ensembles of runs (fjord sweep): the sweep file, the member list, the
# local runner (one child process per member), the SLURM job-array script
# and the summary table of the results.
file(GLOB FJORD_ENSEMBLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fjord_ensemble STATIC ${FJORD_ENSEMBLE_SOURCES})
target_include_directories(fjord_ensemble PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_ensemble PUBLIC fjord_config fjord_io PRIVATE tomlplusplus::tomlplusplus Boost::headers)
