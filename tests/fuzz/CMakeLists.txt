# libFuzzer targets, one per parser (issue 26): tests/fuzz/<target>_fuzz.cpp with its seed
# corpus in tests/fuzz/corpus/<target>/. Built only with -DTILTOPS_FUZZ=ON under clang
# (scripts/fuzz.sh; CI runs each for 10 s from scripts/bootstrap.sh test).
# Each links the lowest library that holds its parser (the default: tiltops::scripting).
set(fuzz_library_time_grammar tiltops::util)
set(fuzz_library_opm_kvn tiltops::sim)
set(fuzz_library_opm_xml tiltops::sim)
set(fuzz_library_oem tiltops::sim)
set(fuzz_library_operator_line tiltops::control)
set(fuzz_library_instructor_line tiltops::control)
set(fuzz_library_campaign tiltops::campaign)
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_executable(tiltops_fuzz_${name} ${source})
  target_include_directories(tiltops_fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT DEFINED fuzz_library_${name})
    set(fuzz_library_${name} tiltops::scripting)
  endif()
  target_link_libraries(tiltops_fuzz_${name} PRIVATE ${fuzz_library_${name}})
  target_compile_options(tiltops_fuzz_${name} PRIVATE -fsanitize=fuzzer ${TILTOPS_FUZZ_SANITIZERS})
  target_link_options(tiltops_fuzz_${name} PRIVATE -fsanitize=fuzzer ${TILTOPS_FUZZ_SANITIZERS})
endforeach()
