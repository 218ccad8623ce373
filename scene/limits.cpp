#include "scene/limits.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>

#include "scene/texture.hpp"

namespace rasterproof::scene {

namespace {

struct Field {
  std::string_view name;
  std::uint64_t Limits::*value;
};
constexpr Field kFields[] = {
    {"pixels", &Limits::pixels},
    {"draws", &Limits::draws},
    {"vertices", &Limits::vertices},
    {"primitives", &Limits::primitives},
    {"texture-size", &Limits::texture_size},
    {"texels", &Limits::texels},
    {"mip-levels", &Limits::mip_levels},
    {"scene-bytes", &Limits::scene_bytes},
    {"memory-mib", &Limits::memory_mib},
};

Limits& current() {
  static Limits l;
  return l;
}

bool read_environment_once(std::string& error) {
  static bool done = false;
  if (done) return true;
  done = true;
  const char* e = std::getenv("RASTERPROOF_LIMITS");
  return !e || set_limits(e, error);
}

std::uint64_t pixel_bytes(const Framebuffer& fb) {
  return (fb.color == ColorFormat::rgba32f ? 16 : 4) + (fb.depth == DepthFormat::none ? 0 : 4) + (fb.stencil ? 1 : 0);
}

std::string over(std::uint64_t value, std::string_view what, std::string_view limit, std::uint64_t max) {
  return std::to_string(value) + " " + std::string(what) + " is over the limit " + std::string(limit) + " = " +
         std::to_string(max) + " (raise it with --limit " + std::string(limit) + "=N; docs/scene-format.md, Limits)";
}

}  // namespace

std::vector<std::string_view> limit_names() {
  std::vector<std::string_view> v;
  for (const Field& f : kFields) v.push_back(f.name);
  return v;
}

const Limits& limits() {
  std::string ignored;  // a malformed RASTERPROOF_LIMITS is reported by the program's start-up
  read_environment_once(ignored);
  return current();
}

bool set_limits(std::string_view spec, std::string& error) {
  if (!read_environment_once(error)) return false;
  while (!spec.empty()) {
    const std::size_t comma = spec.find(',');
    const std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string_view name = item.substr(0, eq);
    const Field* f =
        std::find_if(std::begin(kFields), std::end(kFields), [&](const Field& x) { return x.name == name; });
    if (eq == std::string_view::npos || f == std::end(kFields)) {
      error = "--limit '" + std::string(item) + "': expected NAME=VALUE with NAME one of";
      for (const Field& x : kFields) error += " " + std::string(x.name);
      return false;
    }
    const std::string_view text = item.substr(eq + 1);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || v == 0) {
      error = "--limit '" + std::string(item) + "': the value must be a positive integer";
      return false;
    }
    current().*(f->value) = v;
  }
  return true;
}

std::uint64_t primitive_count(const Draw& d) {
  const std::uint64_t n = d.indices ? d.indices->size() : d.vertices.position.size();
  const bool edges = d.state.polygon_mode != PolygonMode::fill;  // a triangle's three edges or points
  switch (d.topology) {
    case Topology::point_list: return n;
    case Topology::line_list: return n / 2;
    case Topology::line_strip: return n > 1 ? n - 1 : 0;
    case Topology::triangle_list: return (edges ? 3 : 1) * (n / 3);
    case Topology::triangle_strip:
    case Topology::triangle_fan: return (edges ? 3 : 1) * (n > 2 ? n - 2 : 0);
  }
  return n;
}

namespace {

// The memory of one stage (the scene's own draws or a pass's): its framebuffers and primitives.
// Multisampled: the oracle's primitives once a sample (one oracle each), and the reference's one
// sample's image and the resolve's sums (4 doubles a pixel) besides.
std::uint64_t stage_memory(const Framebuffer& fb, const std::vector<Draw>& draws) {
  constexpr std::uint64_t kPerPrimitive = 4096;  // the oracle's primitive and its setup, measured
  constexpr std::uint64_t kPerVertex = 256;      // attributes as read, transformed and lit
  const std::uint64_t px = std::uint64_t(fb.width) * fb.height;
  const std::uint64_t samples = std::max<std::uint64_t>(fb.samples, 1);
  std::uint64_t bytes = px * (2 * pixel_bytes(fb) + 1);
  if (samples > 1) bytes += px * (pixel_bytes(fb) + 32);
  for (const Draw& d : draws)
    bytes += primitive_count(d) * kPerPrimitive * samples + d.vertices.position.size() * kPerVertex;
  return bytes;
}

}  // namespace

std::uint64_t estimate_memory(const Scene& s) {
  constexpr std::uint64_t kProcess = 160ull << 20;  // the program and its libraries, measured
  constexpr std::uint64_t kPerTexel = 16;           // RGBA floats
  std::uint64_t bytes = kProcess + stage_memory(s.framebuffer, s.draws);
  for (const Pass& ps : s.passes) bytes += stage_memory(ps.framebuffer, ps.draws);
  for (const auto& [name, t] : s.textures) bytes += declared_texels(t) * kPerTexel;
  return bytes;
}

std::vector<Diagnostic> check_limits(const Scene& s, const Limits& l) {
  std::vector<Diagnostic> out;
  const std::uint64_t px = std::uint64_t(s.framebuffer.width) * s.framebuffer.height;
  if (px > l.pixels) out.push_back({"/framebuffer", over(px, "pixels (framebuffer area)", "pixels", l.pixels)});
  if (s.draws.size() > l.draws) out.push_back({"/draws", over(s.draws.size(), "draws", "draws", l.draws)});
  std::uint64_t vertices = 0, prims = 0;
  for (const Draw& d : s.draws) vertices += d.vertices.position.size(), prims += primitive_count(d);
  if (vertices > l.vertices) out.push_back({"/draws", over(vertices, "vertices", "vertices", l.vertices)});
  if (prims > l.primitives) out.push_back({"/draws", over(prims, "primitives", "primitives", l.primitives)});
  // Each pass is a framebuffer and draws of its own.
  for (std::size_t i = 0; i < s.passes.size(); ++i) {
    const Pass& ps = s.passes[i];
    const std::string p = "/passes/" + std::to_string(i);
    const std::uint64_t ppx = std::uint64_t(ps.framebuffer.width) * ps.framebuffer.height;
    if (ppx > l.pixels) out.push_back({p + "/framebuffer", over(ppx, "pixels (framebuffer area)", "pixels", l.pixels)});
    if (ps.draws.size() > l.draws) out.push_back({p + "/draws", over(ps.draws.size(), "draws", "draws", l.draws)});
    std::uint64_t pv = 0, pp = 0;
    for (const Draw& d : ps.draws) pv += d.vertices.position.size(), pp += primitive_count(d);
    if (pv > l.vertices) out.push_back({p + "/draws", over(pv, "vertices", "vertices", l.vertices)});
    if (pp > l.primitives) out.push_back({p + "/draws", over(pp, "primitives", "primitives", l.primitives)});
  }
  std::uint64_t texels = 0;
  for (const auto& [name, t] : s.textures) {
    const std::string p = "/textures/" + name;
    if (std::max(t.width, t.height) > l.texture_size)
      out.push_back({p, over(std::max(t.width, t.height), "texels a side", "texture-size", l.texture_size)});
    if (declared_levels(t) > l.mip_levels)
      out.push_back({p, over(declared_levels(t), "mip levels", "mip-levels", l.mip_levels)});
    texels += declared_texels(t);
  }
  if (texels > l.texels)
    out.push_back({"/textures", over(texels, "texels (all textures and levels)", "texels", l.texels)});
  const std::uint64_t mib = (estimate_memory(s) + (1u << 20) - 1) >> 20;
  if (mib > l.memory_mib) out.push_back({"", over(mib, "MiB of estimated memory", "memory-mib", l.memory_mib)});
  return out;
}

}  // namespace rasterproof::scene
