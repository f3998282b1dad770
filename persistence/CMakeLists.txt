# tiltops::persistence — the run folder and the session journal: telemetry.csv and the other
# row files, their writer thread, session.db (written, paged back, and read by anyone only
# through the read-only JournalReader). It implements the interfaces the session owns
# (control/session_record.hpp); docs/design.md, "Floor plan".
file(GLOB TILTOPS_PERSISTENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_persistence STATIC ${TILTOPS_PERSISTENCE_SOURCES})
add_library(tiltops::persistence ALIAS tiltops_persistence)
target_link_libraries(tiltops_persistence PUBLIC tiltops::control SQLite::SQLite3 Threads::Threads
  PRIVATE tiltops_warnings)
