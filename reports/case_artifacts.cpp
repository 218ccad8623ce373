#include "reports/case_artifacts.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <zlib.h>

#include "oracles/envelope.hpp"
#include "oracles/multisample.hpp"
#include "scene/enums.hpp"
#include "scene/json.hpp"

namespace rasterproof::reports {

namespace fs = std::filesystem;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::string base64(const std::vector<std::uint8_t>& in) {
  static constexpr char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(in[i]) << 16 | std::uint32_t(in[i + 1]) << 8 | in[i + 2];
    o += k[v >> 18], o += k[v >> 12 & 63], o += k[v >> 6 & 63], o += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t(in[i]) << 16;
    o += k[v >> 18], o += k[v >> 12 & 63], o += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = std::uint32_t(in[i]) << 16 | std::uint32_t(in[i + 1]) << 8;
    o += k[v >> 18], o += k[v >> 12 & 63], o += k[v >> 6 & 63], o += '=';
  }
  return o;
}

std::vector<std::uint8_t> deflate(const std::vector<std::uint8_t>& in) {
  uLongf n = compressBound(uLong(in.size()));
  std::vector<std::uint8_t> out(n);
  if (compress2(out.data(), &n, in.data(), uLong(in.size()), 6) != Z_OK)
    throw std::runtime_error("zlib: cannot compress a verdict tile");
  out.resize(n);
  return out;
}

// A float in stored units as the tile's f32: lo rounded down, hi rounded up (an envelope end
// stays on the admitting side), UNORM ends (integers) first to the integers they admit.
float end_lo(double v, bool integral) {
  if (integral && std::isfinite(v)) v = std::ceil(v);
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -kInf) : f;
}
float end_hi(double v, bool integral) {
  if (integral && std::isfinite(v)) v = std::floor(v);
  const float f = float(v);
  return double(f) < v ? std::nextafter(f, kInf) : f;
}
std::uint8_t u8_lo(double v) { return std::isnan(v) ? 0 : std::uint8_t(std::clamp(std::ceil(v), 0.0, 255.0)); }
std::uint8_t u8_hi(double v) { return std::isnan(v) ? 255 : std::uint8_t(std::clamp(std::floor(v), 0.0, 255.0)); }
std::uint8_t shown(double stored, bool rgba8) {
  if (std::isnan(stored)) return 0;
  return std::uint8_t(std::clamp(rgba8 ? stored : std::round(stored * 255.0), 0.0, 255.0));
}

// One scalar per pixel of a tile: u8 or f32 (stored filtered: filter() below).
struct Plane {
  std::string name;
  bool f32 = false;
  std::vector<std::uint8_t> bytes;
  void put_u8(std::uint8_t v) { bytes.push_back(v); }
  void put_f32(float v) {
    std::uint8_t b[4];
    std::memcpy(b, &v, 4);
    bytes.insert(bytes.end(), b, b + 4);
  }
};

// Each row of a w x h byte image less its left neighbour (PNG's Sub filter), in place.
void sub_filter(std::uint8_t* p, std::uint32_t w, std::uint32_t h) {
  for (std::uint32_t r = 0; r < h; ++r)
    for (std::uint32_t x = w - 1; x > 0; --x) p[r * w + x] = std::uint8_t(p[r * w + x] - p[r * w + x - 1]);
}

// A plane as it is stored: u8 Sub-filtered; f32 split into its four bytes (byte k of every
// value, k = 0..3 little-endian), each such byte image Sub-filtered. Smooth values (depth,
// shading) then compress about ten times better than their plain floats.
void filter(Plane& q, std::uint32_t w, std::uint32_t h) {
  const std::size_t n = std::size_t(w) * h;
  if (!q.f32) {
    sub_filter(q.bytes.data(), w, h);
    return;
  }
  std::vector<std::uint8_t> split(q.bytes.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 4; ++k) split[k * n + i] = q.bytes[i * 4 + k];
  for (std::size_t k = 0; k < 4; ++k) sub_filter(split.data() + k * n, w, h);
  q.bytes = std::move(split);
}

struct Frame {
  const scene::Scene& s;
  const image::Framebuffer& target;
  const image::Framebuffer* reference;
  const oracles::PrecisionProfile& p;
  const oracles::Verdict& v;
  const std::vector<std::uint8_t>& reason_of;  // per pixel: 1 + reason of a violating pixel
  bool rgba8 = true, depth = false, stencil = false;
  std::vector<std::uint8_t> lo_png, hi_png, verdict_png;  // display images, rgba8
};

// The oracle a tile reads: the scene's, or for a multisampled scene the resolve of its samples'
// (oracles/multisample.hpp) with sample 0's fragments.
class TileOracle {
 public:
  TileOracle(const scene::Scene& s, const oracles::PrecisionProfile& p) {
    if (s.framebuffer.samples > 1)
      ms_ = std::make_unique<oracles::MultisampleOracle>(s, p);
    else
      one_ = std::make_unique<oracles::SceneOracle>(s, p);
  }
  // The pixel's envelope into `env`; its fragments after it (sample 0's when multisampled).
  void evaluate(std::int32_t x, std::int32_t y, oracles::PixelEnvelope& env) {
    if (one_) return one_->evaluate(x, y, {}, env);
    env = ms_->resolve(x, y);
    ms_->sample(0).evaluate(x, y, {}, scratch_);
  }
  const std::vector<oracles::PixelFragment>& fragments() const {
    return one_ ? one_->evaluated_fragments() : ms_->sample(0).evaluated_fragments();
  }
  // The oracle a violation's fragments come from (sample 0's when multisampled).
  oracles::SceneOracle& fragment_oracle() { return one_ ? *one_ : ms_->sample(0); }

 private:
  std::unique_ptr<oracles::SceneOracle> one_;
  std::unique_ptr<oracles::MultisampleOracle> ms_;
  oracles::PixelEnvelope scratch_;
};

// The planes of the tile at (x0, y0), in the order the header lists them (f32 planes first).
std::vector<Plane> tile_planes(Frame& f, TileOracle& oracle, std::uint32_t x0, std::uint32_t y0, std::uint32_t w,
                               std::uint32_t h) {
  std::vector<Plane> pl;
  const auto add = [&](std::string name, bool f32) { pl.push_back({std::move(name), f32, {}}); };
  static constexpr const char* kCh[] = {"r", "g", "b", "a"};
  const char* who[] = {"target", "reference", "lo", "hi"};
  for (const char* w4 : who)
    for (const char* c : kCh) add(std::string(w4) + "." + c, !f.rgba8);
  if (f.depth)
    for (const char* w4 : who) add(std::string(w4) + ".z", true);
  add("class", false), add("must", false), add("may", false), add("states", false);
  if (f.stencil)
    for (const char* w4 : who) add(std::string(w4) + ".s", false);
  // f32 planes first (aligned for the page's readers), then u8.
  std::stable_partition(pl.begin(), pl.end(), [](const Plane& q) { return q.f32; });
  const auto plane = [&](const std::string& n) -> Plane& {
    for (Plane& q : pl)
      if (q.name == n) return q;
    throw std::logic_error("no plane " + n);
  };
  const bool unorm_depth = f.s.framebuffer.depth != scene::DepthFormat::d32f;
  oracles::PixelEnvelope env;
  Plane* col[4][4];
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 4; ++c) col[k][c] = &plane(std::string(who[k]) + "." + kCh[c]);
  Plane& cls = plane("class");
  Plane& must = plane("must");
  Plane& may = plane("may");
  Plane& states = plane("states");
  Plane* z[4] = {};
  Plane* st[4] = {};
  for (int k = 0; k < 4; ++k) {
    if (f.depth) z[k] = &plane(std::string(who[k]) + ".z");
    if (f.stencil) st[k] = &plane(std::string(who[k]) + ".s");
  }
  for (std::uint32_t y = y0; y < y0 + h; ++y)
    for (std::uint32_t x = x0; x < x0 + w; ++x) {
      const std::size_t i = f.target.index(x, y);
      oracle.evaluate(std::int32_t(x), std::int32_t(y), env);
      const std::vector<oracles::PixelFragment>& frags = oracle.fragments();
      for (int c = 0; c < 4; ++c) {
        const double t = image::stored_color(f.target, i, c);
        const double r = f.reference ? image::stored_color(*f.reference, i, c) : std::nan("");
        const oracles::Iv e = env.color[std::size_t(c)];
        if (f.rgba8) {
          col[0][c]->put_u8(std::uint8_t(t)), col[1][c]->put_u8(f.reference ? std::uint8_t(r) : 0);
          col[2][c]->put_u8(u8_lo(e.lo)), col[3][c]->put_u8(u8_hi(e.hi));
        } else {
          col[0][c]->put_f32(float(t)), col[1][c]->put_f32(float(r));
          col[2][c]->put_f32(end_lo(e.lo, false)), col[3][c]->put_f32(end_hi(e.hi, false));
        }
        f.lo_png[i * 4 + std::size_t(c)] = c == 3 ? 255 : shown(std::max(e.lo, 0.0), f.rgba8);
        f.hi_png[i * 4 + std::size_t(c)] = c == 3 ? 255 : shown(std::min(e.hi, f.rgba8 ? 255.0 : 1.0), f.rgba8);
      }
      if (f.depth) {
        z[0]->put_f32(float(image::stored_depth(f.target, i)));
        z[1]->put_f32(f.reference ? float(image::stored_depth(*f.reference, i)) : std::nanf(""));
        z[2]->put_f32(end_lo(env.depth.lo, unorm_depth));
        z[3]->put_f32(end_hi(env.depth.hi, unorm_depth));
      }
      const oracles::PixelClass pc = f.v.classes[i];
      // 0 exact, 1 permitted, 2 + reason a violation (255: one whose reason is not recorded).
      const std::uint8_t code = pc == oracles::PixelClass::exact       ? 0
                                : pc == oracles::PixelClass::permitted ? 1
                                : f.reason_of[i]                       ? std::uint8_t(1 + f.reason_of[i])
                                                                       : 255;
      cls.put_u8(code);
      int nm = 0, nmay = 0;
      for (const oracles::PixelFragment& fr : frags) (fr.cover == oracles::Cover::must ? nm : nmay)++;
      must.put_u8(std::uint8_t(std::min(nm, 255))), may.put_u8(std::uint8_t(std::min(nmay, 255)));
      states.put_u8(std::uint8_t(std::min<std::size_t>(env.states.size(), 255)));
      if (f.stencil) {
        int lo = 255, hi = 0;
        for (int k = 0; k < 256; ++k)
          if (env.stencil.test(std::size_t(k))) lo = std::min(lo, k), hi = std::max(hi, k);
        st[0]->put_u8(f.target.stencil[i]);
        st[1]->put_u8(f.reference && !f.reference->stencil.empty() ? f.reference->stencil[i] : 0);
        st[2]->put_u8(std::uint8_t(lo)), st[3]->put_u8(std::uint8_t(hi));
      }
      static constexpr std::uint8_t kColor[3][4] = {{0, 0, 0, 0}, {255, 204, 0, 255}, {230, 0, 0, 255}};
      const int vc = pc == oracles::PixelClass::exact ? 0 : pc == oracles::PixelClass::permitted ? 1 : 2;
      std::memcpy(&f.verdict_png[i * 4], kColor[vc], 4);
    }
  for (Plane& q : pl) filter(q, w, h);
  return pl;
}

void write_tile(Frame& f, TileOracle& oracle, std::uint32_t tx, std::uint32_t ty, const fs::path& dir) {
  const std::uint32_t x0 = tx * kArtifactTile, y0 = ty * kArtifactTile;
  const std::uint32_t w = std::min<std::uint32_t>(kArtifactTile, f.target.width - x0);
  const std::uint32_t h = std::min<std::uint32_t>(kArtifactTile, f.target.height - y0);
  const std::vector<Plane> pl = tile_planes(f, oracle, x0, y0, w, h);
  nlohmann::json header = {{"tx", tx}, {"ty", ty}, {"x0", x0}, {"y0", y0}, {"w", w}, {"h", h}};
  std::vector<std::uint8_t> raw;
  for (const Plane& q : pl) {
    header["planes"].push_back({q.name, q.f32 ? "f32" : "u8"});
    raw.insert(raw.end(), q.bytes.begin(), q.bytes.end());
  }
  std::ofstream out(dir / ("pixels-" + std::to_string(tx) + "-" + std::to_string(ty) + ".js"));
  out << "rasterproof_tile(" << header.dump() << ",\"" << base64(deflate(raw)) << "\");\n";
  if (!out) throw std::runtime_error("cannot write a verdict tile in " + dir.string());
}

// Every tile, on up to two threads each with its own oracle (SceneOracle keeps memos).
void write_tiles(Frame& f, const fs::path& dir) {
  const std::uint32_t nx = (f.target.width + kArtifactTile - 1) / kArtifactTile;
  const std::uint32_t ny = (f.target.height + kArtifactTile - 1) / kArtifactTile;
  const std::uint32_t n = nx * ny;
  std::atomic<std::uint32_t> next{0};
  std::exception_ptr failed;
  std::atomic<bool> any_failed{false};
  const auto run = [&] {
    try {
      TileOracle oracle(f.s, f.p);
      for (std::uint32_t t = next++; t < n && !any_failed; t = next++) write_tile(f, oracle, t % nx, t / nx, dir);
    } catch (...) {
      if (!any_failed.exchange(true)) failed = std::current_exception();
    }
  };
  const unsigned threads = n >= 4 ? std::clamp(std::thread::hardware_concurrency(), 1u, 2u) : 1u;
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  if (failed) std::rethrow_exception(failed);
}

nlohmann::json end_json(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
nlohmann::json iv_json(oracles::Iv v) { return nlohmann::json::array({end_json(v.lo), end_json(v.hi)}); }

// The first kMaxDetailedPixels violating pixels with every fragment there (a multisampled scene's:
// sample 0's).
void write_details(const Frame& f, const fs::path& dir) {
  TileOracle tiles(f.s, f.p);
  oracles::SceneOracle& oracle = tiles.fragment_oracle();
  std::vector<oracles::PixelFragment> frags;
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < f.v.violations.size() && k < kMaxDetailedPixels; ++k) {
    const oracles::Violation& x = f.v.violations[k];
    nlohmann::json fr = nlohmann::json::array();
    oracle.fragments(x.x, x.y, {}, frags);
    for (const oracles::PixelFragment& pf : frags) {
      const oracles::Prim& pr = oracle.prims()[std::size_t(pf.prim)];
      nlohmann::json colour = nlohmann::json::array();
      for (const oracles::Iv& c : oracle.fragment_color(pf.prim, x.x, x.y)) colour.push_back(iv_json(c));
      fr.push_back({{"draw", pr.draw},
                    {"primitive", pr.prim},
                    {"piece", pr.piece},
                    {"cover", pf.cover == oracles::Cover::must  ? "MUST"
                              : pf.cover == oracles::Cover::may ? "MAY"
                                                                : "MUST_NOT"},
                    {"pair", pf.pair},
                    {"depth", iv_json(oracle.fragment_depth(pf.prim, x.x, x.y))},
                    {"colour", std::move(colour)}});
    }
    out.push_back({{"x", x.x},
                   {"y", x.y},
                   {"reason", oracles::reason_name(x.reason)},
                   {"draw", x.draw},
                   {"primitive", x.primitive},
                   {"bound", x.bound},
                   {"fragments", std::move(fr)}});
  }
  std::ofstream o(dir / "details.js");
  o << "rasterproof_details(" << out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << ","
    << f.v.violations.size() << ");\n";
}

image::Framebuffer display(std::uint32_t w, std::uint32_t h, std::vector<std::uint8_t> rgba) {
  image::Framebuffer fb;
  fb.width = w, fb.height = h;
  fb.color8 = std::move(rgba);
  return fb;
}

// The target's or the reference's colour as shown: alpha 1 (the inspector gives the value).
image::Framebuffer shown_color(const image::Framebuffer& fb) {
  std::vector<std::uint8_t> px(fb.pixels() * 4);
  const bool rgba8 = fb.color_format == scene::ColorFormat::rgba8;
  for (std::size_t i = 0; i < fb.pixels(); ++i)
    for (int c = 0; c < 4; ++c) px[i * 4 + std::size_t(c)] = c == 3 ? 255 : shown(image::stored_color(fb, i, c), rgba8);
  return display(fb.width, fb.height, std::move(px));
}

}  // namespace

DiffStats diff_stats(const image::Framebuffer& t, const image::Framebuffer& r) {
  DiffStats d;
  const double scale = t.color_format == scene::ColorFormat::rgba8 ? 1.0 : 255.0;
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < t.pixels(); ++i) {
    double worst = 0;
    for (int c = 0; c < 4; ++c) {
      double e = std::abs(image::stored_color(t, i, c) - image::stored_color(r, i, c)) * scale;
      if (std::isnan(e)) e = 255;
      worst = std::max(worst, e);
      sum += e, sq += e * e;
    }
    d.max_lsb = std::max(d.max_lsb, worst);
    d.differing += worst > 0;
    d.over_threshold += worst > kDiffThresholdLsb;
  }
  const double n = double(std::max<std::size_t>(1, t.pixels() * 4));
  d.mean_lsb = sum / n;
  d.psnr_db = sq == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / (sq / n));
  return d;
}

nlohmann::json write_case_artifacts(const scene::Scene& s, const image::Framebuffer& target,
                                    const image::Framebuffer* reference, const oracles::PrecisionProfile& p,
                                    const oracles::Verdict& v, const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::uint8_t> reason_of(target.pixels(), 0);
  for (const oracles::Violation& x : v.violations)
    reason_of[target.index(std::uint32_t(x.x), std::uint32_t(x.y))] = std::uint8_t(1 + int(x.reason));
  Frame f{s, target, reference, p, v, reason_of, true, false, false, {}, {}, {}};
  f.rgba8 = target.color_format == scene::ColorFormat::rgba8;
  f.depth = target.depth_format != scene::DepthFormat::none && !target.depth.empty();
  f.stencil = target.has_stencil && !target.stencil.empty();
  f.lo_png.assign(target.pixels() * 4, 0), f.hi_png.assign(target.pixels() * 4, 0);
  f.verdict_png.assign(target.pixels() * 4, 0);
  write_tiles(f, dir);
  write_details(f, dir);
  image::write_color(shown_color(target), dir / "target.png");
  if (reference) image::write_color(shown_color(*reference), dir / "reference.png");
  image::write_color(display(target.width, target.height, std::move(f.lo_png)), dir / "envelope-lo.png");
  image::write_color(display(target.width, target.height, std::move(f.hi_png)), dir / "envelope-hi.png");
  image::write_color(display(target.width, target.height, std::move(f.verdict_png)), dir / "verdict.png");
  std::ofstream(dir / "scene.json") << scene::to_json_string(s) << "\n";
  nlohmann::json reasons = nlohmann::json::object();
  for (std::size_t r = 0; r < oracles::kReasonCount; ++r)
    if (v.by_reason[r]) reasons[std::string(oracles::reason_name(static_cast<oracles::Reason>(r)))] = v.by_reason[r];
  nlohmann::json reason_names = nlohmann::json::array();
  for (std::size_t r = 0; r < oracles::kReasonCount; ++r)
    reason_names.push_back(oracles::reason_name(static_cast<oracles::Reason>(r)));
  nlohmann::json j = {{"width", target.width},
                      {"height", target.height},
                      {"tile", kArtifactTile},
                      {"color_format", f.rgba8 ? "rgba8" : "rgba32f"},
                      {"depth", f.depth},
                      {"stencil", f.stencil},
                      {"depth_format", f.depth ? std::string(scene::to_string(s.framebuffer.depth)) : "none"},
                      {"profile", v.profile},
                      {"exact", v.exact},
                      {"permitted", v.permitted},
                      {"violation", v.violation},
                      {"by_reason", reasons},
                      {"reason_names", reason_names},
                      {"reference", reference != nullptr},
                      {"detailed", std::min(v.violations.size(), kMaxDetailedPixels)}};
  if (reference) {
    const DiffStats d = diff_stats(target, *reference);
    j["diff"] = {{"max_lsb", d.max_lsb},
                 {"mean_lsb", d.mean_lsb},
                 {"psnr_db", end_json(d.psnr_db)},
                 {"differing", d.differing},
                 {"over_threshold", d.over_threshold},
                 {"threshold_lsb", kDiffThresholdLsb}};
  }
  std::ofstream(dir / "case.json") << j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return j;
}

}  // namespace rasterproof::reports
