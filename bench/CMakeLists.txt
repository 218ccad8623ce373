# Micro-benchmarks (Google Benchmark). Benchmarks are not tests: nothing here is run by CTest.
# The tools (not the library `rasterproof bench` links) only outside the sanitizer build.
if(RASTERPROOF_BENCH_TOOLS AND TARGET rasterproof_targets)
  add_executable(pipeline_bench pipeline_bench.cpp)
  target_link_libraries(pipeline_bench PRIVATE rasterproof_pipeline rasterproof_targets rasterproof_bench benchmark::benchmark
                        rasterproof_warnings)
endif()

# The bare render of a suite on a target, the baseline of bench/gate_vs_render.sh.
if(RASTERPROOF_BENCH_TOOLS AND TARGET rasterproof_gate)
  add_executable(render_suite render_suite.cpp)
  target_link_libraries(render_suite PRIVATE rasterproof_gate rasterproof_targets rasterproof_warnings)
endif()

# The envelope's tightness per feature family over a set of scenes on a target (bench/envelope_width.sh).
if(RASTERPROOF_BENCH_TOOLS AND TARGET rasterproof_gate)
  add_executable(envelope_width envelope_width.cpp)
  target_link_libraries(envelope_width PRIVATE rasterproof_gate rasterproof_targets rasterproof_warnings)
  # Why one pixel's envelope is as wide as it is: its fragments' intervals (envelope_probe.cpp).
  add_executable(envelope_probe envelope_probe.cpp)
  target_link_libraries(envelope_probe PRIVATE rasterproof_generators rasterproof_gate rasterproof_targets rasterproof_warnings)
endif()

# `rasterproof bench` (cli/bench_cmd.cpp, docs/bench.md): speed against error, one experiment a file.
if(TARGET rasterproof_gate)
  add_library(rasterproof_bench
    lib/bench_report.cpp
    lib/svg_plot.cpp
    lib/bench_html.cpp
    lib/runner.cpp
    lib/goldens.cpp
    lib/bench_scenes.cpp
    lib/exp_raster_precision.cpp
    lib/exp_shading.cpp
    lib/exp_texturing.cpp
    lib/exp_oracle_modes.cpp
    lib/exp_depth_formats.cpp
    lib/exp_judge_cost.cpp
    lib/exp_lavapipe.cpp
    lib/exp_specialisation.cpp
  )
  target_include_directories(rasterproof_bench PUBLIC "${CMAKE_SOURCE_DIR}")
  target_link_libraries(rasterproof_bench
    PUBLIC nlohmann_json::nlohmann_json
    PRIVATE rasterproof_gate rasterproof_targets rasterproof_oracles rasterproof_pipeline rasterproof_generators
            rasterproof_scene rasterproof_warnings)
endif()

# The whole quick bench; under the sanitizers the sections of the bench's own geometry, plots and
# writers only (the judge and the pipeline run under them in their own tests).
if(BUILD_TESTING AND TARGET rasterproof_bench)
  if(RASTERPROOF_SANITIZE)
    set(_sections raster_precision,depth_formats,oracle_modes)
  else()
    set(_sections "")
  endif()
  add_test(NAME bench_tests
    COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/tests/bench_test.py" "$<TARGET_FILE:rasterproof>" "${CMAKE_SOURCE_DIR}"
            "${CMAKE_BINARY_DIR}/bench-test" ${_sections})
  set_tests_properties(bench_tests PROPERTIES LABELS "cli;vulkan" TIMEOUT 900)
endif()
