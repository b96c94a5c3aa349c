# The only code that knows both models: the one run loop, the exchange maps,
# the schedule, the stand-ins.
file(GLOB FJORD_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fjord_coupling STATIC ${FJORD_COUPLING_SOURCES})
target_include_directories(fjord_coupling PUBLIC ${CMAKE_SOURCE_DIR})
add_dependencies(fjord_coupling fjord_version)
target_include_directories(fjord_coupling PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(fjord_coupling PUBLIC fjord_config fjord_io fjord_forcing fjord_melange fjord_glacier
  spdlog::spdlog)
