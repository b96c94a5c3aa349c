# The mélange DEM; knows nothing of glaciers (links common only).
file(GLOB FJORD_MELANGE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
add_library(fjord_melange STATIC ${FJORD_MELANGE_SOURCES})
target_include_directories(fjord_melange PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_melange PUBLIC fjord_common Eigen3::Eigen OpenMP::OpenMP_CXX)
# The bond pass (dem_bonds.cpp, bond_loads) loads ten element fields per bond
# by index. On the AMD EPYC this project is measured on (GCC 12 tunes for it
# as znver3, with AVX-512), the vector gathers GCC makes of them are slower
# than the scalar loads it makes without them: the bonded step of the shared
# scene runs 1.18x faster with 1 thread and 1.02x with 2, with the same
# results bit for bit (docs/performance.md). Turn it off where gathers are
# fast.
option(FJORD_BOND_SCALAR_LOADS "Build the DEM's bond pass without vector gathers (GCC, x86-64, FJORD_NATIVE)" ON)
if(FJORD_BOND_SCALAR_LOADS AND FJORD_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dem_bonds.cpp PROPERTIES
    COMPILE_OPTIONS "-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts")
endif()
