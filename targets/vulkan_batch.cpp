// One batch of scenes on the Vulkan target (VulkanTarget::Impl::render_batch), in the order of the work:
//   1. CPU preparation, scene by scene (a failure affects only its own scene): attachments, read-back
//      layout, clear values, viewport and scissor; per draw the packed vertices and indices, shader key,
//      uniforms, texture (levels staged, image, sampler) and pipeline; every byte in one upload arena;
//   2. the GPU work of the whole batch (a failure affects every scene in it): the upload, descriptor
//      sets, one command buffer (texture uploads; per scene dynamic rendering with load-op clears, the
//      draws and the copies to the read-back buffer), one submission and its fence;
//   3. the textures freed and every scene's framebuffer read back in the scene's own formats.
// The steps share one vk::Batch.
#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

// Vulkan structs are initialised as {sType} with the rest zero: that is the idiom, not a slip.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include "pipeline/vertex.hpp"
#include "scene/texture.hpp"
#include "targets/draw_prep.hpp"
#include "targets/vulkan_impl.hpp"
#include "targets/vulkan_shaders.hpp"

namespace rasterproof::targets::vk {

namespace {

VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

// CPU-side bytes of one batch, suballocated with alignment.
struct Arena {
  std::vector<unsigned char> bytes;
  VkDeviceSize alloc(VkDeviceSize n, VkDeviceSize align) {
    const VkDeviceSize off = align_up(bytes.size(), align);
    bytes.resize(off + n);
    return off;
  }
};

// The dynamic state set so far: it persists through the command buffer, so recording emits it only
// when it changes (what a driver would otherwise re-validate per draw).
struct Dyn {
  bool valid = false;
  float line_width = 0, bias[3] = {}, blend[4] = {};
  std::uint32_t cmp[2] = {}, wr[2] = {}, ref[2] = {};
};

}  // namespace

// ---- per-batch work ----
struct DrawJob {
  VkPipeline pipeline = VK_NULL_HANDLE;
  bool textured = false;
  int texture = -1;       // index into Batch::textures
  int displacement = -1;  // a displacement map's, into Batch::textures
  int bump = -1;          // a bump map's, into Batch::textures
  int shadow = -1;        // a shadow map's, into Batch::textures
  int layout = 0;         // descriptor_layout() of its shader key
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkDeviceSize vb = 0, ib = 0, ubo = 0;
  std::uint32_t count = 0;
  bool indexed = false;
  const scene::Draw* draw = nullptr;
};
struct TextureJob {
  Image image;
  VkSampler sampler = VK_NULL_HANDLE;
  std::uint32_t levels = 1;
  std::vector<VkBufferImageCopy> regions;  // bufferOffset relative to the upload arena
};
struct SceneJob {
  std::size_t index = 0;
  Attachments* att = nullptr;
  std::vector<DrawJob> draws;
  VkDeviceSize rb_color = 0, rb_depth = 0, rb_stencil = 0;
  VkClearValue clear_color{}, clear_ds{};
  VkViewport viewport{};
  VkRect2D scissor{};
  int first_texture = 0, texture_count = 0;
};

// What the steps of one batch share.
struct Batch {
  std::span<const scene::Scene> scenes;
  std::vector<RenderResult> results;  // one a scene
  VkDeviceSize ubo_align = 16;
  Arena up;                  // uniforms, vertices, indices and texels, offsets as in the upload buffer
  VkDeviceSize rb_size = 0;  // bytes of the read-back buffer
  std::vector<SceneJob> jobs;
  std::vector<TextureJob> textures;
  // The previous draw's uniforms, which an identical next draw shares.
  VkDeviceSize last_ubo = 0;
  std::size_t last_ubo_bytes = 0;
  bool have_last_ubo = false;
  // What the command buffer has bound and set so far (recording emits only what changes).
  Dyn dyn;
  VkDescriptorSet bound_set = VK_NULL_HANDLE;
  std::uint32_t bound_off = ~0u;
  VkDeviceSize bound_vb = ~VkDeviceSize(0);
  VkPipeline bound = VK_NULL_HANDLE;

  // Every scene that got as far as the GPU work fails with `why`.
  void fail_all(const std::string& why) {
    for (const SceneJob& j : jobs) {
      results[j.index].status = RenderStatus::target_error;
      results[j.index].message = why;
    }
  }
};

}  // namespace rasterproof::targets::vk

namespace rasterproof::targets {

using namespace vk;  // the target's internals (targets/vulkan_impl.hpp)

// The batch's scenes: the CPU side scene by scene, then the GPU work of all of them in one submission,
// then the read-back; the results in the scenes' order.
std::vector<RenderResult> VulkanTarget::Impl::render_batch(std::span<const scene::Scene> scenes) {
  Batch b;
  b.scenes = scenes;
  b.results.resize(scenes.size());
  trim_caches();
  ++batch_counter;
  b.ubo_align = std::max<VkDeviceSize>(caps.limits.minUniformBufferOffsetAlignment, 16);
  // Phase A: everything on the CPU side, pipelines and texture images; a failure affects only
  // its own scene.
  for (std::size_t si = 0; si < scenes.size(); ++si) prepare_scene(b, si);
  if (b.jobs.empty()) return std::move(b.results);
  // Phase B: the GPU work, one submission for the batch; a failure affects all of its scenes.
  try {
    execute_batch(b);
  } catch (const VkError& e) {
    if (e.result == VK_ERROR_DEVICE_LOST || e.result == VK_TIMEOUT) {
      lost = true;
      lost_reason = e.what();
    }
    b.fail_all(e.what());
    if (!lost) vkDeviceWaitIdle(device);
    free_textures(b);
    return std::move(b.results);
  } catch (const std::exception& e) {
    b.fail_all(e.what());
    vkDeviceWaitIdle(device);
    free_textures(b);
    return std::move(b.results);
  }
  free_textures(b);
  read_back(b);
  return std::move(b.results);
}

// ---- 1. CPU preparation ----
namespace {

std::uint32_t depth_texel_bytes(VkFormat f) {
  return (f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_D16_UNORM_S8_UINT) ? 2 : 4;
}

// The texture's first tj.levels levels into the arena, texel for texel (rgba8 as UNORM codes), with
// their copy regions.
void stage_texture_levels(Arena& up, const scene::TextureImage& img, TextureJob& tj) {
  for (std::uint32_t L = 0; L < tj.levels; ++L) {
    const scene::MipLevel& lv = img.levels[L];
    const VkDeviceSize off = up.alloc(lv.texels.size() * prep::texel_bytes(img.format), 16);
    prep::level_bytes(lv, img.format, up.bytes.data() + off);
    VkBufferImageCopy r{};
    r.bufferOffset = off;
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, L, 0, 1};
    r.imageExtent = {lv.width, lv.height, 1};
    tj.regions.push_back(r);
  }
}

// A draw's bytes in the arena: uniforms, vertices, indices.
void store_draw_bytes(Batch& b, DrawJob& dj, const vk::DrawUniforms& u, std::size_t ubytes,
                      const prep::PackedDraw& pk) {
  // Identical uniforms as the previous draw (the common case in a campaign): share them,
  // so the recording binds the descriptor set once.
  if (b.have_last_ubo && b.last_ubo_bytes == ubytes && std::memcmp(b.up.bytes.data() + b.last_ubo, &u, ubytes) == 0) {
    dj.ubo = b.last_ubo;
  } else {
    dj.ubo = b.up.alloc(std::max<std::size_t>(ubytes, sizeof(vk::DrawUniforms)), b.ubo_align);
    std::memcpy(b.up.bytes.data() + dj.ubo, &u, ubytes);
    b.last_ubo = dj.ubo;
    b.last_ubo_bytes = ubytes;
    b.have_last_ubo = true;
  }
  dj.vb = b.up.alloc(pk.v.size() * sizeof(float), 16);
  if (!pk.v.empty()) std::memcpy(b.up.bytes.data() + dj.vb, pk.v.data(), pk.v.size() * sizeof(float));
  if (pk.indexed) {
    dj.ib = b.up.alloc(pk.indices.size() * 4, 4);
    if (!pk.indices.empty()) std::memcpy(b.up.bytes.data() + dj.ib, pk.indices.data(), pk.indices.size() * 4);
  }
}

}  // namespace

// One scene: a skip when the device cannot render it, else its SceneJob with its bytes and textures. A
// failure undoes the scene's bytes and textures and marks only this scene.
void VulkanTarget::Impl::prepare_scene(Batch& b, std::size_t si) {
  const scene::Scene& s = b.scenes[si];
  RenderResult& res = b.results[si];
  if (auto why = unsupported(s)) {
    res.status = RenderStatus::skip;
    res.message = *why;
    return;
  }
  const std::size_t up_mark = b.up.bytes.size();
  const std::size_t tex_mark = b.textures.size();
  try {
    SceneJob job = begin_scene_job(b, si);
    const pipeline::Mat4d cam = pipeline::camera_matrix(s);
    std::map<std::string, int> scene_textures;  // texture name -> index in `b.textures`
    job.first_texture = int(b.textures.size());
    for (const scene::Draw& d : s.draws) prepare_draw(b, job, d, cam, scene_textures);
    job.texture_count = int(b.textures.size()) - job.first_texture;
    b.jobs.push_back(std::move(job));
  } catch (const SkipError& e) {
    res.status = RenderStatus::skip;
    res.message = e.what();
  } catch (const std::exception& e) {
    res.status = RenderStatus::target_error;
    res.message = e.what();
  }
  if (res.status != RenderStatus::ok) {
    b.up.bytes.resize(up_mark);
    b.have_last_ubo = b.have_last_ubo && b.last_ubo + b.last_ubo_bytes <= up_mark;
    for (std::size_t t = tex_mark; t < b.textures.size(); ++t) free_image(b.textures[t].image);
    b.textures.resize(tex_mark);
  }
}

// A scene's attachments, its planes' places in the read-back buffer, clear values, viewport and scissor.
SceneJob VulkanTarget::Impl::begin_scene_job(Batch& b, std::size_t si) {
  const scene::Scene& s = b.scenes[si];
  SceneJob job;
  job.index = si;
  job.att = &attachments_for(s.framebuffer);
  const auto& fb = s.framebuffer;
  const std::size_t px = std::size_t(fb.width) * fb.height;
  job.rb_color = align_up(b.rb_size, 16);
  b.rb_size = job.rb_color + px * (fb.color == scene::ColorFormat::rgba32f ? 16 : 4);
  if (job.att->depth_aspect) {
    job.rb_depth = align_up(b.rb_size, 16);
    b.rb_size = job.rb_depth + px * depth_texel_bytes(job.att->ds_format);
  }
  if (job.att->stencil_aspect) {
    job.rb_stencil = align_up(b.rb_size, 16);
    b.rb_size = job.rb_stencil + px;
  }
  // Clear values: rgba8 colour as the exact UNORM code the reference clears to (prep::clear_color).
  const std::array<float, 4> cc = prep::clear_color(fb);
  for (int k = 0; k < 4; ++k) job.clear_color.color.float32[k] = cc[std::size_t(k)];
  job.clear_ds.depthStencil = {fb.clear.depth, fb.clear.stencil};
  const scene::Viewport vp = scene::effective_viewport(s);
  job.viewport = {vp.x, vp.y, vp.width, vp.height, vp.min_depth, vp.max_depth};
  const scene::Scissor sc = scene::effective_scissor(s);
  job.scissor = {{sc.x, sc.y}, {sc.width, sc.height}};
  return job;
}

// One draw: packed vertices and indices, shader key and uniforms, texture, pipeline, bytes in the arena.
// A draw with nothing to draw adds nothing.
void VulkanTarget::Impl::prepare_draw(Batch& b, SceneJob& job, const scene::Draw& d, const pipeline::Mat4d& cam,
                                      std::map<std::string, int>& scene_textures) {
  const scene::Scene& s = b.scenes[job.index];
  const prep::PreparedDraw p = prep::prepare_draw(s, d, cam);
  const std::size_t count = p.packed.count();
  if (count == 0) return;
  DrawJob dj;
  dj.draw = &d;
  dj.count = std::uint32_t(count);
  dj.indexed = p.packed.indexed;
  if (d.texture) {
    dj.texture = texture_for(b, s, *d.texture, scene_textures);
    dj.textured = true;
  }
  if (d.displacement) dj.displacement = texture_for(b, s, scene::height_map_binding(*d.displacement), scene_textures);
  if (p.key.bumped) dj.bump = texture_for(b, s, scene::height_map_binding(*d.bump), scene_textures);
  if (p.key.shadowed) dj.shadow = texture_for(b, s, scene::shadow_binding(*d.shadow), scene_textures);
  dj.layout = descriptor_layout(p.key);
  dj.pipeline = pipeline_for(p.key, d, p.packed.topology, *job.att);
  store_draw_bytes(b, dj, p.uniforms, p.uniform_bytes, p.packed);
  job.draws.push_back(dj);
}

// The index in b.textures of a texture with its sampler, made on its first use in the scene: levels staged,
// image, sampler.
int VulkanTarget::Impl::texture_for(Batch& b, const scene::Scene& s, const scene::TextureBinding& tb,
                                    std::map<std::string, int>& scene_textures) {
  const scene::Sampler& smp = s.samplers.at(tb.sampler);
  const std::string tkey = tb.texture + "\n" + tb.sampler;
  if (auto it = scene_textures.find(tkey); it != scene_textures.end()) return it->second;
  const scene::Texture& tex = s.textures.at(tb.texture);
  const scene::TextureImage img = scene::build_texture(tex, std::filesystem::path(s.base_dir));
  const bool f32 = img.format == scene::TextureFormat::rgba32f;
  TextureJob tj;
  tj.levels = smp.mip == scene::MipMode::none ? 1 : std::uint32_t(img.levels.size());
  stage_texture_levels(b.up, img, tj);
  tj.image = make_image(img.levels[0].width, img.levels[0].height, tj.levels,
                        f32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM,
                        VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
  tj.sampler = sampler_for(smp, tj.levels);
  b.textures.push_back(std::move(tj));
  return scene_textures.emplace(tkey, int(b.textures.size()) - 1).first->second;
}

// ---- 2. the GPU work ----
namespace {

// The stages that test and write a depth/stencil attachment.
const VkPipelineStageFlags kFragmentTests =
    VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;

// One image's layout transition, with its execution and memory dependency.
void image_barrier(VkCommandBuffer cmd, VkImage img, VkImageAspectFlags aspect, std::uint32_t levels,
                   VkImageLayout from, VkImageLayout to, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                   VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = img;
  b.subresourceRange = {aspect, 0, levels, 0, 1};
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// The aspects of the attachments' depth/stencil image (0: there is none).
VkImageAspectFlags ds_aspect_of(const Attachments& a) {
  return (a.depth_aspect ? VK_IMAGE_ASPECT_DEPTH_BIT : 0) | (a.stencil_aspect ? VK_IMAGE_ASPECT_STENCIL_BIT : 0);
}

}  // namespace

// Upload, descriptor sets, the command buffer, one submission and the wait for its fence.
void VulkanTarget::Impl::execute_batch(Batch& b) {
  upload_batch(b);
  allocate_descriptor_sets(b);
  record_commands(b);
  submit_and_wait();
}

// The upload and read-back buffers grown to the batch, the arena copied into the upload buffer.
void VulkanTarget::Impl::upload_batch(const Batch& b) {
  ensure_buffer(upload, b.up.bytes.size() + sizeof(vk::DrawUniforms),
                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT |
                    VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  ensure_buffer(readback, std::max<VkDeviceSize>(b.rb_size, 16), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  // A batch with no vertex data (every draw empty or culled) uploads nothing: memcpy's source
  // must not be null even for 0 bytes.
  if (!b.up.bytes.empty()) std::memcpy(upload.map, b.up.bytes.data(), b.up.bytes.size());
}

// Descriptor sets: one for the draws without a sampler, one per draw with a texture, a
// displacement map, a bump map or a shadow map.
void VulkanTarget::Impl::allocate_descriptor_sets(Batch& b) {
  std::uint32_t tex_draws = 0;
  for (const SceneJob& j : b.jobs)
    for (const DrawJob& d : j.draws) tex_draws += d.layout != 0;
  ensure_descriptor_pool(tex_draws + 1);
  const VkDescriptorSet plain_set = allocate_set(0, {nullptr, nullptr, nullptr, nullptr});
  const auto job = [&](int i) { return i >= 0 ? &b.textures[std::size_t(i)] : nullptr; };
  for (SceneJob& j : b.jobs)
    for (DrawJob& d : j.draws)
      d.set = d.layout != 0 ? allocate_set(d.layout, {job(d.texture), job(d.displacement), job(d.bump), job(d.shadow)})
                            : plain_set;
}

// A descriptor pool with room for `need` sets: a new one when the old one is too small, else the old one
// reset.
void VulkanTarget::Impl::ensure_descriptor_pool(std::uint32_t need) {
  if (dpool_sets < need || !dpool) {
    if (dpool) vkDestroyDescriptorPool(device, dpool, nullptr);
    dpool = VK_NULL_HANDLE;
    const std::uint32_t cap = std::max<std::uint32_t>(need * 2, 64);
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, cap},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cap}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = cap;
    pci.poolSizeCount = 2;
    pci.pPoolSizes = sizes;
    VKC(vkCreateDescriptorPool(device, &pci, nullptr, &dpool));
    dpool_sets = cap;
  } else {
    VKC(vkResetDescriptorPool(device, dpool, 0));
  }
}

// A set of layout `t`: the uniforms (a dynamic offset a draw) and each image the draw has at its
// binding (1 + k: the texture, the displacement map, the bump map, the shadow map).
VkDescriptorSet VulkanTarget::Impl::allocate_set(int t,
                                                 const std::array<const TextureJob*, shader::kSampledBindings>& image) {
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = dpool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &dsl[t];
  VkDescriptorSet set;
  VKC(vkAllocateDescriptorSets(device, &ai, &set));
  VkDescriptorBufferInfo bi{upload.buf, 0, sizeof(vk::DrawUniforms)};
  VkDescriptorImageInfo ii[shader::kSampledBindings] = {};
  VkWriteDescriptorSet w[shader::kSampledBindings + 1] = {};
  for (VkWriteDescriptorSet& e : w) e.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
  std::uint32_t n = 0;
  w[n].dstSet = set;
  w[n].dstBinding = 0;
  w[n].descriptorCount = 1;
  w[n].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
  w[n++].pBufferInfo = &bi;
  for (std::uint32_t k = 0; k < shader::kSampledBindings; ++k) {
    if (!image[k]) continue;
    ii[k] = {image[k]->sampler, image[k]->image.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    w[n].dstSet = set;
    w[n].dstBinding = 1 + k;
    w[n].descriptorCount = 1;
    w[n].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[n++].pImageInfo = &ii[k];
  }
  vkUpdateDescriptorSets(device, n, w, 0, nullptr);
  return set;
}

// The command buffer: texture uploads, then scene by scene its rendering and its copies to the
// read-back buffer, then the copies made visible to the host.
void VulkanTarget::Impl::record_commands(Batch& b) {
  VKC(vkResetCommandBuffer(cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VKC(vkBeginCommandBuffer(cmd, &bi));
  record_texture_uploads(b);
  for (const SceneJob& j : b.jobs) {
    begin_scene_rendering(j);
    for (const DrawJob& d : j.draws) record_draw(b, d);
    vkCmdEndRendering(cmd);
    copy_scene_to_readback(j);
  }
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
  VKC(vkEndCommandBuffer(cmd));
}

// Every texture's levels copied from the upload buffer, then made ready for the fragment shader.
void VulkanTarget::Impl::record_texture_uploads(const Batch& b) {
  for (const TextureJob& t : b.textures) {
    image_barrier(cmd, t.image.img, VK_IMAGE_ASPECT_COLOR_BIT, t.levels, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    vkCmdCopyBufferToImage(cmd, upload.buf, t.image.img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           std::uint32_t(t.regions.size()), t.regions.data());
    image_barrier(
        cmd, t.image.img, VK_IMAGE_ASPECT_COLOR_BIT, t.levels, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
        VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  }
}

// A scene's attachments made ready and its dynamic rendering begun (load-op clears), viewport and scissor
// set.
void VulkanTarget::Impl::begin_scene_rendering(const SceneJob& j) {
  const Attachments& a = *j.att;
  const VkImageAspectFlags ds_aspect = ds_aspect_of(a);
  // The previous scene's copy read these images: wait for it, then discard and clear.
  image_barrier(cmd, a.color.img, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
  if (ds_aspect)
    image_barrier(cmd, a.ds.img, ds_aspect, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, kFragmentTests,
                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
  const bool ms = a.samples > 1;
  if (ms) {  // the resolve images, written at the end of rendering (the resolve is a colour write)
    image_barrier(cmd, a.color_resolve.img, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                  VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
    if (ds_aspect)
      image_barrier(cmd, a.ds_resolve.img, ds_aspect, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | kFragmentTests,
                    VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
  }
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = a.color.view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue = j.clear_color;
  if (ms) {  // VK_RESOLVE_MODE_AVERAGE_BIT: the mean of the samples (docs/scene-format.md "framebuffer")
    ca.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
    ca.resolveImageView = a.color_resolve.view;
    ca.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  }
  VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  da.imageView = a.ds.view;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  da.clearValue = j.clear_ds;
  if (ms) {  // sample 0's depth and stencil (SAMPLE_ZERO: every device supports it)
    da.resolveMode = VK_RESOLVE_MODE_SAMPLE_ZERO_BIT;
    da.resolveImageView = a.ds_resolve.view;
    da.resolveImageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  }
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {a.width, a.height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  ri.pDepthAttachment = a.depth_aspect ? &da : nullptr;
  ri.pStencilAttachment = a.stencil_aspect ? &da : nullptr;
  vkCmdBeginRendering(cmd, &ri);
  vkCmdSetViewport(cmd, 0, 1, &j.viewport);
  vkCmdSetScissor(cmd, 0, 1, &j.scissor);
}

// One draw: its pipeline, dynamic state, descriptor set and vertex buffer, each only when it changes, then
// the draw.
void VulkanTarget::Impl::record_draw(Batch& b, const DrawJob& d) {
  if (d.pipeline != b.bound) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, d.pipeline);
    b.bound = d.pipeline;
  }
  set_dynamic_state(b, d.draw->state);
  const std::uint32_t dyn_off = std::uint32_t(d.ubo);
  if (d.set != b.bound_set || dyn_off != b.bound_off) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout[d.layout], 0, 1, &d.set, 1, &dyn_off);
    b.bound_set = d.set;
    b.bound_off = dyn_off;
  }
  if (d.vb != b.bound_vb) {
    vkCmdBindVertexBuffers(cmd, 0, 1, &upload.buf, &d.vb);
    b.bound_vb = d.vb;
  }
  if (d.indexed) {
    vkCmdBindIndexBuffer(cmd, upload.buf, d.ib, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, d.count, 1, 0, 0, 0);
  } else {
    vkCmdDraw(cmd, d.count, 1, 0, 0);
  }
}

// A draw's line width, depth bias, blend constants and stencil masks and references, each only when it
// differs from what the command buffer has.
void VulkanTarget::Impl::set_dynamic_state(Batch& b, const scene::State& st) {
  Dyn& dyn = b.dyn;
  const float lw = caps.wide_lines ? st.line_width : 1.0f;
  float bias[3] = {0, 0, 0};
  if (st.depth && st.depth->bias) {
    bias[0] = st.depth->bias->constant;
    bias[1] = caps.depth_bias_clamp ? st.depth->bias->clamp : 0.0f;
    bias[2] = st.depth->bias->slope;
  }
  float bc[4] = {0, 0, 0, 0};
  if (st.blend)
    for (int k = 0; k < 4; ++k) bc[k] = st.blend->constant[k];
  const scene::StencilFace sf{}, sb{};
  const scene::StencilFace& F = st.stencil ? st.stencil->front : sf;
  const scene::StencilFace& B = st.stencil ? st.stencil->back : sb;
  const std::uint32_t cmp[2] = {F.compare_mask, B.compare_mask}, wr[2] = {F.write_mask, B.write_mask},
                      ref[2] = {F.reference, B.reference};
  if (!dyn.valid || dyn.line_width != lw) vkCmdSetLineWidth(cmd, lw);
  if (!dyn.valid || std::memcmp(dyn.bias, bias, sizeof bias) != 0) vkCmdSetDepthBias(cmd, bias[0], bias[1], bias[2]);
  if (!dyn.valid || std::memcmp(dyn.blend, bc, sizeof bc) != 0) vkCmdSetBlendConstants(cmd, bc);
  for (int f = 0; f < 2; ++f) {
    const VkStencilFaceFlags face = f ? VK_STENCIL_FACE_BACK_BIT : VK_STENCIL_FACE_FRONT_BIT;
    if (!dyn.valid || dyn.cmp[f] != cmp[f]) vkCmdSetStencilCompareMask(cmd, face, cmp[f]);
    if (!dyn.valid || dyn.wr[f] != wr[f]) vkCmdSetStencilWriteMask(cmd, face, wr[f]);
    if (!dyn.valid || dyn.ref[f] != ref[f]) vkCmdSetStencilReference(cmd, face, ref[f]);
  }
  dyn.valid = true;
  dyn.line_width = lw;
  std::memcpy(dyn.bias, bias, sizeof bias);
  std::memcpy(dyn.blend, bc, sizeof bc);
  for (int f = 0; f < 2; ++f) dyn.cmp[f] = cmp[f], dyn.wr[f] = wr[f], dyn.ref[f] = ref[f];
}

// A scene's colour, depth and stencil copied to its places in the read-back buffer.
void VulkanTarget::Impl::copy_scene_to_readback(const SceneJob& j) {
  const Attachments& a = *j.att;
  const VkImageAspectFlags ds_aspect = ds_aspect_of(a);
  // A multisampled scene's image is its resolve.
  const VkImage color = a.samples > 1 ? a.color_resolve.img : a.color.img;
  const VkImage ds = a.samples > 1 ? a.ds_resolve.img : a.ds.img;
  image_barrier(cmd, color, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  VkBufferImageCopy r{};
  r.imageExtent = {a.width, a.height, 1};
  r.bufferOffset = j.rb_color;
  r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  vkCmdCopyImageToBuffer(cmd, color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
  if (ds_aspect) {
    image_barrier(cmd, ds, ds_aspect, 1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kFragmentTests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    if (a.depth_aspect) {
      r.bufferOffset = j.rb_depth;
      r.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
      vkCmdCopyImageToBuffer(cmd, ds, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
    }
    if (a.stencil_aspect) {
      r.bufferOffset = j.rb_stencil;
      r.imageSubresource = {VK_IMAGE_ASPECT_STENCIL_BIT, 0, 0, 1};
      vkCmdCopyImageToBuffer(cmd, ds, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
    }
  }
}

// One submission of the command buffer, and the wait for its fence.
void VulkanTarget::Impl::submit_and_wait() {
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VKC(vkResetFences(device, 1, &fence));
  VKC(vkQueueSubmit(queue, 1, &si, fence));
  const VkResult wr = vkWaitForFences(device, 1, &fence, VK_TRUE, 300ull * 1000 * 1000 * 1000);
  if (wr != VK_SUCCESS) throw VkError(wr, "vkWaitForFences");
}

// ---- 3. after the fence ----
// The batch's texture images, whether or not the GPU work succeeded.
void VulkanTarget::Impl::free_textures(Batch& b) {
  for (auto& t : b.textures) free_image(t.image);
  b.textures.clear();
}

namespace {

// A scene's framebuffer, in the scene's formats, from its places in the read-back buffer.
image::Framebuffer unpack_scene(const unsigned char* base, const SceneJob& j, const scene::Scene& s) {
  image::Framebuffer fb;
  fb.width = s.framebuffer.width;
  fb.height = s.framebuffer.height;
  fb.color_format = s.framebuffer.color;
  fb.depth_format = s.framebuffer.depth;
  fb.has_stencil = s.framebuffer.stencil;
  const std::size_t px = fb.pixels();
  if (fb.color_format == scene::ColorFormat::rgba8) {
    fb.color8.assign(base + j.rb_color, base + j.rb_color + px * 4);
  } else {
    fb.color32f.resize(px * 4);
    std::memcpy(fb.color32f.data(), base + j.rb_color, px * 16);
  }
  if (fb.depth_format != scene::DepthFormat::none) {
    fb.depth.resize(px);
    const unsigned char* d = base + j.rb_depth;
    if (depth_texel_bytes(j.att->ds_format) == 2) {
      for (std::size_t i = 0; i < px; ++i) {
        std::uint16_t v;
        std::memcpy(&v, d + i * 2, 2);
        fb.depth[i] = v;
      }
    } else {
      std::memcpy(fb.depth.data(), d, px * 4);
      if (fb.depth_format == scene::DepthFormat::d24)
        for (auto& v : fb.depth) v &= 0xffffffu;
    }
  }
  if (fb.has_stencil) fb.stencil.assign(base + j.rb_stencil, base + j.rb_stencil + px);
  return fb;
}

}  // namespace

// Every rendered scene's framebuffer read back.
void VulkanTarget::Impl::read_back(Batch& b) const {
  const auto* base = static_cast<const unsigned char*>(readback.map);
  for (const SceneJob& j : b.jobs) b.results[j.index].fb = unpack_scene(base, j, b.scenes[j.index]);
}

}  // namespace rasterproof::targets
