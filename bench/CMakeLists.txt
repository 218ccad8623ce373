# Micro-benchmarks (Google Benchmark). Benchmarks are not tests: nothing here is run by CTest.
if(TARGET rasterproof_pipeline)
  add_executable(pipeline_bench pipeline_bench.cpp)
  target_link_libraries(pipeline_bench PRIVATE rasterproof_pipeline benchmark::benchmark
                        rasterproof_warnings)
endif()
