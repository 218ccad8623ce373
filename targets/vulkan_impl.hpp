// The Vulkan target's internals, shared by its source files and by nothing else: errors (VkError,
// SkipError, VKC), the validation messages, the device's capabilities (Caps), the buffer, image and
// attachment records, and VulkanTarget::Impl (targets/vulkan_target.hpp), whose member functions are
// defined by concern:
//   targets/vulkan_device.cpp     instance, capabilities, device description and selection, the
//                                 logical device's setup and teardown, the per-scene support check;
//   targets/vulkan_resources.cpp  memory, buffers, images, attachments (kept from batch to batch),
//                                 shader modules, pipelines and samplers (cached);
//   targets/vulkan_batch.cpp      one batch of scenes: CPU preparation, recording, one submission,
//                                 read-back.
// targets/vulkan_target.cpp is the VulkanTarget class itself, which forwards to the Impl.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "pipeline/vertex.hpp"
#include "targets/vulkan_shaders.hpp"
#include "targets/vulkan_target.hpp"

namespace rasterproof::targets::vk {

// ---- errors ----
const char* result_name(VkResult r);

struct VkError : std::runtime_error {
  VkResult result;
  VkError(VkResult r, const std::string& what) : std::runtime_error(what + ": " + result_name(r)), result(r) {}
};
// A scene this device cannot render: a skip, not an error.
struct SkipError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw VkError(r, what);
}
#define VKC(call) vk::check((call), #call)

// ---- instance ----
struct Messages {
  std::mutex mu;
  std::vector<std::string> list;
};

// ---- device capabilities ----
struct Caps {
  bool usable = true;
  std::string unusable_reason;
  bool fill_non_solid = false, wide_lines = false, large_points = false, depth_clamp = false;
  bool depth_bias_clamp = false, anisotropy = false, mirror_clamp = false;
  bool provoking_ext = false, provoking_last = false;
  bool custom_border_ext = false, custom_border = false;
  VkFormat ds_format[4][2] = {};  // [DepthFormat][stencil] chosen format (UNDEFINED: none)
  bool color_rgba32f = false, blend_rgba32f = false;
  bool tex_rgba8 = false, tex_rgba32f = false, tex_rgba32f_linear = false;
  // Multisampling: the standard sample locations, and the counts every attachment kind takes
  // (framebufferColorSampleCounts & framebufferDepthSampleCounts & framebufferStencilSampleCounts).
  bool standard_samples = false;
  VkSampleCountFlags sample_counts = VK_SAMPLE_COUNT_1_BIT;
  VkPhysicalDeviceLimits limits{};
};

// A standard border colour equal to `b`, or nullopt (needs a custom border colour).
std::optional<VkBorderColor> standard_border(const scene::Vec4& b);

// ---- resources ----
struct Buffer {
  VkBuffer buf = VK_NULL_HANDLE;
  VkDeviceMemory mem = VK_NULL_HANDLE;
  void* map = nullptr;
  VkDeviceSize size = 0;
};
struct Image {
  VkImage img = VK_NULL_HANDLE;
  VkDeviceMemory mem = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
};
// A scene's attachments; with samples > 1 `color` and `ds` are multisampled and the scene's
// image is their resolve into `color_resolve` (average) and `ds_resolve` (sample 0).
struct Attachments {
  std::uint32_t width = 0, height = 0;
  std::uint32_t samples = 1;
  Image color, ds;
  Image color_resolve, ds_resolve;
  VkFormat color_format = VK_FORMAT_UNDEFINED, ds_format = VK_FORMAT_UNDEFINED;
  bool depth_aspect = false, stencil_aspect = false;
  std::uint64_t last_used = 0;
};

// ---- per-batch work (targets/vulkan_batch.cpp) ----
struct DrawJob;
struct TextureJob;
struct SceneJob;
struct Batch;

}  // namespace rasterproof::targets::vk

namespace rasterproof::targets {

// ---- the implementation ----
struct VulkanTarget::Impl {
  VulkanOptions opt;
  vk::Messages messages;
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice phys = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memprops{};
  vk::Caps caps;
  VulkanDeviceInfo info;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t qfam = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkPipelineCache pcache = VK_NULL_HANDLE;
  // Indexed by descriptor_layout(): bit 0 the draw's texture (binding 1), bit 1 a displacement map
  // (binding 2, the vertex stage), bit 2 a bump map (binding 3), bit 3 a shadow map (binding 4).
  VkDescriptorSetLayout dsl[shader::kDescriptorLayouts] = {};
  VkPipelineLayout layout[shader::kDescriptorLayouts] = {};
  VkDescriptorPool dpool = VK_NULL_HANDLE;
  std::uint32_t dpool_sets = 0;
  vk::Buffer upload, readback;
  std::map<std::string, vk::Attachments> attachments;
  std::uint64_t batch_counter = 0;
  // Each cache keeps the batch that last used an entry. A campaign's scenes draw an unbounded
  // number of keys (light lists, pipeline states, sampler parameters) and lavapipe keeps each
  // pipeline's compiled code (a worker grew by 15 MB a second); between batches, when no
  // submitted work uses them, trim_caches() keeps each within its bound.
  static constexpr std::size_t kMaxPipelines = kMaxCachedPipelines, kMaxShaders = 256, kMaxSamplers = 256;
  template <class T>
  struct Cached {
    T value;
    std::uint64_t batch = 0;
  };
  std::unordered_map<std::string, Cached<std::pair<VkShaderModule, VkShaderModule>>> shaders;
  std::unordered_map<std::string, Cached<VkPipeline>> pipelines;
  std::unordered_map<std::string, Cached<VkSampler>> samplers;
  bool lost = false;
  std::string lost_reason;

  VkPhysicalDeviceProperties props{};
  VulkanCompileStats stats;

  ~Impl() { destroy(); }

  // ---- setup, teardown and scene checks (targets/vulkan_device.cpp) ----
  void save_pipeline_cache();
  void destroy();
  void init(VkPhysicalDevice pd, std::uint32_t index);
  // init's steps, in order.
  void adopt_physical_device(VkPhysicalDevice pd, std::uint32_t index);
  void find_graphics_queue();
  void create_device();
  void create_command_objects();
  void create_pipeline_cache();
  void create_pipeline_layouts();
  std::optional<std::string> unsupported(const scene::Scene& s) const;

  // ---- resources (targets/vulkan_resources.cpp) ----
  std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags want, VkMemoryPropertyFlags fallback);
  vk::Buffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage);
  void free_buffer(vk::Buffer& b);
  void ensure_buffer(vk::Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage);
  vk::Image make_image(std::uint32_t w, std::uint32_t h, std::uint32_t levels, VkFormat f, VkImageUsageFlags usage,
                       VkImageAspectFlags aspect, std::uint32_t samples = 1);
  void free_image(vk::Image& im);
  void destroy_attachments(vk::Attachments& a);
  std::pair<VkShaderModule, VkShaderModule> shader_pair(const vk::ShaderKey& key);
  VkPipeline pipeline_for(const vk::ShaderKey& key, const scene::Draw& d, scene::Topology topo,
                          const vk::Attachments& att);
  VkSampler sampler_for(const scene::Sampler& s, std::uint32_t levels);
  // Past a cache's bound, destroys its least recently used entries down to half the bound; called
  // before a batch is prepared (the previous batch's work has finished).
  void trim_caches();
  template <class Map>
  auto* cached(Map& m, const std::string& k);
  vk::Attachments& attachments_for(const scene::Framebuffer& fb);

  // ---- one batch (targets/vulkan_batch.cpp), in the order of the work ----
  std::vector<RenderResult> render_batch(std::span<const scene::Scene> scenes);
  // CPU preparation, scene by scene: a failure affects only its own scene.
  void prepare_scene(vk::Batch& b, std::size_t si);
  vk::SceneJob begin_scene_job(vk::Batch& b, std::size_t si);
  void prepare_draw(vk::Batch& b, vk::SceneJob& job, const scene::Draw& d, const pipeline::Mat4d& cam,
                    std::map<std::string, int>& scene_textures);
  int texture_for(vk::Batch& b, const scene::Scene& s, const scene::TextureBinding& tb,
                  std::map<std::string, int>& scene_textures);
  // The GPU work of the whole batch: a failure affects every scene in it.
  void execute_batch(vk::Batch& b);
  void upload_batch(const vk::Batch& b);
  void allocate_descriptor_sets(vk::Batch& b);
  void ensure_descriptor_pool(std::uint32_t need);
  // images[k]: the sampler at binding 1 + k (the texture, the displacement map, the bump map, the
  // shadow map), or null.
  VkDescriptorSet allocate_set(int t, const std::array<const vk::TextureJob*, shader::kSampledBindings>& images);
  void record_commands(vk::Batch& b);
  void record_texture_uploads(const vk::Batch& b);
  void begin_scene_rendering(const vk::SceneJob& j);
  void record_draw(vk::Batch& b, const vk::DrawJob& d);
  void set_dynamic_state(vk::Batch& b, const scene::State& st);
  void copy_scene_to_readback(const vk::SceneJob& j);
  void submit_and_wait();
  // After the fence.
  void free_textures(vk::Batch& b);
  void read_back(vk::Batch& b) const;
};

}  // namespace rasterproof::targets
