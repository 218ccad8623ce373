add_library(rasterproof_pipeline
  vertex.cpp
  displacement.cpp
  assemble.cpp
  clip.cpp
  viewport.cpp
  setup.cpp
  raster.cpp
  interpolate.cpp
  fragment_ops.cpp
  lanes.cpp
  span_kernel.cpp
  phong_kernel.cpp
  faults.cpp
  shade.cpp
  texture.cpp
  shader.cpp
  bands.cpp
  render.cpp
)
target_include_directories(rasterproof_pipeline PUBLIC "${CMAKE_SOURCE_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(rasterproof_pipeline PUBLIC rasterproof_scene PRIVATE Threads::Threads rasterproof_warnings)
# The images are defined by IEEE double operations one at a time: no multiply-add contraction
# (a target or -march with FMA would otherwise fuse a * b + c and change roundings).
target_compile_options(rasterproof_pipeline PRIVATE -ffp-contract=off)

if(BUILD_TESTING)
  file(GLOB RASTERPROOF_PIPELINE_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp")
  add_executable(pipeline_tests ${RASTERPROOF_PIPELINE_TESTS})
  target_link_libraries(pipeline_tests PRIVATE rasterproof_pipeline GTest::gtest_main
                        rasterproof_warnings)
  include(GoogleTest)
  gtest_discover_tests(pipeline_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
