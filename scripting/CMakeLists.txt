# tiltops::scripting — Lua 5.4: scenario files, the sandbox, operation procedures, headless runs.
file(GLOB TILTOPS_SCRIPTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_scripting STATIC ${TILTOPS_SCRIPTING_SOURCES})
add_library(tiltops::scripting ALIAS tiltops_scripting)
target_link_libraries(tiltops_scripting PUBLIC tiltops::persistence PkgConfig::LUA PRIVATE tiltops_warnings)
# The source tree's procedures/ (tests compare ProceduresDir() with it from the build tree).
target_compile_definitions(tiltops_scripting PUBLIC TILTOPS_SOURCE_PROCEDURES="${TILTOPS_SOURCE_PROCEDURES}")

# The procedure prelude is Lua source embedded in the library at build time.
set(_prelude_lua ${CMAKE_CURRENT_SOURCE_DIR}/procedure_prelude.lua)
set(_prelude_hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/scripting/procedure_prelude.hpp)
add_custom_command(OUTPUT ${_prelude_hpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${_prelude_lua} -DOUT=${_prelude_hpp} -DNAME=kPreludeSource
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_lua.cmake
  DEPENDS ${_prelude_lua} ${CMAKE_CURRENT_SOURCE_DIR}/embed_lua.cmake
  COMMENT "Embedding procedure_prelude.lua")
target_sources(tiltops_scripting PRIVATE ${_prelude_hpp})
target_include_directories(tiltops_scripting PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
