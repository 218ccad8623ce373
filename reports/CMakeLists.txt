# The results model and its text, JSON and JUnit forms (reports/results.hpp).
add_library(rasterproof_reports results.cpp junit.cpp summary.cpp)
target_include_directories(rasterproof_reports PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_reports PUBLIC nlohmann_json::nlohmann_json PRIVATE rasterproof_warnings)

if(TARGET rasterproof_oracles)
  # A case's files for the HTML report (reports/case_artifacts.hpp): they need the oracles.
  find_package(ZLIB REQUIRED)
  add_library(rasterproof_case_artifacts case_artifacts.cpp)
  target_link_libraries(rasterproof_case_artifacts PUBLIC rasterproof_oracles rasterproof_scene
                        PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json rasterproof_warnings)
endif()

# The HTML report (reports/html.hpp); its style and script are compiled in from assets/.
set(RP_ASSETS_CPP "${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp")
add_custom_command(OUTPUT "${RP_ASSETS_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DOUT=${RP_ASSETS_CPP} -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css
          -DJS=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS assets/report.css assets/report.js embed_assets.cmake
  COMMENT "Embedding the report's style and script")
add_library(rasterproof_report_html html.cpp "${RP_ASSETS_CPP}")
target_link_libraries(rasterproof_report_html PUBLIC rasterproof_reports PRIVATE nlohmann_json::nlohmann_json rasterproof_warnings)

if(BUILD_TESTING AND TARGET rasterproof_case_artifacts AND TARGET rasterproof_pipeline)
  include(GoogleTest)
  add_executable(reports_tests tests/case_artifacts_test.cpp tests/tightness_test.cpp)
  target_link_libraries(reports_tests PRIVATE rasterproof_case_artifacts rasterproof_report_html rasterproof_pipeline
                        ZLIB::ZLIB GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(reports_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(reports_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The report in a real browser: Debian's chromium through chromium-driver and python3-selenium
# (docs/reports.md, "Tested in a real browser"); exit 77 (skipped) only where they are absent.
# Once per suite run: not under the sanitizer build, where the browser's time is most of it and
# the report's own code runs in reports_tests and the gate tests.
if(BUILD_TESTING AND TARGET rasterproof_case_artifacts AND NOT RASTERPROOF_SANITIZE)
  add_test(NAME report_browser_tests
    COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/tests/report_browser_test.py"
            "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/report-browser-test")
  set_tests_properties(report_browser_tests PROPERTIES LABELS "cli;report" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
