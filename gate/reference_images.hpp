// The goldens' reference images (docs/gate.md, "Reference images"): for every scene of a suite,
// the reference pipeline's rendering as a small PNG for review (SUITE/reference/NAME.png) and a
// digest of every plane it rendered (colour, depth, stencil: SUITE/reference/digests.txt, one
// `DIGEST NAME` a line). They catch changes of the reference pipeline; a target's verdict never
// comes from them (it comes from the oracle).
//
// compare_reference_images() renders every scene and says which digests changed, appeared or
// went missing; with `write` it also rewrites the PNGs and the digest file (`rasterproof goldens
// update`). The digest is FNV-1a (64 bits) over the framebuffer's size, formats and planes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gate/suite.hpp"
#include "pipeline/faults.hpp"
#include "scene/image.hpp"

namespace rasterproof::gate {

std::uint64_t framebuffer_digest(const image::Framebuffer& fb);

struct ImageChange {
  enum class Kind { added, changed, removed } kind = Kind::changed;
  std::string name;
  std::string old_digest, new_digest;
  // Pixels whose 8-bit colour differs from the committed PNG (changed scenes; -1 when the PNG
  // is missing or unreadable). 0 with a changed digest: depth, stencil or float bits changed.
  long long pixels_differ = -1;
};

struct ReferenceImagesReport {
  std::vector<ImageChange> changes;
  std::vector<std::string> errors;  // scenes that do not load or render
  std::size_t scenes = 0;
};

ReferenceImagesReport compare_reference_images(const Suite& suite, bool write, const pipeline::FaultSet& inject = {});

}  // namespace rasterproof::gate
