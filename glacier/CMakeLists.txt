# The reduced glacier ODE (GLACIER.md §1-5); knows nothing of particles.
# SUNDIALS headers are included only under cvode/; Boost.Odeint only under odeint/.
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
file(GLOB FJORD_GLACIER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cvode/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/odeint/*.cpp)
add_library(fjord_glacier STATIC ${FJORD_GLACIER_SOURCES})
target_include_directories(fjord_glacier PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_glacier PUBLIC fjord_common Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense Boost::headers)
# Boost.uBLAS 1.74, which odeint's rosenbrock4 hard-wires for its state and
# Jacobian, calls std::allocator<T>::construct, removed in C++20 (uBLAS is
# fixed from Boost 1.75 on). The one file that includes odeint is therefore
# compiled as C++17; it shares only C++17-clean headers with the rest.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/odeint/odeint_solver.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
