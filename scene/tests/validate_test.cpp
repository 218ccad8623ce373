// Every class of malformed scene is rejected with the JSON path and what was expected; nothing
// crashes or hangs, whatever the bytes.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "scene/json.hpp"

using namespace rasterproof::scene;

namespace {

struct Case {
  const char* what;
  std::string text;
  std::string path;     // expected JSON Pointer of the first error
  std::string message;  // expected substring of its message
};

// A valid base scene with holes to fill.
std::string scene_with(const std::string& framebuffer, const std::string& draws, const std::string& extra = "") {
  return R"({"rasterproof": 1, "framebuffer": )" + framebuffer + extra + R"(, "draws": )" + draws + "}";
}
const std::string kFb = R"({"width": 16, "height": 16})";
const std::string kTri = R"([[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]])";
std::string one_draw(const std::string& body) { return "[{" + body + "}]"; }

// An object draw with normals and uv, and a texture and two samplers for a displacement map.
const std::string kDispTri = R"("space": "object", "vertices": {"position": [[-1,-1,0],[1,-1,0],[0,1,0]], )"
                             R"("normal": [[0,0,1],[0,0,1],[0,0,1]], "uv": [[0,0],[1,0],[0,1]]})";
const std::string kDispRes = R"(, "textures": {"h": {"width": 2, "height": 2, "generate": {"checker": {}}}}, )"
                             R"("samplers": {"n": {}, "m": {"mip": "nearest"}})";

// A Phong-lit object draw with normals, tangents and uv, and a texture and samplers for a bump map.
const std::string kBumpVerts = R"("space": "object", "vertices": {"position": [[-1,-1,0],[1,-1,0],[0,1,0]], )"
                               R"("normal": [[0,0,1],[0,0,1],[0,0,1]], "uv": [[0,0],[1,0],[0,1]], )"
                               R"("tangent": [[1,0,0],[1,0,0],[1,0,0]]})";
const std::string kBumpTri = kBumpVerts + R"(, "shading": {"model": "phong"})";
const std::string kBump = R"(, "bump": {"texture": "h", "sampler": "n", "scale": 2})";

// A scene with one pass "a" (8x8) and a texture of its output.
std::string pass_scene(const std::string& pass_draws, const std::string& texture, const std::string& draws,
                       const std::string& more_passes = "") {
  return R"({"rasterproof": 1, "framebuffer": {"width": 16, "height": 16}, "samplers": {"n": {}}, "textures": {"p": )" +
         texture + R"(}, "passes": [{"name": "a", "framebuffer": {"width": 8, "height": 8}, "draws": )" + pass_draws +
         "}" + more_passes + R"(], "draws": )" + draws + "}";
}
const std::string kPassTex = R"({"pass": "a"})";
const std::string kTexturedTri = R"([{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]], )"
                                 R"("uv": [[0,0],[1,0],[0,1]]}, "texture": {"texture": "p", "sampler": "n"}}])";
const std::string kPlainTri = R"([{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]]}}])";

// A scene with a depth pass "a" (8x8, d24), its depth as texture "p" (unless given), a data
// texture "d", and one Phong-lit object draw with the shadow map `shadow`.
const std::string kDepthTex = R"({"pass": "a", "aspect": "depth", "format": "rgba32f"})";
std::string shadow_scene(const std::string& shadow, const std::string& texture = kDepthTex,
                         const std::string& lights = R"([{"type": "directional"}])", const std::string& model = "phong",
                         const std::string& pass_depth = "d24") {
  return R"({"rasterproof": 1, "framebuffer": {"width": 16, "height": 16}, "lights": )" + lights +
         R"(, "samplers": {"n": {}, "m": {"mip": "nearest"}}, "textures": {"p": )" + texture +
         R"(, "d": {"width": 2, "height": 2, "format": "rgba32f", "generate": {"checker": {}}}}, )"
         R"("passes": [{"name": "a", "framebuffer": {"width": 8, "height": 8, "depth": ")" +
         pass_depth + R"("}, "draws": )" + kPlainTri +
         R"(}], "draws": [{"space": "object", "vertices": {"position": [[-1,-1,0],[1,-1,0],[0,1,0]], )"
         R"("normal": [[0,0,1],[0,0,1],[0,0,1]]}, "shading": {"model": ")" +
         model + R"("}, "shadow": )" + shadow + "}]}";
}
const std::string kShadow = R"({"texture": "p", "sampler": "n", "bias": 0.01})";

std::vector<Case> cases() {
  const std::string tri = R"("vertices": {"position": )" + kTri + "}";
  return {
      {"pass texture of no pass", pass_scene(kPlainTri, R"({"pass": "b"})", kTexturedTri), "/textures/p/pass",
       "no pass named \"b\""},
      {"pass samples its own output", pass_scene(kTexturedTri, kPassTex, kTexturedTri), "/passes/0/draws/0",
       "which this pass renders before"},
      {"pass names repeat",
       pass_scene(kPlainTri, kPassTex, kTexturedTri,
                  R"(, {"name": "a", "framebuffer": {"width": 8, "height": 8}, "draws": []})"),
       "/passes/1/name", "another pass has the name \"a\""},
      {"pass texture format", pass_scene(kPlainTri, R"({"pass": "a", "format": "rgba32f"})", kTexturedTri),
       "/textures/p/format", "its format is rgba8"},
      {"pass texture size", pass_scene(kPlainTri, R"({"pass": "a", "width": 4, "height": 8})", kTexturedTri),
       "/textures/p", "pass \"a\"'s output, 8x8; it declares 4x8"},
      {"sixteen samples", scene_with(R"({"width": 16, "height": 16, "samples": 16})", "[]"), "/framebuffer/samples",
       "modelled for 1, 2, 4 and 8"},
      {"multisampled lines",
       scene_with(R"({"width": 16, "height": 16, "samples": 4})",
                  one_draw(R"("topology": "line_list", "vertices": {"position": [[-1,-1,0,1],[1,1,0,1]]})")),
       "/draws/0", "rasterized as rectangles"},
      {"multisampled polygon mode line",
       scene_with(R"({"width": 16, "height": 16, "samples": 2})",
                  one_draw(R"("vertices": {"position": )" + kTri + R"(}, "state": {"polygon_mode": "line"})")),
       "/draws/0", "rasterized as rectangles"},
      {"multisampled pass",
       R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8}, "passes": [{"name": "a", )"
       R"("framebuffer": {"width": 8, "height": 8, "samples": 4}, "draws": []}], "draws": []})",
       "/passes/0/framebuffer/samples", "a pass renders with one sample"},
      {"shadow without Phong", shadow_scene(kShadow, kDepthTex, R"([{"type": "directional"}])", "gouraud"),
       "/draws/0/shadow", "needs shading/model phong"},
      {"shadow of an ambient light", shadow_scene(kShadow, kDepthTex, R"([{"type": "ambient"}])"),
       "/draws/0/shadow/light", "an ambient light casts no shadow"},
      {"shadow light out of range", shadow_scene(R"({"texture": "p", "sampler": "n", "light": 3})"),
       "/draws/0/shadow/light", "light 3 does not exist"},
      {"shadow matrix missing", shadow_scene(R"({"texture": "d", "sampler": "n"})"), "/draws/0/shadow/matrix",
       "needs its matrix"},
      {"shadow sampler with mipmaps", shadow_scene(R"({"texture": "p", "sampler": "m"})"), "/draws/0/shadow/sampler",
       "samples the base level"},
      {"shadow bias range", shadow_scene(R"({"texture": "p", "sampler": "n", "bias": 2})"), "/draws/0/shadow/bias",
       "[-1, 1]"},
      {"depth texture not float", shadow_scene(kShadow, R"({"pass": "a", "aspect": "depth"})"), "/textures/p/format",
       "a pass's depth is a float texture"},
      {"depth texture of a pass without depth",
       shadow_scene(kShadow, kDepthTex, R"([{"type": "directional"}])", "phong", "none"), "/textures/p/aspect",
       "has no depth attachment"},
      {"aspect without a pass",
       shadow_scene(kShadow, R"({"width": 2, "height": 2, "aspect": "depth", "generate": {"checker": {}}})"),
       "/textures/p/aspect", "applies to a pass texture only"},
      {"depth texture aspect unknown", shadow_scene(kShadow, R"({"pass": "a", "aspect": "stencil"})"),
       "/textures/p/aspect", "expected one of"},
      {"bump texture unknown",
       scene_with(kFb, one_draw(kBumpTri + R"(, "bump": {"texture": "x", "sampler": "n"})"), kDispRes),
       "/draws/0/bump/texture", "no texture named \"x\""},
      {"bump without Phong", scene_with(kFb, one_draw(kBumpVerts + kBump), kDispRes), "/draws/0/bump",
       "needs shading/model phong"},
      {"bump without tangent",
       scene_with(kFb, one_draw(kDispTri + R"(, "shading": {"model": "phong"})" + kBump), kDispRes),
       "/draws/0/vertices", "vertices/tangent"},
      {"tangent count",
       scene_with(kFb, one_draw(R"("vertices": {"position": )" + kTri + R"(, "tangent": [[1,0,0]]})"), ""),
       "/draws/0/vertices/tangent", "expected 3 entries"},
      {"bump with flat interpolation",
       scene_with(kFb, one_draw(kBumpTri + kBump + R"(, "state": {"interpolation": "flat"})"), kDispRes),
       "/draws/0/state/interpolation", "flat interpolation is not modelled"},
      {"bump with a planar texture",
       scene_with(kFb,
                  one_draw(kBumpTri + kBump +
                           R"(, "texture": {"texture": "h", "sampler": "n", "projector": {"type": "planar"}})"),
                  kDispRes),
       "/draws/0/texture/projector", "uses the uv projector"},
      {"bump sampler with mipmaps",
       scene_with(kFb, one_draw(kBumpTri + R"(, "bump": {"texture": "h", "sampler": "m"})"), kDispRes),
       "/draws/0/bump/sampler", "samples the base level"},
      {"displacement texture unknown",
       scene_with(kFb, one_draw(kDispTri + R"(, "displacement": {"texture": "x", "sampler": "n"})"), kDispRes),
       "/draws/0/displacement/texture", "no texture named \"x\""},
      {"displacement on a clip draw",
       scene_with(kFb, one_draw(tri + R"(, "displacement": {"texture": "h", "sampler": "n"})"), kDispRes),
       "/draws/0/displacement", "needs an object draw"},
      {"displacement without uv",
       scene_with(kFb,
                  one_draw(R"("space": "object", "vertices": {"position": [[-1,-1,0],[1,-1,0],[0,1,0]], )"
                           R"("normal": [[0,0,1],[0,0,1],[0,0,1]]}, "displacement": {"texture": "h", "sampler": "n"})"),
                  kDispRes),
       "/draws/0/vertices", "needs vertices/normal (the direction) and vertices/uv"},
      {"displacement sampler with mipmaps",
       scene_with(kFb, one_draw(kDispTri + R"(, "displacement": {"texture": "h", "sampler": "m"})"), kDispRes),
       "/draws/0/displacement/sampler", "samples the base level"},
      {"displacement scale range",
       scene_with(kFb, one_draw(kDispTri + R"(, "displacement": {"texture": "h", "sampler": "n", "scale": 1e6})"),
                  kDispRes),
       "/draws/0/displacement/scale", "[-1000, 1000]"},
      {"empty", "", "", "empty input"},
      {"whitespace only", "  \n\t ", "", "empty input"},
      {"not JSON", "this is not json", "", "not valid JSON"},
      {"truncated", scene_with(kFb, one_draw(tri)).substr(0, 60), "/framebuffer/height", "not valid JSON (truncated?)"},
      {"top level array", "[1, 2]", "", "expected a scene object at the top level, got an array"},
      {"missing version", R"({"framebuffer": {"width": 4, "height": 4}, "draws": []})", "/rasterproof",
       "missing; expected the format version"},
      {"future version", R"({"rasterproof": 2, "framebuffer": {"width": 4, "height": 4}, "draws": []})", "/rasterproof",
       "unsupported format version 2"},
      {"unknown top key", R"({"rasterproof": 1, "framebuffer": {"width": 4, "height": 4}, "draws": [], "drawz": 1})",
       "/drawz", "unknown key \"drawz\"; allowed keys: rasterproof, name, framebuffer"},
      {"missing draws", R"({"rasterproof": 1, "framebuffer": {"width": 4, "height": 4}})", "/draws",
       "missing; expected an array of draws"},
      {"position 3 numbers", scene_with(kFb, one_draw(R"("vertices": {"position": [[0,0,0,1],[1,0,0],[0,1,0,1]]})")),
       "/draws/0/vertices/position/1", "expected 4 numbers, got 3"},
      {"position wrong type",
       scene_with(kFb, one_draw(R"("vertices": {"position": [[0,0,0,1],[1,0,"x",1],[0,1,0,1]]})")),
       "/draws/0/vertices/position/1/2", "expected a number, got the string \"x\""},
      {"position not array", scene_with(kFb, one_draw(R"("vertices": {"position": 5})")), "/draws/0/vertices/position",
       "expected an array with one entry per vertex, got a number"},
      {"width wrong type", scene_with(R"({"width": "64", "height": 16})", "[]"), "/framebuffer/width",
       "expected an integer in [1, 16384], got a string"},
      {"width fraction", scene_with(R"({"width": 1.5, "height": 16})", "[]"), "/framebuffer/width", "got a fraction"},
      {"framebuffer too wide", scene_with(R"({"width": 16385, "height": 16})", "[]"), "/framebuffer/width",
       "integer out of range; expected [1, 16384], got 16385"},
      {"framebuffer too tall", scene_with(R"({"width": 16, "height": 100000})", "[]"), "/framebuffer/height",
       "out of range"},
      {"framebuffer zero", scene_with(R"({"width": 0, "height": 16})", "[]"), "/framebuffer/width", "out of range"},
      {"negative width", scene_with(R"({"width": -4, "height": 16})", "[]"), "/framebuffer/width", "got -4"},
      {"unknown enum", scene_with(R"({"width": 16, "height": 16, "depth": "d25"})", "[]"), "/framebuffer/depth",
       "unknown value \"d25\"; expected one of \"none\", \"d16\", \"d24\" or \"d32f\""},
      {"unknown state key", scene_with(kFb, one_draw(tri + R"(, "state": {"cul": "back"})")), "/draws/0/state/cul",
       "unknown key \"cul\"; allowed keys: cull, front_face"},
      {"bad cull value", scene_with(kFb, one_draw(tri + R"(, "state": {"cull": "sideways"})")), "/draws/0/state/cull",
       "expected one of \"none\", \"front\", \"back\" or \"front_and_back\""},
      {"samples 3", scene_with(R"({"width": 16, "height": 16, "samples": 3})", "[]"), "/framebuffer/samples",
       "expected 1, 2, 4, 8 or 16 samples"},
      {"clear depth out of range", scene_with(R"({"width": 16, "height": 16, "clear": {"depth": 2}})", "[]"),
       "/framebuffer/clear/depth", "out of range; expected [0, 1]"},
      {"stencil reference 256",
       R"({"rasterproof": 1, "framebuffer": {"width": 16, "height": 16, "stencil": true}, "draws": [{"vertices": {"position": )" +
           kTri + R"(}, "state": {"stencil": {"front": {"reference": 256}}}}]})",
       "/draws/0/state/stencil/front/reference", "expected [0, 255]"},
      {"viewport zero height", scene_with(kFb, "[]", R"(, "viewport": {"height": 0})"), "/viewport/height",
       "must not be 0"},
      {"viewport depth range", scene_with(kFb, "[]", R"(, "viewport": {"max_depth": 1.5})"), "/viewport/max_depth",
       "expected [0, 1]"},
      {"nan outside vertex data", scene_with(kFb, "[]", R"(, "viewport": {"x": "nan"})"), "/viewport/x",
       "expected a finite number, got \"nan\""},
      {"bad special string",
       scene_with(kFb, one_draw(R"("vertices": {"position": [["NaN",0,0,1]]}, "topology": "point_list")")),
       "/draws/0/vertices/position/0/0", "the only strings allowed are \"nan\", \"inf\", \"-inf\""},
      {"number beyond float",
       scene_with(kFb, one_draw(R"("vertices": {"position": [[1e39,0,0,1]]}, "topology": "point_list")")),
       "/draws/0/vertices/position/0/0", "out of the range of a 32-bit float"},
      {"dangling material",
       scene_with(kFb, one_draw(tri + R"(, "shading": {"model": "unlit", "material": "gold"})"),
                  R"(, "materials": {"chalk": {}})"),
       "/draws/0/shading/material", "no material named \"gold\"; defined: \"chalk\""},
      {"dangling texture",
       scene_with(kFb,
                  one_draw(R"("vertices": {"position": )" + kTri +
                           R"(, "uv": [[0,0],[1,0],[0,1]]}, "texture": {"texture": "t", "sampler": "s"})"),
                  R"(, "samplers": {"s": {}})"),
       "/draws/0/texture/texture", "no texture named \"t\"; none are defined"},
      {"dangling sampler",
       scene_with(
           kFb,
           one_draw(R"("vertices": {"position": )" + kTri +
                    R"(, "uv": [[0,0],[1,0],[0,1]]}, "texture": {"texture": "t", "sampler": "q"})"),
           R"(, "samplers": {"s": {}}, "textures": {"t": {"width": 1, "height": 1, "generate": {"texel_ids": {}}}})"),
       "/draws/0/texture/sampler", "no sampler named \"q\"; defined: \"s\""},
      {"index out of range", scene_with(kFb, one_draw(tri + R"(, "indices": [0, 1, 3])")), "/draws/0/indices/2",
       "index 3 out of range (the draw has 3 vertices)"},
      {"negative index", scene_with(kFb, one_draw(tri + R"(, "indices": [0, -1, 2])")), "/draws/0/indices/1",
       "out of range"},
      {"incomplete triangle list",
       scene_with(kFb, one_draw(R"("vertices": {"position": [[0,0,0,1],[1,0,0,1],[0,1,0,1],[1,1,0,1]]})")),
       "/draws/0/vertices/position",
       "4 vertex references do not make whole triangles (triangle_list needs a multiple of 3)"},
      {"incomplete indexed list", scene_with(kFb, one_draw(tri + R"(, "indices": [0, 1])")), "/draws/0/indices",
       "2 vertex references do not make whole triangles"},
      {"strip of two",
       scene_with(kFb, one_draw(R"("topology": "triangle_strip", "vertices": {"position": [[0,0,0,1],[1,0,0,1]]})")),
       "/draws/0/vertices/position", "triangle_strip needs at least 3"},
      {"odd line list", scene_with(kFb, one_draw(R"("topology": "line_list", "vertices": {"position": )" + kTri + "}")),
       "/draws/0/vertices/position", "line_list needs a multiple of 2"},
      {"attribute count",
       scene_with(kFb, one_draw(R"("vertices": {"position": )" + kTri + R"(, "color": [[1,0,0,1],[0,1,0,1]]})")),
       "/draws/0/vertices/color", "expected 3 entries (one per vertex, as position has), got 2"},
      {"model on clip draw", scene_with(kFb, one_draw(tri + R"(, "model": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]])")),
       "/draws/0/model", "model applies only to object draws"},
      {"matrix rows", scene_with(kFb, one_draw(R"("space": "object", )" + tri + R"(, "model": [[1,0,0,0],[0,1,0,0]])")),
       "/draws/0/model", "expected a 4x4 matrix as 4 rows of 4 numbers, got 2 rows"},
      {"depth without buffer", scene_with(kFb, one_draw(tri + R"(, "state": {"depth": {"test": true}})")),
       "/draws/0/state/depth", "depth test without a depth buffer"},
      {"light without type", scene_with(kFb, "[]", R"(, "lights": [{"color": [1,1,1]}])"), "/lights/0/type", "missing"},
      {"ambient with position", scene_with(kFb, "[]", R"(, "lights": [{"type": "ambient", "position": [1,1,1]}])"),
       "/lights/0/position", "unknown key \"position\"; allowed keys: type, color"},
      {"gouraud without normals",
       scene_with(kFb, one_draw(tri + R"(, "shading": {"model": "gouraud"})"),
                  R"(, "lights": [{"type": "directional", "direction": [0,0,-1]}])"),
       "/draws/0/vertices", "gouraud shading needs vertices/normal"},
      {"point light on clip draw without world position",
       scene_with(kFb,
                  one_draw(R"("vertices": {"position": )" + kTri +
                           R"(, "normal": [[0,0,1],[0,0,1],[0,0,1]]}, "shading": {"model": "phong"})"),
                  R"(, "lights": [{"type": "point", "position": [0,0,1]}])"),
       "/draws/0/vertices", "needs world_position"},
      {"texture data size",
       scene_with(kFb, "[]", R"(, "textures": {"t": {"width": 2, "height": 2, "data": [[0,0,0,1]]}})"),
       "/textures/t/data", "expected 4 texels (width*height = 2*2), got 1"},
      {"texture two sources",
       scene_with(kFb, "[]", R"(, "textures": {"t": {"width": 2, "height": 2, "data": [], "file": "x.png"}})"),
       "/textures/t", "expected exactly one texel source"},
      {"texture file missing", scene_with(kFb, "[]", R"(, "textures": {"t": {"file": "definitely-missing.png"}})"),
       "/textures/t/file", "definitely-missing.png"},
      {"mip level size",
       scene_with(
           kFb, "[]",
           R"(, "textures": {"t": {"width": 2, "height": 2, "generate": {"texel_ids": {}}, "mipmaps": [[[0,0,0,1],[0,0,0,1]]]}})"),
       "/textures/t/mipmaps/0", "level 1 expected 1 texels (1x1), got 2"},
      {"sampler lod order", scene_with(kFb, "[]", R"(, "samplers": {"s": {"min_lod": 3, "max_lod": 1}})"),
       "/samplers/s/max_lod", "expected max_lod >= min_lod"},
      {"write mask letters", scene_with(kFb, one_draw(tri + R"(, "state": {"write_mask": "rgbx"})")),
       "/draws/0/state/write_mask", "expected a subset of \"rgba\""},
      {"line width zero", scene_with(kFb, one_draw(tri + R"(, "state": {"line_width": 0})")),
       "/draws/0/state/line_width", "expected a line width > 0"},
      {"perspective fov", scene_with(kFb, "[]", R"(, "camera": {"projection": {"perspective": {"fovy_deg": 200}}})"),
       "/camera/projection/perspective/fovy_deg", "(0, 180) degrees"},
      {"absurd nesting", std::string(5000, '[') + std::string(5000, ']'), "", "nesting deeper than 64 levels"},
      // Found by the scene-parser fuzzer (fuzz/libfuzzer): a number beyond double's range escaped
      // as an exception, and a generate object without a known source read a missing key.
      {"number beyond double", R"({"rasterproof": 1, "x": 1e400})", "/x", "not a usable JSON number at line 1"},
      {"duplicate key", R"({"rasterproof": 1, "framebuffer": {"width": 8, "width": 9}})", "/framebuffer/width",
       "appears twice"},
      {"number beyond double in an array", R"({"rasterproof": 1, "draws": [{"vertices": {"position": [[0, 1e999]]}}]})",
       "/draws/0/vertices/position/0/1", "not a usable JSON number"},
      {"generate without a source",
       scene_with(kFb, "[]", R"(, "textures": {"t": {"width": 1, "height": 1, "generate": {"x": 1}}})"),
       "/textures/t/generate", "expected one of checker, gradient or texel_ids"},
      {"absurd nesting in a string is fine but then wrong type",
       R"({"rasterproof": 1, "name": "[[[[[[[[", "framebuffer": 3, "draws": []})", "/framebuffer",
       "expected an object, got a number"},
  };
}

}  // namespace

TEST(SceneValidation, EveryMalformedClassNamesPathAndExpectation) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.what);
    LoadResult r = parse_scene(c.text);
    ASSERT_FALSE(r.ok()) << "accepted: " << c.text;
    ASSERT_FALSE(r.errors.empty());
    bool found = false;
    for (const auto& e : r.errors)
      found = found || (e.path == c.path && e.message.find(c.message) != std::string::npos);
    std::string all;
    for (const auto& e : r.errors) all += "  " + e.str() + "\n";
    EXPECT_TRUE(found) << "expected " << c.path << ": ..." << c.message << "...\ngot:\n" << all;
  }
}

TEST(SceneValidation, ValidVariantsOfTheCasesAreAccepted) {
  // The same shapes without the defect pass, so each case above fails for its own reason.
  const std::string tri = R"("vertices": {"position": )" + kTri + "}";
  for (const std::string& text : {
           scene_with(kFb, one_draw(tri)),
           scene_with(kFb, one_draw(tri + R"(, "indices": [0, 1, 2])")),
           scene_with(R"({"width": 16384, "height": 1})", "[]"),
           scene_with(kFb,
                      one_draw(R"("topology": "point_list", "vertices": {"position": [["nan", "inf", "-inf", 1]]})")),
           scene_with(kFb, one_draw(R"("space": "object", )" + tri +
                                    R"(, "model": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]])")),
           scene_with(R"({"width": 16, "height": 16, "depth": "d16"})",
                      one_draw(tri + R"(, "state": {"depth": {"test": true}})")),
           scene_with(kFb, one_draw(kDispTri + R"(, "displacement": {"texture": "h", "sampler": "n", "scale": -2})"),
                      kDispRes),
           scene_with(kFb, one_draw(kBumpTri + kBump + R"(, "texture": {"texture": "h", "sampler": "n"})"), kDispRes),
           pass_scene(kPlainTri, kPassTex, kTexturedTri),
           shadow_scene(kShadow),
           scene_with(R"({"width": 16, "height": 16, "samples": 8})", one_draw(tri)),
           shadow_scene(R"({"texture": "d", "sampler": "n", "matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})"),
       }) {
    LoadResult r = parse_scene(text);
    EXPECT_TRUE(r.ok()) << text << "\n" << (r.errors.empty() ? "" : r.errors[0].str());
  }
}

TEST(SceneValidation, EveryPrefixAndRandomCorruptionIsAnErrorNotACrash) {
  const std::string good = scene_with(
      R"({"width": 16, "height": 16, "depth": "d24", "stencil": true})",
      one_draw(
          R"("topology": "triangle_strip", "vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[-1,1,0,1],[1,1,0,1]], "color": [[1,0,0,1],[0,1,0,1],[0,0,1,1],[1,1,1,1]]}, "state": {"depth": {"test": true, "compare": "less_or_equal", "bias": {"constant": 1}}, "stencil": {"front": {"pass": "increment_and_wrap"}}, "blend": {"color": {"src": "one", "dst": "one", "op": "add"}}})"));
  ASSERT_TRUE(parse_scene(good).ok());
  for (std::size_t n = 0; n < good.size(); ++n) {
    LoadResult r = parse_scene(good.substr(0, n));
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes accepted";
    ASSERT_FALSE(r.errors.empty());
  }
  std::mt19937 rng(12345);
  const std::string alphabet = "{}[]\",:0123456789.-eE ntrufalsx\\";
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = good;
    const int edits = 1 + int(rng() % 4);
    for (int k = 0; k < edits; ++k) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
    LoadResult r = parse_scene(t);
    if (!r.ok()) {
      ++rejected;
      ASSERT_FALSE(r.errors.empty());
    }
  }
  EXPECT_GT(rejected, 1500);  // most corruptions are errors; the rest must still be valid scenes
}
