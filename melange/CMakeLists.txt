# The mélange DEM; knows nothing of glaciers (links common only).
file(GLOB FJORD_MELANGE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
add_library(fjord_melange STATIC ${FJORD_MELANGE_SOURCES})
target_include_directories(fjord_melange PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fjord_melange PUBLIC fjord_common Eigen3::Eigen OpenMP::OpenMP_CXX)
