// What crowdik::io's glTF readers share (characters, clips, mesh heightfields): a file read
// by tinygltf with its size bounded and its images left undecoded, node names for messages,
// every node's world matrix at rest, local transforms, joint frames, and accessor data read with
// every index and range checked. Each
// throws json_reader::ReadError with a sentence naming the part of the file at fault.
#pragma once

#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace crowdik::gltf {

// Reads a .glb's bytes or a .gltf's text (external buffers from `base`), at most kMaxGltfBytes.
tinygltf::Model ReadModel(std::span<const std::uint8_t> file, const std::filesystem::path& base);

// A node's name, or "node <index>" for a node without one.
std::string NodeName(const tinygltf::Model& m, std::size_t node);

// A node's translation, rotation and scale (each the identity where the node has none).
struct Trs {
  glm::dvec3 t{0.0}, s{1.0};
  glm::dquat r{1.0, 0.0, 0.0, 0.0};

  glm::dmat4 Matrix() const;  // T * R * S
};
Trs NodeTrs(const tinygltf::Node& n);
// A node's local transform at rest: its matrix, or T * R * S.
glm::dmat4 LocalMatrix(const tinygltf::Node& n);

// Every node's world matrix (its matrix, or T * R * S, times its parents'), and its parent (-1
// for a root). Refuses a child index past the nodes, a node with two parents, a cycle.
std::vector<glm::dmat4> WorldMatrices(const tinygltf::Model& m, std::vector<int>& parent);

// A joint's frame from its world matrix: a rotation and one positive scale, refused when the
// scale is uneven, sheared or mirrored (a rig's joints turn, they do not stretch), naming the
// joint and `when` ("at rest", "in clip 'walk' at 0.5 s").
glm::dquat JointFrame(const glm::dmat4& world, const std::string& name, const std::string& when);

// The bytes an accessor reads: `count` elements of `size` bytes, `stride` apart, all within its
// buffer (checked: sparse accessors, missing views and buffers, ranges past either and more than
// 2^28 elements are refused naming `what`), from `data`.
struct Span {
  const unsigned char* data;
  std::size_t count, size, stride;
};
Span AccessorSpan(const tinygltf::Model& m, int index, std::size_t size, const std::string& what);

// The float VEC3 elements of an accessor (POSITION), its view's stride honoured.
std::vector<glm::vec3> ReadVec3(const tinygltf::Model& m, int accessor, const std::string& what);
// The float elements of an accessor of `components` floats each (SCALAR 1, VEC3 3, VEC4 4).
std::vector<float> ReadFloats(const tinygltf::Model& m, int accessor, int components,
                              const std::string& what);
// The indices of an accessor of unsigned bytes, shorts or ints.
std::vector<std::uint32_t> ReadIndices(const tinygltf::Model& m, int accessor,
                                       const std::string& what);

}  // namespace crowdik::gltf
