// The Vulkan target's resources (VulkanTarget::Impl): memory types, host-visible buffers, images with
// their views, the colour and depth/stencil attachments of a framebuffer (kept from batch to batch,
// the least recently used dropped), shader modules (cached by ShaderKey, SPIR-V from the disk cache
// of targets/vulkan_disk_cache.hpp when it has it), graphics pipelines (cached by the state that is
// not dynamic) and samplers (cached by their parameters).
#include <algorithm>
#include <chrono>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

// Vulkan structs are initialised as {sType} with the rest zero: that is the idiom, not a slip.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include "targets/vulkan_disk_cache.hpp"
#include "targets/vulkan_impl.hpp"
#include "targets/vulkan_shaders.hpp"

namespace rasterproof::targets::vk {

// A standard border colour equal to `b`, or nullopt (needs a custom border colour).
std::optional<VkBorderColor> standard_border(const scene::Vec4& b) {
  if (b == scene::Vec4{0, 0, 0, 0}) return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
  if (b == scene::Vec4{0, 0, 0, 1}) return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
  if (b == scene::Vec4{1, 1, 1, 1}) return VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  return std::nullopt;
}

}  // namespace rasterproof::targets::vk

namespace rasterproof::targets {

using namespace vk;  // the target's internals (targets/vulkan_impl.hpp)

namespace {

bool format_has_depth(VkFormat f) {
  return f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_D16_UNORM_S8_UINT || f == VK_FORMAT_X8_D24_UNORM_PACK32 ||
         f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}
bool format_has_stencil(VkFormat f) {
  return f == VK_FORMAT_S8_UINT || f == VK_FORMAT_D16_UNORM_S8_UINT || f == VK_FORMAT_D24_UNORM_S8_UINT ||
         f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

// ---- enum mappings ----
VkCompareOp vk_compare(scene::CompareOp o) { return VkCompareOp(int(o)); }       // same order
VkStencilOp vk_stencil(scene::StencilOp o) { return VkStencilOp(int(o)); }       // same order
VkBlendOp vk_blend_op(scene::BlendOp o) { return VkBlendOp(int(o)); }            // same order
VkBlendFactor vk_factor(scene::BlendFactor f) { return VkBlendFactor(int(f)); }  // same order
static_assert(int(VK_COMPARE_OP_GREATER_OR_EQUAL) == int(scene::CompareOp::greater_or_equal));
static_assert(int(VK_STENCIL_OP_DECREMENT_AND_WRAP) == int(scene::StencilOp::decrement_and_wrap));
static_assert(int(VK_BLEND_OP_MAX) == int(scene::BlendOp::max));
static_assert(int(VK_BLEND_FACTOR_SRC_ALPHA_SATURATE) == int(scene::BlendFactor::src_alpha_saturate));

VkPrimitiveTopology vk_topology(scene::Topology t) {
  switch (t) {
    case scene::Topology::point_list: return VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
    case scene::Topology::line_list: return VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
    case scene::Topology::line_strip: return VK_PRIMITIVE_TOPOLOGY_LINE_STRIP;
    case scene::Topology::triangle_list: return VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    case scene::Topology::triangle_strip: return VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP;
    case scene::Topology::triangle_fan: return VK_PRIMITIVE_TOPOLOGY_TRIANGLE_FAN;
  }
  return VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
}

VkSamplerAddressMode vk_address(scene::AddressMode a) {
  switch (a) {
    case scene::AddressMode::repeat: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    case scene::AddressMode::mirrored_repeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case scene::AddressMode::clamp_to_edge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case scene::AddressMode::clamp_to_border: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    case scene::AddressMode::mirror_clamp_to_edge: return VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE;
  }
  return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

// ---- pipeline state ----
// The pipeline cache's key: the shader key and every state the pipeline bakes in (the rest is
// dynamic state).
std::string pipeline_key(const ShaderKey& key, const scene::State& st, scene::Topology topo, const Attachments& att) {
  std::ostringstream ks;
  ks << key.str() << "|t" << int(topo) << "p" << int(st.polygon_mode) << "c" << int(st.cull) << "f"
     << int(st.front_face) << "v" << int(st.provoking_vertex) << "F" << att.color_format << "D" << att.ds_format << "S"
     << att.samples;
  if (st.depth)
    ks << "d" << st.depth->test << st.depth->write << int(st.depth->compare) << bool(st.depth->bias) << st.depth->clamp;
  if (st.stencil) {
    for (const scene::StencilFace* f : {&st.stencil->front, &st.stencil->back})
      ks << "s" << int(f->fail) << int(f->pass) << int(f->depth_fail) << int(f->compare);
  }
  if (st.blend)
    ks << "b" << int(st.blend->color.src) << int(st.blend->color.dst) << int(st.blend->color.op)
       << int(st.blend->alpha.src) << int(st.blend->alpha.dst) << int(st.blend->alpha.op);
  ks << "m" << st.write_mask.r << st.write_mask.g << st.write_mask.b << st.write_mask.a;
  return ks.str();
}

// The create-info structures of one graphics pipeline (pipelines.adoc §Graphics Pipelines), some
// pointing at others: filled in place, never copied.
struct PipelineState {
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  VkVertexInputBindingDescription bind{0, vk::kVertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attrs[6] = {
      {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
      {2, 0, VK_FORMAT_R32G32B32_SFLOAT, 32},   {3, 0, VK_FORMAT_R32G32_SFLOAT, 44},
      {4, 0, VK_FORMAT_R32G32B32_SFLOAT, 52},   {5, 0, VK_FORMAT_R32G32B32_SFLOAT, 64}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  VkPipelineRasterizationProvokingVertexStateCreateInfoEXT pv{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_PROVOKING_VERTEX_STATE_CREATE_INFO_EXT};
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineColorBlendAttachmentState cba{};
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  const VkDynamicState dyn[8] = {VK_DYNAMIC_STATE_VIEWPORT,           VK_DYNAMIC_STATE_SCISSOR,
                                 VK_DYNAMIC_STATE_LINE_WIDTH,         VK_DYNAMIC_STATE_DEPTH_BIAS,
                                 VK_DYNAMIC_STATE_BLEND_CONSTANTS,    VK_DYNAMIC_STATE_STENCIL_COMPARE_MASK,
                                 VK_DYNAMIC_STATE_STENCIL_WRITE_MASK, VK_DYNAMIC_STATE_STENCIL_REFERENCE};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};

  PipelineState() = default;
  PipelineState(const PipelineState&) = delete;
  PipelineState& operator=(const PipelineState&) = delete;
};

void set_shader_stages(PipelineState& p, VkShaderModule vs, VkShaderModule fs) {
  p.stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  p.stages[0].module = vs;
  p.stages[0].pName = "main";
  p.stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  p.stages[1].module = fs;
  p.stages[1].pName = "main";
}

// The packed vertex (targets/vulkan_shaders.hpp, kVertexStride), the topology, one viewport and
// one scissor (both dynamic).
void set_vertex_input(PipelineState& p, scene::Topology topo) {
  p.vi.vertexBindingDescriptionCount = 1;
  p.vi.pVertexBindingDescriptions = &p.bind;
  p.vi.vertexAttributeDescriptionCount = 6;
  p.vi.pVertexAttributeDescriptions = p.attrs;
  p.ia.topology = vk_topology(topo);
  p.vp.viewportCount = 1;
  p.vp.scissorCount = 1;
}

// Rasterization (with the provoking vertex mode when it is the last), single sampling until the
// attachments say otherwise (pipeline_for).
void set_rasterization(PipelineState& p, const scene::State& st) {
  if (st.provoking_vertex == scene::ProvokingVertex::last) {
    p.pv.provokingVertexMode = VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT;
    p.rs.pNext = &p.pv;
  }
  p.rs.depthClampEnable = st.depth && st.depth->clamp;
  p.rs.polygonMode = st.polygon_mode == scene::PolygonMode::line    ? VK_POLYGON_MODE_LINE
                     : st.polygon_mode == scene::PolygonMode::point ? VK_POLYGON_MODE_POINT
                                                                    : VK_POLYGON_MODE_FILL;
  p.rs.cullMode = VkCullModeFlags(int(st.cull));  // none, front, back, front_and_back
  p.rs.frontFace = st.front_face == scene::FrontFace::ccw ? VK_FRONT_FACE_COUNTER_CLOCKWISE : VK_FRONT_FACE_CLOCKWISE;
  p.rs.depthBiasEnable = st.depth && st.depth->bias;
  p.rs.lineWidth = 1;
  p.ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
}

VkStencilOpState vk_stencil_face(const scene::StencilFace& f) {
  VkStencilOpState o{};
  o.failOp = vk_stencil(f.fail);
  o.passOp = vk_stencil(f.pass);
  o.depthFailOp = vk_stencil(f.depth_fail);
  o.compareOp = vk_compare(f.compare);
  return o;
}

// The depth and stencil tests, each where the attachments have its aspect.
void set_depth_stencil(PipelineState& p, const scene::State& st, const Attachments& att) {
  if (st.depth && st.depth->test && att.depth_aspect) {
    p.ds.depthTestEnable = VK_TRUE;
    p.ds.depthWriteEnable = st.depth->write;
    p.ds.depthCompareOp = vk_compare(st.depth->compare);
  }
  if (st.stencil && att.stencil_aspect) {
    p.ds.stencilTestEnable = VK_TRUE;
    p.ds.front = vk_stencil_face(st.stencil->front);
    p.ds.back = vk_stencil_face(st.stencil->back);
  }
}

// Blending and the colour write mask of the one colour attachment.
void set_color_blend(PipelineState& p, const scene::State& st) {
  if (st.blend) {
    p.cba.blendEnable = VK_TRUE;
    p.cba.srcColorBlendFactor = vk_factor(st.blend->color.src);
    p.cba.dstColorBlendFactor = vk_factor(st.blend->color.dst);
    p.cba.colorBlendOp = vk_blend_op(st.blend->color.op);
    p.cba.srcAlphaBlendFactor = vk_factor(st.blend->alpha.src);
    p.cba.dstAlphaBlendFactor = vk_factor(st.blend->alpha.dst);
    p.cba.alphaBlendOp = vk_blend_op(st.blend->alpha.op);
  }
  p.cba.colorWriteMask =
      (st.write_mask.r ? VK_COLOR_COMPONENT_R_BIT : 0) | (st.write_mask.g ? VK_COLOR_COMPONENT_G_BIT : 0) |
      (st.write_mask.b ? VK_COLOR_COMPONENT_B_BIT : 0) | (st.write_mask.a ? VK_COLOR_COMPONENT_A_BIT : 0);
  p.cb.attachmentCount = 1;
  p.cb.pAttachments = &p.cba;
}

// The dynamic states, and the attachments' formats for dynamic rendering.
void set_dynamic_and_rendering(PipelineState& p, const Attachments& att) {
  p.dy.dynamicStateCount = std::uint32_t(std::size(p.dyn));
  p.dy.pDynamicStates = p.dyn;
  p.ri.colorAttachmentCount = 1;
  p.ri.pColorAttachmentFormats = &att.color_format;
  p.ri.depthAttachmentFormat = att.depth_aspect ? att.ds_format : VK_FORMAT_UNDEFINED;
  p.ri.stencilAttachmentFormat = att.stencil_aspect ? att.ds_format : VK_FORMAT_UNDEFINED;
}

VkGraphicsPipelineCreateInfo pipeline_create_info(const PipelineState& p, VkPipelineLayout layout) {
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.pNext = &p.ri;
  ci.stageCount = 2;
  ci.pStages = p.stages;
  ci.pVertexInputState = &p.vi;
  ci.pInputAssemblyState = &p.ia;
  ci.pViewportState = &p.vp;
  ci.pRasterizationState = &p.rs;
  ci.pMultisampleState = &p.ms;
  ci.pDepthStencilState = &p.ds;
  ci.pColorBlendState = &p.cb;
  ci.pDynamicState = &p.dy;
  ci.layout = layout;
  return ci;
}

}  // namespace

// ---- memory ----
std::uint32_t VulkanTarget::Impl::memory_type(std::uint32_t bits, VkMemoryPropertyFlags want,
                                              VkMemoryPropertyFlags fallback) {
  for (VkMemoryPropertyFlags f : {want, fallback})
    for (std::uint32_t i = 0; i < memprops.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (memprops.memoryTypes[i].propertyFlags & f) == f) return i;
  throw VkError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "no suitable memory type");
}

Buffer VulkanTarget::Impl::make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
  Buffer b;
  b.size = size;
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = size;
  ci.usage = usage;
  VKC(vkCreateBuffer(device, &ci, nullptr, &b.buf));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device, b.buf, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  const VkMemoryPropertyFlags hv = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  ai.memoryTypeIndex = memory_type(req.memoryTypeBits, hv | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, hv);
  const VkResult r = vkAllocateMemory(device, &ai, nullptr, &b.mem);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(device, b.buf, nullptr);
    throw VkError(r, "vkAllocateMemory (buffer of " + std::to_string(size) + " bytes)");
  }
  VKC(vkBindBufferMemory(device, b.buf, b.mem, 0));
  VKC(vkMapMemory(device, b.mem, 0, VK_WHOLE_SIZE, 0, &b.map));
  return b;
}
void VulkanTarget::Impl::free_buffer(Buffer& b) {
  if (b.buf) vkDestroyBuffer(device, b.buf, nullptr);
  if (b.mem) vkFreeMemory(device, b.mem, nullptr);
  b = Buffer{};
}
void VulkanTarget::Impl::ensure_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage) {
  if (b.size >= size) return;
  free_buffer(b);
  b = make_buffer(std::max<VkDeviceSize>(size + size / 2, 1 << 20), usage);
}

Image VulkanTarget::Impl::make_image(std::uint32_t w, std::uint32_t h, std::uint32_t levels, VkFormat f,
                                     VkImageUsageFlags usage, VkImageAspectFlags aspect, std::uint32_t samples) {
  Image im;
  im.format = f;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = f;
  ci.extent = {w, h, 1};
  ci.mipLevels = levels;
  ci.arrayLayers = 1;
  ci.samples = VkSampleCountFlagBits(samples);
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = usage;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VKC(vkCreateImage(device, &ci, nullptr, &im.img));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device, im.img, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
  const VkResult r = vkAllocateMemory(device, &ai, nullptr, &im.mem);
  if (r != VK_SUCCESS) {
    vkDestroyImage(device, im.img, nullptr);
    throw VkError(r, "vkAllocateMemory (image " + std::to_string(w) + "x" + std::to_string(h) + ")");
  }
  VKC(vkBindImageMemory(device, im.img, im.mem, 0));
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = im.img;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = f;
  vi.subresourceRange = {aspect, 0, levels, 0, 1};
  VKC(vkCreateImageView(device, &vi, nullptr, &im.view));
  return im;
}
void VulkanTarget::Impl::free_image(Image& im) {
  if (im.view) vkDestroyImageView(device, im.view, nullptr);
  if (im.img) vkDestroyImage(device, im.img, nullptr);
  if (im.mem) vkFreeMemory(device, im.mem, nullptr);
  im = Image{};
}
void VulkanTarget::Impl::destroy_attachments(Attachments& a) {
  free_image(a.color);
  free_image(a.ds);
  free_image(a.color_resolve);
  free_image(a.ds_resolve);
}

// ---- the caches' bounds ----
namespace {

// Destroys the least recently used entries of m (by the batch that last used them) down to
// cap / 2 once it holds more than cap.
template <class Map, class Destroy>
void trim(Map& m, std::size_t cap, Destroy destroy) {
  if (m.size() <= cap) return;
  std::vector<std::pair<std::uint64_t, std::string>> order;
  order.reserve(m.size());
  for (const auto& [k, c] : m) order.emplace_back(c.batch, k);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size() - cap / 2; ++i) {
    auto it = m.find(order[i].second);
    destroy(it->second.value);
    m.erase(it);
  }
}

}  // namespace

// The cached value of key k, marked as used by this batch; null when there is none.
template <class Map>
auto* VulkanTarget::Impl::cached(Map& m, const std::string& k) {
  const auto it = m.find(k);
  if (it == m.end()) return static_cast<decltype(&it->second.value)>(nullptr);
  it->second.batch = batch_counter;
  return &it->second.value;
}

void VulkanTarget::Impl::trim_caches() {
  trim(pipelines, kMaxPipelines, [&](VkPipeline p) { vkDestroyPipeline(device, p, nullptr); });
  trim(shaders, kMaxShaders, [&](const std::pair<VkShaderModule, VkShaderModule>& m) {
    vkDestroyShaderModule(device, m.first, nullptr);
    vkDestroyShaderModule(device, m.second, nullptr);
  });
  trim(samplers, kMaxSamplers, [&](VkSampler smp) { vkDestroySampler(device, smp, nullptr); });
}

// ---- shaders and pipelines ----
std::pair<VkShaderModule, VkShaderModule> VulkanTarget::Impl::shader_pair(const vk::ShaderKey& key) {
  const std::string k = key.str();
  if (const auto* c = cached(shaders, k)) return *c;
  const vk::ShaderSources src = vk::generate_glsl(key);
  std::string err;
  auto make = [&](const std::string& glsl, bool vert) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> spv;
    if (auto cached = vk::load_spirv(glsl, vert)) {
      spv = std::move(*cached);
      ++stats.spirv_from_disk;
    } else {
      spv = vk::compile_glsl(glsl, vert, k + (vert ? ".vert" : ".frag"), err);
      if (spv.empty()) throw std::runtime_error(err);
      vk::store_spirv(glsl, vert, spv);
    }
    stats.shader_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = spv.size() * 4;
    ci.pCode = spv.data();
    VkShaderModule m;
    VKC(vkCreateShaderModule(device, &ci, nullptr, &m));
    return m;
  };
  const VkShaderModule v = make(src.vertex, true);
  VkShaderModule f;
  try {
    f = make(src.fragment, false);
  } catch (...) {
    vkDestroyShaderModule(device, v, nullptr);
    throw;
  }
  shaders[k] = {{v, f}, batch_counter};
  return {v, f};
}

VkPipeline VulkanTarget::Impl::pipeline_for(const vk::ShaderKey& key, const scene::Draw& d, scene::Topology topo,
                                            const Attachments& att) {
  const scene::State& st = d.state;
  const std::string k = pipeline_key(key, st, topo, att);
  if (const auto* c = cached(pipelines, k)) return *c;

  const auto [vs, fs] = shader_pair(key);
  PipelineState ps;
  set_shader_stages(ps, vs, fs);
  set_vertex_input(ps, topo);
  set_rasterization(ps, st);
  ps.ms.rasterizationSamples = VkSampleCountFlagBits(att.samples);
  set_depth_stencil(ps, st, att);
  set_color_blend(ps, st);
  set_dynamic_and_rendering(ps, att);
  const VkGraphicsPipelineCreateInfo ci = pipeline_create_info(ps, layout[descriptor_layout(key)]);
  VkPipeline p;
  const auto t0 = std::chrono::steady_clock::now();
  VKC(vkCreateGraphicsPipelines(device, pcache, 1, &ci, nullptr, &p));
  stats.pipeline_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pipelines[k] = {p, batch_counter};
  return p;
}

VkSampler VulkanTarget::Impl::sampler_for(const scene::Sampler& s, std::uint32_t levels) {
  std::ostringstream ks;
  ks << int(s.address[0]) << int(s.address[1]) << int(s.mag) << int(s.min) << int(s.mip) << " " << s.lod_bias << " "
     << s.min_lod << " " << s.max_lod << " " << s.anisotropy << " " << s.border[0] << " " << s.border[1] << " "
     << s.border[2] << " " << s.border[3] << " " << levels;
  const std::string k = ks.str();
  if (const auto* c = cached(samplers, k)) return *c;
  VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  ci.magFilter = s.mag == scene::Filter::linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  ci.minFilter = s.min == scene::Filter::linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  ci.mipmapMode = s.mip == scene::MipMode::linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
  ci.addressModeU = vk_address(s.address[0]);
  ci.addressModeV = vk_address(s.address[1]);
  ci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  const float maxb = caps.limits.maxSamplerLodBias;
  ci.mipLodBias = std::clamp(s.lod_bias, -maxb, maxb);
  if (s.anisotropy > 1 && caps.anisotropy) {
    ci.anisotropyEnable = VK_TRUE;
    ci.maxAnisotropy = std::min(s.anisotropy, caps.limits.maxSamplerAnisotropy);
  }
  // mip none: the base level only, minification still decided by lambda (maxLod 0.25 with
  // nearest mip selection, the spec's idiom; docs/pipeline.md "Mipmaps").
  if (s.mip == scene::MipMode::none) {
    ci.minLod = std::min(s.min_lod, 0.25f);
    ci.maxLod = std::min(s.max_lod, 0.25f);
  } else {
    ci.minLod = s.min_lod;
    ci.maxLod = s.max_lod;
  }
  VkSamplerCustomBorderColorCreateInfoEXT cbc{VK_STRUCTURE_TYPE_SAMPLER_CUSTOM_BORDER_COLOR_CREATE_INFO_EXT};
  if (auto b = standard_border(s.border)) {
    ci.borderColor = *b;
  } else {
    ci.borderColor = VK_BORDER_COLOR_FLOAT_CUSTOM_EXT;
    for (int i = 0; i < 4; ++i) cbc.customBorderColor.float32[i] = s.border[i];
    cbc.format = VK_FORMAT_UNDEFINED;
    ci.pNext = &cbc;
  }
  VkSampler smp;
  VKC(vkCreateSampler(device, &ci, nullptr, &smp));
  samplers[k] = {smp, batch_counter};
  return smp;
}

Attachments& VulkanTarget::Impl::attachments_for(const scene::Framebuffer& fb) {
  const VkFormat cf =
      fb.color == scene::ColorFormat::rgba32f ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM;
  const VkFormat dsf = (fb.depth == scene::DepthFormat::none && !fb.stencil)
                           ? VK_FORMAT_UNDEFINED
                           : caps.ds_format[int(fb.depth)][fb.stencil ? 1 : 0];
  if ((fb.depth != scene::DepthFormat::none || fb.stencil) && dsf == VK_FORMAT_UNDEFINED)
    throw SkipError("no depth/stencil format for this framebuffer");
  const std::string key = std::to_string(fb.width) + "x" + std::to_string(fb.height) + ":" + std::to_string(cf) + ":" +
                          std::to_string(dsf) + ":" + std::to_string(fb.samples);
  auto it = attachments.find(key);
  if (it != attachments.end()) {
    it->second.last_used = batch_counter;
    return it->second;
  }
  // Keep the cache small: drop attachments not used by this batch when there are many.
  if (attachments.size() >= 8) {
    for (auto i = attachments.begin(); i != attachments.end();) {
      if (i->second.last_used != batch_counter) {
        destroy_attachments(i->second);
        i = attachments.erase(i);
      } else {
        ++i;
      }
    }
  }
  Attachments a;
  a.width = fb.width;
  a.height = fb.height;
  a.color_format = cf;
  a.ds_format = dsf;
  a.last_used = batch_counter;
  a.samples = fb.samples;
  const bool ms = fb.samples > 1;
  const VkImageUsageFlags color_use = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const VkImageUsageFlags ds_use = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  try {
    a.color = make_image(fb.width, fb.height, 1, cf, color_use, VK_IMAGE_ASPECT_COLOR_BIT, fb.samples);
    if (ms) a.color_resolve = make_image(fb.width, fb.height, 1, cf, color_use, VK_IMAGE_ASPECT_COLOR_BIT);
    if (dsf != VK_FORMAT_UNDEFINED) {
      a.depth_aspect = format_has_depth(dsf);
      a.stencil_aspect = format_has_stencil(dsf);
      const VkImageAspectFlags asp =
          (a.depth_aspect ? VK_IMAGE_ASPECT_DEPTH_BIT : 0) | (a.stencil_aspect ? VK_IMAGE_ASPECT_STENCIL_BIT : 0);
      a.ds = make_image(fb.width, fb.height, 1, dsf, ds_use, asp, fb.samples);
      if (ms) a.ds_resolve = make_image(fb.width, fb.height, 1, dsf, ds_use, asp);
    }
  } catch (...) {
    destroy_attachments(a);
    throw;
  }
  return attachments[key] = a;
}

}  // namespace rasterproof::targets
