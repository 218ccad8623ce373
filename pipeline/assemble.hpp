// Primitive assembly: vertex references -> points, lines, triangles.
//
// Implements: triangle list/strip/fan, line list/strip and point list, with or without an index
// array, and the provoking vertex (first or last) exactly as Vulkan defines them
// (drawing.adoc §Triangle Lists/Strips/Fans, vertexpostproc.adoc §Flat Shading):
//   triangle list  i: {v3i, v3i+1, v3i+2}           provoking first v3i,  last v3i+2
//   triangle strip i: {vi, vi+1+i%2, vi+2-i%2}      provoking first vi,   last vi+2
//   triangle fan   i: {vi+1, vi+2, v0}              provoking first vi+1, last vi+2
//   line list      i: {v2i, v2i+1}                  provoking first v2i,  last v2i+1
//   line strip     i: {vi, vi+1}                    provoking first vi,   last vi+1
// The strip's alternation keeps every triangle's winding that of triangle 0. Incomplete
// trailing primitives are dropped; a primitive that references an index outside the vertex
// array is dropped (validation rejects such scenes; the pipeline stays safe anyway).
//
// Does not implement: primitive restart, adjacency topologies, patches.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::pipeline {

struct Primitive {
  std::array<std::uint32_t, 3> v{};  // vertex numbers (after index lookup); count of them used
  std::uint32_t provoking = 0;       // vertex number of the provoking vertex
  std::uint8_t count = 3;            // 1 point, 2 line, 3 triangle
};

std::vector<Primitive> assemble(scene::Topology topology, std::size_t vertex_count,
                                const std::optional<std::vector<std::uint32_t>>& indices,
                                scene::ProvokingVertex provoking);

}  // namespace rasterproof::pipeline
