// The skeleton of a test character in crowdik's frame, and each joint's own frame in a file's
// convention (characters.h).
#include "characters.h"

#include <cmath>

namespace characters {

std::vector<Joint> Skeleton(const Body& b, const std::vector<std::string>& names, bool floor_root) {
  std::vector<Joint> j;
  const auto add = [&](int parent, glm::dvec3 p) {
    j.push_back({names[j.size()], parent, p});
    return static_cast<int>(j.size() - 1);
  };
  const double calf_y = b.ankle + b.calf, thigh_y = calf_y + b.thigh, pelvis_y = thigh_y + 0.03;
  const int base = floor_root ? add(-1, {0.0, 0.0, 0.0}) : -1;
  const int pelvis = add(base, {0.0, pelvis_y, 0.0});
  const int spine1 = add(pelvis, {0.0, pelvis_y + b.spine, 0.0});
  const int spine2 = add(spine1, {0.0, pelvis_y + 2 * b.spine, 0.0});
  const double chest_y = pelvis_y + 2 * b.spine + b.chest;
  const int chest = add(spine2, {0.0, chest_y, 0.0});
  const int neck = add(chest, {0.0, chest_y + b.neck, 0.0});
  add(neck, {0.0, chest_y + b.neck + b.head, 0.02});
  const double arm_y = chest_y + 0.75 * b.neck;
  for (const double side : {1.0, -1.0}) {
    const int clav = add(chest, {side * b.shoulder, arm_y, 0.0});
    const int upper = add(clav, {side * (b.shoulder + b.clavicle), arm_y, 0.0});
    const int lower = add(upper, {side * (b.shoulder + b.clavicle + b.upper_arm), arm_y, 0.0});
    add(lower, {side * (b.shoulder + b.clavicle + b.upper_arm + b.forearm), arm_y, 0.0});
  }
  for (const double side : {1.0, -1.0}) {
    const int thigh = add(pelvis, {side * b.hip, thigh_y, 0.0});
    const int calf = add(thigh, {side * b.hip, calf_y, 0.0});
    const int foot = add(calf, {side * b.hip, b.ankle, 0.0});
    add(foot, {side * b.hip, 0.25 * b.ankle, b.toe});
  }
  return j;
}

glm::dquat JointFrame(const std::vector<Joint>& j, std::size_t k, const Convention& c) {
  glm::dvec3 along(0.0);
  for (std::size_t child = k + 1; child < j.size(); ++child)
    if (j[child].parent == static_cast<int>(k)) {
      along = j[child].position - j[k].position;
      break;
    }
  if (glm::length(along) < 1e-9 && j[k].parent >= 0)
    along = j[k].position - j[static_cast<std::size_t>(j[k].parent)].position;
  if (glm::length(along) < 1e-9) along = glm::dvec3(0.0, 1.0, 0.0);
  const glm::dvec3 a = glm::normalize(along);
  glm::dvec3 ref = std::abs(a.z) < 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
  ref = glm::normalize(ref - glm::dot(ref, a) * a);
  glm::dmat3 m;
  if (c.bone_axis == 1) {  // y along the bone, z to the front, x = y cross z
    m[1] = a, m[2] = ref, m[0] = glm::cross(a, ref);
  } else {  // x along the bone, y to the front, z = x cross y
    m[0] = a, m[1] = ref, m[2] = glm::cross(a, ref);
  }
  return c.file_from_crowdik * glm::quat_cast(m);
}

}  // namespace characters
