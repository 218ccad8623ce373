# A rasterizer's own project gating itself with the installed rasterproof package
# (docs/in-process.md). Configure with the package's prefix on CMAKE_PREFIX_PATH:
#   cmake -S examples/inprocess-target -B build/example -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(inprocess_target LANGUAGES CXX)

find_package(rasterproof 0.1 REQUIRED)

add_executable(inprocess-target main.cpp)
target_compile_features(inprocess-target PRIVATE cxx_std_20)
target_link_libraries(inprocess-target PRIVATE rasterproof::rasterproof)
# The installed goldens are the suite when none is given.
target_compile_definitions(inprocess-target PRIVATE RASTERPROOF_GOLDENS="${rasterproof_GOLDENS_DIR}")
