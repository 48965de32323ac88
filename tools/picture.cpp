// `crowdik picture`: an SVG of a few chains solved by the CPU reference, side by side: the input
// pose (grey, dashed), the solved pose (blue, joints as dots, the effector ringed), the target
// (red) and the pole direction (green), drawn on the pictures' cairo canvas (figure_canvas.h).
#include "picture.h"

#include "figure_canvas.h"

#include <crowdik/chain_solver.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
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
  Panel middle = MakePanel("effector mid-chain",
                           {{0.3f, 0.0f}, {0.3f, 0.0f}, {0.2f, 0.1f}, {0.2f, 0.1f}}, {0.2f, 0.45f});
  middle.chain.effector = 2;
  panels.push_back(middle);
  // A hinge that folds one way only, from 0 to 90 degrees.
  Panel hinge =
      MakePanel("hinges: 0..90 deg", {{0.3f, 0.0f}, {0.3f, 0.0f}, {0.3f, 0.0f}}, {0.1f, 0.3f});
  hinge.limits.push_back(HingeLimit({0, 0, 1}, {1, 0, 0}, 0.0f, 1.5707964f));
  hinge.joints[1].limit = hinge.joints[2].limit = 0;
  panels.push_back(hinge);
  panels.push_back(
      MakePanel("out of reach", {{0.25f, 0.1f}, {0.25f, -0.1f}, {0.25f, 0.1f}}, {0.9f, 0.6f}));
  return panels;
}

// Colours of the panels: the input pose, the solved pose, the target, the pole, the caption.
constexpr figures::Colour kInput{0.67, 0.67, 0.67}, kSolved{0.12, 0.37, 0.75};
constexpr figures::Colour kTargetMark{0.87, 0.2, 0.2}, kPole{0.16, 0.67, 0.16};
constexpr figures::Colour kCaption{0.4, 0.4, 0.4};

// Where a panel's points go in its cell, the k-th from the left: its input pose, solved pose
// and target fitted in, y up.
struct CellView {
  double left, cell, scale;
  glm::vec2 mid;

  figures::Px operator()(glm::vec3 v) const {
    return figures::Px{left + 0.5 * cell + (v.x - mid.x) * scale,
                       0.5 * cell + 5.0 - (v.y - mid.y) * scale};
  }
};

CellView FitCell(const Panel& p, const std::vector<JointPose>& out, double cell, std::size_t k) {
  glm::vec2 lo(p.chain.target_position_ws), hi = lo;
  for (std::size_t i = 0; i < out.size(); ++i) {
    lo = glm::min(lo, glm::min(glm::vec2(out[i].position_ws), glm::vec2(p.joints[i].position_ws)));
    hi = glm::max(hi, glm::max(glm::vec2(out[i].position_ws), glm::vec2(p.joints[i].position_ws)));
  }
  const double scale = (cell - 90.0) / std::max(hi.x - lo.x, hi.y - lo.y);
  return CellView{cell * static_cast<double>(k), cell, scale, 0.5f * (lo + hi)};
}

// The panel's title at the top of its cell, and what the solve did at the bottom.
void Captions(cairo_t* cr, const Panel& p, const ChainStatus& status, const CellView& at) {
  figures::Label(cr, {at.left + 12.0, 20.0}, p.title, 13.0);
  const char* outcome = (status.flags & CROWDIK_STATUS_REACHED) != 0       ? "reached"
                        : (status.flags & CROWDIK_STATUS_UNREACHABLE) != 0 ? "unreachable"
                                                                           : "not reached";
  char caption[128];
  std::snprintf(caption, sizeof caption, "%u iter., %s%s, %.1f mm off", status.iterations, outcome,
                (status.flags & CROWDIK_STATUS_LIMITED) != 0 ? ", limited" : "",
                static_cast<double>(status.distance) * 1000.0);
  figures::Label(cr, {at.left + 12.0, at.cell - 12.0}, caption, 13.0, kCaption);
}

void Circle(cairo_t* cr, figures::Px q, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, q.x, q.y, radius, 0.0, 2.0 * std::numbers::pi);
}

// The input pose dashed, the solved pose over it with its joints as dots, the effector ringed.
void DrawPoses(cairo_t* cr, const Panel& p, const std::vector<JointPose>& out, const CellView& at) {
  const auto polyline = [&](auto position, figures::Colour c, double width, bool dashed) {
    for (std::size_t i = 0; i < p.joints.size(); ++i) {
      const figures::Px q = at(position(i));
      i == 0 ? cairo_move_to(cr, q.x, q.y) : cairo_line_to(cr, q.x, q.y);
    }
    figures::SetColour(cr, c);
    cairo_set_line_width(cr, width);
    figures::Dashed(cr, dashed);
    cairo_stroke(cr);
    figures::Dashed(cr, false);
  };
  polyline([&](std::size_t i) { return p.joints[i].position_ws; }, kInput, 2.0, true);
  polyline([&](std::size_t i) { return out[i].position_ws; }, kSolved, 3.0, false);
  figures::SetColour(cr, kSolved);
  for (std::size_t i = 0; i < out.size(); ++i) {
    Circle(cr, at(out[i].position_ws), i == 0 ? 5.0 : 3.5);
    cairo_fill(cr);
  }
  Circle(cr, at(out[p.chain.effector].position_ws), 7.0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

// The target as a cross, and the pole direction from the second joint where the pole weighs.
void DrawTargetAndPole(cairo_t* cr, const Panel& p, const std::vector<JointPose>& out,
                       const CellView& at) {
  const figures::Px t = at(p.chain.target_position_ws);
  cairo_move_to(cr, t.x - 5.0, t.y - 5.0);
  cairo_line_to(cr, t.x + 5.0, t.y + 5.0);
  cairo_move_to(cr, t.x + 5.0, t.y - 5.0);
  cairo_line_to(cr, t.x - 5.0, t.y + 5.0);
  figures::SetColour(cr, kTargetMark);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  if (p.chain.pole_weight > 0.0f) {
    const glm::vec3 d = p.chain.pole_direction_ws;
    const figures::Px m = at(out[1].position_ws);
    cairo_move_to(cr, m.x, m.y);
    cairo_line_to(cr, m.x + d.x * 40.0, m.y - d.y * 40.0);
    figures::SetColour(cr, kPole);
    cairo_stroke(cr);
    figures::Label(cr, {m.x + d.x * 44.0 - 12.0, m.y - 8.0}, "pole", 13.0, kPole);
  }
}

// The panels side by side, one cell each, each chain solved by the CPU reference.
Error DrawPanels(cairo_t* cr, const std::vector<Panel>& panels, double cell) {
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    std::vector<JointPose> out(p.joints.size());
    ChainStatus status{};
    const Chain chains[] = {p.chain};
    if (Error e = cpu::Solve({chains, p.joints, p.limits}, {out, {&status, 1}})) return e;
    const CellView at = FitCell(p, out, cell, k);
    Captions(cr, p, status, at);
    DrawPoses(cr, p, out, at);
    DrawTargetAndPole(cr, p, out, at);
  }
  return {};
}

}  // namespace

Error WritePicture(const std::string& path) {
  const std::vector<Panel> panels = Panels();
  constexpr double kCell = 290.0;
  figures::Canvas canvas(static_cast<int>(kCell) * static_cast<int>(panels.size()),
                         static_cast<int>(kCell), figures::CanvasFormat::kSvg);
  if (Error e = DrawPanels(canvas.cr(), panels, kCell)) return e;
  return canvas.Save(path);
}

}  // namespace crowdik
