# tiltops::campaign — many headless runs from one campaign file: the file, its inputs' hashes,
# the runner (local processes or Slurm), the report and its figures (docs/campaigns.md).
file(GLOB TILTOPS_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_campaign STATIC ${TILTOPS_CAMPAIGN_SOURCES})
add_library(tiltops::campaign ALIAS tiltops_campaign)
target_link_libraries(tiltops_campaign PUBLIC tiltops::scripting SQLite::SQLite3 PRIVATE tiltops_warnings)
