add_executable(fjord main.cpp signals.cpp)
target_link_libraries(fjord PRIVATE fjord_coupling fjord_ensemble fjord_odebench CLI11::CLI11)
add_dependencies(fjord fjord_version)
target_include_directories(fjord PRIVATE ${CMAKE_BINARY_DIR}/generated)
set_target_properties(fjord PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# odebench finds tools/plot_work_precision.py here.
target_compile_definitions(fjord PRIVATE FJORD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
