#include "targets/vulkan_target.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <vulkan/vulkan.h>

// Vulkan structs are initialised as {sType} with the rest zero: that is the idiom, not a slip.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include "pipeline/assemble.hpp"
#include "pipeline/shade.hpp"
#include "pipeline/vertex.hpp"
#include "scene/texture.hpp"
#include "targets/vulkan_disk_cache.hpp"
#include "targets/vulkan_shaders.hpp"

namespace rasterproof::targets {

namespace {

using scene::Feature;

// ---- errors ----
const char* result_name(VkResult r) {
  switch (r) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_MEMORY_MAP_FAILED: return "VK_ERROR_MEMORY_MAP_FAILED";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    case VK_ERROR_TOO_MANY_OBJECTS: return "VK_ERROR_TOO_MANY_OBJECTS";
    case VK_ERROR_FORMAT_NOT_SUPPORTED: return "VK_ERROR_FORMAT_NOT_SUPPORTED";
    case VK_ERROR_FRAGMENTED_POOL: return "VK_ERROR_FRAGMENTED_POOL";
    case VK_ERROR_OUT_OF_POOL_MEMORY: return "VK_ERROR_OUT_OF_POOL_MEMORY";
    default: return "VkResult(other)";
  }
}

struct VkError : std::runtime_error {
  VkResult result;
  VkError(VkResult r, const std::string& what)
      : std::runtime_error(what + ": " + result_name(r)), result(r) {}
};
// A scene this device cannot render: a skip, not an error.
struct SkipError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw VkError(r, what);
}
#define VKC(call) check((call), #call)

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool env_on(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

// ---- instance ----
struct Messages {
  std::mutex mu;
  std::vector<std::string> list;
};

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
  auto* m = static_cast<Messages*>(user);
  std::lock_guard<std::mutex> lock(m->mu);
  std::string s = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ";
  if (data && data->pMessage) s += data->pMessage;
  m->list.push_back(std::move(s));
  return VK_FALSE;
}

bool has_layer(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> v(n);
  vkEnumerateInstanceLayerProperties(&n, v.data());
  for (const auto& l : v)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

VkInstance create_instance(bool validation, Messages* messages, VkDebugUtilsMessengerEXT* messenger) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "rasterproof";
  app.apiVersion = VK_API_VERSION_1_3;
  std::vector<const char*> layers, exts;
  if (validation) {
    if (!has_layer("VK_LAYER_KHRONOS_validation"))
      throw std::runtime_error("validation requested but VK_LAYER_KHRONOS_validation is not installed");
    layers.push_back("VK_LAYER_KHRONOS_validation");
    exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  mci.pfnUserCallback = debug_callback;
  mci.pUserData = messages;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = std::uint32_t(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = std::uint32_t(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  if (validation) ci.pNext = &mci;  // messages from instance creation too
  VkInstance inst = VK_NULL_HANDLE;
  VKC(vkCreateInstance(&ci, nullptr, &inst));
  if (validation && messenger) {
    auto fn = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(inst, "vkCreateDebugUtilsMessengerEXT"));
    if (fn) VKC(fn(inst, &mci, nullptr, messenger));
  }
  return inst;
}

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
  VkPhysicalDeviceLimits limits{};
};

bool has_extension(VkPhysicalDevice pd, const char* name) {
  std::uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> v(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, v.data());
  for (const auto& e : v)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

bool format_has(VkPhysicalDevice pd, VkFormat f, VkFormatFeatureFlags need) {
  VkFormatProperties p{};
  vkGetPhysicalDeviceFormatProperties(pd, f, &p);
  return (p.optimalTilingFeatures & need) == need;
}

Caps query_caps(VkPhysicalDevice pd) {
  Caps c;
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(pd, &props);
  c.limits = props.limits;
  if (props.apiVersion < VK_API_VERSION_1_3) {
    c.usable = false;
    c.unusable_reason = "device supports Vulkan " + std::to_string(VK_API_VERSION_MAJOR(props.apiVersion)) +
                        "." + std::to_string(VK_API_VERSION_MINOR(props.apiVersion)) +
                        "; the target needs 1.3 (dynamic rendering)";
    return c;
  }
  c.provoking_ext = has_extension(pd, VK_EXT_PROVOKING_VERTEX_EXTENSION_NAME);
  c.custom_border_ext = has_extension(pd, VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
  VkPhysicalDeviceProvokingVertexFeaturesEXT pv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  VkPhysicalDeviceCustomBorderColorFeaturesEXT cb{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.pNext = &f13;
  void* chain = &f12;
  if (c.provoking_ext) {
    pv.pNext = chain;
    chain = &pv;
  }
  if (c.custom_border_ext) {
    cb.pNext = chain;
    chain = &cb;
  }
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  f2.pNext = chain;
  vkGetPhysicalDeviceFeatures2(pd, &f2);
  if (!f13.dynamicRendering) {
    c.usable = false;
    c.unusable_reason = "device lacks dynamicRendering";
    return c;
  }
  c.fill_non_solid = f2.features.fillModeNonSolid;
  c.wide_lines = f2.features.wideLines;
  c.large_points = f2.features.largePoints;
  c.depth_clamp = f2.features.depthClamp;
  c.depth_bias_clamp = f2.features.depthBiasClamp;
  c.anisotropy = f2.features.samplerAnisotropy;
  c.mirror_clamp = f12.samplerMirrorClampToEdge;
  c.provoking_last = c.provoking_ext && pv.provokingVertexLast;
  c.custom_border = c.custom_border_ext && cb.customBorderColors && cb.customBorderColorWithoutFormat;
  const VkFormatFeatureFlags ds_need =
      VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  auto pick = [&](std::initializer_list<VkFormat> fs) {
    for (VkFormat f : fs)
      if (format_has(pd, f, ds_need)) return f;
    return VK_FORMAT_UNDEFINED;
  };
  using D = scene::DepthFormat;
  c.ds_format[int(D::none)][1] = pick({VK_FORMAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT,
                                       VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D16_UNORM_S8_UINT});
  c.ds_format[int(D::d16)][0] = pick({VK_FORMAT_D16_UNORM});
  c.ds_format[int(D::d16)][1] = pick({VK_FORMAT_D16_UNORM_S8_UINT});
  c.ds_format[int(D::d24)][0] = pick({VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D24_UNORM_S8_UINT});
  c.ds_format[int(D::d24)][1] = pick({VK_FORMAT_D24_UNORM_S8_UINT});
  c.ds_format[int(D::d32f)][0] = pick({VK_FORMAT_D32_SFLOAT});
  c.ds_format[int(D::d32f)][1] = pick({VK_FORMAT_D32_SFLOAT_S8_UINT});
  const VkFormatFeatureFlags color_need =
      VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if (!format_has(pd, VK_FORMAT_R8G8B8A8_UNORM, color_need | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT)) {
    c.usable = false;
    c.unusable_reason = "R8G8B8A8_UNORM is not a blendable colour attachment";
    return c;
  }
  c.color_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, color_need);
  c.blend_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT);
  const VkFormatFeatureFlags tex_need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  c.tex_rgba8 = format_has(pd, VK_FORMAT_R8G8B8A8_UNORM,
                           tex_need | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
  c.tex_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, tex_need);
  c.tex_rgba32f_linear = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT,
                                    VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
  return c;
}

scene::FeatureSet features_of(const Caps& c) {
  scene::FeatureSet s;
  if (!c.usable) return s;
  s = all_features();
  scene::FeatureSet out;
  for (Feature f : s.list()) {
    bool ok = true;
    switch (f) {
      case Feature::multisample: ok = false; break;
      case Feature::polygon_mode_line:
      case Feature::polygon_mode_point: ok = c.fill_non_solid; break;
      case Feature::wide_lines: ok = c.wide_lines; break;
      case Feature::large_points: ok = c.large_points; break;
      case Feature::depth_clamp: ok = c.depth_clamp; break;
      case Feature::depth_bias_clamp: ok = c.depth_bias_clamp; break;
      case Feature::provoking_last: ok = c.provoking_last; break;
      case Feature::anisotropy: ok = c.anisotropy; break;
      case Feature::address_mirror_clamp_to_edge: ok = c.mirror_clamp; break;
      case Feature::depth_d16: ok = c.ds_format[1][0] != VK_FORMAT_UNDEFINED; break;
      case Feature::depth_d24: ok = c.ds_format[2][0] != VK_FORMAT_UNDEFINED; break;
      case Feature::depth_d32f: ok = c.ds_format[3][0] != VK_FORMAT_UNDEFINED; break;
      case Feature::stencil_buffer: ok = c.ds_format[0][1] != VK_FORMAT_UNDEFINED; break;
      case Feature::color_rgba32f: ok = c.color_rgba32f; break;
      case Feature::texture: ok = c.tex_rgba8; break;
      case Feature::texture_rgba32f: ok = c.tex_rgba32f; break;
      default: break;
    }
    if (ok) out.add(f);
  }
  return out;
}

std::string version_string(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

VulkanDeviceInfo describe_device(VkPhysicalDevice pd, std::uint32_t index, const Caps& caps) {
  VulkanDeviceInfo info;
  info.index = index;
  VkPhysicalDeviceDriverProperties drv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDevicePointClippingProperties pc{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_POINT_CLIPPING_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  drv.pNext = &pc;
  p2.pNext = &drv;
  vkGetPhysicalDeviceProperties2(pd, &p2);
  const VkPhysicalDeviceProperties& p = p2.properties;
  info.name = p.deviceName;
  info.driver_name = drv.driverName;
  info.driver_info = drv.driverInfo;
  info.api_version = version_string(p.apiVersion);
  info.lavapipe = drv.driverID == VK_DRIVER_ID_MESA_LLVMPIPE ||
                  lower(info.name).find("llvmpipe") != std::string::npos;
  const VkPhysicalDeviceLimits& l = p.limits;
  // The profile: the spec's promises for the device's subPixelPrecisionBits; the device reports
  // nothing that tightens the rest (no depthBiasExact, no rounding mode, no tie rule).
  info.profile = oracles::spec_profile(int(l.subPixelPrecisionBits));
  info.profile.name = "vulkan:" + info.name;
  info.profile.provoking_first = true;
  // The device's pointClippingBehavior (Vulkan 1.1) decides what happens to points outside the
  // view volume.
  info.profile.point_clipping = pc.pointClippingBehavior == VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES
                                    ? oracles::PointClipping::all_clip_planes
                                    : oracles::PointClipping::user_clip_planes_only;
  // strictLines and the width / size granularities (limits.adoc) decide the lines' and points'
  // coverage (primsrast.adoc §Line Segments, §Points).
  info.profile.strict_lines = l.strictLines == VK_TRUE;
  info.profile.line_width_granularity = std::max(0.0, double(l.lineWidthGranularity));
  info.profile.point_size_granularity = std::max(0.0, double(l.pointSizeGranularity));
  info.features = features_of(caps);
  auto add = [&](const char* k, const std::string& v) { info.limits.emplace_back(k, v); };
  add("apiVersion", info.api_version);
  add("driver", info.driver_name + " " + info.driver_info);
  add("subPixelPrecisionBits", std::to_string(l.subPixelPrecisionBits));
  add("subTexelPrecisionBits", std::to_string(l.subTexelPrecisionBits));
  add("mipmapPrecisionBits", std::to_string(l.mipmapPrecisionBits));
  add("viewportSubPixelBits", std::to_string(l.viewportSubPixelBits));
  add("strictLines", l.strictLines ? "true" : "false");
  add("standardSampleLocations", l.standardSampleLocations ? "true" : "false");
  std::ostringstream r;
  r << "[" << l.lineWidthRange[0] << ", " << l.lineWidthRange[1] << "]";
  add("lineWidthRange", r.str());
  r.str("");
  r << "[" << l.pointSizeRange[0] << ", " << l.pointSizeRange[1] << "]";
  add("pointSizeRange", r.str());
  add("maxSamplerAnisotropy", std::to_string(l.maxSamplerAnisotropy));
  add("maxSamplerLodBias", std::to_string(l.maxSamplerLodBias));
  add("maxImageDimension2D", std::to_string(l.maxImageDimension2D));
  add("pointClippingBehavior", pc.pointClippingBehavior == VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES
                                   ? "ALL_CLIP_PLANES"
                                   : "USER_CLIP_PLANES_ONLY");
  if (!caps.usable) add("unusable", caps.unusable_reason);
  return info;
}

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
struct Attachments {
  std::uint32_t width = 0, height = 0;
  Image color, ds;
  VkFormat color_format = VK_FORMAT_UNDEFINED, ds_format = VK_FORMAT_UNDEFINED;
  bool depth_aspect = false, stencil_aspect = false;
  std::uint64_t last_used = 0;
};

bool format_has_depth(VkFormat f) {
  return f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_D16_UNORM_S8_UINT ||
         f == VK_FORMAT_X8_D24_UNORM_PACK32 || f == VK_FORMAT_D24_UNORM_S8_UINT ||
         f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}
bool format_has_stencil(VkFormat f) {
  return f == VK_FORMAT_S8_UINT || f == VK_FORMAT_D16_UNORM_S8_UINT ||
         f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}
std::uint32_t depth_texel_bytes(VkFormat f) {
  return (f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_D16_UNORM_S8_UINT) ? 2 : 4;
}

// ---- enum mappings ----
VkCompareOp vk_compare(scene::CompareOp o) { return VkCompareOp(int(o)); }  // same order
VkStencilOp vk_stencil(scene::StencilOp o) { return VkStencilOp(int(o)); }  // same order
VkBlendOp vk_blend_op(scene::BlendOp o) { return VkBlendOp(int(o)); }       // same order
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

// A standard border colour equal to `b`, or nullopt (needs a custom border colour).
std::optional<VkBorderColor> standard_border(const scene::Vec4& b) {
  if (b == scene::Vec4{0, 0, 0, 0}) return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
  if (b == scene::Vec4{0, 0, 0, 1}) return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
  if (b == scene::Vec4{1, 1, 1, 1}) return VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  return std::nullopt;
}

void to_gpu_matrix(const pipeline::Mat4d& m, float* out) {  // column-major
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[c * 4 + r] = float(m[r][c]);
}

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

}  // namespace

// ---- the implementation ----
struct VulkanTarget::Impl {
  VulkanOptions opt;
  Messages messages;
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice phys = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memprops{};
  Caps caps;
  VulkanDeviceInfo info;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t qfam = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkPipelineCache pcache = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl[2] = {};
  VkPipelineLayout layout[2] = {};
  VkDescriptorPool dpool = VK_NULL_HANDLE;
  std::uint32_t dpool_sets = 0;
  Buffer upload, readback;
  std::map<std::string, Attachments> attachments;
  std::uint64_t batch_counter = 0;
  std::unordered_map<std::string, std::pair<VkShaderModule, VkShaderModule>> shaders;
  std::unordered_map<std::string, VkPipeline> pipelines;
  std::unordered_map<std::string, VkSampler> samplers;
  bool lost = false;
  std::string lost_reason;

  VkPhysicalDeviceProperties props{};
  VulkanCompileStats stats;

  ~Impl() { destroy(); }

  void save_pipeline_cache() {
    std::size_t n = 0;
    if (vkGetPipelineCacheData(device, pcache, &n, nullptr) != VK_SUCCESS || n == 0) return;
    std::vector<char> data(n);
    if (vkGetPipelineCacheData(device, pcache, &n, data.data()) != VK_SUCCESS) return;
    data.resize(n);
    vk::store_pipeline_cache(props, data);
  }

  void destroy() {
    if (device) {
      vkDeviceWaitIdle(device);
      for (auto& [k, p] : pipelines) vkDestroyPipeline(device, p, nullptr);
      for (auto& [k, s] : shaders) {
        vkDestroyShaderModule(device, s.first, nullptr);
        vkDestroyShaderModule(device, s.second, nullptr);
      }
      for (auto& [k, s] : samplers) vkDestroySampler(device, s, nullptr);
      for (auto& [k, a] : attachments) destroy_attachments(a);
      free_buffer(upload);
      free_buffer(readback);
      if (dpool) vkDestroyDescriptorPool(device, dpool, nullptr);
      for (int i = 0; i < 2; ++i) {
        if (layout[i]) vkDestroyPipelineLayout(device, layout[i], nullptr);
        if (dsl[i]) vkDestroyDescriptorSetLayout(device, dsl[i], nullptr);
      }
      if (pcache) {
        if (!pipelines.empty()) save_pipeline_cache();
        vkDestroyPipelineCache(device, pcache, nullptr);
      }
      if (fence) vkDestroyFence(device, fence, nullptr);
      if (pool) vkDestroyCommandPool(device, pool, nullptr);
      vkDestroyDevice(device, nullptr);
      device = VK_NULL_HANDLE;
    }
    if (messenger) {
      auto fn = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
      if (fn) fn(instance, messenger, nullptr);
      messenger = VK_NULL_HANDLE;
    }
    if (instance) vkDestroyInstance(instance, nullptr);
    instance = VK_NULL_HANDLE;
  }

  // ---- memory ----
  std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags want, VkMemoryPropertyFlags fallback) {
    for (VkMemoryPropertyFlags f : {want, fallback})
      for (std::uint32_t i = 0; i < memprops.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (memprops.memoryTypes[i].propertyFlags & f) == f) return i;
    throw VkError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "no suitable memory type");
  }

  Buffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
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
  void free_buffer(Buffer& b) {
    if (b.buf) vkDestroyBuffer(device, b.buf, nullptr);
    if (b.mem) vkFreeMemory(device, b.mem, nullptr);
    b = Buffer{};
  }
  void ensure_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage) {
    if (b.size >= size) return;
    free_buffer(b);
    b = make_buffer(std::max<VkDeviceSize>(size + size / 2, 1 << 20), usage);
  }

  Image make_image(std::uint32_t w, std::uint32_t h, std::uint32_t levels, VkFormat f,
                   VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    Image im;
    im.format = f;
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = f;
    ci.extent = {w, h, 1};
    ci.mipLevels = levels;
    ci.arrayLayers = 1;
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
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
  void free_image(Image& im) {
    if (im.view) vkDestroyImageView(device, im.view, nullptr);
    if (im.img) vkDestroyImage(device, im.img, nullptr);
    if (im.mem) vkFreeMemory(device, im.mem, nullptr);
    im = Image{};
  }
  void destroy_attachments(Attachments& a) {
    free_image(a.color);
    free_image(a.ds);
  }

  // ---- setup ----
  void init(VkPhysicalDevice pd, std::uint32_t index) {
    phys = pd;
    caps = query_caps(pd);
    info = describe_device(pd, index, caps);
    if (!caps.usable) throw std::runtime_error(info.name + ": " + caps.unusable_reason);
    vkGetPhysicalDeviceMemoryProperties(pd, &memprops);
    std::uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qf(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, qf.data());
    qfam = nq;
    for (std::uint32_t i = 0; i < nq; ++i)
      if (qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
        qfam = i;
        break;
      }
    if (qfam == nq) throw std::runtime_error(info.name + ": no graphics queue");
    float prio = 1;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = qfam;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.features.fillModeNonSolid = caps.fill_non_solid;
    f2.features.wideLines = caps.wide_lines;
    f2.features.largePoints = caps.large_points;
    f2.features.depthClamp = caps.depth_clamp;
    f2.features.depthBiasClamp = caps.depth_bias_clamp;
    f2.features.samplerAnisotropy = caps.anisotropy;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.samplerMirrorClampToEdge = caps.mirror_clamp;
    f12.pNext = &f13;
    f2.pNext = &f12;
    void** tail = &f13.pNext;
    std::vector<const char*> exts;
    VkPhysicalDeviceProvokingVertexFeaturesEXT pv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
    if (caps.provoking_last) {
      exts.push_back(VK_EXT_PROVOKING_VERTEX_EXTENSION_NAME);
      pv.provokingVertexLast = VK_TRUE;
      *tail = &pv;
      tail = &pv.pNext;
    }
    VkPhysicalDeviceCustomBorderColorFeaturesEXT cb{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
    if (caps.custom_border) {
      exts.push_back(VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
      cb.customBorderColors = VK_TRUE;
      cb.customBorderColorWithoutFormat = VK_TRUE;
      *tail = &cb;
      tail = &cb.pNext;
    }
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &f2;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = std::uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    VKC(vkCreateDevice(pd, &dci, nullptr, &device));
    vkGetDeviceQueue(device, qfam, 0, &queue);
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = qfam;
    VKC(vkCreateCommandPool(device, &pci, nullptr, &pool));
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    VKC(vkAllocateCommandBuffers(device, &cai, &cmd));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VKC(vkCreateFence(device, &fci, nullptr, &fence));
    // The pipeline cache, with what an earlier run saved (targets/vulkan_disk_cache.hpp); data the
    // driver refuses is dropped.
    vkGetPhysicalDeviceProperties(phys, &props);
    const std::vector<char> saved = vk::load_pipeline_cache(props);
    VkPipelineCacheCreateInfo pcci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    pcci.initialDataSize = saved.size();
    pcci.pInitialData = saved.empty() ? nullptr : saved.data();
    if (vkCreatePipelineCache(device, &pcci, nullptr, &pcache) != VK_SUCCESS) {
      pcci.initialDataSize = 0;
      pcci.pInitialData = nullptr;
      VKC(vkCreatePipelineCache(device, &pcci, nullptr, &pcache));
    }
    for (int t = 0; t < 2; ++t) {
      VkDescriptorSetLayoutBinding b[2] = {};
      b[0].binding = 0;
      b[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
      b[0].descriptorCount = 1;
      b[0].stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
      b[1].binding = 1;
      b[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      b[1].descriptorCount = 1;
      b[1].stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
      VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
      dl.bindingCount = t == 0 ? 1 : 2;
      dl.pBindings = b;
      VKC(vkCreateDescriptorSetLayout(device, &dl, nullptr, &dsl[t]));
      VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
      pl.setLayoutCount = 1;
      pl.pSetLayouts = &dsl[t];
      VKC(vkCreatePipelineLayout(device, &pl, nullptr, &layout[t]));
    }
  }

  // ---- scene checks ----
  std::optional<std::string> unsupported(const scene::Scene& s) const {
    if (!caps.usable) return caps.unusable_reason;
    if (auto m = missing_feature(s, info.features)) return m;
    const auto& L = caps.limits;
    const auto& fb = s.framebuffer;
    if (fb.width > L.maxFramebufferWidth || fb.height > L.maxFramebufferHeight ||
        fb.width > L.maxImageDimension2D || fb.height > L.maxImageDimension2D)
      return "framebuffer " + std::to_string(fb.width) + "x" + std::to_string(fb.height) +
             " exceeds the device's maxFramebufferWidth/Height";
    if (fb.color == scene::ColorFormat::rgba32f)
      for (const auto& d : s.draws)
        if (d.state.blend && !caps.blend_rgba32f) return "R32G32B32A32_SFLOAT does not blend on this device";
    for (const auto& d : s.draws) {
      const bool lines = scene::is_line(d.topology) ||
                         (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::line);
      const bool points = d.topology == scene::Topology::point_list ||
                          (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::point);
      if (lines && d.state.line_width != 1) {
        if (!caps.wide_lines) return "wide lines (wideLines) not supported";
        if (d.state.line_width < L.lineWidthRange[0] || d.state.line_width > L.lineWidthRange[1])
          return "line width " + std::to_string(d.state.line_width) + " outside lineWidthRange";
      }
      if (points && d.state.point_size != 1) {
        if (!caps.large_points) return "large points (largePoints) not supported";
        if (d.state.point_size < L.pointSizeRange[0] || d.state.point_size > L.pointSizeRange[1])
          return "point size " + std::to_string(d.state.point_size) + " outside pointSizeRange";
      }
      if (d.texture) {
        const auto tex = s.textures.find(d.texture->texture);
        const auto smp = s.samplers.find(d.texture->sampler);
        if (tex == s.textures.end() || smp == s.samplers.end()) return "texture or sampler not found";
        if (tex->second.width > L.maxImageDimension2D || tex->second.height > L.maxImageDimension2D)
          return "texture exceeds maxImageDimension2D";
        const bool uses_border = smp->second.address[0] == scene::AddressMode::clamp_to_border ||
                                 smp->second.address[1] == scene::AddressMode::clamp_to_border;
        if (uses_border && !standard_border(smp->second.border) && !caps.custom_border)
          return "custom border colour (VK_EXT_custom_border_color) not supported";
        if (tex->second.format == scene::TextureFormat::rgba32f && !caps.tex_rgba32f_linear &&
            (smp->second.mag == scene::Filter::linear || smp->second.min == scene::Filter::linear ||
             smp->second.mip == scene::MipMode::linear))
          return "R32G32B32A32_SFLOAT textures cannot be filtered linearly on this device";
      }
    }
    return std::nullopt;
  }

  // ---- shaders and pipelines ----
  std::pair<VkShaderModule, VkShaderModule> shader_pair(const vk::ShaderKey& key) {
    const std::string k = key.str();
    if (auto it = shaders.find(k); it != shaders.end()) return it->second;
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
    return shaders[k] = {v, f};
  }

  VkPipeline pipeline_for(const vk::ShaderKey& key, const scene::Draw& d, scene::Topology topo,
                          const Attachments& att) {
    const scene::State& st = d.state;
    std::ostringstream ks;
    ks << key.str() << "|t" << int(topo) << "p" << int(st.polygon_mode) << "c" << int(st.cull) << "f"
       << int(st.front_face) << "v" << int(st.provoking_vertex) << "F" << att.color_format << "D"
       << att.ds_format;
    if (st.depth)
      ks << "d" << st.depth->test << st.depth->write << int(st.depth->compare) << bool(st.depth->bias)
         << st.depth->clamp;
    if (st.stencil) {
      for (const scene::StencilFace* f : {&st.stencil->front, &st.stencil->back})
        ks << "s" << int(f->fail) << int(f->pass) << int(f->depth_fail) << int(f->compare);
    }
    if (st.blend)
      ks << "b" << int(st.blend->color.src) << int(st.blend->color.dst) << int(st.blend->color.op)
         << int(st.blend->alpha.src) << int(st.blend->alpha.dst) << int(st.blend->alpha.op);
    ks << "m" << st.write_mask.r << st.write_mask.g << st.write_mask.b << st.write_mask.a;
    const std::string k = ks.str();
    if (auto it = pipelines.find(k); it != pipelines.end()) return it->second;

    const auto [vs, fs] = shader_pair(key);
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs;
    stages[1].pName = "main";
    VkVertexInputBindingDescription bind{0, vk::kVertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
    const VkVertexInputAttributeDescription attrs[6] = {
        {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},  {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
        {2, 0, VK_FORMAT_R32G32B32_SFLOAT, 32},    {3, 0, VK_FORMAT_R32G32_SFLOAT, 44},
        {4, 0, VK_FORMAT_R32G32B32_SFLOAT, 52},    {5, 0, VK_FORMAT_R32G32B32_SFLOAT, 64}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = 1;
    vi.pVertexBindingDescriptions = &bind;
    vi.vertexAttributeDescriptionCount = 6;
    vi.pVertexAttributeDescriptions = attrs;
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = vk_topology(topo);
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    VkPipelineRasterizationProvokingVertexStateCreateInfoEXT pv{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_PROVOKING_VERTEX_STATE_CREATE_INFO_EXT};
    if (st.provoking_vertex == scene::ProvokingVertex::last) {
      pv.provokingVertexMode = VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT;
      rs.pNext = &pv;
    }
    rs.depthClampEnable = st.depth && st.depth->clamp;
    rs.polygonMode = st.polygon_mode == scene::PolygonMode::line    ? VK_POLYGON_MODE_LINE
                     : st.polygon_mode == scene::PolygonMode::point ? VK_POLYGON_MODE_POINT
                                                                    : VK_POLYGON_MODE_FILL;
    rs.cullMode = VkCullModeFlags(int(st.cull));  // none, front, back, front_and_back
    rs.frontFace = st.front_face == scene::FrontFace::ccw ? VK_FRONT_FACE_COUNTER_CLOCKWISE
                                                          : VK_FRONT_FACE_CLOCKWISE;
    rs.depthBiasEnable = st.depth && st.depth->bias;
    rs.lineWidth = 1;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    if (st.depth && st.depth->test && att.depth_aspect) {
      ds.depthTestEnable = VK_TRUE;
      ds.depthWriteEnable = st.depth->write;
      ds.depthCompareOp = vk_compare(st.depth->compare);
    }
    if (st.stencil && att.stencil_aspect) {
      ds.stencilTestEnable = VK_TRUE;
      auto face = [](const scene::StencilFace& f) {
        VkStencilOpState o{};
        o.failOp = vk_stencil(f.fail);
        o.passOp = vk_stencil(f.pass);
        o.depthFailOp = vk_stencil(f.depth_fail);
        o.compareOp = vk_compare(f.compare);
        return o;
      };
      ds.front = face(st.stencil->front);
      ds.back = face(st.stencil->back);
    }
    VkPipelineColorBlendAttachmentState cba{};
    if (st.blend) {
      cba.blendEnable = VK_TRUE;
      cba.srcColorBlendFactor = vk_factor(st.blend->color.src);
      cba.dstColorBlendFactor = vk_factor(st.blend->color.dst);
      cba.colorBlendOp = vk_blend_op(st.blend->color.op);
      cba.srcAlphaBlendFactor = vk_factor(st.blend->alpha.src);
      cba.dstAlphaBlendFactor = vk_factor(st.blend->alpha.dst);
      cba.alphaBlendOp = vk_blend_op(st.blend->alpha.op);
    }
    cba.colorWriteMask = (st.write_mask.r ? VK_COLOR_COMPONENT_R_BIT : 0) |
                         (st.write_mask.g ? VK_COLOR_COMPONENT_G_BIT : 0) |
                         (st.write_mask.b ? VK_COLOR_COMPONENT_B_BIT : 0) |
                         (st.write_mask.a ? VK_COLOR_COMPONENT_A_BIT : 0);
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &cba;
    const VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT,
                                  VK_DYNAMIC_STATE_SCISSOR,
                                  VK_DYNAMIC_STATE_LINE_WIDTH,
                                  VK_DYNAMIC_STATE_DEPTH_BIAS,
                                  VK_DYNAMIC_STATE_BLEND_CONSTANTS,
                                  VK_DYNAMIC_STATE_STENCIL_COMPARE_MASK,
                                  VK_DYNAMIC_STATE_STENCIL_WRITE_MASK,
                                  VK_DYNAMIC_STATE_STENCIL_REFERENCE};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = std::uint32_t(std::size(dyn));
    dy.pDynamicStates = dyn;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &att.color_format;
    ri.depthAttachmentFormat = att.depth_aspect ? att.ds_format : VK_FORMAT_UNDEFINED;
    ri.stencilAttachmentFormat = att.stencil_aspect ? att.ds_format : VK_FORMAT_UNDEFINED;
    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    ci.pNext = &ri;
    ci.stageCount = 2;
    ci.pStages = stages;
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = &vp;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = &ms;
    ci.pDepthStencilState = &ds;
    ci.pColorBlendState = &cb;
    ci.pDynamicState = &dy;
    ci.layout = layout[key.textured ? 1 : 0];
    VkPipeline p;
    const auto t0 = std::chrono::steady_clock::now();
    VKC(vkCreateGraphicsPipelines(device, pcache, 1, &ci, nullptr, &p));
    stats.pipeline_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return pipelines[k] = p;
  }

  VkSampler sampler_for(const scene::Sampler& s, std::uint32_t levels) {
    std::ostringstream ks;
    ks << int(s.address[0]) << int(s.address[1]) << int(s.mag) << int(s.min) << int(s.mip) << " "
       << s.lod_bias << " " << s.min_lod << " " << s.max_lod << " " << s.anisotropy << " "
       << s.border[0] << " " << s.border[1] << " " << s.border[2] << " " << s.border[3] << " " << levels;
    const std::string k = ks.str();
    if (auto it = samplers.find(k); it != samplers.end()) return it->second;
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
    return samplers[k] = smp;
  }

  Attachments& attachments_for(const scene::Framebuffer& fb) {
    const VkFormat cf = fb.color == scene::ColorFormat::rgba32f ? VK_FORMAT_R32G32B32A32_SFLOAT
                                                                : VK_FORMAT_R8G8B8A8_UNORM;
    const VkFormat dsf = (fb.depth == scene::DepthFormat::none && !fb.stencil)
                             ? VK_FORMAT_UNDEFINED
                             : caps.ds_format[int(fb.depth)][fb.stencil ? 1 : 0];
    if ((fb.depth != scene::DepthFormat::none || fb.stencil) && dsf == VK_FORMAT_UNDEFINED)
      throw SkipError("no depth/stencil format for this framebuffer");
    const std::string key = std::to_string(fb.width) + "x" + std::to_string(fb.height) + ":" +
                            std::to_string(cf) + ":" + std::to_string(dsf);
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
    a.color = make_image(fb.width, fb.height, 1, cf,
                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT);
    if (dsf != VK_FORMAT_UNDEFINED) {
      a.depth_aspect = format_has_depth(dsf);
      a.stencil_aspect = format_has_stencil(dsf);
      const VkImageAspectFlags asp = (a.depth_aspect ? VK_IMAGE_ASPECT_DEPTH_BIT : 0) |
                                     (a.stencil_aspect ? VK_IMAGE_ASPECT_STENCIL_BIT : 0);
      try {
        a.ds = make_image(fb.width, fb.height, 1, dsf,
                          VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, asp);
      } catch (...) {
        free_image(a.color);
        throw;
      }
    }
    return attachments[key] = a;
  }

  std::vector<RenderResult> render_batch(std::span<const scene::Scene> scenes);
};

namespace {

// ---- per-batch work ----
struct DrawJob {
  VkPipeline pipeline = VK_NULL_HANDLE;
  bool textured = false;
  int texture = -1;  // index into BatchTexture list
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

// Packs one draw's vertices (kVertexStride bytes each) and indices.
struct PackedDraw {
  std::vector<float> v;  // 20 floats a vertex
  std::vector<std::uint32_t> indices;
  scene::Topology topology = scene::Topology::triangle_list;
  bool indexed = false;
  bool world_normals = false;  // normals computed on the CPU in world space
};

pipeline::Vec3d world_of(const scene::Draw& d, std::size_t i) {
  if (d.space == scene::Space::object) {
    const scene::Mat4 m = d.model ? *d.model : scene::kIdentity;
    const scene::Vec4& p = d.vertices.position[i];
    double q[4];
    for (int r = 0; r < 4; ++r)
      q[r] = m[r][0] * double(p[0]) + m[r][1] * double(p[1]) + m[r][2] * double(p[2]) + m[r][3] * double(p[3]);
    const double w = q[3] != 0 ? q[3] : 1.0;
    return {q[0] / w, q[1] / w, q[2] / w};
  }
  if (!d.vertices.world_position.empty()) {
    const auto& p = d.vertices.world_position[i];
    return {p[0], p[1], p[2]};
  }
  return {0, 0, 0};
}

PackedDraw pack_draw(const scene::Draw& d, vk::Lit lit) {
  PackedDraw out;
  const std::size_t n = d.vertices.position.size();
  const auto& V = d.vertices;
  std::vector<pipeline::Vec3d> normals;  // world-space normals computed here (average / face)
  const bool average = lit != vk::Lit::none && d.shading && d.shading->normals == scene::NormalSource::average;
  const bool face = lit == vk::Lit::flat && !average && V.normal.empty() && scene::is_triangle(d.topology);
  if (average) {
    std::vector<pipeline::Vec3d> world(n);
    for (std::size_t i = 0; i < n; ++i) world[i] = world_of(d, i);
    std::vector<std::array<std::uint32_t, 3>> tris;
    for (const auto& p : pipeline::assemble(d.topology, n, d.indices, scene::ProvokingVertex::first))
      if (p.count == 3) tris.push_back({p.v[0], p.v[1], p.v[2]});
    normals = pipeline::average_normals(world, tris);
    out.world_normals = true;
  }
  auto emit = [&](std::size_t i, const pipeline::Vec3d* n_override) {
    float f[20] = {};
    for (int k = 0; k < 4; ++k) f[k] = V.position[i][k];
    for (int k = 0; k < 4; ++k) f[4 + k] = V.color.empty() ? 1.0f : V.color[i][k];
    if (n_override) {
      for (int k = 0; k < 3; ++k) f[8 + k] = float((*n_override)[k]);
    } else if (!normals.empty()) {
      for (int k = 0; k < 3; ++k) f[8 + k] = float(normals[i][k]);
    } else if (!V.normal.empty()) {
      for (int k = 0; k < 3; ++k) f[8 + k] = V.normal[i][k];
    }
    if (!V.uv.empty()) f[11] = V.uv[i][0], f[12] = V.uv[i][1];
    if (!V.world_position.empty())
      for (int k = 0; k < 3; ++k) f[13 + k] = V.world_position[i][k];
    if (d.texture && d.texture->projector.type != scene::ProjectorType::uv) {
      scene::Vec3 in{0, 0, 0};
      if (d.texture->projector.input == scene::ProjectorInput::normal) {
        if (!V.normal.empty()) in = V.normal[i];
      } else if (d.space == scene::Space::object) {
        in = {V.position[i][0], V.position[i][1], V.position[i][2]};
      } else if (!V.world_position.empty()) {
        in = V.world_position[i];
      }
      for (int k = 0; k < 3; ++k) f[16 + k] = in[k];
    }
    out.v.insert(out.v.end(), f, f + 20);
  };
  if (face) {
    // Flat shading without normals: every triangle gets its face normal (world space) on its
    // three vertices, de-indexed into a list, rotated so that the provoking vertex keeps its
    // place (first: position 0, last: position 2; rotation keeps the winding).
    out.topology = scene::Topology::triangle_list;
    out.world_normals = true;
    for (const auto& p : pipeline::assemble(d.topology, n, d.indices, d.state.provoking_vertex)) {
      if (p.count != 3) continue;
      const auto a = world_of(d, p.v[0]), b = world_of(d, p.v[1]), c = world_of(d, p.v[2]);
      const pipeline::Vec3d e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const pipeline::Vec3d e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const pipeline::Vec3d fn = pipeline::normalize(pipeline::cross(e1, e2));
      int pk = 0;
      for (int k = 0; k < 3; ++k)
        if (p.v[k] == p.provoking) pk = k;
      const int want = d.state.provoking_vertex == scene::ProvokingVertex::first ? 0 : 2;
      for (int k = 0; k < 3; ++k) emit(p.v[(pk - want + k + 3) % 3], &fn);
    }
    return out;
  }
  out.topology = d.topology;
  for (std::size_t i = 0; i < n; ++i) emit(i, nullptr);
  if (d.indices) {
    out.indexed = true;
    out.indices = *d.indices;
  }
  return out;
}

vk::Lit lit_of(const scene::Draw& d) {
  if (!d.shading) return vk::Lit::none;
  switch (d.shading->model) {
    case scene::ShadingModel::unlit: return vk::Lit::none;
    case scene::ShadingModel::flat: return vk::Lit::flat;
    case scene::ShadingModel::gouraud: return vk::Lit::gouraud;
    case scene::ShadingModel::phong: return vk::Lit::phong;
  }
  return vk::Lit::none;
}

void copy_matrix_identity(float* out) {
  for (int i = 0; i < 16; ++i) out[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

}  // namespace

std::vector<RenderResult> VulkanTarget::Impl::render_batch(std::span<const scene::Scene> scenes) {
  std::vector<RenderResult> results(scenes.size());
  ++batch_counter;
  const VkDeviceSize ubo_align = std::max<VkDeviceSize>(caps.limits.minUniformBufferOffsetAlignment, 16);
  Arena up;
  VkDeviceSize rb_size = 0;
  std::vector<SceneJob> jobs;
  std::vector<TextureJob> textures;
  VkDeviceSize last_ubo = 0;
  std::size_t last_ubo_bytes = 0;
  bool have_last_ubo = false;
  auto cleanup_textures = [&] {
    for (auto& t : textures) free_image(t.image);
    textures.clear();
  };

  // Phase A: everything on the CPU side, pipelines and texture images; a failure affects only
  // its own scene.
  for (std::size_t si = 0; si < scenes.size(); ++si) {
    const scene::Scene& s = scenes[si];
    RenderResult& res = results[si];
    if (auto why = unsupported(s)) {
      res.status = RenderStatus::skip;
      res.message = *why;
      continue;
    }
    const std::size_t up_mark = up.bytes.size();
    const std::size_t tex_mark = textures.size();
    try {
      SceneJob job;
      job.index = si;
      job.att = &attachments_for(s.framebuffer);
      const auto& fb = s.framebuffer;
      const std::size_t px = std::size_t(fb.width) * fb.height;
      job.rb_color = align_up(rb_size, 16);
      rb_size = job.rb_color + px * (fb.color == scene::ColorFormat::rgba32f ? 16 : 4);
      if (job.att->depth_aspect) {
        job.rb_depth = align_up(rb_size, 16);
        rb_size = job.rb_depth + px * depth_texel_bytes(job.att->ds_format);
      }
      if (job.att->stencil_aspect) {
        job.rb_stencil = align_up(rb_size, 16);
        rb_size = job.rb_stencil + px;
      }
      // Clear values: rgba8 colour as the exact UNORM code the reference clears to (clears are
      // set-up, not rasterization: the scene's clear must not depend on a driver's rounding).
      if (fb.color == scene::ColorFormat::rgba8) {
        for (int k = 0; k < 4; ++k)
          job.clear_color.color.float32[k] = float(image::float_to_unorm(fb.clear.color[k], 8)) / 255.0f;
      } else {
        for (int k = 0; k < 4; ++k) job.clear_color.color.float32[k] = fb.clear.color[k];
      }
      job.clear_ds.depthStencil = {fb.clear.depth, fb.clear.stencil};
      const scene::Viewport vp = scene::effective_viewport(s);
      job.viewport = {vp.x, vp.y, vp.width, vp.height, vp.min_depth, vp.max_depth};
      const scene::Scissor sc = scene::effective_scissor(s);
      job.scissor = {{sc.x, sc.y}, {sc.width, sc.height}};
      const pipeline::Mat4d cam = pipeline::camera_matrix(s);
      std::map<std::string, int> scene_textures;  // texture name -> index in `textures`
      job.first_texture = int(textures.size());
      for (const scene::Draw& d : s.draws) {
        const vk::Lit lit = lit_of(d);
        PackedDraw pk = pack_draw(d, lit);
        const std::size_t count = pk.indexed ? pk.indices.size() : pk.v.size() / 20;
        if (count == 0) continue;
        DrawJob dj;
        dj.draw = &d;
        dj.count = std::uint32_t(count);
        dj.indexed = pk.indexed;
        // Shader key and uniforms.
        vk::ShaderKey key;
        key.object = d.space == scene::Space::object;
        key.lit = lit;
        key.vertex_color = !d.vertices.color.empty();
        key.interpolation = d.state.interpolation;
        if (d.state.alpha_test && d.state.alpha_test->compare != scene::CompareOp::always) {
          key.alpha_test = d.state.alpha_test->compare;
          key.alpha_clamp = s.framebuffer.color == scene::ColorFormat::rgba8;
        }
        key.point_size = d.topology == scene::Topology::point_list ||
                         (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::point);
        const std::size_t ubytes = vk::uniform_bytes(s.lights.size());
        vk::DrawUniforms u{};
        const scene::Mat4 model = d.model ? *d.model : scene::kIdentity;
        to_gpu_matrix(pipeline::multiply(cam, pipeline::to_double(model)), u.mvp);
        to_gpu_matrix(pipeline::to_double(model), u.model);
        copy_matrix_identity(u.normal_matrix);
        // The reference clamped to [0, 1] (GL's alpha test; the reference pipeline and the oracle).
        u.misc[0] = d.state.alpha_test ? std::clamp(d.state.alpha_test->reference, 0.0f, 1.0f) : 0;
        u.misc[1] = d.state.point_size;
        std::size_t nlights = 0;
        if (lit != vk::Lit::none) {
          const pipeline::LightingModel lm = pipeline::make_lighting_model(s, *d.shading);
          // Reflection and viewer change the shader only with a specular term.
          key.specular = lm.specular;
          if (lm.specular) key.reflection = lm.reflection, key.local_viewer = lm.local_viewer;
          if (key.object && !pk.world_normals) {
            const pipeline::Mat3d nm = pipeline::normal_matrix(model);
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c) u.normal_matrix[c * 4 + r] = float(nm[r][c]);
          }
          for (int k = 0; k < 3; ++k) {
            u.eye[k] = float(lm.eye[k]);
            u.ka_alpha[k] = lm.material.ambient[k];
            u.kd[k] = lm.material.diffuse[k];
            u.ks_n[k] = lm.material.specular[k];
            u.ambient[k] = float(lm.ambient_light[k]);
          }
          u.ka_alpha[3] = lm.material.alpha;
          u.ks_n[3] = lm.material.shininess;
          for (const pipeline::ResolvedLight& l : lm.lights) {
            if (nlights >= std::size_t(vk::kMaxShaderLights)) break;
            vk::LightKey lk;
            lk.type = l.type;
            lk.attenuated = l.attenuated;
            lk.cone = l.type == scene::LightType::spot && l.cos_cutoff > -1.5;
            key.lights.push_back(lk);
            vk::GpuLight& g = u.lights[nlights++];
            for (int k = 0; k < 3; ++k) {
              g.color[k] = float(l.color[k]);
              g.position[k] = float(l.position[k]);
              g.direction[k] = float(l.type == scene::LightType::directional ? l.to_light[k] : l.spot_dir[k]);
            }
            g.direction[3] = float(l.exponent);
            g.params[0] = float(l.c1);
            g.params[1] = float(l.c2);
            g.params[2] = float(l.c3);
            g.params[3] = float(l.cos_cutoff);
          }
        }
        if (d.texture) {
          const scene::TextureBinding& tb = *d.texture;
          key.textured = true;
          key.projector = tb.projector.type;
          key.axis = tb.projector.axis;
          key.function = tb.function;
          const scene::Sampler& smp = s.samplers.at(tb.sampler);
          const std::string tkey = tb.texture + "\n" + tb.sampler;
          auto it = scene_textures.find(tkey);
          if (it == scene_textures.end()) {
            const scene::Texture& tex = s.textures.at(tb.texture);
            const scene::TextureImage img = scene::build_texture(tex, std::filesystem::path(s.base_dir));
            const bool f32 = img.format == scene::TextureFormat::rgba32f;
            TextureJob tj;
            tj.levels = smp.mip == scene::MipMode::none ? 1 : std::uint32_t(img.levels.size());
            for (std::uint32_t L = 0; L < tj.levels; ++L) {
              const scene::MipLevel& lv = img.levels[L];
              const std::size_t bytes = lv.texels.size() * (f32 ? 16 : 4);
              const VkDeviceSize off = up.alloc(bytes, 16);
              unsigned char* dst = up.bytes.data() + off;
              if (f32) {
                std::memcpy(dst, lv.texels.data(), bytes);
              } else {
                for (std::size_t t = 0; t < lv.texels.size(); ++t)
                  for (int k = 0; k < 4; ++k)
                    dst[t * 4 + k] = static_cast<unsigned char>(image::float_to_unorm(lv.texels[t][k], 8));
              }
              VkBufferImageCopy r{};
              r.bufferOffset = off;
              r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, L, 0, 1};
              r.imageExtent = {lv.width, lv.height, 1};
              tj.regions.push_back(r);
            }
            tj.image = make_image(img.levels[0].width, img.levels[0].height, tj.levels,
                                  f32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM,
                                  VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                  VK_IMAGE_ASPECT_COLOR_BIT);
            tj.sampler = sampler_for(smp, tj.levels);
            textures.push_back(std::move(tj));
            it = scene_textures.emplace(tkey, int(textures.size()) - 1).first;
          }
          dj.textured = true;
          dj.texture = it->second;
        }
        dj.pipeline = pipeline_for(key, d, pk.topology, *job.att);
        // Bytes: uniforms, vertices, indices.
        // Identical uniforms as the previous draw (the common case in a campaign): share them,
        // so the recording binds the descriptor set once.
        if (have_last_ubo && last_ubo_bytes == ubytes &&
            std::memcmp(up.bytes.data() + last_ubo, &u, ubytes) == 0) {
          dj.ubo = last_ubo;
        } else {
          dj.ubo = up.alloc(std::max<std::size_t>(ubytes, sizeof(vk::DrawUniforms)), ubo_align);
          std::memcpy(up.bytes.data() + dj.ubo, &u, ubytes);
          last_ubo = dj.ubo;
          last_ubo_bytes = ubytes;
          have_last_ubo = true;
        }
        dj.vb = up.alloc(pk.v.size() * sizeof(float), 16);
        if (!pk.v.empty()) std::memcpy(up.bytes.data() + dj.vb, pk.v.data(), pk.v.size() * sizeof(float));
        if (pk.indexed) {
          dj.ib = up.alloc(pk.indices.size() * 4, 4);
          if (!pk.indices.empty()) std::memcpy(up.bytes.data() + dj.ib, pk.indices.data(), pk.indices.size() * 4);
        }
        job.draws.push_back(dj);
      }
      job.texture_count = int(textures.size()) - job.first_texture;
      jobs.push_back(std::move(job));
    } catch (const SkipError& e) {
      res.status = RenderStatus::skip;
      res.message = e.what();
    } catch (const std::exception& e) {
      res.status = RenderStatus::target_error;
      res.message = e.what();
    }
    if (res.status != RenderStatus::ok) {
      up.bytes.resize(up_mark);
      have_last_ubo = have_last_ubo && last_ubo + last_ubo_bytes <= up_mark;
      for (std::size_t t = tex_mark; t < textures.size(); ++t) free_image(textures[t].image);
      textures.resize(tex_mark);
    }
  }
  if (jobs.empty()) return results;

  auto fail_all = [&](const std::string& why) {
    for (const SceneJob& j : jobs) {
      results[j.index].status = RenderStatus::target_error;
      results[j.index].message = why;
    }
  };
  try {
    ensure_buffer(upload, up.bytes.size() + sizeof(vk::DrawUniforms),
                  VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT |
                      VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    ensure_buffer(readback, std::max<VkDeviceSize>(rb_size, 16), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    // A batch with no vertex data (every draw empty or culled) uploads nothing: memcpy's source
    // must not be null even for 0 bytes.
    if (!up.bytes.empty()) std::memcpy(upload.map, up.bytes.data(), up.bytes.size());

    // Descriptor sets: one for the untextured draws, one per textured draw.
    std::uint32_t tex_draws = 0;
    for (const SceneJob& j : jobs)
      for (const DrawJob& d : j.draws) tex_draws += d.textured;
    const std::uint32_t need = tex_draws + 1;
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
    auto alloc_set = [&](int t, const TextureJob* tj) {
      VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      ai.descriptorPool = dpool;
      ai.descriptorSetCount = 1;
      ai.pSetLayouts = &dsl[t];
      VkDescriptorSet set;
      VKC(vkAllocateDescriptorSets(device, &ai, &set));
      VkDescriptorBufferInfo bi{upload.buf, 0, sizeof(vk::DrawUniforms)};
      VkDescriptorImageInfo ii{};
      VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
      w[0].dstSet = set;
      w[0].dstBinding = 0;
      w[0].descriptorCount = 1;
      w[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
      w[0].pBufferInfo = &bi;
      if (tj) {
        ii = {tj->sampler, tj->image.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        w[1].dstSet = set;
        w[1].dstBinding = 1;
        w[1].descriptorCount = 1;
        w[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w[1].pImageInfo = &ii;
      }
      vkUpdateDescriptorSets(device, tj ? 2 : 1, w, 0, nullptr);
      return set;
    };
    const VkDescriptorSet plain_set = alloc_set(0, nullptr);
    for (SceneJob& j : jobs)
      for (DrawJob& d : j.draws) d.set = d.textured ? alloc_set(1, &textures[std::size_t(d.texture)]) : plain_set;

    // Phase B: record.
    VKC(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VKC(vkBeginCommandBuffer(cmd, &bi));
    auto image_barrier = [&](VkImage img, VkImageAspectFlags aspect, std::uint32_t levels,
                             VkImageLayout from, VkImageLayout to, VkPipelineStageFlags src_stage,
                             VkAccessFlags src_access, VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
      VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
      b.srcAccessMask = src_access;
      b.dstAccessMask = dst_access;
      b.oldLayout = from;
      b.newLayout = to;
      b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      b.image = img;
      b.subresourceRange = {aspect, 0, levels, 0, 1};
      vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
    };
    for (TextureJob& t : textures) {
      image_barrier(t.image.img, VK_IMAGE_ASPECT_COLOR_BIT, t.levels, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
      vkCmdCopyBufferToImage(cmd, upload.buf, t.image.img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             std::uint32_t(t.regions.size()), t.regions.data());
      image_barrier(t.image.img, VK_IMAGE_ASPECT_COLOR_BIT, t.levels, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_SHADER_READ_BIT);
    }
    const VkPipelineStageFlags tests = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    // Dynamic state persists through the command buffer: emit it only when it changes (what a
    // driver would otherwise re-validate per draw).
    struct Dyn {
      bool valid = false;
      float line_width = 0, bias[3] = {}, blend[4] = {};
      std::uint32_t cmp[2] = {}, wr[2] = {}, ref[2] = {};
    } dyn;
    VkDescriptorSet bound_set = VK_NULL_HANDLE;
    std::uint32_t bound_off = ~0u;
    VkDeviceSize bound_vb = ~VkDeviceSize(0);
    VkPipeline bound = VK_NULL_HANDLE;
    for (const SceneJob& j : jobs) {
      const Attachments& a = *j.att;
      const VkImageAspectFlags ds_aspect = (a.depth_aspect ? VK_IMAGE_ASPECT_DEPTH_BIT : 0) |
                                           (a.stencil_aspect ? VK_IMAGE_ASPECT_STENCIL_BIT : 0);
      // The previous scene's copy read these images: wait for it, then discard and clear.
      image_barrier(a.color.img, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT);
      if (ds_aspect)
        image_barrier(a.ds.img, ds_aspect, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                      tests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
      VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      ca.imageView = a.color.view;
      ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      ca.clearValue = j.clear_color;
      VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      da.imageView = a.ds.view;
      da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
      da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      da.clearValue = j.clear_ds;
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
      for (const DrawJob& d : j.draws) {
        const scene::State& st = d.draw->state;
        if (d.pipeline != bound) {
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, d.pipeline);
          bound = d.pipeline;
        }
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
        if (!dyn.valid || std::memcmp(dyn.bias, bias, sizeof bias) != 0)
          vkCmdSetDepthBias(cmd, bias[0], bias[1], bias[2]);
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
        const std::uint32_t dyn_off = std::uint32_t(d.ubo);
        if (d.set != bound_set || dyn_off != bound_off) {
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout[d.textured ? 1 : 0], 0, 1,
                                  &d.set, 1, &dyn_off);
          bound_set = d.set;
          bound_off = dyn_off;
        }
        if (d.vb != bound_vb) {
          vkCmdBindVertexBuffers(cmd, 0, 1, &upload.buf, &d.vb);
          bound_vb = d.vb;
        }
        if (d.indexed) {
          vkCmdBindIndexBuffer(cmd, upload.buf, d.ib, VK_INDEX_TYPE_UINT32);
          vkCmdDrawIndexed(cmd, d.count, 1, 0, 0, 0);
        } else {
          vkCmdDraw(cmd, d.count, 1, 0, 0);
        }
      }
      vkCmdEndRendering(cmd);
      image_barrier(a.color.img, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_TRANSFER_READ_BIT);
      VkBufferImageCopy r{};
      r.imageExtent = {a.width, a.height, 1};
      r.bufferOffset = j.rb_color;
      r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      vkCmdCopyImageToBuffer(cmd, a.color.img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
      if (ds_aspect) {
        image_barrier(a.ds.img, ds_aspect, 1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, tests,
                      VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_ACCESS_TRANSFER_READ_BIT);
        if (a.depth_aspect) {
          r.bufferOffset = j.rb_depth;
          r.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
          vkCmdCopyImageToBuffer(cmd, a.ds.img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
        }
        if (a.stencil_aspect) {
          r.bufferOffset = j.rb_stencil;
          r.imageSubresource = {VK_IMAGE_ASPECT_STENCIL_BIT, 0, 0, 1};
          vkCmdCopyImageToBuffer(cmd, a.ds.img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buf, 1, &r);
        }
      }
    }
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
    VKC(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    VKC(vkResetFences(device, 1, &fence));
    VKC(vkQueueSubmit(queue, 1, &si, fence));
    const VkResult wr = vkWaitForFences(device, 1, &fence, VK_TRUE, 300ull * 1000 * 1000 * 1000);
    if (wr != VK_SUCCESS) throw VkError(wr, "vkWaitForFences");
  } catch (const VkError& e) {
    if (e.result == VK_ERROR_DEVICE_LOST || e.result == VK_TIMEOUT) {
      lost = true;
      lost_reason = e.what();
    }
    fail_all(e.what());
    if (!lost) vkDeviceWaitIdle(device);
    cleanup_textures();
    return results;
  } catch (const std::exception& e) {
    fail_all(e.what());
    vkDeviceWaitIdle(device);
    cleanup_textures();
    return results;
  }
  cleanup_textures();

  // Read back.
  const auto* base = static_cast<const unsigned char*>(readback.map);
  for (const SceneJob& j : jobs) {
    const scene::Scene& s = scenes[j.index];
    RenderResult& res = results[j.index];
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
    res.fb = std::move(fb);
  }
  return results;
}

// ---- VulkanTarget ----
VulkanTarget::VulkanTarget(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VulkanTarget::~VulkanTarget() = default;
std::string VulkanTarget::name() const { return "vulkan:" + impl_->info.name; }
oracles::PrecisionProfile VulkanTarget::profile() const { return impl_->info.profile; }
scene::FeatureSet VulkanTarget::supported_features() const { return impl_->info.features; }
std::optional<std::string> VulkanTarget::unsupported(const scene::Scene& s) const {
  return impl_->unsupported(s);
}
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

// ---- construction and device listing ----
namespace {

std::vector<VkPhysicalDevice> physical_devices(VkInstance inst) {
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  std::vector<VkPhysicalDevice> v(n);
  vkEnumeratePhysicalDevices(inst, &n, v.data());
  v.resize(n);
  return v;
}

}  // namespace

std::vector<VulkanDeviceInfo> list_vulkan_devices(std::string& error) {
  std::vector<VulkanDeviceInfo> out;
  VkInstance inst = VK_NULL_HANDLE;
  try {
    inst = create_instance(false, nullptr, nullptr);
  } catch (const std::exception& e) {
    error = std::string("no Vulkan instance: ") + e.what();
    return out;
  }
  const auto pds = physical_devices(inst);
  for (std::uint32_t i = 0; i < pds.size(); ++i) out.push_back(describe_device(pds[i], i, query_caps(pds[i])));
  vkDestroyInstance(inst, nullptr);
  if (out.empty()) error = "no Vulkan physical devices";
  return out;
}

std::unique_ptr<VulkanTarget> make_vulkan_target(const VulkanOptions& opt, std::string& error) {
  auto impl = std::make_unique<VulkanTarget::Impl>();
  impl->opt = opt;
  const bool validation = opt.validation || env_on("RASTERPROOF_VK_VALIDATION");
  try {
    impl->instance = create_instance(validation, &impl->messages, &impl->messenger);
    const auto pds = physical_devices(impl->instance);
    if (pds.empty()) {
      error = "vulkan: no Vulkan physical devices (is mesa-vulkan-drivers installed?)";
      return nullptr;
    }
    std::vector<VulkanDeviceInfo> infos;
    for (std::uint32_t i = 0; i < pds.size(); ++i) infos.push_back(describe_device(pds[i], i, query_caps(pds[i])));
    int chosen = -1;
    if (opt.device.empty()) {
      for (std::size_t i = 0; i < infos.size() && chosen < 0; ++i)
        if (infos[i].lavapipe) chosen = int(i);
    } else {
      const std::string want = lower(opt.device);
      for (std::size_t i = 0; i < infos.size() && chosen < 0; ++i)
        if (want == std::to_string(i) || lower(infos[i].name).find(want) != std::string::npos ||
            lower(infos[i].driver_name).find(want) != std::string::npos)
          chosen = int(i);
    }
    if (chosen < 0) {
      std::string list;
      for (const auto& d : infos) list += (list.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
      error = opt.device.empty() ? "vulkan: no lavapipe (llvmpipe) device; devices: " + list
                                 : "vulkan: no device matches '" + opt.device + "'; devices: " + list;
      return nullptr;
    }
    impl->init(pds[std::size_t(chosen)], std::uint32_t(chosen));
  } catch (const std::exception& e) {
    error = std::string("vulkan: ") + e.what();
    return nullptr;
  }
  return std::make_unique<VulkanTarget>(std::move(impl));
}

}  // namespace rasterproof::targets
