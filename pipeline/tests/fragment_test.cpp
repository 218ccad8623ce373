// Fragment operations: the seed's z-buffer walk-through, depth formats, compare ops, bias,
// stencil, alpha test, blending, write masks, with hand-derived expectations.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "pipeline/fragment_ops.hpp"
#include "pipeline/interpolate.hpp"
#include "pipeline/tests/test_util.hpp"
#include "scene/enums.hpp"

namespace rasterproof::pipeline {
namespace {

using scene::BlendFactor;
using scene::BlendOp;
using scene::CompareOp;
using scene::StencilOp;
using scene::Topology;
using namespace test;

// Every compare op, in the order of the expectation tables below.
constexpr CompareOp kCompareOps[8] = {CompareOp::never,
                                      CompareOp::less,
                                      CompareOp::equal,
                                      CompareOp::less_or_equal,
                                      CompareOp::greater,
                                      CompareOp::not_equal,
                                      CompareOp::greater_or_equal,
                                      CompareOp::always};

// A triangle covering the whole viewport at constant depth z (w = 1).
scene::Draw& fullscreen(scene::Scene& s, float z, scene::Vec4 color) {
  return add_draw(s, Topology::triangle_list, {{-1, -1, z, 1}, {3, -1, z, 1}, {-1, 3, z, 1}}, {color, color, color});
}

scene::DepthState depth_state(CompareOp op = CompareOp::less, bool write = true) {
  scene::DepthState d;
  d.test = true;
  d.write = write;
  d.compare = op;
  return d;
}

TEST(Depth, SeedZBufferWalkthroughNearerZWinsPerPixel) {
  // Seed 000: "At the start, I enter infinite in a buffer ... when I am about to write a pixel,
  // I look if the z value of what I am drawing is smaller than the current value". d32f cleared
  // to +inf. A: triangle (0,0) (8,0) (0,8) at z = 1/4 (red): pixels with x + y < 7.
  // B: (0,0) (16,0) (0,16), z = 0 at x = 0 rising to 1 at x = 16 (blue): covers all 8x8, with
  // z_B = (x + .5) / 16 at pixel centres. B wins where z_B < 1/4, i.e. x <= 3, or outside A.
  scene::Scene s = make_scene(8, 8, scene::DepthFormat::d32f);
  s.framebuffer.clear.depth = INFINITY;
  const scene::Vec4 red{1, 0, 0, 1}, blue{0, 0, 1, 1};
  scene::Draw a;
  a.vertices.position = {at(s, 0, 0, 0.25), at(s, 8, 0, 0.25), at(s, 0, 8, 0.25)};
  a.vertices.color = {red, red, red};
  a.state.depth = depth_state();
  scene::Draw b;
  b.vertices.position = {at(s, 0, 0, 0), at(s, 16, 0, 1), at(s, 0, 16, 0)};
  b.vertices.color = {blue, blue, blue};
  b.state.depth = depth_state();
  // A alone: uncovered pixels keep infinity.
  s.draws = {a};
  const image::Framebuffer only_a = render_scene(s);
  EXPECT_EQ(only_a.depth_value(7, 7), INFINITY);
  EXPECT_EQ(only_a.depth_value(0, 0), 0.25);
  for (int order = 0; order < 2; ++order) {
    s.draws = order == 0 ? std::vector<scene::Draw>{a, b} : std::vector<scene::Draw>{b, a};
    const image::Framebuffer fb = render_scene(s);
    for (std::uint32_t y = 0; y < 8; ++y)
      for (std::uint32_t x = 0; x < 8; ++x) {
        const bool in_a = x + y < 7;
        const double zb = (x + 0.5) / 16;
        const bool a_wins = in_a && 0.25 < zb;
        EXPECT_EQ(rgba8(fb, x, y), a_wins ? (std::array<int, 4>{255, 0, 0, 255}) : (std::array<int, 4>{0, 0, 255, 255}))
            << x << "," << y << " order " << order;
        EXPECT_EQ(fb.depth_value(x, y), a_wins ? 0.25 : zb) << x << "," << y;
      }
  }
}

TEST(Depth, UnormQuantisationRoundsToNearest) {
  // d24: k = floor(z (2^24 - 1) + 1/2). z = (k + 1/4) / (2^24 - 1) -> k; (k + 3/4) / ... -> k + 1.
  // k = 2^20 keeps z near 1/16, where a float's ulp (2^-28) is 1/16 of an LSB.
  const double m24 = 16777215.0, m16 = 65535.0;
  struct Case {
    scene::DepthFormat f;
    double z;
    std::uint32_t k;
  };
  const Case cases[] = {
      {scene::DepthFormat::d24, (1048576 + 0.25) / m24, 1048576},
      {scene::DepthFormat::d24, (1048576 + 0.75) / m24, 1048577},
      {scene::DepthFormat::d16, (4096 + 0.25) / m16, 4096},
      {scene::DepthFormat::d16, (4096 + 0.75) / m16, 4097},
      {scene::DepthFormat::d16, 1.0, 65535},
      {scene::DepthFormat::d24, 0.0, 0},
      {scene::DepthFormat::d24, 0.5, 8388608},  // 8388607.5 exactly: the tie rounds up
  };
  for (const Case& c : cases) {
    scene::Scene s = make_scene(4, 4, c.f);
    fullscreen(s, float(c.z), {1, 1, 1, 1}).state.depth = depth_state(CompareOp::always);
    EXPECT_EQ(render_scene(s).depth[5], c.k) << c.z;
  }
  // d32f stores the nearest float of z_f.
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d32f);
  fullscreen(s, 0.3f, {1, 1, 1, 1}).state.depth = depth_state(CompareOp::always);
  EXPECT_EQ(std::bit_cast<float>(render_scene(s).depth[5]), 0.3f);
  // The viewport depth range maps z_d = .5 to .25 + .5 * .5 = .5 exactly.
  s.viewport = scene::Viewport{0, 0, 4, 4, 0.25f, 0.75f};
  s.draws[0].vertices.position = {{-1, -1, 0.5f, 1}, {3, -1, 0.5f, 1}, {-1, 3, 0.5f, 1}};
  EXPECT_EQ(std::bit_cast<float>(render_scene(s).depth[5]), 0.5f);
}

TEST(Depth, D24TruncateFault) {
  // z = .5: 8388607.5 rounds to 8388608; truncation gives 8388607.
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
  fullscreen(s, 0.5f, {1, 1, 1, 1}).state.depth = depth_state(CompareOp::always);
  EXPECT_EQ(render_scene(s).depth[0], 8388608u);
  EXPECT_EQ(render_scene(s, with_fault(Fault::d24_truncate)).depth[0], 8388607u);
  // d16 is not affected by the d24 fault.
  scene::Scene s16 = make_scene(4, 4, scene::DepthFormat::d16);
  s16.draws = s.draws;
  EXPECT_EQ(render_scene(s16, with_fault(Fault::d24_truncate)).depth[0], 32768u);
}

TEST(Depth, AllCompareOps) {
  // compare(op, a, b) is "a OP b" (Vulkan: reference z_f OP test z_a).
  const auto& ops = kCompareOps;
  const bool lt[8] = {false, true, false, true, false, true, false, true};  // 1 vs 2
  const bool eq[8] = {false, false, true, true, false, false, true, true};  // 2 vs 2
  const bool gt[8] = {false, false, false, false, true, true, true, true};  // 3 vs 2
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(compare(ops[i], 1, 2), lt[i]) << i;
    EXPECT_EQ(compare(ops[i], 2, 2), eq[i]) << i;
    EXPECT_EQ(compare(ops[i], 3, 2), gt[i]) << i;
    EXPECT_EQ(compare(ops[i], std::nan(""), 2), ops[i] == CompareOp::not_equal || ops[i] == CompareOp::always);
  }
  // End to end on d16: first draw at z = .5 (red, always), second (green) at z = .25 / .5 / .75.
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 3; ++j) {
      const float z2[3] = {0.25f, 0.5f, 0.75f};
      scene::Scene s = make_scene(4, 4, scene::DepthFormat::d16);
      fullscreen(s, 0.5f, {1, 0, 0, 1}).state.depth = depth_state(CompareOp::always);
      fullscreen(s, z2[j], {0, 1, 0, 1}).state.depth = depth_state(ops[i]);
      const bool expect_green = j == 0 ? lt[i] : j == 1 ? eq[i] : gt[i];
      const image::Framebuffer fb = render_scene(s);
      EXPECT_EQ(rgba8(fb, 1, 1)[1], expect_green ? 255 : 0) << i << " " << j;
      EXPECT_EQ(fb.depth[0], expect_green ? to_unorm(z2[j], 16, 0.5) : 32768u);
    }
}

TEST(Depth, LequalAsLessFaultAndWriteMask) {
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
  fullscreen(s, 0.5f, {1, 0, 0, 1}).state.depth = depth_state(CompareOp::always);
  fullscreen(s, 0.5f, {0, 1, 0, 1}).state.depth = depth_state(CompareOp::less_or_equal);
  EXPECT_EQ(rgba8(render_scene(s), 0, 0), (std::array<int, 4>{0, 255, 0, 255}));
  EXPECT_EQ(rgba8(render_scene(s, with_fault(Fault::depth_lequal_as_less)), 0, 0),
            (std::array<int, 4>{255, 0, 0, 255}));
  // Write off: the test still runs, the buffer keeps the first draw's value.
  s.draws[1].state.depth = depth_state(CompareOp::always, false);
  s.draws[1].vertices.position = {{-1, -1, 0.25f, 1}, {3, -1, 0.25f, 1}, {-1, 3, 0.25f, 1}};
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(fb.depth[0], 8388608u);
  EXPECT_EQ(rgba8(fb, 0, 0)[1], 255);
  // Test off: no writes at all (Vulkan), every fragment passes.
  s.draws[1].state.depth->test = false;
  s.draws[1].state.depth->write = true;
  EXPECT_EQ(render_scene(s).depth[0], 8388608u);
}

TEST(Depth, ConstantAndSlopeBiasWithClampAndSign) {
  // d24 at z = 1/4: 0.25 (2^24 - 1) = 4194303.75 -> 4194304. Constant bias 4: r = 2^-24, o = 4 r:
  // 4194303.75 + 4 (1 - 2^-24) = 4194307.74999976 -> 4194308. Fault depth-bias-sign:
  // 4194299.75... -> 4194300.
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
  scene::Draw& d = fullscreen(s, 0.25f, {1, 1, 1, 1});
  d.state.depth = depth_state(CompareOp::always);
  d.state.depth->bias = scene::DepthBias{4, 0, 0};
  EXPECT_EQ(render_scene(s).depth[0], 4194308u);
  EXPECT_EQ(render_scene(s, with_fault(Fault::depth_bias_sign)).depth[0], 4194300u);
  // Clamp 2^-24 (> 0): o = min(4 r, r) = r -> 4194304.75 -> 4194305.
  s.draws[0].state.depth->bias->clamp = float(std::ldexp(1.0, -24));
  EXPECT_EQ(render_scene(s).depth[0], 4194305u);
  // Slope: z = x / 64 in window units over (0,0) (64,0) (0,64) of a 4x4 window: dz/dx = 1/64,
  // dz/dy = 0, m = 1/64. Slope factor 1 adds 1/64: pixel (0,0) z = .5/64 + 1/64 = 1.5/64.
  scene::Scene t = make_scene(4, 4, scene::DepthFormat::d32f);
  scene::Draw& e = add_draw(t, Topology::triangle_list, {at(t, 0, 0, 0), at(t, 64, 0, 1), at(t, 0, 64, 0)});
  e.state.depth = depth_state(CompareOp::always);
  e.state.depth->bias = scene::DepthBias{0, 1, 0};
  EXPECT_EQ(render_scene(t).depth_value(0, 0), float(1.5 / 64));
  EXPECT_EQ(render_scene(t).depth_value(2, 1), float(3.5 / 64));
  // d32f constant bias: r = 2^(e - 23), e = exponent of the largest |z| = 1 (at (64,0)): 2^-23.
  EXPECT_DOUBLE_EQ(minimum_resolvable_difference(scene::DepthFormat::d32f, 1.0), std::ldexp(1.0, -23));
  EXPECT_DOUBLE_EQ(minimum_resolvable_difference(scene::DepthFormat::d32f, 0.75), std::ldexp(1.0, -24));
  EXPECT_DOUBLE_EQ(minimum_resolvable_difference(scene::DepthFormat::d16, 0.75), std::ldexp(1.0, -16));
  EXPECT_DOUBLE_EQ(depth_bias({1, 0, -0.5f}, 0, -1), -0.5);  // negative clamp: max(o, clamp)
}

TEST(Depth, DepthClampClampsToTheViewportRange) {
  // z_c = 2 > w: clipped normally; with depth clamp it is drawn at max_depth = .75.
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d32f);
  s.viewport = scene::Viewport{0, 0, 4, 4, 0.25f, 0.75f};
  scene::Draw& d = fullscreen(s, 2.0f, {1, 1, 1, 1});
  d.state.depth = depth_state(CompareOp::always);
  EXPECT_EQ(count_lit(render_scene(s)), 0);
  s.draws[0].state.depth->clamp = true;
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(count_lit(fb), 16);
  EXPECT_EQ(fb.depth_value(0, 0), 0.75);
}

TEST(Stencil, OpsOnTheEightBitPlane) {
  EXPECT_EQ(stencil_op(StencilOp::keep, 7, 3), 7);
  EXPECT_EQ(stencil_op(StencilOp::zero, 7, 3), 0);
  EXPECT_EQ(stencil_op(StencilOp::replace, 7, 3), 3);
  EXPECT_EQ(stencil_op(StencilOp::increment_and_clamp, 255, 3), 255);
  EXPECT_EQ(stencil_op(StencilOp::increment_and_clamp, 7, 3), 8);
  EXPECT_EQ(stencil_op(StencilOp::decrement_and_clamp, 0, 3), 0);
  EXPECT_EQ(stencil_op(StencilOp::decrement_and_clamp, 7, 3), 6);
  EXPECT_EQ(stencil_op(StencilOp::invert, 0x0f, 3), 0xf0);
  EXPECT_EQ(stencil_op(StencilOp::increment_and_wrap, 255, 3), 0);
  EXPECT_EQ(stencil_op(StencilOp::decrement_and_wrap, 0, 3), 255);
  EXPECT_EQ(stencil_write(0xaa, 0x55, 0x0f), 0xa5);
}

scene::StencilFace face(StencilOp fail, StencilOp pass, StencilOp dfail, CompareOp cmp, std::uint32_t ref,
                        std::uint32_t cmask = 0xff, std::uint32_t wmask = 0xff) {
  scene::StencilFace f;
  f.fail = fail, f.pass = pass, f.depth_fail = dfail, f.compare = cmp;
  f.reference = ref, f.compare_mask = cmask, f.write_mask = wmask;
  return f;
}

TEST(Stencil, FrontBackFailPassDepthFailAndMasks) {
  scene::Scene s = make_scene(4, 4, scene::DepthFormat::d16, true);
  s.framebuffer.clear.stencil = 255;
  // Front-facing full-screen triangle? fullscreen() is (-1,-1) (3,-1) (-1,3) in clip space:
  // window (0,0) (8,0) (0,8): 2a = -64 < 0, clockwise: back-facing for front_face ccw.
  scene::Draw& d = fullscreen(s, 0.5f, {1, 1, 1, 1});
  d.state.stencil =
      scene::StencilState{face(StencilOp::keep, StencilOp::replace, StencilOp::keep, CompareOp::always, 3),
                          face(StencilOp::keep, StencilOp::increment_and_wrap, StencilOp::keep, CompareOp::always, 7)};
  // Back state, pass: 255 + 1 wraps to 0; fault stencil-wrap-as-clamp saturates at 255.
  EXPECT_EQ(render_scene(s).stencil[0], 0);
  EXPECT_EQ(render_scene(s, with_fault(Fault::stencil_wrap_as_clamp)).stencil[0], 255);
  // front_face cw makes it front-facing: replace with 3.
  s.draws[0].state.front_face = scene::FrontFace::cw;
  EXPECT_EQ(render_scene(s).stencil[0], 3);
  // Compare fails (ref 3 & 0x0f = 3) < (255 & 0x0f = 15)? less: 3 < 15 passes; greater fails ->
  // fail op invert: ~255 = 0, through write mask 0xf0: (255 & 0x0f) | (0 & 0xf0) = 0x0f.
  s.draws[0].state.stencil->front =
      face(StencilOp::invert, StencilOp::zero, StencilOp::zero, CompareOp::greater, 3, 0x0f, 0xf0);
  image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(fb.stencil[0], 0x0f);
  EXPECT_EQ(count_lit(fb), 0);  // failed stencil discards
  // Depth fail: depth test never -> depth_fail op (decrement_and_clamp: 254), nothing drawn.
  s.draws[0].state.stencil->front =
      face(StencilOp::zero, StencilOp::zero, StencilOp::decrement_and_clamp, CompareOp::always, 0);
  s.draws[0].state.depth = depth_state(CompareOp::never);
  fb = render_scene(s);
  EXPECT_EQ(fb.stencil[0], 254);
  EXPECT_EQ(count_lit(fb), 0);
}

TEST(AlphaTest, AllOpsAndStrictFault) {
  // Fragment alpha .5 against reference .5 (and .25 / .75 by moving the reference).
  const auto& ops = kCompareOps;
  const bool alpha_lt_ref[8] = {false, true, false, true, false, true, false, true};  // ref .75
  const bool alpha_eq_ref[8] = {false, false, true, true, false, false, true, true};  // ref .5
  const bool alpha_gt_ref[8] = {false, false, false, false, true, true, true, true};  // ref .25
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 3; ++j) {
      const float refs[3] = {0.75f, 0.5f, 0.25f};
      scene::Scene s = make_scene(4, 4);
      fullscreen(s, 0.5f, {1, 1, 1, 0.5f}).state.alpha_test = scene::AlphaTest{ops[i], refs[j]};
      const bool pass = j == 0 ? alpha_lt_ref[i] : j == 1 ? alpha_eq_ref[i] : alpha_gt_ref[i];
      EXPECT_EQ(count_lit(render_scene(s)), pass ? 16 : 0) << i << " " << j;
    }
  scene::Scene s = make_scene(4, 4);
  fullscreen(s, 0.5f, {1, 1, 1, 0.5f}).state.alpha_test = scene::AlphaTest{CompareOp::greater_or_equal, 0.5f};
  EXPECT_EQ(count_lit(render_scene(s)), 16);
  EXPECT_EQ(count_lit(render_scene(s, with_fault(Fault::alpha_test_strict))), 0);
}

TEST(Blend, EveryFactor) {
  const double s[4] = {0.25, 0.5, 0.75, 0.4}, d[4] = {0.1, 0.2, 0.3, 0.6}, k[4] = {0.9, 0.8, 0.7, 0.35};
  struct Case {
    BlendFactor f;
    double rgb0, alpha;  // factor for channel 0 and for alpha
  };
  const Case cases[] = {
      {BlendFactor::zero, 0, 0},
      {BlendFactor::one, 1, 1},
      {BlendFactor::src_color, 0.25, 0.4},
      {BlendFactor::one_minus_src_color, 0.75, 0.6},
      {BlendFactor::dst_color, 0.1, 0.6},
      {BlendFactor::one_minus_dst_color, 0.9, 0.4},
      {BlendFactor::src_alpha, 0.4, 0.4},
      {BlendFactor::one_minus_src_alpha, 0.6, 0.6},
      {BlendFactor::dst_alpha, 0.6, 0.6},
      {BlendFactor::one_minus_dst_alpha, 0.4, 0.4},
      {BlendFactor::constant_color, 0.9, 0.35},
      {BlendFactor::one_minus_constant_color, 0.1, 0.65},
      {BlendFactor::constant_alpha, 0.35, 0.35},
      {BlendFactor::one_minus_constant_alpha, 0.65, 0.65},
      {BlendFactor::src_alpha_saturate, 0.4, 1},  // min(.4, 1 - .6) = .4; alpha: 1
  };
  ASSERT_EQ(std::size(cases), scene::enum_count<BlendFactor>());
  for (const Case& c : cases) {
    EXPECT_NEAR(blend_factor(c.f, 0, s, d, k), c.rgb0, 1e-15) << scene::to_string(c.f);
    EXPECT_NEAR(blend_factor(c.f, 3, s, d, k), c.alpha, 1e-15) << scene::to_string(c.f);
  }
  const double s2[4] = {0.5, 0, 0, 0.8}, d2[4] = {0, 0, 0, 0.5};
  EXPECT_DOUBLE_EQ(blend_factor(BlendFactor::src_alpha_saturate, 1, s2, d2, k), 0.5);
}

TEST(Blend, EveryOpAndMinMaxIgnoreFactors) {
  EXPECT_DOUBLE_EQ(blend_op(BlendOp::add, 0.5, 0.5, 0.25, 1), 0.5);
  EXPECT_DOUBLE_EQ(blend_op(BlendOp::subtract, 0.5, 1, 0.25, 1), 0.25);
  EXPECT_DOUBLE_EQ(blend_op(BlendOp::reverse_subtract, 0.5, 1, 0.25, 1), -0.25);
  EXPECT_DOUBLE_EQ(blend_op(BlendOp::min, 0.5, 0, 0.25, 0), 0.25);
  EXPECT_DOUBLE_EQ(blend_op(BlendOp::max, 0.5, 0, 0.25, 0), 0.5);
  // End to end, rgba8: src (1, .5, 0, .5) onto a cleared (0, 0, 1, 1).
  struct Case {
    BlendOp op;
    std::array<int, 4> expect;
  };
  // Factors src = src_alpha, dst = one_minus_src_alpha for colour, one/zero... for alpha use
  // src one, dst one (alpha .5 + 1 = 1.5 -> clamped 255, except where the op says otherwise).
  const Case cases[] = {
      {BlendOp::add, {128, 64, 128, 255}},            // r .5, g .25 (63.75 -> 64), b .5
      {BlendOp::subtract, {128, 64, 0, 0}},           // b: 0 - .5 -> 0; a: .5 - 1 -> 0
      {BlendOp::reverse_subtract, {0, 0, 128, 128}},  // r: 0 - .5 -> 0; b: .5 - 0; a: 1 - .5
      {BlendOp::min, {0, 0, 0, 128}},                 // min(src, dst) per channel
      {BlendOp::max, {255, 128, 255, 255}},           // max(src, dst): g .5 -> 127.5 -> 128
  };
  for (const Case& c : cases) {
    scene::Scene s = make_scene(4, 4);
    s.framebuffer.clear.color = {0, 0, 1, 1};
    fullscreen(s, 0.5f, {1, 0.5f, 0, 0.5f}).state.blend =
        scene::Blend{{BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha, c.op},
                     {BlendFactor::one, BlendFactor::one, c.op},
                     {0, 0, 0, 0}};
    EXPECT_EQ(rgba8(render_scene(s), 2, 2), c.expect) << scene::to_string(c.op);
  }
}

TEST(Blend, ConstantColorSaturateWriteMaskAndFloatTarget) {
  scene::Scene s = make_scene(4, 4);
  s.framebuffer.clear.color = {0.2f, 0.2f, 0.2f, 0.2f};
  // constant_color (.5, .25, 1, .75) times src (1,1,1,1) + zero: (128, 64, 255, 191).
  fullscreen(s, 0.5f, {1, 1, 1, 1}).state.blend =
      scene::Blend{{BlendFactor::constant_color, BlendFactor::zero, BlendOp::add},
                   {BlendFactor::constant_color, BlendFactor::zero, BlendOp::add},
                   {0.5f, 0.25f, 1, 0.75f}};
  EXPECT_EQ(rgba8(render_scene(s), 0, 0), (std::array<int, 4>{128, 64, 255, 191}));
  // src_alpha_saturate: f = min(A_s = .8, 1 - A_d = 1 - 51/255 = .8) = .8: r = 1 * .8 = 204; a 1 * 1.
  s.draws[0].vertices.color.assign(3, {1, 1, 1, 0.8f});
  s.draws[0].state.blend = scene::Blend{{BlendFactor::src_alpha_saturate, BlendFactor::zero, BlendOp::add},
                                        {BlendFactor::src_alpha_saturate, BlendFactor::zero, BlendOp::add},
                                        {0, 0, 0, 0}};
  EXPECT_EQ(rgba8(render_scene(s), 0, 0), (std::array<int, 4>{204, 204, 204, 204}));
  // Write mask: only g and a written (clear .2 -> 51 elsewhere).
  s.draws[0].state.blend.reset();
  s.draws[0].state.write_mask = scene::ColorWriteMask{false, true, false, true};
  EXPECT_EQ(rgba8(render_scene(s), 0, 0), (std::array<int, 4>{51, 255, 51, 204}));
  // rgba32f: no clamping: one + one of 1.5 onto .25 = 1.75.
  scene::Scene f = make_scene(4, 4);
  f.framebuffer.color = scene::ColorFormat::rgba32f;
  f.framebuffer.clear.color = {0.25f, 0.25f, 0.25f, 0.25f};
  fullscreen(f, 0.5f, {1.5f, -1, 2, 1}).state.blend = scene::Blend{{BlendFactor::one, BlendFactor::one, BlendOp::add},
                                                                   {BlendFactor::one, BlendFactor::one, BlendOp::add},
                                                                   {0, 0, 0, 0}};
  const image::Framebuffer fb = render_scene(f);
  EXPECT_EQ(fb.color32f[0], 1.75f);
  EXPECT_EQ(fb.color32f[1], -0.75f);
  EXPECT_EQ(fb.color32f[2], 2.25f);
}

TEST(Blend, FactorsSwappedAndUnormTruncateFaults) {
  // src (1,0,0,.25) over (0,0,1,1) with src_alpha / one_minus_src_alpha:
  // r = .25 -> 63.75 -> 64, b = .75 -> 191.25 -> 191. Swapped: r .75 -> 191, b .25 -> 64.
  scene::Scene s = make_scene(4, 4);
  s.framebuffer.clear.color = {0, 0, 1, 1};
  fullscreen(s, 0.5f, {1, 0, 0, 0.25f}).state.blend =
      scene::Blend{{BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha, BlendOp::add},
                   {BlendFactor::one, BlendFactor::zero, BlendOp::add},
                   {0, 0, 0, 0}};
  EXPECT_EQ(rgba8(render_scene(s), 1, 1), (std::array<int, 4>{64, 0, 191, 64}));
  // Swapped alpha: src zero, dst one: alpha = clear 1 -> 255.
  EXPECT_EQ(rgba8(render_scene(s, with_fault(Fault::blend_factors_swapped)), 1, 1),
            (std::array<int, 4>{191, 0, 64, 255}));
  // unorm-truncate: 63.75 -> 63, 191.25 -> 191, alpha .25 -> 63.
  EXPECT_EQ(rgba8(render_scene(s, with_fault(Fault::unorm_truncate)), 1, 1), (std::array<int, 4>{63, 0, 191, 63}));
  // Conversion: to_unorm rounds to nearest (ties up) after clamping; NaN -> 0.
  EXPECT_EQ(to_unorm(0.5, 8, 0.5), 128u);
  EXPECT_EQ(to_unorm(127.49 / 255, 8, 0.5), 127u);
  EXPECT_EQ(to_unorm(-3, 8, 0.5), 0u);
  EXPECT_EQ(to_unorm(7, 8, 0.5), 255u);
  EXPECT_EQ(to_unorm(std::nan(""), 8, 0.5), 0u);
  EXPECT_EQ(to_unorm(0.5, 8, 0), 127u);
  for (double v : {0.0, 0.1, 0.5, 0.7, 1.0, 1.0 / 3})
    EXPECT_EQ(to_unorm(v, 16, 0.5), image::float_to_unorm(v, 16)) << v;
}

}  // namespace
}  // namespace rasterproof::pipeline
