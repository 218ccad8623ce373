# The CI gate: suites and their manifests, baselines, worker processes, reference images
# (gate/gate.hpp, docs/gate.md).
add_library(rasterproof_gate suite.cpp expectations.cpp run_case.cpp reduce_case.cpp worker.cpp pool.cpp gate.cpp report.cpp
            reference_images.cpp)
# GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s std::regex compiler at -O1 (the
# sanitizer build), a false positive about the library's own code; the one file that compiles
# regular expressions is built without that warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(expectations.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()
target_include_directories(rasterproof_gate PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_gate
  PUBLIC rasterproof_reports rasterproof_report_html rasterproof_case_artifacts rasterproof_reduce rasterproof_known_failures rasterproof_generators rasterproof_targets rasterproof_oracles rasterproof_pipeline rasterproof_scene
  PRIVATE nlohmann_json::nlohmann_json rasterproof_warnings)

# Fuzzing campaigns run on the gate's worker processes (fuzz/campaign.hpp).
add_library(rasterproof_campaign "${CMAKE_SOURCE_DIR}/fuzz/campaign.cpp")
target_link_libraries(rasterproof_campaign PUBLIC rasterproof_gate PRIVATE nlohmann_json::nlohmann_json rasterproof_warnings)

if(BUILD_TESTING)
  add_test(NAME gate_tests
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_test.sh" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}")
  set_tests_properties(gate_tests PROPERTIES LABELS "unit;cli;golden" TIMEOUT 600)
endif()

# The gate on a caller's target in this process (gate/tests/in_process_test.cpp).
if(BUILD_TESTING)
  include(GoogleTest)
  add_executable(gate_in_process_tests tests/in_process_test.cpp)
  target_link_libraries(gate_in_process_tests PRIVATE rasterproof_gate GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(gate_in_process_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(gate_in_process_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
