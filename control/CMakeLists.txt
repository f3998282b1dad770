# tiltops::control — the ground loop: reference, EKF, controllers, the command queue, alarms and
# limits, the session. What the session writes down goes through control/session_record.hpp.
file(GLOB TILTOPS_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_control STATIC ${TILTOPS_CONTROL_SOURCES})
add_library(tiltops::control ALIAS tiltops_control)
target_link_libraries(tiltops_control PUBLIC tiltops::service Threads::Threads PRIVATE tiltops_warnings)
# The per-frame hot path at -O3 in optimized builds (TILTOPS_HOT_PATH_OPTIONS, top level):
# 5 % fewer instructions on the session's thread for 6 h of Fig. 9 (callgrind), and the
# EKF step 0.60 → 0.49 µs (ekf_products.cpp at -O3 runs more instructions, but faster).
# The rest stays at -O2: the whole suite's build is most of CI's 30 minutes.
set_source_files_properties(ekf.cpp ekf_products.cpp session.cpp session_detection.cpp
  alarms.cpp limits.cpp telemetry_history.cpp
  PROPERTIES COMPILE_OPTIONS "${TILTOPS_HOT_PATH_OPTIONS}")
