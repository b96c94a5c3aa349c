# HDF5 output: the result file, group writers, XDMF, state files, the info
# reader. The only library that includes HDF5 headers.
file(GLOB FJORD_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fjord_io STATIC ${FJORD_IO_SOURCES})
target_include_directories(fjord_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_io PUBLIC fjord_melange PRIVATE hdf5::hdf5 hdf5::hdf5_hl
  # only to read melange.ice_density_kg_m3 from /config of result files older than the snapshot density
  tomlplusplus::tomlplusplus)
