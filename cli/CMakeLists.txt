set(RASTERPROOF_CLI_SOURCES main.cpp validate_cmd.cpp)
if(TARGET rasterproof_pipeline)
  list(APPEND RASTERPROOF_CLI_SOURCES render_cmd.cpp)
endif()
add_executable(rasterproof ${RASTERPROOF_CLI_SOURCES})
target_link_libraries(rasterproof PRIVATE rasterproof_scene CLI11::CLI11 rasterproof_warnings)
if(TARGET rasterproof_pipeline)
  target_link_libraries(rasterproof PRIVATE rasterproof_pipeline)
  target_compile_definitions(rasterproof PRIVATE RASTERPROOF_HAVE_PIPELINE=1)
endif()
target_compile_definitions(rasterproof PRIVATE RASTERPROOF_VERSION="${PROJECT_VERSION}")

if(BUILD_TESTING)
  add_test(NAME cli_tests
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh" "$<TARGET_FILE:rasterproof>"
            "${CMAKE_SOURCE_DIR}")
  set_tests_properties(cli_tests PROPERTIES LABELS "unit;cli")
endif()
