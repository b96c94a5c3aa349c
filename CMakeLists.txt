cmake_minimum_required(VERSION 3.25)
# C is enabled because FindHDF5 probes the C compiler wrapper.
project(fjord VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FJORD_WERROR "Treat warnings as errors" ON)
# The DEM's element loops are vectorised; AVX2/AVX-512 doubles their speed over
# baseline SSE2. Results are reproducible bit for bit on one machine; turn this
# off for a binary that runs on any x86-64.
option(FJORD_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
add_compile_options(-Wall -Wextra)
if(FJORD_WERROR)
  add_compile_options(-Werror)
endif()
# -fno-math-errno lets sqrt vectorise (no errno branch); it changes no result.
add_compile_options(-fno-math-errno)
if(FJORD_NATIVE)
  add_compile_options(-march=native)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # The DEM's hot loops carry hints for GCC's vectoriser (`#pragma GCC ivdep`,
  # [[gnu::optimize("no-tree-vectorize")]]) that clang does not know and
  # ignores; clang has no narrower switch for those two than these.
  add_compile_options(-Wno-unknown-pragmas -Wno-unknown-attributes)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# make test-sanitize: the suite under AddressSanitizer and
# UndefinedBehaviorSanitizer (every report is an error: the run stops there),
# then the threaded DEM tests under ThreadSanitizer (FJORD_SANITIZE=thread,
# built with clang and LLVM's libomp; see below).
set(FJORD_SANITIZE "" CACHE STRING "Sanitizers for a checking build, e.g. address,undefined or thread; empty = none")
if(FJORD_SANITIZE)
  add_compile_options(-fsanitize=${FJORD_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's instrumentation makes -Wmaybe-uninitialized fire inside its own
    # AVX-512 intrinsics header (through Eigen): a false positive, off here only.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${FJORD_SANITIZE})
endif()
# make fuzz: libFuzzer programs for the input readers (fuzz/), clang only.
# Every library is compiled with the fuzzer's coverage instrumentation and
# AddressSanitizer + UndefinedBehaviorSanitizer, so the fuzzer is guided by
# the readers' own branches and any report stops it (-fno-sanitize-recover).
option(FJORD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(FJORD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FJORD_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++ (make fuzz does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(Catch2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Odeint (glacier/odeint), Math (ensemble: Student t)
# ThreadSanitizer sees the DEM's OpenMP barriers and reductions only if the
# OpenMP runtime tells it about them: GCC's libgomp does not (it is not
# instrumented, so every barrier would look like a race), LLVM's libomp does
# through its OMPT tool Archer (libarcher.so, beside libomp), which the
# tests load through OMP_TOOL_LIBRARIES=${FJORD_ARCHER} (make test-sanitize).
if(FJORD_SANITIZE MATCHES "thread")
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT "omp" IN_LIST OpenMP_CXX_LIB_NAMES)
    message(FATAL_ERROR "FJORD_SANITIZE=thread needs clang with LLVM's libomp (OpenMP runtime found: "
                        "${OpenMP_CXX_LIB_NAMES}); libgomp would report its own barriers as races. "
                        "Configure with -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 (make test-sanitize does)")
  endif()
  get_filename_component(FJORD_OMP_DIR "${OpenMP_omp_LIBRARY}" DIRECTORY)
  find_library(FJORD_ARCHER archer HINTS "${FJORD_OMP_DIR}" NO_DEFAULT_PATH REQUIRED)
  message(STATUS "ThreadSanitizer build: OpenMP ${OpenMP_omp_LIBRARY}, Archer ${FJORD_ARCHER}")
endif()
if(FJORD_FUZZ)
  # toml++ compiled into the loader instead of linked as Debian's shared
  # library, so that its parser is instrumented too: the fuzzer then sees
  # which TOML it has built, not only which keys the loader took.
  set_target_properties(tomlplusplus::tomlplusplus PROPERTIES INTERFACE_COMPILE_OPTIONS "-DTOML_HEADER_ONLY=1")
endif()

# Program version recorded in every result file, refreshed at every build.
add_custom_target(fjord_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/fjord_version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/fjord_version.hpp)

# Dependency arrows (ARCHITECTURE.md): common <- forcing, melange, glacier;
# those <- config, io <- coupling, ensemble <- app, bench, tests.
add_subdirectory(common)
add_subdirectory(forcing)
add_subdirectory(melange)
add_subdirectory(glacier)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(coupling)
add_subdirectory(ensemble)
add_subdirectory(app)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
add_subdirectory(fuzz)
