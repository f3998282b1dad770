# tiltops::util — the floor below sim/: formatting (fmt), JSON (nlohmann-json), the command
# line (CLI11), the one time/duration grammar, CSV, invariant checks, the version and where
# the installed data is. Every library may use it.
file(GLOB TILTOPS_UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_util STATIC ${TILTOPS_UTIL_SOURCES})
add_library(tiltops::util ALIAS tiltops_util)

configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/tiltops_version.hpp @ONLY)
target_include_directories(tiltops_util PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(tiltops_util PUBLIC fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE PkgConfig::ERFA tiltops_warnings)  # ERFA: the leap-second table (time_grammar)
target_compile_definitions(tiltops_util PRIVATE
  TILTOPS_PROCEDURES_FROM_BINDIR="${TILTOPS_PROCEDURES_FROM_BINDIR}"
  TILTOPS_SOURCE_PROCEDURES_DIR="${TILTOPS_SOURCE_PROCEDURES}"
  TILTOPS_BUILD_DIR="${PROJECT_BINARY_DIR}")
