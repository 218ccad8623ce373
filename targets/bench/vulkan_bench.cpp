// Throughput of the Vulkan target: 1000 scenes of 64x64 with 8 triangles each through
// VulkanTarget::render_many, against a bare hand-written loop doing the same work on the same
// device (one command buffer: per scene a clear, one pipeline bind, one draw of 24 vertices, a
// copy of the colour attachment to a host buffer; one submission; then every image copied out
// of the mapped buffer). The ratio of the two is what the target adds (goal: at most 1.25).
// Run: vulkan_bench --benchmark_min_time=2
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include <benchmark/benchmark.h>
#include <unistd.h>
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fuzz/campaign_scene.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "targets/vulkan_shaders.hpp"
#include "targets/vulkan_target.hpp"

namespace {

using namespace rasterproof;

constexpr int kScenes = 1000, kSize = 64, kTriangles = 8;

std::vector<scene::Scene> make_scenes() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1, 1), c(0, 1);
  std::vector<scene::Scene> out;
  for (int i = 0; i < kScenes; ++i) {
    scene::Scene s;
    s.framebuffer.width = s.framebuffer.height = kSize;
    scene::Draw d;
    for (int t = 0; t < kTriangles * 3; ++t) {
      d.vertices.position.push_back({u(rng), u(rng), 0.5f, 1});
      d.vertices.color.push_back({c(rng), c(rng), c(rng), 1});
    }
    s.draws.push_back(d);
    out.push_back(std::move(s));
  }
  return out;
}

void check(VkResult r) {
  if (r != VK_SUCCESS) throw std::runtime_error("Vulkan call failed: " + std::to_string(r));
}

// The bare loop: the least a program must do for the same images.
struct Bare {
  VkInstance inst{};
  VkPhysicalDevice pd{};
  VkDevice dev{};
  VkQueue q{};
  VkCommandPool pool{};
  VkCommandBuffer cmd{};
  VkFence fence{};
  VkImage img{};
  VkDeviceMemory img_mem{};
  VkImageView view{};
  VkBuffer vb{}, rb{}, ub{};
  VkDeviceMemory vb_mem{}, rb_mem{}, ub_mem{};
  void *vb_map{}, *rb_map{};
  VkPipelineLayout layout{};
  VkDescriptorSetLayout dsl{};
  VkDescriptorPool dpool{};
  VkDescriptorSet set{};
  VkPipeline pipe{};
  VkPhysicalDeviceMemoryProperties mp{};

  std::uint32_t mem_type(std::uint32_t bits, VkMemoryPropertyFlags f) {
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & f) == f) return i;
    throw std::runtime_error("memory type");
  }
  void buffer(VkDeviceSize size, VkBufferUsageFlags usage, VkBuffer& b, VkDeviceMemory& m, void** map) {
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = size;
    ci.usage = usage;
    check(vkCreateBuffer(dev, &ci, nullptr, &b));
    VkMemoryRequirements r;
    vkGetBufferMemoryRequirements(dev, b, &r);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = r.size;
    ai.memoryTypeIndex =
        mem_type(r.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkAllocateMemory(dev, &ai, nullptr, &m));
    check(vkBindBufferMemory(dev, b, m, 0));
    void* p;
    check(vkMapMemory(dev, m, 0, VK_WHOLE_SIZE, 0, &p));
    if (map) *map = p;
  }

  Bare() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    check(vkCreateInstance(&ici, nullptr, &inst));
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(inst, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(inst, &n, pds.data());
    for (VkPhysicalDevice p : pds) {
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(p, &props);
      if (std::strstr(props.deviceName, "llvmpipe")) pd = p;
    }
    if (!pd) throw std::runtime_error("no lavapipe");
    vkGetPhysicalDeviceMemoryProperties(pd, &mp);
    float prio = 1;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &f13;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    check(vkCreateDevice(pd, &dci, nullptr, &dev));
    vkGetDeviceQueue(dev, 0, 0, &q);
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    check(vkCreateCommandPool(dev, &pci, nullptr, &pool));
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(dev, &cai, &cmd));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(dev, &fci, nullptr, &fence));
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = VK_FORMAT_R8G8B8A8_UNORM;
    ii.extent = {kSize, kSize, 1};
    ii.mipLevels = ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    check(vkCreateImage(dev, &ii, nullptr, &img));
    VkMemoryRequirements r;
    vkGetImageMemoryRequirements(dev, img, &r);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = r.size;
    ai.memoryTypeIndex = mem_type(r.memoryTypeBits, 0);
    check(vkAllocateMemory(dev, &ai, nullptr, &img_mem));
    check(vkBindImageMemory(dev, img, img_mem, 0));
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = ii.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    check(vkCreateImageView(dev, &vi, nullptr, &view));
    buffer(VkDeviceSize(kScenes) * kTriangles * 3 * targets::vk::kVertexStride, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, vb,
           vb_mem, &vb_map);
    buffer(VkDeviceSize(kScenes) * kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, rb, rb_mem, &rb_map);
    buffer(sizeof(targets::vk::DrawUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, ub, ub_mem, nullptr);
    // The same shaders the target generates for these draws (unlit, clip space).
    const targets::vk::ShaderKey key{};
    const auto src = targets::vk::generate_glsl(key);
    std::string err;
    const auto vs = targets::vk::compile_glsl(src.vertex, true, "bench.vert", err);
    const auto fs = targets::vk::compile_glsl(src.fragment, false, "bench.frag", err);
    VkShaderModule mods[2];
    for (int i = 0; i < 2; ++i) {
      VkShaderModuleCreateInfo sci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
      sci.codeSize = (i ? fs : vs).size() * 4;
      sci.pCode = (i ? fs : vs).data();
      check(vkCreateShaderModule(dev, &sci, nullptr, &mods[i]));
    }
    VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                                   VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dl.bindingCount = 1;
    dl.pBindings = &b;
    check(vkCreateDescriptorSetLayout(dev, &dl, nullptr, &dsl));
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &dsl;
    check(vkCreatePipelineLayout(dev, &pl, nullptr, &layout));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = &ps;
    check(vkCreateDescriptorPool(dev, &dpi, nullptr, &dpool));
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = dpool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &dsl;
    check(vkAllocateDescriptorSets(dev, &dai, &set));
    VkDescriptorBufferInfo dbi{ub, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    w.pBufferInfo = &dbi;
    vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
    VkPipelineShaderStageCreateInfo st[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                             {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    st[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    st[0].module = mods[0];
    st[0].pName = "main";
    st[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    st[1].module = mods[1];
    st[1].pName = "main";
    VkVertexInputBindingDescription bind{0, targets::vk::kVertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription at[6] = {
        {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
        {2, 0, VK_FORMAT_R32G32B32_SFLOAT, 32},   {3, 0, VK_FORMAT_R32G32_SFLOAT, 44},
        {4, 0, VK_FORMAT_R32G32B32_SFLOAT, 52},   {5, 0, VK_FORMAT_R32G32B32_SFLOAT, 64}};
    VkPipelineVertexInputStateCreateInfo vis{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vis.vertexBindingDescriptionCount = 1;
    vis.pVertexBindingDescriptions = &bind;
    vis.vertexAttributeDescriptionCount = 6;
    vis.pVertexAttributeDescriptions = at;
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkViewport vp{0, 0, kSize, kSize, 0, 1};
    VkRect2D sc{{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo vps{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vps.viewportCount = vps.scissorCount = 1;
    vps.pViewports = &vp;
    vps.pScissors = &sc;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.lineWidth = 1;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineColorBlendAttachmentState cba{};
    cba.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &cba;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    VkFormat cf = VK_FORMAT_R8G8B8A8_UNORM;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &cf;
    VkGraphicsPipelineCreateInfo gci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gci.pNext = &ri;
    gci.stageCount = 2;
    gci.pStages = st;
    gci.pVertexInputState = &vis;
    gci.pInputAssemblyState = &ia;
    gci.pViewportState = &vps;
    gci.pRasterizationState = &rs;
    gci.pMultisampleState = &ms;
    gci.pDepthStencilState = &ds;
    gci.pColorBlendState = &cb;
    gci.layout = layout;
    check(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gci, nullptr, &pipe));
    vkDestroyShaderModule(dev, mods[0], nullptr);
    vkDestroyShaderModule(dev, mods[1], nullptr);
  }
  ~Bare() {
    vkDeviceWaitIdle(dev);
    vkDestroyPipeline(dev, pipe, nullptr);
    vkDestroyDescriptorPool(dev, dpool, nullptr);
    vkDestroyPipelineLayout(dev, layout, nullptr);
    vkDestroyDescriptorSetLayout(dev, dsl, nullptr);
    for (VkBuffer b : {vb, rb, ub}) vkDestroyBuffer(dev, b, nullptr);
    for (VkDeviceMemory m : {vb_mem, rb_mem, ub_mem, img_mem}) vkFreeMemory(dev, m, nullptr);
    vkDestroyImageView(dev, view, nullptr);
    vkDestroyImage(dev, img, nullptr);
    vkDestroyFence(dev, fence, nullptr);
    vkDestroyCommandPool(dev, pool, nullptr);
    vkDestroyDevice(dev, nullptr);
    vkDestroyInstance(inst, nullptr);
  }

  void barrier(VkImageLayout from, VkImageLayout to, VkPipelineStageFlags s, VkAccessFlags sa, VkPipelineStageFlags d,
               VkAccessFlags da) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = sa;
    b.dstAccessMask = da;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = img;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, s, d, 0, 0, nullptr, 0, nullptr, 1, &b);
  }

  // One run: upload all vertices, record and submit every scene, copy every image out.
  void run(const std::vector<scene::Scene>& scenes, std::vector<std::vector<std::uint8_t>>& out) {
    auto* v = static_cast<float*>(vb_map);
    for (const auto& s : scenes)
      for (std::size_t i = 0; i < s.draws[0].vertices.position.size(); ++i) {
        float f[20] = {};
        std::memcpy(f, s.draws[0].vertices.position[i].data(), 16);
        std::memcpy(f + 4, s.draws[0].vertices.color[i].data(), 16);
        std::memcpy(v, f, sizeof f);
        v += 20;
      }
    check(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &bi));
    for (int i = 0; i < kScenes; ++i) {
      barrier(VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
              VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
      VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      ca.imageView = view;
      ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      ca.clearValue.color = {{0, 0, 0, 1}};
      VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
      ri.renderArea = {{0, 0}, {kSize, kSize}};
      ri.layerCount = 1;
      ri.colorAttachmentCount = 1;
      ri.pColorAttachments = &ca;
      vkCmdBeginRendering(cmd, &ri);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
      const VkDeviceSize off = VkDeviceSize(i) * kTriangles * 3 * targets::vk::kVertexStride;
      vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &off);
      vkCmdDraw(cmd, kTriangles * 3, 1, 0, 0);
      vkCmdEndRendering(cmd);
      barrier(VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
              VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
      VkBufferImageCopy r{};
      r.bufferOffset = VkDeviceSize(i) * kSize * kSize * 4;
      r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      r.imageExtent = {kSize, kSize, 1};
      vkCmdCopyImageToBuffer(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, rb, 1, &r);
    }
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
    check(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    check(vkResetFences(dev, 1, &fence));
    check(vkQueueSubmit(q, 1, &si, fence));
    check(vkWaitForFences(dev, 1, &fence, VK_TRUE, UINT64_MAX));
    const auto* p = static_cast<const std::uint8_t*>(rb_map);
    for (int i = 0; i < kScenes; ++i)
      out[std::size_t(i)].assign(p + std::size_t(i) * kSize * kSize * 4, p + std::size_t(i + 1) * kSize * kSize * 4);
  }
};

void BM_BareSubmitReadBack(benchmark::State& state) {
  const auto scenes = make_scenes();
  Bare bare;
  std::vector<std::vector<std::uint8_t>> out(kScenes);
  for (auto _ : state) {
    bare.run(scenes, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kScenes);
}

// A fresh lavapipe target, or the benchmark skipped with the reason.
std::unique_ptr<targets::VulkanTarget> target_or_skip(benchmark::State& state) {
  std::string err;
  auto t = targets::make_vulkan_target({}, err);
  if (!t) state.SkipWithError(err.c_str());
  return t;
}

void BM_VulkanTargetRenderMany(benchmark::State& state) {
  const auto scenes = make_scenes();
  auto t = target_or_skip(state);
  if (!t) return;
  t->render_many(scenes);  // warm the shader and pipeline caches
  for (auto _ : state) {
    auto r = t->render_many(scenes);
    if (!r[0].ok()) state.SkipWithError(r[0].message.c_str());
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * kScenes);
}

// The judge of one case as a campaign's worker does it (gate/run_case.cpp): the reference render,
// then the judge of the target's image under the target's profile.
// Without the reference the judge still decides every pixel; only the exact/permitted split of
// the passing pixels needs it.
bool judge_case(const scene::Scene& s, const image::Framebuffer& fb, const oracles::PrecisionProfile& p,
                bool with_reference = true) {
  if (!with_reference) return oracles::judge(s, fb, nullptr, p).clean();
  const image::Framebuffer ref = pipeline::render(s, pipeline::RenderOptions{});
  return oracles::judge(s, fb, &ref, p).clean();
}

// Reference render + judge of each scene alone (the images from one render_many).
void BM_JudgeOnly(benchmark::State& state) {
  const auto scenes = make_scenes();
  auto t = target_or_skip(state);
  if (!t) return;
  const auto r = t->render_many(scenes);
  const oracles::PrecisionProfile p = t->profile();
  std::size_t clean = 0;
  for (auto _ : state)
    for (std::size_t i = 0; i < scenes.size(); ++i) clean += judge_case(scenes[i], r[i].fb, p, state.range(0) != 0);
  state.counters["clean"] = double(clean) / double(state.iterations() * kScenes);
  state.SetItemsProcessed(state.iterations() * kScenes);
}

// End to end, as a campaign's worker pair spends its two cores: generate a batch, render it with
// render_many (one submission), judge it on a second thread while the next batch renders.
// Arguments: the batch size; LP_NUM_THREADS for this target's device (-1: lavapipe's default, a
// thread a core; 0: lavapipe renders on the calling thread, leaving the other core to the judge);
// whether the judge renders the reference (1) as the gate does, or not (0) as campaigns do; the
// judge's threads (1; or 2, each half of the batch, so that neither core waits while lavapipe
// renders on the calling thread).
void BM_EndToEndGenerateRenderJudge(benchmark::State& state) {
  const std::size_t batch = std::size_t(state.range(0));
  const bool with_reference = state.range(2) != 0;
  const std::size_t judges = std::size_t(std::max<std::int64_t>(1, state.range(3)));
  if (state.range(1) >= 0) setenv("LP_NUM_THREADS", std::to_string(state.range(1)).c_str(), 1);
  auto t = target_or_skip(state);
  unsetenv("LP_NUM_THREADS");
  if (!t) return;
  t->render_many(make_scenes());  // warm the shader and pipeline caches
  const oracles::PrecisionProfile p = t->profile();
  std::size_t clean = 0;
  for (auto _ : state) {
    std::vector<scene::Scene> next = make_scenes();  // generation: a fresh set every iteration
    std::vector<std::thread> judge;
    std::vector<scene::Scene> judged_scenes;
    std::vector<targets::RenderResult> judged;
    std::atomic<std::size_t> ok{0};
    const auto join = [&] {
      for (std::thread& j : judge) j.join();
      judge.clear();
    };
    for (std::size_t at = 0; at < next.size(); at += batch) {
      std::vector<scene::Scene> b(next.begin() + std::ptrdiff_t(at),
                                  next.begin() + std::ptrdiff_t(std::min(next.size(), at + batch)));
      std::vector<targets::RenderResult> r = t->render_many(b);
      join();
      judged_scenes = std::move(b);
      judged = std::move(r);
      for (std::size_t k = 0; k < judges; ++k)
        judge.emplace_back([&, k] {
          for (std::size_t i = k; i < judged.size(); i += judges)
            ok += judge_case(judged_scenes[i], judged[i].fb, p, with_reference);
        });
    }
    join();
    clean += ok;
  }
  state.counters["clean"] = double(clean) / double(state.iterations() * kScenes);
  state.SetItemsProcessed(state.iterations() * kScenes);
}

// The campaign's own cases (fuzz/campaign_scene.hpp: the sound mixture, seeds 1..N) rendered in
// batches of 32 on a fresh target each iteration (a fresh worker): what shader variants and
// pipelines cost a campaign. Argument: 0, the disk cache (targets/vulkan_disk_cache.hpp) empty
// each time (a first run); 1, kept from an earlier run. Counters per case: shader pairs and
// pipelines created, seconds in shader compilation and in vkCreateGraphicsPipelines.
void BM_CampaignCasesFreshTarget(benchmark::State& state) {
  constexpr std::uint64_t kCases = 256;
  std::vector<scene::Scene> cases;
  for (std::uint64_t k = 1; k <= kCases; ++k) cases.push_back(fuzz::campaign_scene(k, fuzz::kSoundMixture));
  std::size_t shaders = 0, pipelines = 0;
  double shader_s = 0, pipeline_s = 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rasterproof-bench-cache-" + std::to_string(::getpid()));
  setenv("RASTERPROOF_CACHE_DIR", dir.c_str(), 1);
  if (state.range(0) == 1) {  // an earlier run fills the cache
    std::string err;
    if (auto t = targets::make_vulkan_target({}, err)) t->render_many(cases);
  }
  for (auto _ : state) {
    if (state.range(0) == 0) std::filesystem::remove_all(dir);
    std::string err;
    auto t = targets::make_vulkan_target({}, err);
    if (!t) {
      state.SkipWithError(err.c_str());
      return;
    }
    for (std::size_t at = 0; at < cases.size(); at += 32)
      benchmark::DoNotOptimize(
          t->render_many(std::span(cases).subspan(at, std::min<std::size_t>(32, cases.size() - at))));
    shaders += t->shaders_compiled();
    pipelines += t->pipelines_created();
    shader_s += t->compile_stats().shader_seconds;
    pipeline_s += t->compile_stats().pipeline_seconds;
  }
  std::filesystem::remove_all(dir);
  unsetenv("RASTERPROOF_CACHE_DIR");
  const double n = double(state.iterations() * kCases);
  state.counters["shaders_per_case"] = double(shaders) / n;
  state.counters["pipelines_per_case"] = double(pipelines) / n;
  state.counters["shader_ms_per_case"] = 1e3 * shader_s / n;
  state.counters["pipeline_ms_per_case"] = 1e3 * pipeline_s / n;
  state.SetItemsProcessed(state.iterations() * std::int64_t(kCases));
}

BENCHMARK(BM_BareSubmitReadBack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VulkanTargetRenderMany)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CampaignCasesFreshTarget)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_JudgeOnly)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EndToEndGenerateRenderJudge)
    ->Args({100, -1, 1, 1})
    ->Args({100, -1, 0, 1})
    ->Args({100, 0, 0, 1})
    ->Args({100, 0, 0, 2})
    ->Args({100, 1, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
