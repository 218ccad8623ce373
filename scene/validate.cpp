#include "scene/validate.hpp"

#include <cmath>

#include "scene/enums.hpp"
#include "scene/image.hpp"
#include "scene/multisample.hpp"
#include "scene/passes.hpp"
#include "scene/texture.hpp"

namespace rasterproof::scene {

namespace {

std::string draw_path(std::size_t i) { return "/draws/" + std::to_string(i); }

template <class M>
std::string defined_names(const M& m) {
  if (m.empty()) return "none are defined";
  std::string s = "defined: ";
  bool first = true;
  for (const auto& [k, v] : m) {
    if (!first) s += ", ";
    s += '"' + k + '"';
    first = false;
  }
  return s;
}

std::string whole_primitives_message(Topology t, std::size_t n) {
  const std::string count = std::to_string(n) + " vertex reference" + (n == 1 ? "" : "s");
  switch (t) {
    case Topology::line_list: return count + " do not make whole lines (line_list needs a multiple of 2)";
    case Topology::line_strip: return count + " do not make a line (line_strip needs at least 2)";
    case Topology::triangle_list: return count + " do not make whole triangles (triangle_list needs a multiple of 3)";
    case Topology::triangle_strip: return count + " do not make a triangle (triangle_strip needs at least 3)";
    case Topology::triangle_fan: return count + " do not make a triangle (triangle_fan needs at least 3)";
    case Topology::point_list: break;
  }
  return count;
}

bool incomplete(Topology t, std::size_t n) {
  if (n == 0) return false;  // an empty draw draws nothing
  switch (t) {
    case Topology::point_list: return false;
    case Topology::line_list: return n % 2 != 0;
    case Topology::line_strip: return n < 2;
    case Topology::triangle_list: return n % 3 != 0;
    case Topology::triangle_strip:
    case Topology::triangle_fan: return n < 3;
  }
  return false;
}

std::uint64_t level_texels(const Texture& t, std::size_t level) {
  const std::uint64_t w = std::max<std::uint64_t>(1, t.width >> level);
  const std::uint64_t h = std::max<std::uint64_t>(1, t.height >> level);
  return w * h;
}

// Adds the diagnostic `msg` at the JSON Pointer `path`.
void err(std::vector<Diagnostic>& out, std::string path, std::string msg) {
  out.push_back({std::move(path), std::move(msg)});
}

// The scissor's and the framebuffer's extents of the scene or a pass (`p`: "" or "/passes/i").
void check_extents(const Framebuffer& fb, const std::optional<Scissor>& scissor, const std::string& p,
                   std::vector<Diagnostic>& out) {
  if (scissor) {
    if (std::int64_t(scissor->x) + scissor->width > std::int64_t(INT32_MAX))
      err(out, p + "/scissor/width", "x + width overflows a 32-bit signed integer");
    if (std::int64_t(scissor->y) + scissor->height > std::int64_t(INT32_MAX))
      err(out, p + "/scissor/height", "y + height overflows a 32-bit signed integer");
  }
  if (std::uint64_t(fb.width) * fb.height * 16 > (std::uint64_t(16) << 30))
    err(out, p + "/framebuffer", "framebuffer needs more than 16 GiB");
}

// A multisampled framebuffer (multisample.hpp): standard locations exist for its count, and its
// draws have no lines (a multisampled line is a rectangle, primsrast.adoc §Lines, which the
// reference does not rasterize); a pass renders single-sampled.
void check_samples(const Scene& s, std::vector<Diagnostic>& out) {
  for (std::size_t i = 0; i < s.passes.size(); ++i)
    if (s.passes[i].framebuffer.samples != 1)
      err(out, "/passes/" + std::to_string(i) + "/framebuffer/samples",
          "a pass renders with one sample (its colour is a texture); multisampled passes are not modelled");
  if (s.framebuffer.samples == 1) return;
  if (standard_sample_locations(s.framebuffer.samples).empty())
    err(out, "/framebuffer/samples",
        std::to_string(s.framebuffer.samples) +
            " samples: the standard sample locations are modelled for 1, 2, 4 and 8");
  for (std::size_t k = 0; k < s.draws.size(); ++k) {
    const Draw& d = s.draws[k];
    if (is_line(d.topology) || (is_triangle(d.topology) && d.state.polygon_mode == PolygonMode::line))
      err(out, "/draws/" + std::to_string(k),
          "lines with samples > 1 are rasterized as rectangles (primsrast.adoc §Lines), which is not modelled");
  }
}

// The index of the pass named `name`, or passes.size().
std::size_t pass_index(const Scene& s, const std::string& name) {
  std::size_t i = 0;
  while (i < s.passes.size() && s.passes[i].name != name) ++i;
  return i;
}

// The passes' names (unique, not empty) and each pass texture's pass, size, format and levels.
void check_passes(const Scene& s, std::vector<Diagnostic>& out) {
  for (std::size_t i = 0; i < s.passes.size(); ++i) {
    const std::string p = "/passes/" + std::to_string(i);
    if (s.passes[i].name.empty()) err(out, p + "/name", "expected a non-empty name");
    if (pass_index(s, s.passes[i].name) != i)
      err(out, p + "/name", "another pass has the name \"" + s.passes[i].name + "\"");
  }
  for (const auto& [name, t] : s.textures) {
    const auto* po = std::get_if<PassOutput>(&t.source);
    if (!po) continue;
    const std::string p = "/textures/" + name;
    const std::size_t i = pass_index(s, po->pass);
    if (i == s.passes.size()) {
      err(out, p + "/pass", "no pass named \"" + po->pass + "\"");
      continue;
    }
    const Framebuffer& fb = s.passes[i].framebuffer;
    if (t.width != fb.width || t.height != fb.height)
      err(out, p,
          "the texture is pass \"" + po->pass + "\"'s output, " + std::to_string(fb.width) + "x" +
              std::to_string(fb.height) + "; it declares " + std::to_string(t.width) + "x" + std::to_string(t.height));
    if (po->aspect == PassAspect::depth) {
      if (fb.depth == DepthFormat::none)
        err(out, p + "/aspect", "pass \"" + po->pass + "\" has no depth attachment (its framebuffer's depth is none)");
      if (t.format != TextureFormat::rgba32f)
        err(out, p + "/format", "a pass's depth is a float texture: its format is rgba32f");
    }
    const bool f32 = fb.color == ColorFormat::rgba32f;
    if (po->aspect == PassAspect::color && (t.format == TextureFormat::rgba32f) != f32)
      err(out, p + "/format",
          std::string("the texture is pass \"") + po->pass + "\"'s output: its format is " +
              (f32 ? "rgba32f" : "rgba8"));
    if (t.mipmaps == MipmapSource::levels)
      err(out, p + "/mipmaps", "a pass's output gives its base level only: mipmaps none or generate");
  }
}

// The textures a draw samples (its texture, displacement and bump maps).
std::vector<std::string> sampled_textures(const Draw& d) {
  std::vector<std::string> out;
  if (d.texture) out.push_back(d.texture->texture);
  if (d.displacement) out.push_back(d.displacement->texture);
  if (d.bump) out.push_back(d.bump->texture);
  if (d.shadow) out.push_back(d.shadow->texture);
  return out;
}

// A draw of pass `i` samples only earlier passes' outputs.
void check_pass_order(const Scene& s, std::size_t i, const Draw& d, const std::string& p,
                      std::vector<Diagnostic>& out) {
  for (const std::string& name : sampled_textures(d)) {
    const auto it = s.textures.find(name);
    if (it == s.textures.end()) continue;
    const auto* po = std::get_if<PassOutput>(&it->second.source);
    if (po && pass_index(s, po->pass) >= i && pass_index(s, po->pass) < s.passes.size())
      err(out, p, "texture \"" + name + "\" is pass \"" + po->pass + "\"'s output, which this pass renders before");
  }
}

// A texture's levels below the base, when it gives them: their count and sizes.
void check_mip_levels(const std::string& p, const Texture& t, std::vector<Diagnostic>& out) {
  if (t.levels.size() + 1 > full_mip_count(t.width, t.height))
    err(out, p + "/mipmaps",
        "a " + std::to_string(t.width) + "x" + std::to_string(t.height) + " texture has at most " +
            std::to_string(full_mip_count(t.width, t.height) - 1) + " levels below the base; got " +
            std::to_string(t.levels.size()));
  for (std::size_t l = 0; l < t.levels.size(); ++l)
    if (t.levels[l].texels.size() != level_texels(t, l + 1))
      err(out, p + "/mipmaps/" + std::to_string(l),
          "level " + std::to_string(l + 1) + " expected " + std::to_string(level_texels(t, l + 1)) + " texels (" +
              std::to_string(std::max(1u, t.width >> (l + 1))) + "x" +
              std::to_string(std::max(1u, t.height >> (l + 1))) + "), got " +
              std::to_string(t.levels[l].texels.size()));
}

// An image file's size against the texture's.
void check_texture_file(const std::string& p, const Texture& t, const TexelFile& f,
                        const std::filesystem::path& base_dir, std::vector<Diagnostic>& out) {
  const std::filesystem::path fp = base_dir / f.path;
  try {
    auto [w, h] = image::probe_size(fp);
    if (w != t.width || h != t.height)
      err(out, p + "/file",
          "image is " + std::to_string(w) + "x" + std::to_string(h) + ", the texture declares " +
              std::to_string(t.width) + "x" + std::to_string(t.height));
  } catch (const image::ImageError& e) {
    err(out, p + "/file", e.what());
  }
}

// One texture at path `p`: its size, its texels (given, generated, levels, file).
void check_texture(const std::string& p, const Texture& t, const std::filesystem::path& base_dir,
                   std::vector<Diagnostic>& out) {
  if (t.width == 0 || t.height == 0) {
    err(out, p, "texture size unknown");
    return;
  }
  const std::uint64_t total = declared_texels(t);
  if (total > kMaxTextureTexels)
    err(out, p,
        "texture has " + std::to_string(total) + " texels in all levels; at most " + std::to_string(kMaxTextureTexels));
  if (const auto* d = std::get_if<TexelData>(&t.source)) {
    if (d->texels.size() != level_texels(t, 0))
      err(out, p + "/data",
          "expected " + std::to_string(level_texels(t, 0)) + " texels (width*height = " + std::to_string(t.width) +
              "*" + std::to_string(t.height) + "), got " + std::to_string(d->texels.size()));
  }
  if (std::holds_alternative<TexelIds>(t.source) && t.format == TextureFormat::rgba8 &&
      (t.width > 1024 || t.height > 1024))
    err(out, p + "/generate/texel_ids",
        "rgba8 texel_ids encode coordinates up to 1023; use rgba32f for larger textures");
  if (const auto* c = std::get_if<Checker>(&t.source); c && c->size == 0)
    err(out, p + "/generate/checker/size", "expected a size >= 1");
  if (t.mipmaps == MipmapSource::levels) check_mip_levels(p, t, out);
  if (const auto* f = std::get_if<TexelFile>(&t.source)) check_texture_file(p, t, *f, base_dir, out);
}

// The checks of one draw at path `p`, in order: its vertices, its indices, its shading, its
// texture and its depth and stencil state.
struct DrawCheck {
  const Scene& s;
  const Draw& d;
  const std::string p;
  std::vector<Diagnostic>& out;
  const std::size_t nv = d.vertices.position.size();

  void err(std::string path, std::string msg) { scene::err(out, std::move(path), std::move(msg)); }

  // Every attribute given per vertex, and the attributes and model the draw's space allows.
  void vertices() {
    auto same_count = [&](const char* key, std::size_t n) {
      if (n != 0 && n != nv)
        err(p + "/vertices/" + key,
            "expected " + std::to_string(nv) + " entries (one per vertex, as position has), got " + std::to_string(n));
    };
    same_count("color", d.vertices.color.size());
    same_count("normal", d.vertices.normal.size());
    same_count("uv", d.vertices.uv.size());
    same_count("world_position", d.vertices.world_position.size());
    same_count("tangent", d.vertices.tangent.size());
    if (d.space == Space::clip && d.model)
      err(p + "/model", "model applies only to object draws (\"space\": \"object\")");
    if (d.space == Space::object && !d.vertices.world_position.empty())
      err(p + "/vertices/world_position",
          "only clip draws carry world_position; object draws compute it as model*position");
  }

  // Indices in range and whole primitives; false when there are too many diagnostics to go on.
  bool primitives() {
    std::size_t refs = nv;
    if (d.indices) {
      refs = d.indices->size();
      for (std::size_t k = 0; k < d.indices->size(); ++k) {
        if ((*d.indices)[k] >= nv) {
          err(p + "/indices/" + std::to_string(k), "index " + std::to_string((*d.indices)[k]) +
                                                       " out of range (the draw has " + std::to_string(nv) +
                                                       " vertices)");
          if (out.size() > 100) return false;
        }
      }
    }
    if (incomplete(d.topology, refs))
      err(p + (d.indices ? "/indices" : "/vertices/position"), whole_primitives_message(d.topology, refs));
    return true;
  }

  // The material, and what lighting needs: world positions, a camera, normals.
  void shading() {
    const Shading& sh = *d.shading;
    if (!sh.material.empty() && !s.materials.count(sh.material))
      err(p + "/shading/material", "no material named \"" + sh.material + "\"; " + defined_names(s.materials));
    if (sh.model == ShadingModel::unlit) return;
    bool positional = false, directional = false;
    for (const Light& l : s.lights) {
      positional = positional || l.type == LightType::point || l.type == LightType::spot;
      directional = directional || l.type == LightType::directional;
    }
    Material m;
    if (auto it = s.materials.find(sh.material); it != s.materials.end()) m = it->second;
    const bool specular = m.specular != Vec3{0, 0, 0} && (positional || directional);
    if (d.space == Space::clip && d.vertices.world_position.empty() && (positional || specular))
      err(p + "/vertices",
          "a clip draw lit by point or spot lights or with specular reflection "
          "needs world_position (where each vertex is lit)");
    if (d.space == Space::object && (positional || specular) && !s.camera && specular)
      err(p + "/shading", "specular reflection on an object draw needs a camera (the eye position)");
    const bool needs_normals =
        (positional || directional) && (sh.model == ShadingModel::gouraud || sh.model == ShadingModel::phong);
    if (needs_normals && sh.normals == NormalSource::given && d.vertices.normal.empty())
      err(p + "/vertices",
          std::string(to_string(sh.model)) + " shading needs vertices/normal, or \"normals\": \"average\" in shading");
    if (sh.normals == NormalSource::average && !is_triangle(d.topology))
      err(p + "/shading/normals", "averaged normals need a triangle topology");
  }

  // The texture and sampler named, and the attributes the projector reads.
  void texture() {
    const TextureBinding& tb = *d.texture;
    if (!s.textures.count(tb.texture))
      err(p + "/texture/texture", "no texture named \"" + tb.texture + "\"; " + defined_names(s.textures));
    if (!s.samplers.count(tb.sampler))
      err(p + "/texture/sampler", "no sampler named \"" + tb.sampler + "\"; " + defined_names(s.samplers));
    if (tb.projector.type == ProjectorType::uv && d.vertices.uv.empty())
      err(p + "/vertices", "the uv projector needs vertices/uv");
    if (tb.projector.type != ProjectorType::uv) {
      if (tb.projector.input == ProjectorInput::normal && d.vertices.normal.empty())
        err(p + "/vertices", "a projector from the normal needs vertices/normal");
      if (tb.projector.input == ProjectorInput::position && d.space == Space::clip && d.vertices.world_position.empty())
        err(p + "/vertices", "a projector from the position on a clip draw needs world_position");
      // The reflection vector: the world normal, and with a camera (the eye) the world position.
      if (tb.projector.input == ProjectorInput::reflection && d.vertices.normal.empty())
        err(p + "/vertices", "a projector from the reflection vector needs vertices/normal");
      if (tb.projector.input == ProjectorInput::reflection && s.camera && d.space == Space::clip &&
          d.vertices.world_position.empty())
        err(p + "/vertices",
            "a projector from the reflection vector on a clip draw with a camera needs world_position");
    }
  }

  // A height map's texture and sampler (`key`: "displacement" or "bump"): both named, and a
  // sampler that reads the base level with the magnification filter (lambda = 0 after bias and
  // clamp).
  void height_map(const HeightMap& m, const char* key, const char* what) {
    const std::string q = p + "/" + key;
    if (!s.textures.count(m.texture))
      err(q + "/texture", "no texture named \"" + m.texture + "\"; " + defined_names(s.textures));
    if (!s.samplers.count(m.sampler))
      err(q + "/sampler", "no sampler named \"" + m.sampler + "\"; " + defined_names(s.samplers));
    if (auto it = s.samplers.find(m.sampler); it != s.samplers.end()) {
      const Sampler& sm = it->second;
      if (sm.mip != MipMode::none || sm.lod_bias != 0 || sm.min_lod != 0 || sm.anisotropy != 1)
        err(q + "/sampler", std::string(what) +
                                " samples the base level: its sampler needs mip none, lod_bias 0, min_lod 0, "
                                "anisotropy 1");
    }
  }

  // A displacement map: an object draw (the normal is object space), the normal it moves along and
  // the uv it samples at.
  void displacement() {
    height_map(*d.displacement, "displacement", "a displacement map");
    if (d.space != Space::object)
      err(p + "/displacement", "a displacement map needs an object draw (\"space\": \"object\")");
    if (d.vertices.normal.empty() || d.vertices.uv.empty())
      err(p + "/vertices",
          "a displacement map needs vertices/normal (the direction) and vertices/uv (where it samples)");
    if (d.shading && d.shading->normals == NormalSource::average)
      err(p + "/shading/normals",
          "a displacement map moves vertices along vertices/normal; averaged normals are not modelled with it");
  }

  // A bump map: Phong lighting (the normal it tilts is a fragment's), the normal, tangent and uv it
  // reads, interpolated per fragment, and a texture (if any) that shares the uv.
  void bump() {
    height_map(*d.bump, "bump", "a bump map");
    if (!d.shading || d.shading->model != ShadingModel::phong)
      err(p + "/bump", "a bump map tilts the normal Phong lighting uses per fragment: it needs shading/model phong");
    if (d.vertices.normal.empty() || d.vertices.tangent.empty() || d.vertices.uv.empty())
      err(p + "/vertices",
          "a bump map needs vertices/normal and vertices/tangent (the frame it tilts) and vertices/uv (where it "
          "samples)");
    if (d.shading && d.shading->normals == NormalSource::average)
      err(p + "/shading/normals",
          "a bump map tilts vertices/normal in the frame of vertices/tangent; averaged normals are not modelled with "
          "it");
    if (d.state.interpolation == Interpolation::flat)
      err(p + "/state/interpolation",
          "a bump map samples at each fragment's own uv: flat interpolation is not modelled");
    if (d.texture && d.texture->projector.type != ProjectorType::uv)
      err(p + "/texture/projector", "a bump-mapped draw's texture uses the uv projector (the two share vertices/uv)");
  }

  // A shadow map: Phong lighting (the compare is per fragment, at its world position), a light that
  // is not ambient, and a matrix, given or its depth texture's pass's.
  void shadow() {
    const Shadow& sm = *d.shadow;
    height_map(HeightMap{sm.texture, sm.sampler, 1}, "shadow", "a shadow map");
    if (!d.shading || d.shading->model != ShadingModel::phong)
      err(p + "/shadow", "a shadow map darkens Phong lighting per fragment: it needs shading/model phong");
    if (sm.light >= s.lights.size())
      err(p + "/shadow/light", "light " + std::to_string(sm.light) + " does not exist (the scene has " +
                                   std::to_string(s.lights.size()) + " lights)");
    else if (s.lights[sm.light].type == LightType::ambient)
      err(p + "/shadow/light", "an ambient light casts no shadow; name a directional, point or spot light");
    if (d.space == Space::clip && d.vertices.world_position.empty())
      err(p + "/vertices", "a shadow map on a clip draw needs world_position (where each fragment is compared)");
    if (!sm.matrix) {
      const auto it = s.textures.find(sm.texture);
      const auto* po = it == s.textures.end() ? nullptr : std::get_if<PassOutput>(&it->second.source);
      if (it != s.textures.end() && (!po || po->aspect != PassAspect::depth))
        err(p + "/shadow/matrix",
            "a shadow map on a texture that is not a pass's depth needs its matrix (world to the texture's s, t, z)");
    }
  }

  // Depth and stencil state only with the buffers they use.
  void depth_stencil() {
    if (d.state.depth && d.state.depth->test && s.framebuffer.depth == DepthFormat::none &&
        d.state.depth->compare != CompareOp::always)
      err(p + "/state/depth", "depth test without a depth buffer; set framebuffer.depth (d16, d24 or d32f)");
    if (d.state.stencil && !s.framebuffer.stencil)
      err(p + "/state/stencil", "stencil state without a stencil buffer; set framebuffer.stencil to true");
  }

  // All of the draw's checks; false when validation is to stop.
  bool run() {
    vertices();
    if (!primitives()) return false;
    if (d.shading) shading();
    if (d.texture) texture();
    if (d.displacement) displacement();
    if (d.bump) bump();
    if (d.shadow) shadow();
    depth_stencil();
    return true;
  }
};

}  // namespace

std::vector<Diagnostic> validate(const Scene& s, const std::filesystem::path& base_dir) {
  std::vector<Diagnostic> out;
  check_extents(s.framebuffer, s.scissor, "", out);
  check_passes(s, out);
  check_samples(s, out);
  for (const auto& [name, t] : s.textures)
    if (!std::holds_alternative<PassOutput>(t.source) || t.width) check_texture("/textures/" + name, t, base_dir, out);
  for (std::size_t i = 0; i < s.passes.size(); ++i) {
    const std::string p = "/passes/" + std::to_string(i);
    const Scene st = stage(s, i);
    check_extents(st.framebuffer, st.scissor, p, out);
    for (std::size_t k = 0; k < st.draws.size(); ++k) {
      check_pass_order(s, i, st.draws[k], p + draw_path(k), out);
      if (!DrawCheck{st, st.draws[k], p + draw_path(k), out}.run()) return out;
    }
  }
  for (std::size_t i = 0; i < s.draws.size(); ++i)
    if (!DrawCheck{s, s.draws[i], draw_path(i), out}.run()) return out;
  return out;
}

}  // namespace rasterproof::scene
