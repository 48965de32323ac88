#include <crowdik/compare.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>

namespace crowdik {

namespace {

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Elements [first, first + n) of two arrays, bit for bit.
template <class T>
bool SameBits(std::span<T> a, std::span<T> b, std::size_t first, std::size_t n) {
  return std::memcmp(a.data() + first, b.data() + first, n * sizeof(T)) == 0;
}

// |a - b|, with a NaN on either side counted as infinitely far unless the bits agree.
float Gap(float a, float b) {
  if (SameBits(a, b)) return 0.0f;
  const float d = std::abs(a - b);
  return std::isnan(d) ? INFINITY : d;
}

}  // namespace

OutputDifference CompareOutputs(const ChainBatch& batch, const ChainOutput& a,
                                const ChainOutput& b) {
  OutputDifference diff;
  diff.chains = batch.chains.size();
  for (std::size_t c = 0; c < batch.chains.size(); ++c) {
    const Chain& chain = batch.chains[c];
    const ChainStatus& sa = a.statuses[c];
    const ChainStatus& sb = b.statuses[c];
    bool differs = !SameBits(sa, sb);
    diff.iteration_mismatches += sa.iterations != sb.iterations;
    diff.flag_mismatches += sa.flags != sb.flags;
    diff.max_distance = std::max(diff.max_distance, Gap(sa.distance, sb.distance));
    for (std::uint32_t i = 0; i < chain.joint_count; ++i) {
      const JointPose& pa = a.poses[chain.joint_offset + i];
      const JointPose& pb = b.poses[chain.joint_offset + i];
      if (SameBits(pa, pb)) continue;
      differs = true;
      for (int k = 0; k < 3; ++k) {
        const float gap = Gap(pa.position_ws[k], pb.position_ws[k]);
        if (gap > diff.max_position) {
          diff.max_position = gap;
          diff.worst_chain = c;
        }
      }
      for (int k = 0; k < 4; ++k)
        diff.max_rotation = std::max(diff.max_rotation, Gap(pa.rotation_ws[k], pb.rotation_ws[k]));
    }
    diff.chains_differing += differs;
  }
  return diff;
}

std::size_t HumanoidsDiffering(const Rig& rig, const HumanoidOutput& a, const HumanoidOutput& b,
                               std::size_t count) {
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  std::size_t differing = 0;
  for (std::size_t i = 0; i < count; ++i)
    differing += !SameBits(a.poses, b.poses, i * joints, joints) ||
                 !SameBits(a.chain_statuses, b.chain_statuses, i * chains, chains) ||
                 !SameBits(a.statuses, b.statuses, i, 1);
  return differing;
}

}  // namespace crowdik
