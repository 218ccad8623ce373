# The CI gate: suites and their manifests, baselines, worker processes, reference images
# (gate/gate.hpp, docs/gate.md).
add_library(rasterproof_gate suite.cpp expectations.cpp run_case.cpp worker.cpp pool.cpp gate.cpp
            reference_images.cpp)
target_include_directories(rasterproof_gate PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_gate
  PUBLIC rasterproof_reports rasterproof_targets rasterproof_oracles rasterproof_pipeline rasterproof_scene
  PRIVATE nlohmann_json::nlohmann_json rasterproof_warnings)

if(BUILD_TESTING)
  add_test(NAME gate_tests
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_test.sh" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}")
  set_tests_properties(gate_tests PROPERTIES LABELS "unit;cli;golden" TIMEOUT 600)
endif()
