# occloop_report, the results browser: a static site over results folders. Needs core only (no
# SUMO, no torch), so the sanitizer tree (OCCLOOP_SANITIZE_CORE) builds and tests it too.
set(generated ${PROJECT_BINARY_DIR}/generated)

# The results browser's assets (its style, its glue and Chart.js from third_party/), embedded in the
# binary so that a site can be written anywhere.
set(report_assets
  site.css=${CMAKE_CURRENT_SOURCE_DIR}/assets/site.css
  site.js=${CMAKE_CURRENT_SOURCE_DIR}/assets/site.js
  chart.umd.min.js=${PROJECT_SOURCE_DIR}/third_party/chartjs/chart.umd.min.js
  chart.js.LICENSE.md=${PROJECT_SOURCE_DIR}/third_party/chartjs/LICENSE.md)
set(report_asset_files ${report_assets})
list(TRANSFORM report_asset_files REPLACE "^[^=]*=" "")
add_custom_command(
  OUTPUT ${generated}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DFILES=${report_assets}" -DNAMESPACE=occloop::report -DOUTPUT=${generated}/report_assets.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${report_asset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "the results browser's assets"
  VERBATIM)

# A regression folder's current cases, shared with occloop_regress (here: the sanitizer tree builds
# this folder only).
occloop_library(occloop_regress_cases
  SOURCES ${PROJECT_SOURCE_DIR}/sim/regress/current_cases.cpp
  PUBLIC occloop_core nlohmann_json::nlohmann_json
)

occloop_library(occloop_report
  SOURCES
    html.cpp
    results_run.cpp
    site_writer.cpp
    run_tables.cpp
    openloop_pages.cpp
    closedloop_pages.cpp
    sweep_pages.cpp
    episode_page.cpp
    diff_page.cpp
    report_site.cpp
    ${generated}/report_assets.cpp
  PUBLIC
    occloop_core occloop_regress_cases nlohmann_json::nlohmann_json
)
set_source_files_properties(${generated}/report_assets.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
