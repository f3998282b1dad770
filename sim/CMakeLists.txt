# tiltops::sim — the truth side: orbit, environment, dynamics (CVODE), sensors, actuators.
file(GLOB TILTOPS_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_sim STATIC ${TILTOPS_SIM_SOURCES})
add_library(tiltops::sim ALIAS tiltops_sim)
target_include_directories(tiltops_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tiltops_sim PUBLIC tiltops::util Eigen3::Eigen SUNDIALS::cvode SUNDIALS::nvecserial
  PRIVATE EXPAT::EXPAT PkgConfig::ERFA tiltops_warnings)
# The truth's right-hand side and the solver's vector operations at -O3 in optimized builds
# (control/CMakeLists.txt says why and what was measured).
set_source_files_properties(simulator.cpp environment.cpp serial_vector_ops.cpp actuators.cpp earth.cpp
  PROPERTIES COMPILE_OPTIONS "${TILTOPS_HOT_PATH_OPTIONS}")
