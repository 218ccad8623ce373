// Minimal headless Vulkan program (no rasterproof code) for the lavapipe heap overflow under
// LP_NATIVE_VECTOR_WIDTH=128: Vulkan 1.3 instance, the llvmpipe physical device, dynamic
// rendering into a 64x64 R8G8B8A8_UNORM image cleared to (0, 0, 0, 1), the two triangles of
// goldens/demos/pipeline-split-square.json (vertex buffer: vec4 position, vec4 colour; the vertex
// shader passes the colour through), copied back to a host-visible buffer; prints a checksum.
// The Vulkan validation layer reports nothing for any option below.
//
// Build: ./build.sh   Reproduce: ./repro.sh   (see README.md)
//
// Options (argv words):
//   (none)          two draws of 3 vertices (the split square)
//   draws=N         N draws of 3 vertices            count=N   one draw of N vertices
//   onedraw         one draw of the 6 vertices       first0    every draw from vertex 0
//   blend           ONE+ONE colour / ONE,ZERO alpha blending (the demo scene's state)
//   posonly         position-only vertex shader (one attribute), constant-colour fragment shader
//   novb            no vertex input at all (positions from gl_VertexIndex)
//   discard         rasterizerDiscardEnable          offscreen every vertex at x + 4 (no pixels)
//   noatt           no colour attachment             nocopy    no copy back
//   size=N          N x N framebuffer                print     device name and some pixels
#include <vulkan/vulkan.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
#include "idx_vert.h"
#include "pos_vert.h"
#include "tri_frag.h"
#include "tri_vert.h"
#include "white_frag.h"

#define VK(x)                               \
  do {                                      \
    VkResult r_ = (x);                      \
    if (r_ != VK_SUCCESS) {                 \
      fprintf(stderr, "%s = %d\n", #x, r_); \
      exit(1);                              \
    }                                       \
  } while (0)

static bool opt(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i)
    if (!strcmp(argv[i], name)) return true;
  return false;
}
static int optval(int argc, char** argv, const char* name, int def) {
  size_t n = strlen(name);
  for (int i = 1; i < argc; ++i)
    if (!strncmp(argv[i], name, n) && argv[i][n] == '=') return atoi(argv[i] + n + 1);
  return def;
}

int main(int argc, char** argv) {
  const bool blend = opt(argc, argv, "blend");
  const bool onedraw = opt(argc, argv, "onedraw");
  const bool print = opt(argc, argv, "print");
  const int ndraws = optval(argc, argv, "draws", 2);    // draws of 3 vertices each
  const bool first0 = opt(argc, argv, "first0");        // every draw starts at vertex 0
  const bool nocopy = opt(argc, argv, "nocopy");        // no copy back
  const bool novb = opt(argc, argv, "novb");            // no vertex input: idx.vert (gl_VertexIndex)
  const bool posonly = opt(argc, argv, "posonly");      // pos.vert + white.frag (no varyings)
  const bool discard = opt(argc, argv, "discard");      // rasterizerDiscardEnable
  const bool noatt = opt(argc, argv, "noatt");          // no colour attachment at all
  const int count = optval(argc, argv, "count", 0);     // one draw of `count` vertices (the 6 repeated)
  const bool offscreen = opt(argc, argv, "offscreen");  // every vertex moved off the viewport (x += 4)
  const uint32_t W = optval(argc, argv, "size", 64), H = W;

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkInstance inst;
  VK(vkCreateInstance(&ici, nullptr, &inst));
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  std::vector<VkPhysicalDevice> pds(n);
  vkEnumeratePhysicalDevices(inst, &n, pds.data());
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  for (auto p : pds) {
    VkPhysicalDeviceProperties pr;
    vkGetPhysicalDeviceProperties(p, &pr);
    if (strstr(pr.deviceName, "llvmpipe")) {
      pd = p;
      if (print) printf("%s\n", pr.deviceName);
    }
  }
  if (!pd) {
    fprintf(stderr, "no lavapipe\n");
    return 1;
  }

  float prio = 1;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = 0;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &f13;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  VkDevice dev;
  VK(vkCreateDevice(pd, &dci, nullptr, &dev));
  VkQueue q;
  vkGetDeviceQueue(dev, 0, 0, &q);
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(pd, &mp);
  auto memtype = [&](uint32_t bits, VkMemoryPropertyFlags f) {
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & f) == f) return i;
    fprintf(stderr, "no memtype\n");
    exit(1);
  };

  // Colour image.
  const VkFormat fmt = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageCreateInfo ic{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ic.imageType = VK_IMAGE_TYPE_2D;
  ic.format = fmt;
  ic.extent = {W, H, 1};
  ic.mipLevels = 1;
  ic.arrayLayers = 1;
  ic.samples = VK_SAMPLE_COUNT_1_BIT;
  ic.tiling = VK_IMAGE_TILING_OPTIMAL;
  ic.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VkImage img;
  VK(vkCreateImage(dev, &ic, nullptr, &img));
  VkMemoryRequirements mr;
  vkGetImageMemoryRequirements(dev, img, &mr);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = mr.size;
  mai.memoryTypeIndex = memtype(mr.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory imem;
  VK(vkAllocateMemory(dev, &mai, nullptr, &imem));
  VK(vkBindImageMemory(dev, img, imem, 0));
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = img;
  vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vci.format = fmt;
  vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view;
  VK(vkCreateImageView(dev, &vci, nullptr, &view));

  // Host buffers: vertices and readback.
  auto make_buffer = [&](VkDeviceSize size, VkBufferUsageFlags usage, VkBuffer& b, VkDeviceMemory& m, void*& map) {
    VkBufferCreateInfo bc{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bc.size = size;
    bc.usage = usage;
    VK(vkCreateBuffer(dev, &bc, nullptr, &b));
    VkMemoryRequirements r;
    vkGetBufferMemoryRequirements(dev, b, &r);
    VkMemoryAllocateInfo a{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    a.allocationSize = r.size;
    a.memoryTypeIndex =
        memtype(r.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    VK(vkAllocateMemory(dev, &a, nullptr, &m));
    VK(vkBindBufferMemory(dev, b, m, 0));
    VK(vkMapMemory(dev, m, 0, VK_WHOLE_SIZE, 0, &map));
  };
  // The split square of goldens/demos/pipeline-split-square.json: position vec4, colour vec4.
  const float verts[6][8] = {
      {-0.734375f, -0.734375f, 0.5f, 1, 1, 0, 0, 1}, {0.765625f, -0.734375f, 0.5f, 1, 1, 0, 0, 1},
      {0.765625f, 0.765625f, 0.5f, 1, 1, 0, 0, 1},   {-0.734375f, -0.734375f, 0.5f, 1, 0, 1, 0, 1},
      {0.765625f, 0.765625f, 0.5f, 1, 0, 1, 0, 1},   {-0.734375f, 0.765625f, 0.5f, 1, 0, 1, 0, 1}};
  VkBuffer vb, rb;
  VkDeviceMemory vm, rm;
  void *vmap, *rmap;
  const int nv = count > 6 ? count : 6;
  make_buffer(VkDeviceSize(nv) * 32, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, vb, vm, vmap);
  for (int i = 0; i < nv; ++i) {
    float v[8];
    memcpy(v, verts[i % 6], sizeof v);
    if (offscreen) v[0] += 4;
    memcpy(static_cast<char*>(vmap) + i * 32, v, sizeof v);
  }
  make_buffer(VkDeviceSize(W) * H * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, rb, rm, rmap);

  // Pipeline.
  auto module = [&](const unsigned char* code, unsigned len) {
    VkShaderModuleCreateInfo c{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    c.codeSize = len;
    c.pCode = reinterpret_cast<const uint32_t*>(code);
    VkShaderModule m;
    VK(vkCreateShaderModule(dev, &c, nullptr, &m));
    return m;
  };
  std::vector<unsigned char> vs_code(tri_vert_spv, tri_vert_spv + tri_vert_spv_len);
  std::vector<unsigned char> fs_code(tri_frag_spv, tri_frag_spv + tri_frag_spv_len);
  if (novb) vs_code.assign(idx_vert_spv, idx_vert_spv + idx_vert_spv_len);
  if (posonly) {
    vs_code.assign(pos_vert_spv, pos_vert_spv + pos_vert_spv_len);
    fs_code.assign(white_frag_spv, white_frag_spv + white_frag_spv_len);
  }
  if (novb && posonly)
    fs_code.assign(white_frag_spv, white_frag_spv + white_frag_spv_len),
        vs_code.assign(idx_vert_spv, idx_vert_spv + idx_vert_spv_len);
  VkShaderModule vs = module(vs_code.data(), unsigned(vs_code.size())),
                 fs = module(fs_code.data(), unsigned(fs_code.size()));
  VkPipelineLayoutCreateInfo plc{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkPipelineLayout layout;
  VK(vkCreatePipelineLayout(dev, &plc, nullptr, &layout));
  VkPipelineShaderStageCreateInfo st[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                           {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  st[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  st[0].module = vs;
  st[0].pName = "main";
  st[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  st[1].module = fs;
  st[1].pName = "main";
  VkVertexInputBindingDescription bind{0, 32, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attrs[2] = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                                {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &bind;
  vi.vertexAttributeDescriptionCount = posonly ? 1 : 2;
  vi.pVertexAttributeDescriptions = attrs;
  if (novb) vi.vertexBindingDescriptionCount = 0, vi.vertexAttributeDescriptionCount = 0;
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkViewport vpt{0, 0, float(W), float(H), 0, 1};
  VkRect2D sc{{0, 0}, {W, H}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.pViewports = &vpt;
  vp.scissorCount = 1;
  vp.pScissors = &sc;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.rasterizerDiscardEnable = discard;
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.lineWidth = 1;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState cba{};
  if (blend) {
    cba.blendEnable = VK_TRUE;
    cba.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    cba.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    cba.colorBlendOp = VK_BLEND_OP_ADD;
    cba.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    cba.dstAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    cba.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  cba.colorWriteMask = 0xf;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &cba;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineRenderingCreateInfo pri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  pri.colorAttachmentCount = noatt ? 0 : 1;
  pri.pColorAttachmentFormats = &fmt;
  if (noatt) cb.attachmentCount = 0;
  VkGraphicsPipelineCreateInfo gpc{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  gpc.pNext = &pri;
  gpc.stageCount = 2;
  gpc.pStages = st;
  gpc.pVertexInputState = &vi;
  gpc.pInputAssemblyState = &ia;
  gpc.pViewportState = &vp;
  gpc.pRasterizationState = &rs;
  gpc.pMultisampleState = &ms;
  gpc.pDepthStencilState = &ds;
  gpc.pColorBlendState = &cb;
  gpc.layout = layout;
  VkPipeline pipe;
  VK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gpc, nullptr, &pipe));

  // Record.
  VkCommandPoolCreateInfo cpc{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  VkCommandPool pool;
  VK(vkCreateCommandPool(dev, &cpc, nullptr, &pool));
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cai.commandPool = pool;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  VK(vkAllocateCommandBuffers(dev, &cai, &cmd));
  VkCommandBufferBeginInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  VK(vkBeginCommandBuffer(cmd, &cbi));
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  b.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = img;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &b);
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue.color = {{0, 0, 0, 1}};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {W, H}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = noatt ? 0 : 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cmd, &ri);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
  VkDeviceSize off = 0;
  if (!novb) vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &off);
  if (count) {
    vkCmdDraw(cmd, count, 1, 0, 0);
  } else if (onedraw) {
    vkCmdDraw(cmd, 6, 1, 0, 0);
  } else {
    for (int d = 0; d < ndraws; ++d) vkCmdDraw(cmd, 3, 1, first0 ? 0 : 3 * (d % 2), 0);
  }
  vkCmdEndRendering(cmd);
  b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &b);
  VkBufferImageCopy r{};
  r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  r.imageExtent = {W, H, 1};
  if (!nocopy) vkCmdCopyImageToBuffer(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, rb, 1, &r);
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
  VK(vkEndCommandBuffer(cmd));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  VK(vkCreateFence(dev, &fci, nullptr, &fence));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VK(vkQueueSubmit(q, 1, &si, fence));
  VK(vkWaitForFences(dev, 1, &fence, VK_TRUE, UINT64_MAX));

  const unsigned char* px = static_cast<const unsigned char*>(rmap);
  if (print)
    for (uint32_t y : {2u, 20u, 32u, 44u, 60u})
      for (uint32_t x : {2u, 20u, 32u, 44u, 60u}) {
        const unsigned char* p = px + (size_t(y) * W + x) * 4;
        printf("(%2u,%2u) %3d %3d %3d %3d\n", x, y, p[0], p[1], p[2], p[3]);
      }
  unsigned long sum = 0;
  for (size_t i = 0; i < size_t(W) * H * 4; ++i) sum += px[i];
  printf("checksum %lu\n", sum);

  vkDestroyFence(dev, fence, nullptr);
  vkDestroyCommandPool(dev, pool, nullptr);
  vkDestroyPipeline(dev, pipe, nullptr);
  vkDestroyPipelineLayout(dev, layout, nullptr);
  vkDestroyShaderModule(dev, vs, nullptr);
  vkDestroyShaderModule(dev, fs, nullptr);
  vkDestroyBuffer(dev, vb, nullptr);
  vkFreeMemory(dev, vm, nullptr);
  vkDestroyBuffer(dev, rb, nullptr);
  vkFreeMemory(dev, rm, nullptr);
  vkDestroyImageView(dev, view, nullptr);
  vkDestroyImage(dev, img, nullptr);
  vkFreeMemory(dev, imem, nullptr);
  vkDestroyDevice(dev, nullptr);
  vkDestroyInstance(inst, nullptr);
  return 0;
}
