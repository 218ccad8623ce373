# Micro-benchmarks (Google Benchmark). Benchmarks are not tests: nothing here is run by CTest.
if(TARGET rasterproof_targets)
  add_executable(pipeline_bench pipeline_bench.cpp)
  target_link_libraries(pipeline_bench PRIVATE rasterproof_pipeline rasterproof_targets benchmark::benchmark
                        rasterproof_warnings)
endif()

# The bare render of a suite on a target, the baseline of bench/gate_vs_render.sh.
if(TARGET rasterproof_gate)
  add_executable(render_suite render_suite.cpp)
  target_link_libraries(render_suite PRIVATE rasterproof_gate rasterproof_targets rasterproof_warnings)
endif()

# The envelope's tightness per feature family over a set of scenes on a target (bench/envelope_width.sh).
if(TARGET rasterproof_gate)
  add_executable(envelope_width envelope_width.cpp)
  target_link_libraries(envelope_width PRIVATE rasterproof_gate rasterproof_targets rasterproof_warnings)
endif()
