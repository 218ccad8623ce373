set(RASTERPROOF_CLI_SOURCES main.cpp validate_cmd.cpp)
if(TARGET rasterproof_pipeline)
  list(APPEND RASTERPROOF_CLI_SOURCES render_cmd.cpp)
endif()
if(TARGET rasterproof_targets)
  list(APPEND RASTERPROOF_CLI_SOURCES check_cmd.cpp targets_cmd.cpp exec_adapter_cmd.cpp gate_cmd.cpp goldens_cmd.cpp fuzz_cmd.cpp reduce_cmd.cpp report_cmd.cpp bench_cmd.cpp)
endif()
add_executable(rasterproof ${RASTERPROOF_CLI_SOURCES})
target_link_libraries(rasterproof PRIVATE rasterproof_scene rasterproof_reports CLI11::CLI11 rasterproof_warnings)
if(TARGET rasterproof_pipeline)
  target_link_libraries(rasterproof PRIVATE rasterproof_pipeline)
  target_compile_definitions(rasterproof PRIVATE RASTERPROOF_HAVE_PIPELINE=1)
endif()
if(TARGET rasterproof_oracles)
  target_link_libraries(rasterproof PRIVATE rasterproof_oracles)
  target_compile_definitions(rasterproof PRIVATE RASTERPROOF_HAVE_ORACLES=1)
endif()
if(TARGET rasterproof_targets)
  target_link_libraries(rasterproof PRIVATE rasterproof_targets rasterproof_gate rasterproof_campaign rasterproof_reports
                        rasterproof_bench)
  target_compile_definitions(rasterproof PRIVATE RASTERPROOF_HAVE_TARGETS=1)
endif()
target_compile_definitions(rasterproof PRIVATE RASTERPROOF_VERSION="${PROJECT_VERSION}")

if(BUILD_TESTING)
  add_test(NAME cli_tests
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh" "$<TARGET_FILE:rasterproof>"
            "${CMAKE_SOURCE_DIR}")
  set_tests_properties(cli_tests PROPERTIES LABELS "unit;cli")
  # The kill-and-resume campaign: 4000 cases, 1000 under the sanitizers (slower cases; it is killed
  # after 300).
  if(RASTERPROOF_SANITIZE)
    set(_resume_cases 1000)
  else()
    set(_resume_cases 4000)
  endif()
  add_test(NAME fuzz_campaign_tests
    COMMAND bash "${CMAKE_SOURCE_DIR}/fuzz/tests/campaign_test.sh" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}"
            ${_resume_cases})
  set_tests_properties(fuzz_campaign_tests PROPERTIES LABELS "unit;cli" TIMEOUT 900)
  add_test(NAME fuzz_campaign_lavapipe_tests
    COMMAND bash "${CMAKE_SOURCE_DIR}/fuzz/tests/campaign_lavapipe_test.sh" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}")
  set_tests_properties(fuzz_campaign_lavapipe_tests PROPERTIES LABELS "cli;vulkan" TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# Every scene the pipeline tests render, exported (RASTERPROOF_EXPORT_SCENES) and judged by
# `rasterproof check` on the reference and on lavapipe (pipeline/tests/check_exported_scenes.sh).
if(BUILD_TESTING AND TARGET pipeline_tests AND TARGET rasterproof_targets)
  foreach(_t reference vulkan)
    add_test(NAME pipeline_scenes_check_${_t}
      COMMAND bash "${CMAKE_SOURCE_DIR}/pipeline/tests/check_exported_scenes.sh"
              "$<TARGET_FILE:pipeline_tests>" "$<TARGET_FILE:rasterproof>" ${_t}
              "${CMAKE_BINARY_DIR}/exported-scenes/${_t}")
  endforeach()
  set_tests_properties(pipeline_scenes_check_reference PROPERTIES LABELS "cli" TIMEOUT 900)
  set_tests_properties(pipeline_scenes_check_vulkan PROPERTIES LABELS "cli;vulkan" TIMEOUT 900)
endif()

# Hostile input (docs/scene-format.md, "Hostile input"): every case of cli/tests/hostile/cases.json
# and a check stopped by SIGINT; then randomly mutated goldens, each ending with a status.
if(BUILD_TESTING AND TARGET rasterproof_targets)
  add_test(NAME hostile_input_tests
    COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/tests/hostile_test.py" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}"
            "${CMAKE_BINARY_DIR}/hostile-input-test")
  set_tests_properties(hostile_input_tests PROPERTIES LABELS "cli" TIMEOUT 900)
  add_test(NAME mutated_scenes_tests
    COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/tests/mutate_scenes.py" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}"
            "${CMAKE_BINARY_DIR}/mutated-scenes-test" --cases 40 --seed 7 --jobs 2)
  set_tests_properties(mutated_scenes_tests PROPERTIES LABELS "cli" TIMEOUT 900)
endif()
