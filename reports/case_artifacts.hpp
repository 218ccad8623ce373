// The files behind one case page of an HTML report (docs/reports.md, "A case's folder"), written
// where the case was judged, from the scene, the target's image, the reference's and the verdict:
//   target.png, reference.png          the colour images as they are shown (alpha shown as 1;
//                                      rgba32f clamped to [0, 1])
//   envelope-lo.png, envelope-hi.png   each channel's lowest and highest admissible value
//   verdict.png                        violations red, permitted yellow, exact transparent
//   pixels-TX-TY.js                    the per-pixel verdict file: for each pixel of a tile of
//                                      kArtifactTile x kArtifactTile pixels its class (exact,
//                                      permitted, or violation with its reason), the target's and
//                                      the reference's values, the envelope per channel (colour,
//                                      depth, stencil), the MUST and MAY fragments there and the
//                                      admissible histories; zlib-compressed planes, base64, in a
//                                      script the page loads when the pointer reaches the tile
//                                      (a page opened from a folder may load scripts, not read
//                                      files)
//   details.js                         the violating pixels explained: reason, draw, primitive,
//                                      bound broken, and every fragment with its coverage verdict
//                                      and its depth and colour intervals (the first
//                                      kMaxDetailedPixels)
//   case.json                          figures: pixels per class and reason, the image-difference
//                                      statistics (DiffStats), the framebuffer's formats
//   scene.json                         the scene
// The envelope of every pixel is evaluated in full (the judge decides most pixels by its fast
// pass, which gives one admissible history, not the hull), on both cores for large images.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::reports {

inline constexpr int kArtifactTile = 128;                // pixels a side of a per-pixel verdict tile
inline constexpr std::size_t kMaxDetailedPixels = 2000;  // violating pixels explained in details.js

// idiff / FLIP-style figures of the target's colour against the reference's, in LSB of an
// 8-bit channel (rgba32f: units of 1/255): the largest and the mean absolute difference over
// every channel of every pixel, the pixels where some channel differs at all and by more than
// kDiffThresholdLsb, and the PSNR over the four channels (infinite when the images agree).
inline constexpr double kDiffThresholdLsb = 1;  // UNORM conversion may round to either neighbour
                                                // (fundamentals.adoc, Conversion From
                                                // Floating-Point to Normalized Fixed-Point)
struct DiffStats {
  double max_lsb = 0, mean_lsb = 0, psnr_db = 0;
  std::uint64_t differing = 0, over_threshold = 0;
};
DiffStats diff_stats(const image::Framebuffer& target, const image::Framebuffer& reference);

// Writes the folder (created if needed) and returns case.json's content. `reference` may be
// null (no reference image: no exact / permitted split, no difference figures).
nlohmann::json write_case_artifacts(const scene::Scene& s, const image::Framebuffer& target,
                                    const image::Framebuffer* reference, const oracles::PrecisionProfile& p,
                                    const oracles::Verdict& v, const std::filesystem::path& dir);

}  // namespace rasterproof::reports
