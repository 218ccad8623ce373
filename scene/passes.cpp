// Multi-pass scenes (passes.hpp).
#include "scene/passes.hpp"

#include <stdexcept>
#include <variant>

#include "scene/camera.hpp"

namespace rasterproof::scene {

namespace {

// The pass whose depth `texture` is, or s.passes.size().
std::size_t depth_pass(const Scene& s, const std::string& texture) {
  const auto it = s.textures.find(texture);
  if (it == s.textures.end()) return s.passes.size();
  const auto* po = std::get_if<PassOutput>(&it->second.source);
  if (!po || po->aspect != PassAspect::depth) return s.passes.size();
  std::size_t i = 0;
  while (i < s.passes.size() && s.passes[i].name != po->pass) ++i;
  return i;
}

// Every shadow map of `draws` without a matrix, on a pass's depth, takes that pass's
// shadow_matrix (`s`: the scene with the passes and textures).
void fill_shadow_matrices(const Scene& s, std::vector<Draw>& draws) {
  for (Draw& d : draws) {
    if (!d.shadow || d.shadow->matrix) continue;
    const std::size_t p = depth_pass(s, d.shadow->texture);
    if (p < s.passes.size()) d.shadow->matrix = shadow_matrix(s, p);
  }
}

}  // namespace

Mat4 shadow_matrix(const Scene& s, std::size_t i) {
  const Pass& ps = s.passes.at(i);
  Scene view;
  view.framebuffer = ps.framebuffer;
  view.viewport = ps.viewport;
  const Viewport vp = effective_viewport(view);
  const double w = ps.framebuffer.width, h = ps.framebuffer.height;
  Mat4d b{};
  b[0][0] = double(vp.width) / (2 * w), b[0][3] = (double(vp.x) + double(vp.width) / 2) / w;
  b[1][1] = double(vp.height) / (2 * h), b[1][3] = (double(vp.y) + double(vp.height) / 2) / h;
  b[2][2] = double(vp.max_depth) - double(vp.min_depth), b[2][3] = vp.min_depth;
  b[3][3] = 1;
  const Mat4d m = multiply(b, camera_matrix(ps.camera));
  Mat4 out{};
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) out[r][c] = float(m[r][c]);
  return out;
}

Mat4 shadow_matrix_of(const Scene& s, const Shadow& m) {
  if (m.matrix) return *m.matrix;
  const std::size_t p = depth_pass(s, m.texture);
  return p < s.passes.size() ? shadow_matrix(s, p) : kIdentity;
}

Scene stage(const Scene& s, std::size_t i) {
  Scene out;
  out.lights = s.lights;
  out.materials = s.materials;
  out.samplers = s.samplers;
  out.base_dir = s.base_dir;
  out.textures = s.textures;
  if (i >= s.passes.size()) {
    out.name = s.name;
    out.framebuffer = s.framebuffer;
    out.viewport = s.viewport, out.scissor = s.scissor, out.camera = s.camera;
    out.draws = s.draws;
    fill_shadow_matrices(s, out.draws);
    return out;
  }
  const Pass& ps = s.passes[i];
  out.name = s.name + "/" + ps.name;
  out.framebuffer = ps.framebuffer;
  out.viewport = ps.viewport, out.scissor = ps.scissor, out.camera = ps.camera;
  out.draws = ps.draws;
  fill_shadow_matrices(s, out.draws);
  return out;
}

void resolve_pass(Scene& s, const std::string& name, const image::Framebuffer& fb) {
  for (Pass& ps : s.passes) fill_shadow_matrices(s, ps.draws);
  fill_shadow_matrices(s, s.draws);
  for (auto& [key, t] : s.textures) {
    const auto* po = std::get_if<PassOutput>(&t.source);
    if (!po || po->pass != name) continue;
    const bool depth = po->aspect == PassAspect::depth;
    if (depth && fb.depth.size() != fb.pixels())
      throw std::invalid_argument("pass \"" + name + "\" has no depth plane for texture \"" + key + "\"");
    TexelData d;
    d.texels.reserve(fb.pixels());
    for (std::uint32_t y = 0; y < fb.height; ++y)
      for (std::uint32_t x = 0; x < fb.width; ++x)
        d.texels.push_back(depth ? Vec4{float(fb.depth_value(x, y)), 0, 0, 1} : fb.color(x, y));
    t.width = fb.width, t.height = fb.height;
    t.source = std::move(d);
  }
}

}  // namespace rasterproof::scene
