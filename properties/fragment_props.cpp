// Depth, stencil, blending, alpha-test and colour-conversion properties.
#include <algorithm>
#include <cmath>

#include "properties/harness.hpp"
#include "properties/props.hpp"
#include "properties/scenes.hpp"

namespace rasterproof::properties {

namespace {

constexpr std::uint32_t kW = 16, kH = 16;
using scene::BlendFactor;
using scene::BlendOp;
using scene::CompareOp;

struct Rect {
  double x0, y0, x1, y1;
};

// A rectangle with sides a quarter pixel off the centres (no sample on its edges).
rc::Gen<Rect> rect() {
  return rc::gen::exec([] {
    const int x0 = *rc::gen::inRange(0, 10), y0 = *rc::gen::inRange(0, 10);
    const int x1 = *rc::gen::inRange(x0 + 1, 16), y1 = *rc::gen::inRange(y0 + 1, 16);
    return Rect{x0 + 0.25, y0 + 0.25, x1 + 0.25, y1 + 0.25};
  });
}

scene::Draw& draw_rect(scene::Scene& s, const Rect& r, scene::Vec4 c, double z = 0.5) {
  return add_rect(s, r.x0, r.y0, r.x1, r.y1, c, z);
}

scene::Vec4 code_color() {  // a colour of exact 8-bit codes
  auto c = [] { return float(*rc::gen::inRange(0, 256)) / 255.0f; };
  return {c(), c(), c(), 1};
}

scene::DepthState depth(CompareOp op, bool write = true) {
  scene::DepthState d;
  d.test = true;
  d.write = write;
  d.compare = op;
  return d;
}

void depth_order_independence(targets::Target& t) {
  const int n = *rc::gen::inRange(2, 5);
  const auto fmt = *rc::gen::element(scene::DepthFormat::d16, scene::DepthFormat::d24, scene::DepthFormat::d32f);
  std::vector<Rect> rs;
  std::vector<scene::Vec4> cs;
  std::vector<double> zs;
  std::vector<int> levels = *rc::gen::unique<std::vector<int>>(n, rc::gen::inRange(1, 15));
  for (int i = 0; i < n; ++i) {
    rs.push_back(*rect());
    cs.push_back(code_color());
    zs.push_back(levels[i] / 16.0);  // distinct depths, 1/16 apart: far beyond any depth error
  }
  auto img = [&](bool reversed) {
    scene::Scene s = blank(kW, kH, fmt);
    for (int k = 0; k < n; ++k) {
      const int i = reversed ? n - 1 - k : k;
      draw_rect(s, rs[i], cs[i], zs[i]).state.depth = depth(CompareOp::less);
    }
    record_case("depth-order-independence", s);
    return render_case(t, s).color8;
  };
  RC_ASSERT(img(false) == img(true));
}

// Draw a base rectangle at z0, then a second at z1 with OP or with its complement: the pixels
// each lets through are disjoint and together the second rectangle's coverage. Equal depths
// (z1 == z0, the same constant depth) are included, where ops that accept equality differ.
void compare_complements(targets::Target& t) {
  const auto pair = *rc::gen::element(
      std::pair{CompareOp::less, CompareOp::greater_or_equal}, std::pair{CompareOp::less_or_equal, CompareOp::greater},
      std::pair{CompareOp::equal, CompareOp::not_equal}, std::pair{CompareOp::never, CompareOp::always});
  const auto fmt = *rc::gen::element(scene::DepthFormat::d16, scene::DepthFormat::d24, scene::DepthFormat::d32f);
  const Rect base = *rect(), top = *rect();
  const double z0 = *rc::gen::inRange(1, 15) / 16.0;
  const double z1 = *rc::gen::arbitrary<bool>() ? z0 : *rc::gen::inRange(1, 15) / 16.0;
  auto img = [&](CompareOp op) {
    scene::Scene s = blank(kW, kH, fmt);
    draw_rect(s, base, {0, 0, 1, 1}, z0).state.depth = depth(CompareOp::always);
    draw_rect(s, top, {1, 0, 0, 1}, z1).state.depth = depth(op);
    record_case("depth-compare-complements", s);
    return render_case(t, s);
  };
  const image::Framebuffer a = img(pair.first), b = img(pair.second);
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      const bool in_top = cx > top.x0 && cx < top.x1 && cy > top.y0 && cy < top.y1;
      const bool pa = rgba8_at(a, x, y)[0] == 255, pb = rgba8_at(b, x, y)[0] == 255;
      RC_ASSERT(!(pa && pb));
      RC_ASSERT((pa || pb) == in_top);
    }
}

// A positive constant depth bias never brings a fragment nearer (primsrast.adoc §Depth Bias
// Computation: o = r * constant is added); with constant >= 2 the stored value moves.
void depth_bias_sign(targets::Target& t) {
  const auto fmt = *rc::gen::element(scene::DepthFormat::d16, scene::DepthFormat::d24);
  const double z = *rc::gen::inRange(2, 12) / 16.0;
  const float c = float(*rc::gen::inRange(2, 16));
  const Rect r = *rect();
  auto img = [&](float bias) {
    scene::Scene s = blank(kW, kH, fmt);
    scene::DepthState d = depth(CompareOp::always);
    if (bias != 0) d.bias = scene::DepthBias{bias, 0, 0};
    draw_rect(s, r, {1, 1, 1, 1}, z).state.depth = d;
    record_case("depth-bias-sign", s);
    return render_case(t, s);
  };
  const image::Framebuffer plain = img(0), biased = img(c);
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x)
      if (rgba8_at(plain, x, y)[0] == 255) RC_ASSERT(biased.depth[plain.index(x, y)] > plain.depth[plain.index(x, y)]);
}

// The reference stores UNORM depth as round(z (2^n - 1)).
void depth_unorm_rounds_to_nearest(targets::Target& t) {
  const auto fmt = *rc::gen::element(scene::DepthFormat::d16, scene::DepthFormat::d24);
  const int bits = fmt == scene::DepthFormat::d16 ? 16 : 24;
  const double maxv = double((1u << bits) - 1);
  // A float depth whose scaled value is at least 1/8 code away from a rounding tie.
  const float z = *rc::gen::suchThat(
      rc::gen::map(rc::gen::inRange(1, 1 << 20), [](int k) { return float(k) / float(1 << 20); }), [maxv](float v) {
        const double f = double(v) * maxv - std::floor(double(v) * maxv);
        return std::fabs(f - 0.5) > 0.125;
      });
  scene::Scene s = blank(kW, kH, fmt);
  draw_rect(s, Rect{0.25, 0.25, 8.25, 8.25}, {1, 1, 1, 1}, z).state.depth = depth(CompareOp::always);
  record_case("depth-unorm-round-to-nearest", s);
  const image::Framebuffer fb = render_case(t, s);
  RC_ASSERT(fb.depth[fb.index(2, 2)] == std::uint32_t(std::floor(double(z) * maxv + 0.5)));
}

scene::StencilFace face(scene::StencilOp pass, std::uint32_t ref = 0) {
  scene::StencilFace f;
  f.pass = pass;
  f.reference = ref;
  return f;
}

std::uint8_t stencil_at(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  return fb.stencil[fb.index(x, y)];
}

// keep leaves the clear value, replace writes the reference (through the write mask), invert
// twice restores, increment_and_wrap wraps 255 to 0, increment_and_clamp stays at 255
// (fragops.adoc §Stencil Test, VkStencilOp).
void stencil_laws(targets::Target& t) {
  const std::uint32_t clear = std::uint32_t(*rc::gen::inRange(0, 256));
  const std::uint32_t ref = std::uint32_t(*rc::gen::inRange(0, 256));
  const std::uint32_t mask = *rc::gen::element(0xffu, 0x0fu, 0xf0u, 0x5au);
  const Rect r = *rect();
  auto run = [&](std::vector<scene::StencilFace> faces, std::uint32_t clear_value) {
    scene::Scene s = blank(kW, kH, scene::DepthFormat::none, true);
    s.framebuffer.clear.stencil = clear_value;
    for (auto f : faces) {
      f.write_mask = f.pass == scene::StencilOp::replace ? mask : 0xffu;
      draw_rect(s, r, {1, 1, 1, 1}).state.stencil = scene::StencilState{f, f};
    }
    record_case("stencil-laws", s);
    return render_case(t, s);
  };
  std::uint32_t px = 0, py = 0;
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x)
      if (x + 0.5 > r.x0 && x + 0.5 < r.x1 && y + 0.5 > r.y0 && y + 0.5 < r.y1) px = x, py = y;
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::keep)}, clear), px, py) == clear);
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::replace, ref)}, clear), px, py) == ((clear & ~mask) | (ref & mask)));
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::invert), face(scene::StencilOp::invert)}, clear), px, py) == clear);
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::increment_and_wrap)}, 255), px, py) == 0);
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::decrement_and_wrap)}, 0), px, py) == 255);
  RC_ASSERT(stencil_at(run({face(scene::StencilOp::increment_and_clamp)}, 255), px, py) == 255);
}

scene::Blend blend(BlendFactor src, BlendFactor dst, BlendOp op = BlendOp::add) {
  scene::Blend b;
  b.color = {src, dst, op};
  b.alpha = b.color;
  return b;
}

// one/zero replaces, zero/one keeps, src_alpha over with alpha 1 is the source, min and max
// commute (framebuffer.adoc §Blend Factors, §Blend Operations), on colours of exact 8-bit codes,
// each law in its own 3 x 3 pixel square of one scene (draws in one square never reach
// another). The image is judged by the envelope under the target's profile: on the reference
// (exact blending, round to nearest) that is each law's exact code, so min and max drawn in
// either order agree; on a spec device the blend precision and the UNORM conversion's either
// neighbour (blend_lsb_error, fundamentals.adoc §Conversion from Floating-Point to Normalized
// Fixed-Point) leave a few LSB. A case that is permitted but not the exact codes is tagged.
void blend_laws(targets::Target& t) {
  const scene::Vec4 dst = code_color(), src = code_color(), other = code_color();
  struct Law {
    std::vector<std::pair<scene::Vec4, scene::Blend>> draws;
    scene::Vec4 expected;
  };
  std::vector<Law> laws = {{{{src, blend(BlendFactor::one, BlendFactor::zero)}}, src},
                           {{{src, blend(BlendFactor::zero, BlendFactor::one)}}, dst},
                           {{{src, blend(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha)}}, src}};
  for (BlendOp op : {BlendOp::min, BlendOp::max}) {
    scene::Vec4 m;
    for (std::size_t c = 0; c < 4; ++c)
      m[c] = op == BlendOp::min ? std::min(src[c], other[c]) : std::max(src[c], other[c]);
    laws.push_back(
        {{{src, blend(BlendFactor::one, BlendFactor::zero)}, {other, blend(BlendFactor::one, BlendFactor::one, op)}},
         m});
    laws.push_back(
        {{{other, blend(BlendFactor::one, BlendFactor::zero)}, {src, blend(BlendFactor::one, BlendFactor::one, op)}},
         m});
  }
  scene::Scene s = blank(4 * std::uint32_t(laws.size()), 4);
  s.framebuffer.clear.color = dst;
  for (std::size_t i = 0; i < laws.size(); ++i)
    for (const auto& [c, b] : laws[i].draws)
      draw_rect(s, Rect{4.0 * i + 0.25, 0.25, 4.0 * i + 3.25, 3.25}, c).state.blend = b;
  record_case("blend-laws", s);
  const image::Framebuffer fb = render_case(t, s);
  assert_permitted(t, s, fb, "blend laws (squares: one/zero, zero/one, src_alpha, min, min, max, max)");
  bool exact = true;
  for (std::size_t i = 0; i < laws.size(); ++i) {
    const auto px = rgba8_at(fb, 4 * std::uint32_t(i) + 1, 1);
    for (std::size_t c = 0; c < 4; ++c) exact = exact && px[c] == int(std::lround(laws[i].expected[c] * 255));
  }
  if (!exact) RC_TAG("permitted, not the exact code");
}

// The reference converts colour to UNORM8 by round to nearest (Vulkan allows either neighbour).
void unorm_rounds_to_nearest(targets::Target& t) {
  const float c = *rc::gen::suchThat(
      rc::gen::map(rc::gen::inRange(0, 1 << 16), [](int k) { return float(k) / 65536.0f; }), [](float v) {
        const double f = double(v) * 255 - std::floor(double(v) * 255);
        return std::fabs(f - 0.5) > 0.01;
      });
  scene::Scene s = blank(kW, kH);
  draw_rect(s, Rect{0.25, 0.25, 8.25, 8.25}, {c, c, c, 1});
  record_case("color-unorm-round-to-nearest", s);
  RC_ASSERT(rgba8_at(render_case(t, s), 3, 3)[0] == int(std::floor(double(c) * 255 + 0.5)));
}

// Alpha test (GL semantics) with a flat alpha equal to the reference: the ops that accept
// equality pass, the strict ones do not.
void alpha_test_at_equality(targets::Target& t) {
  const float a = float(*rc::gen::inRange(1, 256)) / 256.0f;
  const CompareOp op = *rc::gen::element(CompareOp::greater_or_equal, CompareOp::less_or_equal, CompareOp::equal,
                                         CompareOp::greater, CompareOp::less, CompareOp::not_equal);
  scene::Scene s = blank(kW, kH);
  scene::Draw& d = draw_rect(s, Rect{0.25, 0.25, 8.25, 8.25}, {1, 1, 1, a});
  d.state.interpolation = scene::Interpolation::flat;
  d.state.alpha_test = scene::AlphaTest{op, a};
  record_case("alpha-test-at-equality", s);
  const bool pass = op == CompareOp::greater_or_equal || op == CompareOp::less_or_equal || op == CompareOp::equal;
  RC_ASSERT((rgba8_at(render_case(t, s), 3, 3)[0] == 255) == pass);
}

}  // namespace

std::vector<Property> fragment_properties() {
  return {
      {"depth-order-independence",
       "fragops.adoc §Depth Comparison: with less and well-separated depths the nearest fragment wins "
       "whatever the draw order",
       Requirement::spec, depth_order_independence},
      {"depth-compare-complements",
       "VkCompareOp (samplers.adoc): less/greater_or_equal, less_or_equal/greater, equal/not_equal, "
       "never/always are complements; invariance.adoc: the same depth is computed twice alike",
       Requirement::spec, compare_complements},
      {"depth-bias-sign", "primsrast.adoc §Depth Bias Computation: o = r * constantFactor is added to z",
       Requirement::spec, depth_bias_sign},
      {"depth-unorm-round-to-nearest",
       "reference: UNORM depth k = round(z (2^n - 1)) (fragment_ops.hpp); Vulkan allows either "
       "neighbour (docs/spec-rules.md §7)",
       Requirement::reference_only, depth_unorm_rounds_to_nearest},
      {"stencil-laws", "fragops.adoc §Stencil Test, VkStencilOp: keep, replace with write mask, invert, wrap, clamp",
       Requirement::spec, stencil_laws},
      {"blend-laws", "framebuffer.adoc §Blend Factors, §Blend Operations", Requirement::spec, blend_laws},
      {"color-unorm-round-to-nearest",
       "reference: rgba8 k = round(255 c) (fragment_ops.hpp); Vulkan allows either neighbour "
       "(fundamentals.adoc §Conversion From Floating-Point to Normalized Fixed-Point)",
       Requirement::reference_only, unorm_rounds_to_nearest},
      {"alpha-test-at-equality",
       "GL alpha test semantics (glAlphaFunc), emulated by discard; flat outputs are the provoking "
       "vertex's value (shaders.adoc §Interpolation Decorations)",
       Requirement::spec, alpha_test_at_equality},
  };
}

}  // namespace rasterproof::properties
