# One test program per source folder, linking only that folder's library (and
# what it depends on), so the tests keep the dependency arrows too.
include(Catch)
# A Catch2 test spec limiting the tests ctest discovers, e.g. "~[long]" for a
# sanitized run without the minute-long runs; empty = all. The hidden
# measurement tests ([.measure], run by hand) stay out either way: a spec
# of exclusions alone would select them.
set(FJORD_TEST_SPEC "" CACHE STRING "Catch2 test spec limiting the discovered tests, e.g. ~[long]; empty = all")
function(fjord_test_program name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_executable(fjord_tests_${name} ${sources})
  target_link_libraries(fjord_tests_${name} PRIVATE ${ARGN} Catch2::Catch2WithMain)
  target_include_directories(fjord_tests_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  # Tests find the program (for exit-code checks), the sources and the shared reference data here.
  target_compile_definitions(fjord_tests_${name} PRIVATE
    FJORD_EXE="$<TARGET_FILE:fjord>"
    FJORD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FJORD_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
  # Tests that need ../shared/data print "skipping: ..." when it is absent.
  # -w NoTests: a test name ctest cannot pass back to Catch fails instead of passing empty.
  # LABELS: the program's name, so that `ctest -L` (make test-sanitize
  # SANITIZE_PROGRAMS) runs the tests of the programs it built.
  set(spec)
  if(FJORD_TEST_SPEC)
    set(spec TEST_SPEC "${FJORD_TEST_SPEC}~[.]")
  endif()
  catch_discover_tests(fjord_tests_${name} ${spec} EXTRA_ARGS -w NoTests PROPERTIES SKIP_REGULAR_EXPRESSION "skipping: " LABELS ${name})
endfunction()
fjord_test_program(forcing fjord_forcing)
fjord_test_program(melange fjord_melange)
fjord_test_program(glacier fjord_odebench)
fjord_test_program(config fjord_config)
fjord_test_program(io fjord_io hdf5::hdf5)
fjord_test_program(coupling fjord_coupling hdf5::hdf5)
fjord_test_program(app fjord_coupling hdf5::hdf5)
fjord_test_program(ensemble fjord_ensemble hdf5::hdf5)
# Only these programs' tests run the fjord program itself (tests/support/
# run_fjord.hpp, the sweep's member processes); the others need only their
# libraries, so a subset (the sanitized runs) builds no more than it tests.
add_dependencies(fjord_tests_app fjord)
add_dependencies(fjord_tests_ensemble fjord)
