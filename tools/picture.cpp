// `crowdik picture`: an SVG of a few chains solved by the CPU reference, side by side: the input
// pose (grey), the solved pose (blue, joints as dots, the effector ringed), the target (red) and
// the pole direction (green arrow). SVG is plain text, so no drawing library is needed here.
#include "picture.h"
#include "write_whole.h"

#include <crowdik/chain_solver.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace crowdik {

namespace {

struct Panel {
  std::string title;
  Chain chain{};
  std::vector<Joint> joints;
  std::vector<JointLimit> limits;
};

const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);

// A chain in the x-y plane from bone vectors, with identity rotations and defaults.
Panel MakePanel(std::string title, const std::vector<glm::vec2>& bones, glm::vec2 target) {
  Panel p;
  p.title = std::move(title);
  glm::vec3 at(0.0f);
  p.joints.push_back({at, kIdentity, 0.0f, CROWDIK_NO_LIMIT});
  for (const glm::vec2 b : bones) {
    at += glm::vec3(b, 0.0f);
    p.joints.push_back({at, kIdentity, 0.0f, CROWDIK_NO_LIMIT});
  }
  Chain& c = p.chain;
  c.joint_count = static_cast<std::uint32_t>(p.joints.size());
  c.effector = c.joint_count - 1;
  c.max_iterations = 32;
  c.tolerance = 1e-4f;
  c.target_position_ws = glm::vec3(target, 0.0f);
  c.target_rotation_ws = kIdentity;
  c.root_parent_rotation_ws = kIdentity;
  c.ik_weight = 1.0f;
  return p;
}

std::vector<Panel> Panels() {
  std::vector<Panel> panels;
  // Legs, straight in the input; the pole picks the side the knee bends to.
  Panel knee = MakePanel("pole: knee forward", {{0.0f, -0.45f}, {0.0f, -0.45f}}, {0.1f, -0.6f});
  knee.chain.pole_direction_ws = {1.0f, 0.0f, 0.0f};
  knee.chain.pole_weight = 1.0f;
  panels.push_back(knee);
  Panel back = knee;
  back.title = "pole: knee back";
  back.chain.pole_direction_ws = {-1.0f, 0.0f, 0.0f};
  panels.push_back(back);
  // A long chain reaching round.
  std::vector<glm::vec2> tentacle(10, glm::vec2(0.1f, 0.0f));
  panels.push_back(MakePanel("10 joints", tentacle, {0.3f, 0.55f}));
  // The effector in the middle: the last two joints follow it rigidly.
  Panel middle = MakePanel("effector mid-chain", {{0.3f, 0.0f}, {0.3f, 0.0f}, {0.2f, 0.1f},
                                                  {0.2f, 0.1f}}, {0.2f, 0.45f});
  middle.chain.effector = 2;
  panels.push_back(middle);
  // A hinge that folds one way only, from 0 to 90 degrees.
  Panel hinge = MakePanel("hinges: 0..90 deg", {{0.3f, 0.0f}, {0.3f, 0.0f}, {0.3f, 0.0f}},
                          {0.1f, 0.3f});
  hinge.limits.push_back(HingeLimit({0, 0, 1}, {1, 0, 0}, 0.0f, 1.5707964f));
  hinge.joints[1].limit = hinge.joints[2].limit = 0;
  panels.push_back(hinge);
  panels.push_back(MakePanel("out of reach", {{0.25f, 0.1f}, {0.25f, -0.1f}, {0.25f, 0.1f}},
                             {0.9f, 0.6f}));
  return panels;
}

// The SVG of the panels, side by side.
void DrawPanels(std::FILE* f) {
  const std::vector<Panel> panels = Panels();
  const float cell = 290.0f;
  std::fprintf(f,
               "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' "
               "font-family='sans-serif' font-size='13'>\n<rect width='100%%' height='100%%' "
               "fill='white'/>\n",
               cell * static_cast<float>(panels.size()), cell);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    std::vector<JointPose> out(p.joints.size());
    ChainStatus status{};
    const Chain chains[] = {p.chain};
    cpu::Solve({chains, p.joints, p.limits}, {out, {&status, 1}});
    // Fit the input pose, the solved pose and the target into the cell, y up.
    glm::vec2 lo(p.chain.target_position_ws), hi = lo;
    for (std::size_t i = 0; i < out.size(); ++i) {
      lo = glm::min(lo, glm::min(glm::vec2(out[i].position_ws), glm::vec2(p.joints[i].position_ws)));
      hi = glm::max(hi, glm::max(glm::vec2(out[i].position_ws), glm::vec2(p.joints[i].position_ws)));
    }
    const float scale = (cell - 90.0f) / std::max(hi.x - lo.x, hi.y - lo.y);
    const glm::vec2 mid = 0.5f * (lo + hi);
    const float left = cell * static_cast<float>(k);
    auto X = [&](glm::vec3 v) { return left + 0.5f * cell + (v.x - mid.x) * scale; };
    auto Y = [&](glm::vec3 v) { return 0.5f * cell + 5.0f - (v.y - mid.y) * scale; };
    std::fprintf(f, "<text x='%.1f' y='20'>%s</text>\n", left + 12.0f, p.title.c_str());
    const char* outcome = (status.flags & CROWDIK_STATUS_REACHED) != 0       ? "reached"
                          : (status.flags & CROWDIK_STATUS_UNREACHABLE) != 0 ? "unreachable"
                                                                             : "not reached";
    std::fprintf(f, "<text x='%.1f' y='%.1f' fill='#666'>%u iter., %s%s, %.1f mm off</text>\n",
                 left + 12.0f, cell - 12.0f, status.iterations, outcome,
                 (status.flags & CROWDIK_STATUS_LIMITED) != 0 ? ", limited" : "",
                 status.distance * 1000.0f);
    auto polyline = [&](auto position, const char* style) {
      std::fprintf(f, "<polyline fill='none' %s points='", style);
      for (std::size_t i = 0; i < p.joints.size(); ++i)
        std::fprintf(f, "%.1f,%.1f ", X(position(i)), Y(position(i)));
      std::fprintf(f, "'/>\n");
    };
    polyline([&](std::size_t i) { return p.joints[i].position_ws; },
             "stroke='#aaa' stroke-width='2' stroke-dasharray='5,4'");
    polyline([&](std::size_t i) { return out[i].position_ws; }, "stroke='#1f5fbf' stroke-width='3'");
    for (std::size_t i = 0; i < out.size(); ++i)
      std::fprintf(f, "<circle cx='%.1f' cy='%.1f' r='%s' fill='#1f5fbf'/>\n",
                   X(out[i].position_ws), Y(out[i].position_ws), i == 0 ? "5" : "3.5");
    const glm::vec3 e = out[p.chain.effector].position_ws;
    std::fprintf(f, "<circle cx='%.1f' cy='%.1f' r='7' fill='none' stroke='#1f5fbf'/>\n", X(e), Y(e));
    const glm::vec3 t = p.chain.target_position_ws;
    std::fprintf(f, "<path d='M%.1f %.1fl10 10m0 -10l-10 10' stroke='#d33' stroke-width='2'/>\n",
                 X(t) - 5.0f, Y(t) - 5.0f);
    if (p.chain.pole_weight > 0.0f) {
      const glm::vec3 d = p.chain.pole_direction_ws;
      const float mx = X(out[1].position_ws), my = Y(out[1].position_ws);
      std::fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#2a2' "
                   "stroke-width='2'/><text x='%.1f' y='%.1f' fill='#2a2'>pole</text>\n",
                   mx, my, mx + d.x * 40.0f, my - d.y * 40.0f, mx + d.x * 44.0f - 12.0f, my - 8.0f);
    }
  }
  std::fprintf(f, "</svg>\n");
}

}  // namespace

bool WritePicture(const std::string& path) {
  return WriteWhole(path, [](const std::string& to) {
    std::FILE* f = std::fopen(to.c_str(), "w");
    if (f == nullptr) return std::string("cannot open ") + to;
    DrawPanels(f);
    const bool failed = std::ferror(f) != 0;
    return std::fclose(f) == 0 && !failed ? std::string() : std::string("cannot write ") + to;
  }).empty();
}

}  // namespace crowdik
