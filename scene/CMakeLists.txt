add_library(rasterproof_scene
  scene.cpp
  json.cpp
  validate.cpp
  features.cpp
  texture.cpp
  image.cpp
  limits.cpp
)
target_include_directories(rasterproof_scene PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_scene
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO rasterproof_warnings)

if(BUILD_TESTING)
  add_executable(scene_tests
    tests/json_test.cpp
    tests/validate_test.cpp
    tests/features_test.cpp
    tests/texture_test.cpp
    tests/image_test.cpp
    tests/roundtrip_property_test.cpp
  )
  target_link_libraries(scene_tests PRIVATE rasterproof_scene rapidcheck GTest::gtest_main
                        rasterproof_warnings)
  target_compile_definitions(scene_tests PRIVATE
    RASTERPROOF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(scene_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
