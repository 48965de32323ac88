// The shared glTF readers of crowdik::io (gltf_model.h).
#include "gltf_model.h"

#include <crowdik/character.h>

#include "file_rules.h"
#include "gltf_checks.h"
#include "json_reader.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstring>

namespace crowdik::gltf {

using json_reader::ReadError;

namespace {

// tinygltf's file access, given only the buffer files CheckUris let through (it joins a URI to
// the glTF file's folder and to the working directory, and asks whether each exists): the
// question is answered without opening anything, and a file is read only when it is one of
// those, a regular file when opened, and within kMaxGltfBytes with the others read before it.
// A small .gltf must not make the reader take a disk image into memory.
struct FileAccess {
  ExternalFiles allowed;
  std::uint64_t left = kMaxGltfBytes;

  bool Allowed(const std::string& path) const {
    std::error_code ec;
    const std::string resolved = std::filesystem::weakly_canonical(path, ec).string();
    return !ec && allowed.buffers.contains(resolved);
  }
};

bool AllowedFileExists(const std::string& path, void* user) {
  return static_cast<const FileAccess*>(user)->Allowed(path);
}

std::string SamePath(const std::string& path, void*) { return path; }

bool ReadAllowedFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  auto* access = static_cast<FileAccess*>(user);
  if (!access->Allowed(path)) {
    if (err) *err += "'" + path + "' is not a buffer file of this glTF file";
    return false;
  }
  std::string bytes;
  if (const Error error = file_rules::ReadRegularFile(path, access->left, bytes)) {
    if (err) *err += error.message;
    return false;
  }
  access->left -= bytes.size();
  out->assign(bytes.begin(), bytes.end());
  return true;
}

bool WriteNothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the glTF reader writes no file";
  return false;
}

// Images are never decoded: a character's textures play no part in its rig.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

}  // namespace

Span AccessorSpan(const tinygltf::Model& m, int index, std::size_t size, const std::string& what) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size())
    throw ReadError(what + " names accessor " + std::to_string(index) + ", which does not exist");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.sparse.isSparse) throw ReadError(what + ": sparse accessors are not read");
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size())
    throw ReadError(what + ": accessor " + std::to_string(index) + " has no buffer view");
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m.buffers.size())
    throw ReadError(what + ": buffer view " + std::to_string(a.bufferView) + " has no buffer");
  const std::vector<unsigned char>& buffer = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  const std::size_t stride = v.byteStride != 0 ? v.byteStride : size;
  const std::size_t count = a.count;
  // In 64-bit arithmetic that cannot wrap for counts and offsets below 2^32 each.
  const std::uint64_t need = count == 0
                                 ? 0
                                 : static_cast<std::uint64_t>(a.byteOffset) +
                                       static_cast<std::uint64_t>(stride) * (count - 1) + size;
  if (stride < size || count > (std::size_t{1} << 28) || a.byteOffset > v.byteLength ||
      need > v.byteLength || v.byteOffset > buffer.size() ||
      v.byteLength > buffer.size() - v.byteOffset)
    throw ReadError(what + ": accessor " + std::to_string(index) +
                    " reads past its buffer view or buffer");
  return {buffer.data() + v.byteOffset + a.byteOffset, count, size, stride};
}

std::string NodeName(const tinygltf::Model& m, std::size_t node) {
  const std::string& name = m.nodes[node].name;
  return name.empty() ? "node " + std::to_string(node) : name;
}

namespace {

// A node's rotation must be a quaternion of length about 1 (glTF requires unit quaternions);
// one of zero length or not finite is refused rather than read as some rotation.
void CheckRotations(const tinygltf::Model& m) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const std::vector<double>& r = m.nodes[i].rotation;
    if (r.size() != 4) continue;
    const double norm2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
    if (!(norm2 > 0.25 && norm2 < 4.0))
      throw ReadError("glTF node '" + NodeName(m, i) +
                      "' has a rotation that is not a unit quaternion (length " +
                      std::to_string(std::sqrt(norm2)) + "): write [0, 0, 0, 1] for no rotation");
  }
}

}  // namespace

glm::dmat4 Trs::Matrix() const {
  return glm::scale(glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r), s);
}

Trs NodeTrs(const tinygltf::Node& n) {
  Trs trs;
  if (n.translation.size() == 3) trs.t = {n.translation[0], n.translation[1], n.translation[2]};
  if (n.rotation.size() == 4)
    trs.r = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) trs.s = {n.scale[0], n.scale[1], n.scale[2]};
  return trs;
}

glm::dmat4 LocalMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() != 16) return NodeTrs(n).Matrix();
  glm::dmat4 m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[static_cast<std::size_t>(c * 4 + r)];
  return m;
}

// Every node's world matrix, from its parents (a node is the child of at most one, and no node
// its own ancestor: refused otherwise, as glTF requires).
std::vector<glm::dmat4> WorldMatrices(const tinygltf::Model& m, std::vector<int>& parent) {
  const std::size_t n = m.nodes.size();
  parent.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (const int c : m.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n)
        throw ReadError("glTF node '" + NodeName(m, i) + "' has a child that does not exist");
      if (parent[static_cast<std::size_t>(c)] >= 0)
        throw ReadError("glTF node '" + NodeName(m, static_cast<std::size_t>(c)) +
                        "' has two parents");
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  std::vector<glm::dmat4> world(n);
  std::vector<char> done(n, 0);
  std::vector<std::size_t> path;  // a node and its ancestors not yet done, nearest first
  for (std::size_t i = 0; i < n; ++i) {
    path.clear();
    for (int k = static_cast<int>(i); k >= 0 && !done[static_cast<std::size_t>(k)];
         k = parent[static_cast<std::size_t>(k)]) {
      if (path.size() > n)
        throw ReadError("glTF node '" + NodeName(m, path.back()) + "' is its own ancestor");
      path.push_back(static_cast<std::size_t>(k));
    }
    for (auto k = path.rbegin(); k != path.rend(); ++k) {
      const int p = parent[*k];
      const glm::dmat4 local = LocalMatrix(m.nodes[*k]);
      world[*k] = p < 0 ? local : world[static_cast<std::size_t>(p)] * local;
      done[*k] = 1;
    }
  }
  return world;
}

glm::dquat JointFrame(const glm::dmat4& world, const std::string& name, const std::string& when) {
  glm::dmat3 r(world);
  const double sx = glm::length(r[0]), sy = glm::length(r[1]), sz = glm::length(r[2]);
  const double s = (sx + sy + sz) / 3.0;
  if (!std::isfinite(s) || !(s > 1e-9) || std::abs(sx - s) > 1e-3 * s ||
      std::abs(sy - s) > 1e-3 * s || std::abs(sz - s) > 1e-3 * s || glm::determinant(r) <= 0.0 ||
      std::abs(glm::dot(r[0], r[1])) > 1e-3 * s * s ||
      std::abs(glm::dot(r[1], r[2])) > 1e-3 * s * s ||
      std::abs(glm::dot(r[0], r[2])) > 1e-3 * s * s)
    throw ReadError("glTF joint '" + name + "' is scaled unevenly, sheared, mirrored or beyond " +
                    "float " + when + ": a joint may only be turned and scaled evenly");
  return glm::normalize(glm::quat_cast(r / s));
}

tinygltf::Model ReadModel(std::span<const std::uint8_t> file, const std::filesystem::path& base) {
  if (file.size() > kMaxGltfBytes)
    throw ReadError("a glTF file may have at most 256 MiB, this one has " +
                    std::to_string(file.size()) + " bytes");
  const std::string_view json = GltfJson(file);
  CheckNesting(json);
  FileAccess access{CheckUris(json, base)};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&SkipImage, nullptr);
  loader.SetFsCallbacks({&AllowedFileExists, &SamePath, &ReadAllowedFile, &WriteNothing, &access});
  tinygltf::Model model;
  std::string err, warn;
  const bool binary =
      file.size() >= 4 && file[0] == 'g' && file[1] == 'l' && file[2] == 'T' && file[3] == 'F';
  const std::string dir = base.string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(),
                                                       static_cast<unsigned int>(file.size()), dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn,
                                                      reinterpret_cast<const char*>(file.data()),
                                                      static_cast<unsigned int>(file.size()), dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw ReadError(std::string("glTF file: ") + (err.empty() ? "cannot be read" : err));
  }
  CheckRotations(model);
  return model;
}

std::vector<float> ReadFloats(const tinygltf::Model& m, int accessor, int components,
                              const std::string& what) {
  const int type = components == 1   ? TINYGLTF_TYPE_SCALAR
                   : components == 3 ? TINYGLTF_TYPE_VEC3
                                     : TINYGLTF_TYPE_VEC4;
  if (accessor >= 0 && static_cast<std::size_t>(accessor) < m.accessors.size()) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.type != type)
      throw ReadError(what + " must be an accessor of float " +
                      (components == 1   ? "SCALAR"
                       : components == 3 ? "VEC3"
                                         : "VEC4"));
  }
  const auto size = static_cast<std::size_t>(components) * 4;
  const Span s = AccessorSpan(m, accessor, size, what);
  std::vector<float> out(s.count * static_cast<std::size_t>(components));
  for (std::size_t i = 0; i < s.count; ++i)
    std::memcpy(&out[i * static_cast<std::size_t>(components)], s.data + i * s.stride, size);
  return out;
}

std::vector<glm::vec3> ReadVec3(const tinygltf::Model& m, int accessor, const std::string& what) {
  const std::vector<float> f = ReadFloats(m, accessor, 3, what);
  std::vector<glm::vec3> out(f.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  return out;
}

std::vector<std::uint32_t> ReadIndices(const tinygltf::Model& m, int accessor,
                                       const std::string& what) {
  std::size_t size = 0;
  if (accessor >= 0 && static_cast<std::size_t>(accessor) < m.accessors.size()) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    if (a.type == TINYGLTF_TYPE_SCALAR) {
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) size = 1;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) size = 2;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) size = 4;
    }
    if (size == 0) throw ReadError(what + " must be an accessor of unsigned scalars");
  }
  const Span s = AccessorSpan(m, accessor, size == 0 ? 1 : size, what);
  std::vector<std::uint32_t> out(s.count);
  for (std::size_t i = 0; i < s.count; ++i) {
    const unsigned char* p = s.data + i * s.stride;
    if (size == 1) out[i] = p[0];
    if (size == 2) out[i] = static_cast<std::uint32_t>(p[0] | (p[1] << 8));
    if (size == 4)
      out[i] = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
               (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  }
  return out;
}

}  // namespace crowdik::gltf
