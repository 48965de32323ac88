// What crowdik::import's glTF readers share (characters, mesh heightfields): a file read by
// tinygltf with its size bounded and its images left undecoded, node names for messages, every
// node's world matrix at rest, and accessor data read with every index and range checked. Each
// throws json_reader::JsonError with a sentence naming the part of the file at fault.
#pragma once

#include <tiny_gltf.h>

#include <glm/glm.hpp>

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

// Every node's world matrix (its matrix, or T * R * S, times its parents'), and its parent (-1
// for a root). Refuses a child index past the nodes, a node with two parents, a cycle.
std::vector<glm::dmat4> WorldMatrices(const tinygltf::Model& m, std::vector<int>& parent);

// The float VEC3 elements of an accessor (POSITION), its view's stride honoured.
std::vector<glm::vec3> ReadVec3(const tinygltf::Model& m, int accessor, const std::string& what);
// The indices of an accessor of unsigned bytes, shorts or ints.
std::vector<std::uint32_t> ReadIndices(const tinygltf::Model& m, int accessor,
                                       const std::string& what);

}  // namespace crowdik::gltf
