# What drives the models from outside: sea-ice thickness, frontal melt, the
# stand-in mélange force laws. Depends on common only.
file(GLOB FJORD_FORCING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fjord_forcing STATIC ${FJORD_FORCING_SOURCES})
target_include_directories(fjord_forcing PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_forcing PUBLIC fjord_common)
