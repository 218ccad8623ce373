// The camera's transforms in double (docs/scene-format.md "camera"), shared by the reference
// pipeline's vertex stage, the targets' uniforms and a shadow map's matrix.
//
// Implements: row-major 4x4 matrices in double (m[row][col], p' = M * p), their product, the
// right-handed look-at (gluLookAt: view space has the eye at the origin looking down -z), the
// perspective and ortho projections into Vulkan clip space (y down, z_view = -near -> z_c = 0,
// z_view = -far -> z_c = w), and projection * view of a scene's camera.
//
// Does not implement: the model transform's use (pipeline/vertex.hpp), rounding to float.
#pragma once

#include <array>

#include "scene/scene.hpp"

namespace rasterproof::scene {

using Mat4d = std::array<std::array<double, 4>, 4>;

Mat4d to_double(const Mat4& m);
Mat4d multiply(const Mat4d& a, const Mat4d& b);
Mat4d identity_d();
Mat4d look_at(const LookAt& l);
Mat4d perspective(const Perspective& p);
Mat4d ortho(const Ortho& o);
// projection * view of `camera` (identity when absent).
Mat4d camera_matrix(const std::optional<Camera>& camera);
inline Mat4d camera_matrix(const Scene& s) { return camera_matrix(s.camera); }

}  // namespace rasterproof::scene
