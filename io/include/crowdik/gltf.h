// crowdik/gltf.h: the solved crowd out, as one binary glTF 2.0 file (.glb) that Blender, three.js,
// assimp and engines open: each humanoid's skeleton, a skinned body of its own (boxes, or the
// character's own meshes), one animation of the joints' local transforms over the recorded
// frames, and the terrain as a mesh.
#pragma once

#include <crowdik/character.h>
#include <crowdik/recording.h>

#include <filesystem>
#include <string>

namespace crowdik {

// The walkers' bodies in a crowd's .glb: with no character, one box per bone (for rigs from rig
// files, or by choice); with one, the skinned meshes of the glTF file it came from.
struct CrowdGlbBody {
  // The glTF file (.gltf or .glb) that ReadGltfCharacter read `character` from, and that
  // character, whose rig must be the recording's (the same joint names and rest rotations). The
  // character must outlive the call.
  std::filesystem::path gltf;
  const Character* character = nullptr;
};

// Writes the recording to `path` as a .glb, whole or not at all (a temporary name renamed when
// complete). Per humanoid h: a root node "h<h>" (h counted in the crowd: the recording's
// first_humanoid() plus its own index) of the scene above joint nodes "h<h>/<joint name>" in the
// rig's hierarchy, posed by their local transforms (WorldToLocal) at frame 0; a
// skin "h<h>" of its own bound to those joints, and a mesh of its own (accessors shared between
// the humanoids) on a root node "h<h>/body"; and channels of the animation "crowd" at every
// frame (time frame / fps, linear, one time accessor for all): the root's translation, every
// other joint's translation where it leaves the joint's rest offset by more than 1e-6 m (the
// node holds that offset otherwise), and each rotation where it leaves its first frame's by more
// than 1e-6 rad (the node holds that rotation otherwise). The body is one box per bone bound to
// the bone's parent joint, or, with `body.character`, each skinned mesh of `body.gltf`, on a
// root node "h<h>/<the mesh node's name>", with a skin per skin of the file re-bound to the
// humanoid's joints at its scale (skin joints the rig lacks get nodes of their own, fixed to the
// nearest joint above them); the file's materials, textures, samplers and images come with them
// in the file's order, images as the file's bytes, never decoded (an image file is read only
// inside the folder of `body.gltf`: docs/SECURITY.md). The
// terrain, when the recording has one, is a grey mesh of its heightfield over its whole extent:
// a grid of every k-th sample, at most 257 per side, with the last row and column, and both
// samples of each step (neighbours more than a cell apart in height) so that risers stay one
// cell wide, as the solvers' heights have them (at most 513 per side with steps). kInvalidInput
// for a recording with no frame or no humanoid, a character of another rig, or a character file
// that cannot be copied (unreadable, no skinned mesh, a compressed mesh, an image outside its
// folder or of no known type), with a sentence naming the file; kIo naming the path when it
// cannot be written.
Error WriteCrowdGlb(const CrowdRecording& recording, const std::string& path,
                    const CrowdGlbBody& body);
// The same with box bodies.
Error WriteCrowdGlb(const CrowdRecording& recording, const std::string& path);

}  // namespace crowdik
