cmake_minimum_required(VERSION 3.25)
project(tiltops VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TILTOPS_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(TILTOPS_WERROR "Treat warnings as errors" OFF)
# The test executables parse GoogleTest, Eigen and nlohmann-json once each instead of once
# per file (docs/design.md, "Build").
option(TILTOPS_PCH "Precompile the heavy third-party headers" ON)
# The libFuzzer targets of tests/fuzz/ (clang only: scripts/fuzz.sh). The libraries they
# need are built with -fsanitize=fuzzer-no-link,address,undefined, the targets with
# -fsanitize=fuzzer,address,undefined; with BUILD_TESTING=OFF nothing else is configured.
option(TILTOPS_FUZZ "Build only the libFuzzer targets (tests/fuzz) and the libraries they need" OFF)
# RelWithDebInfo keeps line tables only (-g1): enough for perf, gdb backtraces and sanitizer
# reports, and full -g made the build 40 % slower. Set CMAKE_CXX_FLAGS_RELWITHDEBINFO to
# anything else (e.g. "-O2 -g -DNDEBUG ") and that is used instead.
if(CMAKE_CXX_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")
endif()
# The per-frame hot path's files (named in control/ and sim/CMakeLists.txt) at -O3 where the
# build optimizes (-O2 or -O3 in its flags), not in the sanitized build (-O0) or a debug one.
# -O3 changes no floating-point result: without FMA in the baseline x86-64 target there is
# no contraction, and GCC reassociates nothing without -ffast-math (the output is compared
# byte for byte in docs/design.md's numbers).
string(TOUPPER "${CMAKE_BUILD_TYPE}" TILTOPS_BUILD_TYPE_UPPER)
set(TILTOPS_HOT_PATH_OPTIONS "")
if(NOT TILTOPS_SANITIZE AND "${CMAKE_CXX_FLAGS_${TILTOPS_BUILD_TYPE_UPPER}}" MATCHES "-O[23]")
  set(TILTOPS_HOT_PATH_OPTIONS -O3)
endif()

include(CTest)

include(GNUInstallDirs)

# Dependencies: Debian packages only, imported targets only; CMake downloads nothing (the
# set-up may compile SUNDIALS from Debian's source package first: scripts/sundials.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# SUNDIALS: Debian's libsundials-dev, or the same version compiled from Debian's source
# package with the project's optimization (scripts/sundials.sh passes its SUNDIALS_DIR;
# docs/design.md, "Build").
find_package(SUNDIALS 6 REQUIRED)
# SUNDIALS 7 exports SUNDIALS::cvode; Debian 12's SUNDIALS 6 only the _shared/_static names
# (Debian's package the shared libraries, scripts/sundials.sh the static ones).
foreach(sundials_lib cvode nvecserial)
  if(NOT TARGET SUNDIALS::${sundials_lib})
    if(TARGET SUNDIALS::${sundials_lib}_shared)
      add_library(SUNDIALS::${sundials_lib} ALIAS SUNDIALS::${sundials_lib}_shared)
    else()
      add_library(SUNDIALS::${sundials_lib} ALIAS SUNDIALS::${sundials_lib}_static)
    endif()
  endif()
endforeach()
# scripts/sundials.sh leaves a stamp naming the Debian source package it compiled.
set(TILTOPS_SUNDIALS_STAMP "${SUNDIALS_DIR}/../../../tiltops-sundials.stamp")
if(EXISTS "${TILTOPS_SUNDIALS_STAMP}")
  file(STRINGS "${TILTOPS_SUNDIALS_STAMP}" TILTOPS_SUNDIALS_SOURCE LIMIT_COUNT 1)
  set(TILTOPS_CVODE_BUILD "compiled with the project from Debian's source package ${TILTOPS_SUNDIALS_SOURCE}")
elseif(TARGET SUNDIALS::cvode_shared AND SUNDIALS_DIR MATCHES "^/usr/lib/")
  set(TILTOPS_CVODE_BUILD "Debian's shared library")
else()
  set(TILTOPS_CVODE_BUILD "the SUNDIALS at ${SUNDIALS_DIR}")
endif()
message(STATUS "tiltops: SUNDIALS ${SUNDIALS_VERSION}, CVODE ${TILTOPS_CVODE_BUILD} (${SUNDIALS_DIR})")
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
pkg_check_modules(NCURSESW REQUIRED IMPORTED_TARGET ncursesw)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)  # IAU SOFA time scales and Earth orientation (sim/earth_orientation)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# For the campaign store (issue 12), linked as SQLite::SQLite3 where it is used.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)  # the telemetry writer's thread
# The XML form of an OPM (sim/xml_lite.cpp): Debian's libexpat1-dev.
find_package(EXPAT REQUIRED)

add_library(tiltops_warnings INTERFACE)
target_compile_options(tiltops_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion $<$<BOOL:${TILTOPS_WERROR}>:-Werror>)
if(TILTOPS_SANITIZE)
  target_compile_options(tiltops_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(tiltops_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(TILTOPS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TILTOPS_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  set(TILTOPS_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  target_compile_options(tiltops_warnings INTERFACE -fsanitize=fuzzer-no-link ${TILTOPS_FUZZ_SANITIZERS})
  target_link_options(tiltops_warnings INTERFACE ${TILTOPS_FUZZ_SANITIZERS})
endif()

# tiltops_precompile(target header...): the target's precompiled header, when TILTOPS_PCH.
# Only the tests use it: with a PCH, g++ 12 no longer treats the libstdc++ code inlined from
# it as a system header, and its known false positives on std::string concatenation
# (-Warray-bounds, -Wstringop-overflow/-overread: GCC PR 105651 and duplicates) surface in
# char_traits.h. The tests, where the PCH saves the most (GoogleTest), go without those three;
# the libraries keep every warning and parse their headers per file.
set(TILTOPS_PCH_COMMON <algorithm> <cmath> <functional> <map> <memory> <optional> <string>
    <string_view> <vector> <fmt/format.h>)
function(tiltops_precompile target)
  if(TILTOPS_PCH)
    target_precompile_headers(${target} PRIVATE ${TILTOPS_PCH_COMMON} ${ARGN})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # clang (the fuzz and sanitized tree) has no such false positives
      target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread)
    endif()
  endif()
endfunction()

# procedures/ in the source tree: used only by executables that run from this build tree;
# an installed tiltops finds <prefix>/${CMAKE_INSTALL_DATADIR}/tiltops/procedures relative to
# itself (util/install_paths.cpp), so the installed tree can be moved.
set(TILTOPS_SOURCE_PROCEDURES "${CMAKE_CURRENT_SOURCE_DIR}/procedures")
file(RELATIVE_PATH TILTOPS_PROCEDURES_FROM_BINDIR "/prefix/${CMAKE_INSTALL_BINDIR}"
     "/prefix/${CMAKE_INSTALL_DATADIR}/tiltops/procedures")

# The rooms, bottom floor first (docs/design.md, "Floor plan"): each includes only those below.
add_subdirectory(util)
add_subdirectory(sim)
add_subdirectory(service)
add_subdirectory(control)
add_subdirectory(persistence)
add_subdirectory(scripting)
add_subdirectory(campaign)
if(TILTOPS_FUZZ)
  add_subdirectory(tests/fuzz)
  # scripts/fuzz.sh's own tree: the fuzz targets and what they need, nothing more. With
  # BUILD_TESTING the rest is configured too, so that one clang tree holds the fuzz targets
  # and the sanitized unit tests (scripts/bootstrap.sh test builds both from it).
  if(NOT BUILD_TESTING)
    return()
  endif()
endif()
add_subdirectory(plot)  # gnuplot figures: only util below it (built after the fuzz targets' return)
add_subdirectory(debrief)
add_subdirectory(console)
add_subdirectory(station)
add_subdirectory(cli)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# `cmake --install build --prefix /opt/tiltops`: bin/tiltops and share/tiltops/procedures.
install(TARGETS tiltops RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY procedures/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tiltops/procedures)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
