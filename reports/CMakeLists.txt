# The results model and its text, JSON and JUnit forms (reports/results.hpp).
add_library(rasterproof_reports results.cpp junit.cpp summary.cpp)
target_include_directories(rasterproof_reports PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_reports PUBLIC nlohmann_json::nlohmann_json PRIVATE rasterproof_warnings)
