# Scenario files -> validated ScenarioConfig (one key file per section).
file(GLOB FJORD_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fjord_config STATIC ${FJORD_CONFIG_SOURCES})
target_include_directories(fjord_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_config PUBLIC fjord_forcing fjord_melange fjord_glacier PRIVATE tomlplusplus::tomlplusplus)
