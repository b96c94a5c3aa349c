include(Catch)
file(GLOB FJORD_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/melange/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/glacier/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp)
add_executable(fjord_tests ${FJORD_TEST_SOURCES})
target_link_libraries(fjord_tests PRIVATE fjord_coupling Catch2::Catch2WithMain hdf5::hdf5)
# Tests find the program (for exit-code checks) and the shared reference data here.
target_compile_definitions(fjord_tests PRIVATE
  FJORD_EXE="$<TARGET_FILE:fjord>"
  FJORD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FJORD_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
add_dependencies(fjord_tests fjord)
# Tests that need ../shared/data print "skipping: ..." when it is absent.
# -w NoTests: a test name ctest cannot pass back to Catch fails instead of passing empty.
catch_discover_tests(fjord_tests EXTRA_ARGS -w NoTests PROPERTIES SKIP_REGULAR_EXPRESSION "skipping: ")
