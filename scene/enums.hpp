// JSON spellings of the scene enums: exactly the enumerator names, in declaration order.
// Implements: name <-> value for every enum of scene.hpp, and the list of allowed names for
// error messages. Does not implement: any parsing of documents (scene/json.hpp).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "scene/scene.hpp"

namespace rasterproof::scene {

template <class E>
struct EnumNames;  // specialised below: static constexpr std::array<std::string_view, N> names

#define RP_ENUM_NAMES(E, ...)                                                     \
  template <>                                                                     \
  struct EnumNames<E> {                                                           \
    static constexpr auto names = std::to_array<std::string_view>({__VA_ARGS__}); \
    static constexpr std::string_view type = #E;                                  \
  };

RP_ENUM_NAMES(ColorFormat, "rgba8", "rgba32f")
RP_ENUM_NAMES(DepthFormat, "none", "d16", "d24", "d32f")
RP_ENUM_NAMES(Topology, "point_list", "line_list", "line_strip", "triangle_list", "triangle_strip", "triangle_fan")
RP_ENUM_NAMES(Space, "clip", "object")
RP_ENUM_NAMES(CompareOp, "never", "less", "equal", "less_or_equal", "greater", "not_equal", "greater_or_equal",
              "always")
RP_ENUM_NAMES(StencilOp, "keep", "zero", "replace", "increment_and_clamp", "decrement_and_clamp", "invert",
              "increment_and_wrap", "decrement_and_wrap")
RP_ENUM_NAMES(BlendFactor, "zero", "one", "src_color", "one_minus_src_color", "dst_color", "one_minus_dst_color",
              "src_alpha", "one_minus_src_alpha", "dst_alpha", "one_minus_dst_alpha", "constant_color",
              "one_minus_constant_color", "constant_alpha", "one_minus_constant_alpha", "src_alpha_saturate")
RP_ENUM_NAMES(BlendOp, "add", "subtract", "reverse_subtract", "min", "max")
RP_ENUM_NAMES(CullMode, "none", "front", "back", "front_and_back")
RP_ENUM_NAMES(FrontFace, "ccw", "cw")
RP_ENUM_NAMES(PolygonMode, "fill", "line", "point")
RP_ENUM_NAMES(ProvokingVertex, "first", "last")
RP_ENUM_NAMES(Interpolation, "perspective", "noperspective", "flat")
RP_ENUM_NAMES(LightType, "ambient", "directional", "point", "spot")
RP_ENUM_NAMES(ShadingModel, "unlit", "flat", "gouraud", "phong")
RP_ENUM_NAMES(Reflection, "lambert", "phong", "blinn_phong")
RP_ENUM_NAMES(NormalSource, "given", "average")
RP_ENUM_NAMES(TextureFormat, "rgba8", "rgba32f")
RP_ENUM_NAMES(AddressMode, "repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border", "mirror_clamp_to_edge")
RP_ENUM_NAMES(Filter, "nearest", "linear")
RP_ENUM_NAMES(MipMode, "none", "nearest", "linear")
RP_ENUM_NAMES(TextureFunction, "replace", "modulate", "decal", "add")
RP_ENUM_NAMES(ProjectorType, "uv", "planar", "cylindrical", "spherical", "cube", "sphere_map")
RP_ENUM_NAMES(ProjectorInput, "position", "normal", "reflection")
RP_ENUM_NAMES(Axis, "x", "y", "z")
RP_ENUM_NAMES(PassAspect, "color", "depth")
RP_ENUM_NAMES(MipmapSource, "none", "generate", "levels")
#undef RP_ENUM_NAMES

template <class E>
constexpr std::size_t enum_count() {
  return EnumNames<E>::names.size();
}

template <class E>
constexpr std::string_view to_string(E e) {
  return EnumNames<E>::names[static_cast<std::size_t>(e)];
}

template <class E>
constexpr std::optional<E> enum_from_string(std::string_view s) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i)
    if (EnumNames<E>::names[i] == s) return static_cast<E>(i);
  return std::nullopt;
}

// "a, b or c" for error messages.
template <class E>
std::string allowed_names() {
  std::string out;
  const auto& n = EnumNames<E>::names;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (i) out += (i + 1 == n.size()) ? " or " : ", ";
    out += '"';
    out += n[i];
    out += '"';
  }
  return out;
}

}  // namespace rasterproof::scene
