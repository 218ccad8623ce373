// The Vulkan target's public face (targets/vulkan_target.hpp): VulkanTarget forwards to its Impl
// (targets/vulkan_impl.hpp) and splits render_many() into batches bounded by the pixels they read back.
#include "targets/vulkan_target.hpp"

#include <mutex>
#include <utility>

#include "targets/vulkan_impl.hpp"

namespace rasterproof::targets {

// ---- VulkanTarget ----
VulkanTarget::VulkanTarget(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VulkanTarget::~VulkanTarget() = default;
std::string VulkanTarget::name() const { return "vulkan:" + impl_->info.name; }
oracles::PrecisionProfile VulkanTarget::profile() const { return impl_->info.profile; }
scene::FeatureSet VulkanTarget::supported_features() const { return impl_->info.features; }
std::optional<std::string> VulkanTarget::unsupported(const scene::Scene& s) const { return impl_->unsupported(s); }
const VulkanDeviceInfo& VulkanTarget::device_info() const { return impl_->info; }
bool VulkanTarget::validation_enabled() const { return impl_->messenger != VK_NULL_HANDLE; }
std::vector<std::string> VulkanTarget::validation_messages() const {
  std::lock_guard<std::mutex> lock(impl_->messages.mu);
  return impl_->messages.list;
}
void VulkanTarget::clear_validation_messages() {
  std::lock_guard<std::mutex> lock(impl_->messages.mu);
  impl_->messages.list.clear();
}
std::vector<std::string> VulkanTarget::take_usage_messages() {
  std::lock_guard<std::mutex> lock(impl_->messages.mu);
  return std::exchange(impl_->messages.list, {});
}
std::size_t VulkanTarget::shaders_compiled() const { return impl_->shaders.size(); }
std::size_t VulkanTarget::pipelines_created() const { return impl_->pipelines.size(); }
VulkanCompileStats VulkanTarget::compile_stats() const { return impl_->stats; }

RenderResult VulkanTarget::render(const scene::Scene& s) {
  auto r = render_many(std::span<const scene::Scene>(&s, 1));
  return std::move(r[0]);
}

std::vector<RenderResult> VulkanTarget::render_many(std::span<const scene::Scene> scenes) {
  std::vector<RenderResult> out;
  out.reserve(scenes.size());
  if (impl_->lost) {
    for (std::size_t i = 0; i < scenes.size(); ++i)
      out.push_back({RenderStatus::target_error, {}, "device lost earlier: " + impl_->lost_reason});
    return out;
  }
  // Batches bounded by pixels read back (so memory stays bounded for big campaigns).
  constexpr std::size_t kBatchPixels = std::size_t(1) << 24;
  std::size_t begin = 0;
  while (begin < scenes.size()) {
    std::size_t end = begin, px = 0;
    while (end < scenes.size() && (end == begin || px < kBatchPixels)) {
      px += std::size_t(scenes[end].framebuffer.width) * scenes[end].framebuffer.height;
      ++end;
    }
    std::vector<RenderResult> part;
    try {
      part = impl_->render_batch(scenes.subspan(begin, end - begin));
    } catch (const std::exception& e) {
      part.assign(end - begin, RenderResult{RenderStatus::target_error, {}, e.what()});
    }
    for (auto& r : part) out.push_back(std::move(r));
    begin = end;
  }
  return out;
}

}  // namespace rasterproof::targets
