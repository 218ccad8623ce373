// A case's report folder read back as the page's script reads it (reports/case_artifacts.hpp,
// reports/assets/report.js): every tile's planes decoded (base64, zlib, the filters undone) give
// the target's values, the verdict's class and reason of every pixel, and an envelope that
// holds every value the judge accepted; case.json repeats the verdict's counts. And the HTML
// helpers: escaping, script data, case folder names.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <zlib.h>

#include "oracles/judge.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "reports/case_artifacts.hpp"
#include "reports/html.hpp"
#include "scene/json.hpp"

namespace rp = rasterproof;
namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> unbase64(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    int v = c >= 'A' && c <= 'Z'   ? c - 'A'
            : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+'             ? 62
            : c == '/'             ? 63
                                   : -1;
    if (v < 0) continue;
    acc = acc << 6 | std::uint32_t(v), bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(std::uint8_t(acc >> bits));
  }
  return out;
}

void unsub(std::uint8_t* p, std::uint32_t w, std::uint32_t h) {
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 1; x < w; ++x) p[y * w + x] = std::uint8_t(p[y * w + x] + p[y * w + x - 1]);
}

struct Tile {
  std::uint32_t x0 = 0, y0 = 0, w = 0, h = 0;
  std::map<std::string, std::vector<double>> planes;  // every value as a double
};

Tile read_tile(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // rasterproof_tile({HEADER},"BASE64");
  const std::string open = "rasterproof_tile(";
  EXPECT_EQ(text.rfind(open, 0), 0u);
  const std::size_t end = text.find("},\"");
  const std::size_t last = text.rfind("\");");
  EXPECT_TRUE(end != std::string::npos && last != std::string::npos);
  const nlohmann::json hd = nlohmann::json::parse(text.substr(open.size(), end + 1 - open.size()));
  const std::string data = text.substr(end + 3, last - end - 3);
  Tile t{hd["x0"], hd["y0"], hd["w"], hd["h"], {}};
  const std::size_t n = std::size_t(t.w) * t.h;
  std::size_t size = 0;
  for (const auto& p : hd["planes"]) size += p[1] == "f32" ? 4 * n : n;
  const std::vector<std::uint8_t> z = unbase64(data);
  std::vector<std::uint8_t> raw(size);
  uLongf got = uLongf(size);
  EXPECT_EQ(uncompress(raw.data(), &got, z.data(), uLong(z.size())), Z_OK);
  EXPECT_EQ(got, size);
  std::size_t off = 0;
  for (const auto& p : hd["planes"]) {
    std::vector<double>& v = t.planes[p[0].get<std::string>()];
    if (p[1] == "f32") {
      for (int k = 0; k < 4; ++k) unsub(raw.data() + off + std::size_t(k) * n, t.w, t.h);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t b[4];
        for (std::size_t k = 0; k < 4; ++k) b[k] = raw[off + k * n + i];
        float f;
        std::memcpy(&f, b, 4);
        v.push_back(f);
      }
      off += 4 * n;
    } else {
      unsub(raw.data() + off, t.w, t.h);
      for (std::size_t i = 0; i < n; ++i) v.push_back(raw[off + i]);
      off += n;
    }
  }
  return t;
}

// Judges `scene` rendered with `fault` against the clean reference, writes the folder and reads
// every tile back.
void check_folder(const std::string& scene, const char* fault) {
  SCOPED_TRACE(scene + (fault ? std::string(" + ") + fault : ""));
  const auto lr = rp::scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/" + scene + ".json");
  ASSERT_TRUE(lr.ok());
  const rp::scene::Scene& s = *lr.scene;
  rp::pipeline::RenderOptions faulty;
  if (fault) faulty.faults.add(*rp::pipeline::fault_from_name(fault));
  const rp::image::Framebuffer target = rp::pipeline::render(s, faulty);
  const rp::image::Framebuffer reference = rp::pipeline::render(s, rp::pipeline::RenderOptions{});
  const rp::oracles::PrecisionProfile p = rp::oracles::reference_profile();
  const rp::oracles::Verdict v = rp::oracles::judge(s, target, &reference, p);
  if (fault) {
    EXPECT_FALSE(v.clean()) << "the fault should show in this scene";
  }
  const fs::path dir = fs::path(testing::TempDir()) / ("artifacts-" + rp::reports::case_slug(scene));
  fs::remove_all(dir);
  const nlohmann::json j = rp::reports::write_case_artifacts(s, target, &reference, p, v, dir);
  EXPECT_EQ(j["exact"], v.exact);
  EXPECT_EQ(j["violation"], v.violation);
  for (const char* f : {"target.png", "reference.png", "envelope-lo.png", "envelope-hi.png", "verdict.png",
                        "details.js", "case.json", "scene.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::map<std::size_t, int> reason;
  for (const auto& x : v.violations) reason[target.index(std::uint32_t(x.x), std::uint32_t(x.y))] = int(x.reason);
  std::vector<int> seen(target.pixels(), 0);
  const bool has_depth = target.depth_format != rp::scene::DepthFormat::none;
  const int tile = rp::reports::kArtifactTile;
  for (std::uint32_t ty = 0; ty * tile < target.height; ++ty)
    for (std::uint32_t tx = 0; tx * tile < target.width; ++tx) {
      const Tile t = read_tile(dir / ("pixels-" + std::to_string(tx) + "-" + std::to_string(ty) + ".js"));
      for (std::uint32_t y = 0; y < t.h; ++y)
        for (std::uint32_t x = 0; x < t.w; ++x) {
          const std::size_t k = std::size_t(y) * t.w + x, i = target.index(t.x0 + x, t.y0 + y);
          ++seen[i];
          const int cls = int(t.planes.at("class")[k]);
          const rp::oracles::PixelClass pc = v.classes[i];
          if (pc == rp::oracles::PixelClass::violation) {
            ASSERT_EQ(cls, 2 + reason.at(i)) << "pixel " << t.x0 + x << "," << t.y0 + y;
          } else {
            ASSERT_EQ(cls, pc == rp::oracles::PixelClass::exact ? 0 : 1);
          }
          static const char* kCh[] = {"r", "g", "b", "a"};
          for (int c = 0; c < 4; ++c) {
            const std::string ch = kCh[c];
            ASSERT_EQ(t.planes.at("target." + ch)[k], rp::image::stored_color(target, i, c));
            ASSERT_EQ(t.planes.at("reference." + ch)[k], rp::image::stored_color(reference, i, c));
            // An accepted value lies inside the hull the tile gives.
            if (pc != rp::oracles::PixelClass::violation) {
              ASSERT_LE(t.planes.at("lo." + ch)[k], rp::image::stored_color(target, i, c))
                  << "pixel " << i << " channel " << ch;
              ASSERT_GE(t.planes.at("hi." + ch)[k], rp::image::stored_color(target, i, c))
                  << "pixel " << i << " channel " << ch;
            }
          }
          if (has_depth) {
            ASSERT_EQ(t.planes.at("target.z")[k], rp::image::stored_depth(target, i));
            if (pc != rp::oracles::PixelClass::violation) {
              ASSERT_LE(t.planes.at("lo.z")[k], rp::image::stored_depth(target, i));
              ASSERT_GE(t.planes.at("hi.z")[k], rp::image::stored_depth(target, i));
            }
          }
          ASSERT_GE(t.planes.at("must")[k] + t.planes.at("may")[k] + (pc == rp::oracles::PixelClass::exact), 0);
        }
    }
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], 1) << "pixel " << i << " in exactly one tile";
}

}  // namespace

TEST(CaseArtifacts, TilesDecodeToTheTargetTheVerdictAndAnEnvelopeHoldingEveryAcceptedValue) {
  check_folder("demos/pipeline-split-square", "fill-bottom-right");
  check_folder("demos/pipeline-zbuffer", "fill-bottom-right");           // depth planes
  check_folder("demos/pipeline-stencil", "fill-bottom-right");           // stencil planes
  check_folder("features/blend-over-rgba32f", "blend-factors-swapped");  // f32 colour planes
  check_folder("demos/shading-phong-n8", nullptr);                       // clean: every pixel inside
}

TEST(CaseArtifacts, DiffStatisticsCountWhatDiffers) {
  rp::scene::Framebuffer desc;
  desc.width = 4, desc.height = 2;
  rp::image::Framebuffer a = rp::image::Framebuffer::cleared(desc), b = a;
  rp::reports::DiffStats d = rp::reports::diff_stats(a, b);
  EXPECT_EQ(d.max_lsb, 0);
  EXPECT_EQ(d.differing, 0u);
  EXPECT_TRUE(std::isinf(d.psnr_db));
  b.color8[0] = std::uint8_t(b.color8[0] + 3);
  b.color8[5] = std::uint8_t(b.color8[5] + 1);
  d = rp::reports::diff_stats(a, b);
  EXPECT_EQ(d.max_lsb, 3);
  EXPECT_EQ(d.differing, 2u);
  EXPECT_EQ(d.over_threshold, 1u);  // 1 LSB is within the threshold
  EXPECT_DOUBLE_EQ(d.mean_lsb, 4.0 / 32);
  EXPECT_NEAR(d.psnr_db, 10 * std::log10(255.0 * 255 / (10.0 / 32)), 1e-9);
}

TEST(ReportHtml, StringsFromScenesAndTargetsNeverBecomeMarkup) {
  EXPECT_EQ(rp::reports::html_escape("<img src=x onerror=\"a\">&'"),
            "&lt;img src=x onerror=&quot;a&quot;&gt;&amp;&apos;");
  const std::string js = rp::reports::script_json({{"name", "</script><!-- <b>"}});
  EXPECT_EQ(js.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(js)["name"], "</script><!-- <b>");
  EXPECT_NE(rp::reports::case_slug("a/b"), rp::reports::case_slug("a-b"));
  EXPECT_EQ(rp::reports::case_slug("demos/x y").rfind("demos-x-y-", 0), 0u);
  EXPECT_EQ(rp::reports::case_slug("../..").find('.'), std::string::npos);
}
