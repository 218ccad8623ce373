// Vertex stage: object -> world -> view -> clip.
//
// Implements: for `object` draws, clip = projection * view * model * position, with `model` per
// draw (absent = identity), the camera's `view` (a matrix, or eye/target/up: a right-handed
// look-at, view space looking down -z) and `projection` (a matrix, perspective or ortho, both
// producing Vulkan clip space: y down, 0 <= z <= w); `clip` draws pass their positions through
// unchanged, bit for bit. Each vertex leaves with its varyings (the vertex outputs the later
// stages interpolate): the RGBA colour (default white) in varyings[0..3]; the draw's shader
// (pipeline/shader.hpp) appends the lighting and texture inputs after it and may replace the
// colour with the Gouraud-lit one.
// The matrix product is composed and applied in double and rounded to float once at the end
// (the float a GPU would see is within a few ULP of it; object-space scenes carry that bounded
// transform error, docs/scene-format.md).
//
// Does not implement here: lighting, normals and texture coordinates (pipeline/shader.hpp);
// at all: vertex fetch from buffers (vertices come straight from the scene), primitive
// restart, instancing.
#pragma once

#include <array>
#include <vector>

#include "scene/camera.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// Vertex outputs carried through clipping and interpolation. Slots 0..3: colour RGBA.
inline constexpr int kMaxVaryings = 16;
inline constexpr int kColorVarying = 0;

struct ClipVertex {
  scene::Vec4 position{0, 0, 0, 1};  // clip space (x, y, z, w), binary32
  std::array<float, kMaxVaryings> varyings{};
};

struct VertexOutput {
  std::vector<ClipVertex> vertices;  // one per scene vertex, in the draw's order
  int varying_count = 4;             // slots in use
};

// The camera's transforms (scene/camera.hpp), under the names this stage has always used.
using scene::camera_matrix;
using scene::look_at;
using scene::Mat4d;
using scene::multiply;
using scene::ortho;
using scene::perspective;
using scene::to_double;

VertexOutput run_vertex_stage(const scene::Scene& s, const scene::Draw& d);

}  // namespace rasterproof::pipeline
