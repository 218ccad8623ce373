// The Vulkan target's device: the instance (with the validation layer and its messenger when asked),
// each physical device's capabilities (Caps: features, extensions, formats, limits), its description
// (VulkanDeviceInfo: precision profile, supported features, the limits `targets` lists), device
// selection (make_vulkan_target, list_vulkan_devices), the logical device's setup and teardown
// (VulkanTarget::Impl::init, destroy, the pipeline cache kept on disk) and the per-scene support
// check (VulkanTarget::Impl::unsupported).
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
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
#include "targets/vulkan_target.hpp"

namespace rasterproof::targets::vk {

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

}  // namespace rasterproof::targets::vk

namespace rasterproof::targets {

using namespace vk;  // the target's internals (targets/vulkan_impl.hpp)

namespace {

using scene::Feature;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool env_on(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

// ---- instance ----
VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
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
  mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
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
  c.standard_samples = props.limits.standardSampleLocations == VK_TRUE;
  c.sample_counts = props.limits.framebufferColorSampleCounts & props.limits.framebufferDepthSampleCounts &
                    props.limits.framebufferStencilSampleCounts;
  if (props.apiVersion < VK_API_VERSION_1_3) {
    c.usable = false;
    c.unusable_reason = "device supports Vulkan " + std::to_string(VK_API_VERSION_MAJOR(props.apiVersion)) + "." +
                        std::to_string(VK_API_VERSION_MINOR(props.apiVersion)) +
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
  c.ds_format[int(D::none)][1] =
      pick({VK_FORMAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D16_UNORM_S8_UINT});
  c.ds_format[int(D::d16)][0] = pick({VK_FORMAT_D16_UNORM});
  c.ds_format[int(D::d16)][1] = pick({VK_FORMAT_D16_UNORM_S8_UINT});
  c.ds_format[int(D::d24)][0] = pick({VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D24_UNORM_S8_UINT});
  c.ds_format[int(D::d24)][1] = pick({VK_FORMAT_D24_UNORM_S8_UINT});
  c.ds_format[int(D::d32f)][0] = pick({VK_FORMAT_D32_SFLOAT});
  c.ds_format[int(D::d32f)][1] = pick({VK_FORMAT_D32_SFLOAT_S8_UINT});
  const VkFormatFeatureFlags color_need = VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if (!format_has(pd, VK_FORMAT_R8G8B8A8_UNORM, color_need | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT)) {
    c.usable = false;
    c.unusable_reason = "R8G8B8A8_UNORM is not a blendable colour attachment";
    return c;
  }
  c.color_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, color_need);
  c.blend_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT);
  const VkFormatFeatureFlags tex_need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  c.tex_rgba8 = format_has(pd, VK_FORMAT_R8G8B8A8_UNORM, tex_need | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
  c.tex_rgba32f = format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, tex_need);
  c.tex_rgba32f_linear =
      format_has(pd, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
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
      // The oracle knows the standard locations only (scene/multisample.hpp).
      case Feature::multisample:
        ok = c.standard_samples &&
             (c.sample_counts & (VK_SAMPLE_COUNT_2_BIT | VK_SAMPLE_COUNT_4_BIT | VK_SAMPLE_COUNT_8_BIT));
        break;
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
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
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
  info.lavapipe = drv.driverID == VK_DRIVER_ID_MESA_LLVMPIPE || lower(info.name).find("llvmpipe") != std::string::npos;
  const VkPhysicalDeviceLimits& l = p.limits;
  // The profile: the spec's promises for the device's subPixelPrecisionBits,
  // subTexelPrecisionBits and mipmapPrecisionBits (limits.adoc); the device reports nothing that
  // tightens the rest (no depthBiasExact, no rounding mode, no tie rule). Two named tightenings:
  // its fixed-function arithmetic rounds as binary32 (oracles::with_binary32, where the spec says
  // only "about 1 part in 10^5"), and it draws a clipped polygon as triangles of its vertices
  // (oracles::with_triangulated, where the spec allows any convex combination of their values);
  // `--profile spec` judges without either.
  info.profile =
      oracles::with_triangulated(oracles::with_binary32(oracles::spec_profile(int(l.subPixelPrecisionBits))));
  info.profile.subtexel_bits = std::max(info.profile.subtexel_bits, int(l.subTexelPrecisionBits));
  info.profile.mipmap_bits = std::max(info.profile.mipmap_bits, int(l.mipmapPrecisionBits));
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

std::vector<VkPhysicalDevice> physical_devices(VkInstance inst) {
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  std::vector<VkPhysicalDevice> v(n);
  vkEnumeratePhysicalDevices(inst, &n, v.data());
  v.resize(n);
  return v;
}

// The features and extensions the logical device enables (devsandqueues.adoc §Device Creation,
// features.adoc): those of the capabilities the target uses, in one pNext chain; filled in place,
// never copied.
struct DeviceFeatures {
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceProvokingVertexFeaturesEXT pv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  VkPhysicalDeviceCustomBorderColorFeaturesEXT cb{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
  std::vector<const char*> exts;

  explicit DeviceFeatures(const Caps& caps) {
    f2.features.fillModeNonSolid = caps.fill_non_solid;
    f2.features.wideLines = caps.wide_lines;
    f2.features.largePoints = caps.large_points;
    f2.features.depthClamp = caps.depth_clamp;
    f2.features.depthBiasClamp = caps.depth_bias_clamp;
    f2.features.samplerAnisotropy = caps.anisotropy;
    f13.dynamicRendering = VK_TRUE;
    f12.samplerMirrorClampToEdge = caps.mirror_clamp;
    f12.pNext = &f13;
    f2.pNext = &f12;
    void** tail = &f13.pNext;
    if (caps.provoking_last) {
      exts.push_back(VK_EXT_PROVOKING_VERTEX_EXTENSION_NAME);
      pv.provokingVertexLast = VK_TRUE;
      *tail = &pv;
      tail = &pv.pNext;
    }
    if (caps.custom_border) {
      exts.push_back(VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
      cb.customBorderColors = VK_TRUE;
      cb.customBorderColorWithoutFormat = VK_TRUE;
      *tail = &cb;
      tail = &cb.pNext;
    }
  }
  DeviceFeatures(const DeviceFeatures&) = delete;
  DeviceFeatures& operator=(const DeviceFeatures&) = delete;
};

}  // namespace

// ---- setup and teardown ----
void VulkanTarget::Impl::save_pipeline_cache() {
  std::size_t n = 0;
  if (vkGetPipelineCacheData(device, pcache, &n, nullptr) != VK_SUCCESS || n == 0) return;
  std::vector<char> data(n);
  if (vkGetPipelineCacheData(device, pcache, &n, data.data()) != VK_SUCCESS) return;
  data.resize(n);
  vk::store_pipeline_cache(props, data);
}

void VulkanTarget::Impl::destroy() {
  if (device) {
    vkDeviceWaitIdle(device);
    for (auto& [k, p] : pipelines) vkDestroyPipeline(device, p.value, nullptr);
    for (auto& [k, s] : shaders) {
      vkDestroyShaderModule(device, s.value.first, nullptr);
      vkDestroyShaderModule(device, s.value.second, nullptr);
    }
    for (auto& [k, s] : samplers) vkDestroySampler(device, s.value, nullptr);
    for (auto& [k, a] : attachments) destroy_attachments(a);
    free_buffer(upload);
    free_buffer(readback);
    if (dpool) vkDestroyDescriptorPool(device, dpool, nullptr);
    for (int i = 0; i < shader::kDescriptorLayouts; ++i) {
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

void VulkanTarget::Impl::init(VkPhysicalDevice pd, std::uint32_t index) {
  adopt_physical_device(pd, index);
  find_graphics_queue();
  create_device();
  create_command_objects();
  create_pipeline_cache();
  create_pipeline_layouts();
}

// The physical device's capabilities, description and memory types; throws when it is unusable.
void VulkanTarget::Impl::adopt_physical_device(VkPhysicalDevice pd, std::uint32_t index) {
  phys = pd;
  caps = query_caps(pd);
  info = describe_device(pd, index, caps);
  if (!caps.usable) throw std::runtime_error(info.name + ": " + caps.unusable_reason);
  vkGetPhysicalDeviceMemoryProperties(pd, &memprops);
}

// The first queue family with graphics; throws when there is none.
void VulkanTarget::Impl::find_graphics_queue() {
  std::uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(phys, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> qf(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(phys, &nq, qf.data());
  qfam = nq;
  for (std::uint32_t i = 0; i < nq; ++i)
    if (qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
      qfam = i;
      break;
    }
  if (qfam == nq) throw std::runtime_error(info.name + ": no graphics queue");
}

// The logical device with one queue of the graphics family and the features the target uses.
void VulkanTarget::Impl::create_device() {
  float prio = 1;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = qfam;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  const DeviceFeatures features(caps);
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &features.f2;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = std::uint32_t(features.exts.size());
  dci.ppEnabledExtensionNames = features.exts.data();
  VKC(vkCreateDevice(phys, &dci, nullptr, &device));
  vkGetDeviceQueue(device, qfam, 0, &queue);
}

// The command pool, its one command buffer and the fence of a submission.
void VulkanTarget::Impl::create_command_objects() {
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
}

// The pipeline cache, with what an earlier run saved (targets/vulkan_disk_cache.hpp); data the
// driver refuses is dropped.
void VulkanTarget::Impl::create_pipeline_cache() {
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
}

// The descriptor set layouts and pipeline layouts, indexed by descriptor_layout(): the draw's
// uniforms (binding 0), with bit 0 the texture's combined image sampler (binding 1, fragment
// stage), bit 1 a displacement map's (binding 2, vertex stage), bit 2 a bump map's (binding 3,
// fragment stage), bit 3 a shadow map's (binding 4, fragment stage).
void VulkanTarget::Impl::create_pipeline_layouts() {
  for (int t = 0; t < shader::kDescriptorLayouts; ++t) {
    VkDescriptorSetLayoutBinding b[shader::kSampledBindings + 1] = {};
    std::uint32_t n = 0;
    b[n].binding = 0;
    b[n].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    b[n].descriptorCount = 1;
    b[n++].stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    for (std::uint32_t binding = 1; binding <= std::uint32_t(shader::kSampledBindings); ++binding) {
      if (!(t & (1 << (binding - 1)))) continue;
      b[n].binding = binding;
      b[n].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      b[n].descriptorCount = 1;
      b[n++].stageFlags = binding == 2 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
    }
    VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dl.bindingCount = n;
    dl.pBindings = b;
    VKC(vkCreateDescriptorSetLayout(device, &dl, nullptr, &dsl[t]));
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &dsl[t];
    VKC(vkCreatePipelineLayout(device, &pl, nullptr, &layout[t]));
  }
}

// ---- scene checks ----
std::optional<std::string> VulkanTarget::Impl::unsupported(const scene::Scene& s) const {
  if (!caps.usable) return caps.unusable_reason;
  if (auto m = missing_feature(s, info.features)) return m;
  const auto& L = caps.limits;
  const auto& fb = s.framebuffer;
  if (fb.width > L.maxFramebufferWidth || fb.height > L.maxFramebufferHeight || fb.width > L.maxImageDimension2D ||
      fb.height > L.maxImageDimension2D)
    return "framebuffer " + std::to_string(fb.width) + "x" + std::to_string(fb.height) +
           " exceeds the device's maxFramebufferWidth/Height";
  if (fb.samples > 1 && !(caps.sample_counts & fb.samples))
    return std::to_string(fb.samples) + " samples: not among the device's framebuffer sample counts";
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

// ---- construction and device listing ----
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
