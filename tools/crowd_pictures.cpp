// The pictures of `crowdik crowd`, drawn with cairo's image surface and toy text API.
//
// Each scene is solved by the Vulkan kernel, frame after frame with the ground state fed back,
// and by the CPU reference on the same input; the pictures show the kernel's poses. Views are
// orthographic: side views put world x to the right and y up (the walkers head along +x, so
// their right side faces the viewer and the left side is drawn lighter, behind); the front
// view of the folded leg looks along -x, the humanoid's left on the picture's right.
#include "crowd_pictures.h"
#include "write_whole.h"

#include <crowdik/crowd.h>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace crowdik {

namespace {

constexpr float kFps = 60.0f;

// ---- Scenes ----

// One frame of a scene: its input and the kernel's output.
struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states;
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chain_statuses;
  std::vector<HumanoidStatus> statuses;
};

// The default rig fitted to a terrain, and the solver whose agreement with the CPU is counted.
struct Scene {
  Rig rig;
  Terrain terrain;
  vk::HumanoidSolver& solver;
  PictureReport& report;

  Scene(Terrain t, vk::HumanoidSolver& s, PictureReport& r)
      : rig(DefaultHumanoidRig()), terrain(std::move(t)), solver(s), report(r) {
    terrain.Apply(rig.info);
  }

  std::span<const JointPose> Pose(const Frame& f, std::size_t humanoid) const {
    return std::span(f.poses).subspan(humanoid * rig.joints.size(), rig.joints.size());
  }
  std::span<const HumanoidTarget> Targets(const Frame& f, std::size_t humanoid) const {
    return std::span(f.targets).subspan(humanoid * rig.chains.size(), rig.chains.size());
  }

  // Solves the frame's input on the kernel into its outputs, and on the CPU reference, and
  // counts the humanoids whose outputs differ in any bit.
  std::string Solve(Frame& f) {
    const std::size_t n = f.humanoids.size(), joints = rig.joints.size(), chains = rig.chains.size();
    f.poses.resize(n * joints);
    f.chain_statuses.resize(n * chains);
    f.statuses.resize(n);
    const HumanoidBatch batch{&rig, &terrain, f.humanoids, f.locals, f.targets, f.states};
    // The scenes share the solver: each gives it its terrain (a few frames each, small grids).
    if (Error e = solver.SetTerrain(terrain)) return e.message;
    if (Error e = solver.Solve(batch, {f.poses, f.chain_statuses, f.statuses})) return e.message;
    std::vector<JointPose> poses(f.poses.size());
    std::vector<ChainStatus> chain_statuses(f.chain_statuses.size());
    std::vector<HumanoidStatus> statuses(n);
    if (Error e = cpu::SolveHumanoids(batch, {poses, chain_statuses, statuses})) return e.message;
    for (std::size_t i = 0; i < n; ++i) {
      const bool same =
          std::memcmp(&poses[i * joints], &f.poses[i * joints], joints * sizeof(JointPose)) == 0 &&
          std::memcmp(&chain_statuses[i * chains], &f.chain_statuses[i * chains],
                      chains * sizeof(ChainStatus)) == 0 &&
          std::memcmp(&statuses[i], &f.statuses[i], sizeof(HumanoidStatus)) == 0;
      ++report.humanoid_frames;
      report.mismatches += same ? 0 : 1;
    }
    return {};
  }
};

// `count` frames of the walkers at 60 fps from time 0, each solved from the previous one's
// ground state.
std::string Walk(Scene& scene, const std::vector<Walker>& walkers, std::uint32_t count,
                 std::vector<Frame>& frames) {
  frames.assign(count, Frame{});
  for (std::uint32_t f = 0; f < count; ++f) {
    Frame& frame = frames[f];
    AnimateCrowd(scene.rig, scene.terrain, walkers, static_cast<float>(f) / kFps,
                 f == 0 ? 0.0f : 1.0f / kFps, frame.humanoids, frame.locals, frame.targets);
    frame.states.assign(walkers.size(), GroundState{});
    if (f > 0)
      for (std::size_t i = 0; i < walkers.size(); ++i) frame.states[i] = frames[f - 1].statuses[i].state;
    if (std::string e = scene.Solve(frame); !e.empty()) return e;
  }
  return {};
}

// A walker of average build and pace along +x from (x, z).
Walker Stroller(float x, float z) {
  Walker w;
  w.start_xz = glm::vec2(x, z);
  w.speed = 1.0f;
  w.stride = 1.25f;  // MakeCrowd's: speed times its 1.25 s cycle
  w.step_height = 0.12f;
  return w;
}

// ---- Drawing helpers ----

struct Colour {
  double r, g, b;
};
constexpr Colour kInk{0.12, 0.12, 0.12};
constexpr Colour kGround{0.85, 0.80, 0.70};
constexpr Colour kGroundEdge{0.45, 0.38, 0.28};
constexpr Colour kBody{0.10, 0.28, 0.70};
constexpr Colour kAnimated{0.55, 0.55, 0.55};
constexpr Colour kTarget{0.85, 0.15, 0.15};
constexpr Colour kNormal{0.10, 0.55, 0.20};
constexpr Colour kSole{0.85, 0.45, 0.05};

Colour Mix(Colour a, Colour b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// The colour of a frame `age` through a sequence (0 oldest, 1 latest): matplotlib's viridis
// from green (0.8) back to dark purple (0), so that overlaid figures stay apart.
Colour FrameColour(double age) {
  constexpr Colour kStops[] = {{0.478, 0.820, 0.318}, {0.133, 0.659, 0.518}, {0.165, 0.471, 0.557},
                               {0.255, 0.267, 0.529}, {0.267, 0.005, 0.329}};
  const double at = std::clamp(age, 0.0, 1.0) * 4.0;
  const int k = std::min(static_cast<int>(at), 3);
  return Mix(kStops[k], kStops[k + 1], at - k);
}

struct Px {
  double x, y;
};

// An orthographic view: world axis `axis` (0: x, 2: z) times `sign` to the right, y up,
// `scale` pixels per metre, the world point (u0, y0) at pixel (left, bottom).
struct View {
  int axis = 0;
  double sign = 1.0;
  double u0 = 0.0, y0 = 0.0;
  double left = 0.0, bottom = 0.0;
  double scale = 1.0;
  double width = 0.0, height = 0.0;  // of the pixel rectangle the view was fitted into

  // Where a pixel column lies in world coordinates, along the view's axis.
  double UAt(double px) const { return u0 + (px - left) / scale; }

  double U(glm::vec3 p) const { return sign * p[axis]; }
  Px operator()(glm::vec3 p) const {
    return {left + (U(p) - u0) * scale, bottom - (p.y - y0) * scale};
  }
};

// A box in view coordinates (u, y), grown point by point.
struct Bounds {
  double u_min = std::numeric_limits<double>::max(), u_max = -std::numeric_limits<double>::max();
  double y_min = std::numeric_limits<double>::max(), y_max = -std::numeric_limits<double>::max();
  void Add(double u, double y) {
    u_min = std::min(u_min, u), u_max = std::max(u_max, u);
    y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  }
};

// The view along `axis` that fits `b` plus `margin` metres into the pixel rectangle
// (left, top, width, height), centred, the same scale both ways.
View Fit(const Bounds& b, double margin, int axis, double sign, double left, double top,
         double width, double height) {
  View v;
  v.axis = axis;
  v.sign = sign;
  const double du = b.u_max - b.u_min + 2.0 * margin, dy = b.y_max - b.y_min + 2.0 * margin;
  v.scale = std::min(width / du, height / dy);
  v.u0 = b.u_min - margin - 0.5 * (width / v.scale - du);
  v.y0 = b.y_min - margin - 0.5 * (height / v.scale - dy);
  v.left = left;
  v.bottom = top + height;
  v.width = width;
  v.height = height;
  return v;
}

// A white ARGB image; Save writes it as PNG.
class Canvas {
 public:
  Canvas(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)),
        cr_(cairo_create(surface_)) {
    cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  // Empty on success, else why the file could not be written.
  std::string Save(const std::string& path) const {
    cairo_surface_flush(surface_);
    return WriteWhole(path, [&](const std::string& to) {
      const cairo_status_t status = cairo_surface_write_to_png(surface_, to.c_str());
      return status == CAIRO_STATUS_SUCCESS ? std::string()
                                            : "cannot write " + path + ": " + cairo_status_to_string(status);
    });
  }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

void SetColour(cairo_t* cr, Colour c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void Line(cairo_t* cr, const View& v, glm::vec3 a, glm::vec3 b, Colour c, double width,
          double alpha = 1.0) {
  const Px pa = v(a), pb = v(b);
  SetColour(cr, c, alpha);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, pa.x, pa.y);
  cairo_line_to(cr, pb.x, pb.y);
  cairo_stroke(cr);
}

void Dot(cairo_t* cr, const View& v, glm::vec3 p, double radius, Colour c, double alpha = 1.0) {
  const Px at = v(p);
  SetColour(cr, c, alpha);
  cairo_arc(cr, at.x, at.y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

// An arrow from `from` along `direction` for `length` metres, the head 10 px long.
void Arrow(cairo_t* cr, const View& v, glm::vec3 from, glm::vec3 direction, float length,
           Colour c, double width) {
  const Px a = v(from), b = v(from + direction * length);
  const double dx = b.x - a.x, dy = b.y - a.y, d = std::max(std::hypot(dx, dy), 1e-6);
  const double ux = dx / d, uy = dy / d, head = 10.0;
  SetColour(cr, c);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, a.x, a.y);
  cairo_line_to(cr, b.x - ux * head * 0.5, b.y - uy * head * 0.5);
  cairo_stroke(cr);
  cairo_move_to(cr, b.x, b.y);
  cairo_line_to(cr, b.x - ux * head - uy * head * 0.45, b.y - uy * head + ux * head * 0.45);
  cairo_line_to(cr, b.x - ux * head + uy * head * 0.45, b.y - uy * head - ux * head * 0.45);
  cairo_close_path(cr);
  cairo_fill(cr);
}

void Cross(cairo_t* cr, const View& v, glm::vec3 p, double half, Colour c) {
  const Px at = v(p);
  SetColour(cr, c);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, at.x - half, at.y - half);
  cairo_line_to(cr, at.x + half, at.y + half);
  cairo_move_to(cr, at.x - half, at.y + half);
  cairo_line_to(cr, at.x + half, at.y - half);
  cairo_stroke(cr);
}

// Text with its baseline at `at`; `anchor` 0 puts its left end there, 0.5 its middle, 1 its end.
void Label(cairo_t* cr, Px at, const std::string& text, double size, Colour c = kInk,
           double anchor = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  SetColour(cr, c);
  cairo_move_to(cr, at.x - anchor * extents.x_advance, at.y);
  cairo_show_text(cr, text.c_str());
}

void Title(cairo_t* cr, const std::string& title, const std::string& subtitle) {
  Label(cr, {16.0, 28.0}, title, 18.0);
  Label(cr, {16.0, 50.0}, subtitle, 13.0, Mix(kInk, Colour{1, 1, 1}, 0.35));
}

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The terrain's cut along the segment from `from` to `to` (world xz, y ignored), filled down to
// `bottom_y`: exact, as heights are bilinear between the samples a cell apart.
void Ground(cairo_t* cr, const View& v, const Scene& scene, glm::vec3 from, glm::vec3 to,
            float bottom_y, double fade = 0.0) {
  const float length = glm::length(glm::vec2(to.x - from.x, to.z - from.z));
  const int steps = std::max(static_cast<int>(std::ceil(length / (0.5f * scene.terrain.cell))), 1);
  auto point = [&](int k) {
    const glm::vec3 p = from + (to - from) * (static_cast<float>(k) / static_cast<float>(steps));
    bool outside = false;
    return glm::vec3(p.x, TerrainHeight(scene.rig.info, scene.terrain.heights, p.x, p.z, outside), p.z);
  };
  const Px start = v(glm::vec3(from.x, bottom_y, from.z));
  cairo_move_to(cr, start.x, start.y);
  for (int k = 0; k <= steps; ++k) {
    const Px at = v(point(k));
    cairo_line_to(cr, at.x, at.y);
  }
  const Px end = v(glm::vec3(to.x, bottom_y, to.z));
  cairo_line_to(cr, end.x, end.y);
  cairo_close_path(cr);
  SetColour(cr, Mix(kGround, Colour{1, 1, 1}, fade));
  cairo_fill_preserve(cr);
  SetColour(cr, Mix(kGroundEdge, Colour{1, 1, 1}, fade));
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
}

// The terrain's cut through `through` along the view's horizontal axis, across the view's
// rectangle and down to its bottom edge; `fade` toward white (0: none) for a cut behind another.
void GroundAcross(cairo_t* cr, const View& v, const Scene& scene, glm::vec3 through,
                  double fade = 0.0) {
  glm::vec3 from = through, to = through;
  from[v.axis] = static_cast<float>(v.sign * v.UAt(v.left));
  to[v.axis] = static_cast<float>(v.sign * v.UAt(v.left + v.width));
  cairo_save(cr);
  cairo_rectangle(cr, v.left, v.bottom - v.height, v.width, v.height);
  cairo_clip(cr);
  Ground(cr, v, scene, from, to, static_cast<float>(v.y0), fade);
  cairo_restore(cr);
}

bool FarSide(const Rig& rig, std::size_t joint) {
  const std::string& name = rig.joint_names[joint];
  return name.size() > 2 && name.compare(name.size() - 2, 2, "_l") == 0;
}

// Bones as lines from each joint to its parent, joints as dots. With `side_view` the left
// side, behind, is drawn lighter.
void Skeleton(cairo_t* cr, const View& v, const Rig& rig, std::span<const JointPose> pose,
              Colour c, double alpha, double width, bool side_view) {
  for (int pass = 0; pass < 2; ++pass)  // the far side first, under the near side
    for (std::size_t j = 1; j < rig.joints.size(); ++j) {
      const bool far = side_view && FarSide(rig, j);
      if (far != (pass == 0)) continue;
      const Colour shade = far ? Mix(c, Colour{1, 1, 1}, 0.45) : c;
      Line(cr, v, pose[rig.joints[j].parent].position_ws, pose[j].position_ws, shade, width, alpha);
      Dot(cr, v, pose[j].position_ws, width * 1.1, shade, alpha);
    }
  Dot(cr, v, pose[0].position_ws, width * 1.4, c, alpha);
}

// A leg's sole points (heel, toe) in world space from its solved ankle.
struct Sole {
  glm::vec3 heel, toe;
};
Sole SoleOf(const Rig& rig, std::uint32_t leg, std::span<const JointPose> pose, float scale) {
  const RigChain& chain = rig.chains[leg];
  const JointPose& ankle = pose[chain.joint[chain.effector]];
  return {ankle.position_ws + ankle.rotation_ws * (chain.heel_ls * scale),
          ankle.position_ws + ankle.rotation_ws * (chain.toe_ls * scale)};
}

// The soles of the legs (heel to toe, the points grounding keeps on the ground), thin.
void Soles(cairo_t* cr, const View& v, const Rig& rig, std::span<const JointPose> pose, float scale,
           Colour c, bool side_view) {
  for (std::uint32_t leg = 0; leg < rig.info.leg_count; ++leg) {
    const RigChain& chain = rig.chains[leg];
    const bool far = side_view && FarSide(rig, chain.joint[chain.effector]);
    const Sole sole = SoleOf(rig, leg, pose, scale);
    Line(cr, v, sole.heel, sole.toe, far ? Mix(c, Colour{1, 1, 1}, 0.45) : c, 1.5);
  }
}

// Forward kinematics of the animated input (what the solvers start from).
std::vector<JointPose> AnimatedPose(const Rig& rig, const Humanoid& h, std::span<const glm::quat> locals) {
  std::vector<JointPose> pose(rig.joints.size());
  pose[0] = {h.root_position_ws, h.root_rotation_ws * locals[0]};
  for (std::size_t j = 1; j < rig.joints.size(); ++j) {
    const JointPose& parent = pose[rig.joints[j].parent];
    pose[j] = {parent.position_ws + parent.rotation_ws * (rig.joints[j].offset_ls * h.scale),
               parent.rotation_ws * locals[j]};
  }
  return pose;
}

void Dashed(cairo_t* cr, bool on) {
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, on ? 2 : 0, 0.0);
}

float GroundAt(const Scene& scene, glm::vec3 p) {
  bool outside = false;
  return TerrainHeight(scene.rig.info, scene.terrain.heights, p.x, p.z, outside);
}

// ---- Pictures ----

// Walker `who` of `frames` at `shown` frames overlaid, older ones lighter, over the terrain's
// cut along its path, each labelled with its time.
std::string WalkPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames,
                        std::size_t who, const std::vector<std::uint32_t>& shown,
                        const std::string& title, int width, int height) {
  Bounds b;
  for (std::uint32_t f : shown)
    for (const JointPose& p : scene.Pose(frames[f], who)) b.Add(p.position_ws.x, p.position_ws.y);
  b.Add(b.u_min, b.y_min - 0.15);  // some ground under the lowest foot
  const View v = Fit(b, 0.25, 0, 1.0, 20.0, 70.0, width - 40.0, height - 110.0);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  GroundAcross(cr, v, scene, frames[0].humanoids[who].root_position_ws);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double age = shown.size() > 1 ? static_cast<double>(k) / static_cast<double>(shown.size() - 1) : 1.0;
    const Colour c = FrameColour(age);
    const std::span<const JointPose> pose = scene.Pose(frames[shown[k]], who);
    Skeleton(cr, v, scene.rig, pose, c, 1.0, 3.0, true);
    Soles(cr, v, scene.rig, pose, frames[shown[k]].humanoids[who].scale, c, true);
    const int head = scene.rig.JointIndex("head");
    const Px top = v(pose[static_cast<std::size_t>(std::max(head, 0))].position_ws);
    Label(cr, {top.x, top.y - 14.0}, Format("%.2f s", static_cast<double>(shown[k]) / kFps), 12.0,
          Mix(kInk, c, 0.5), 0.5);
  }
  Title(cr, title,
        "side view, x to the right, y up; " + std::to_string(shown.size()) +
            " frames of one walk at 60 fps, green to purple the latest; the far (left) limbs lighter; "
            "thin lines: the soles. Solved by the Vulkan kernel, bit for bit the CPU reference's.");
  return canvas.Save(path);
}

std::string StairsPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::vector<std::uint32_t> shown;
  for (std::uint32_t k = 0; k < 8; ++k) shown.push_back(51 + 18 * k);  // 0.85 s to 2.95 s
  return WalkPicture(path, scene, frames, 0, shown, "Walking up the stairs of the course", 1400, 900);
}

std::string SlopePicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::vector<std::uint32_t> shown;
  for (std::uint32_t k = 0; k < 8; ++k) shown.push_back(30 + 60 * k);  // 0.5 s to 7.5 s
  return WalkPicture(path, scene, frames, 1, shown,
                     "Walking the course's slopes: 12 degrees down, flat, 10 degrees up", 1600, 700);
}

// The frame and leg of walker 0 (the stairs walker) whose planted foot best shows a step edge:
// in contact with its tread, with a riser (a change of over 5 cm) within 6 cm beyond its toe or
// behind its heel; the middle of the longest such run of frames. Returns false when no frame
// qualifies.
bool FindFootOnEdge(const Scene& scene, const std::vector<Frame>& frames, std::uint32_t& frame,
                    std::uint32_t& leg) {
  std::uint32_t best_length = 0;
  for (std::uint32_t l = 0; l < scene.rig.info.leg_count; ++l) {
    std::uint32_t run = 0;
    for (std::uint32_t f = 0; f <= frames.size(); ++f) {
      bool on_edge = false;
      if (f < frames.size()) {
        const float scale = frames[f].humanoids[0].scale;
        const Sole sole = SoleOf(scene.rig, l, scene.Pose(frames[f], 0), scale);
        const float heel_ground = GroundAt(scene, sole.heel), toe_ground = GroundAt(scene, sole.toe);
        const float clearance = std::min(sole.heel.y - heel_ground, sole.toe.y - toe_ground);
        glm::vec3 forward = sole.toe - sole.heel;
        forward.y = 0.0f;
        forward = glm::normalize(forward) * 0.06f;
        const bool riser = std::abs(GroundAt(scene, sole.toe + forward) - toe_ground) > 0.05f ||
                           std::abs(GroundAt(scene, sole.heel - forward) - heel_ground) > 0.05f;
        on_edge = std::abs(clearance) < 0.003f && riser;
      }
      if (on_edge) {
        ++run;
      } else {
        if (run > best_length) {
          best_length = run;
          frame = f - 1 - run / 2;
          leg = l;
        }
        run = 0;
      }
    }
  }
  return best_length > 0;
}

std::string FootPicture(const std::string& path, const Scene& scene, const std::vector<Frame>& frames) {
  std::uint32_t f = 0, leg = 0;
  if (!FindFootOnEdge(scene, frames, f, leg)) return "no frame of the stairs walk has a foot on a step edge";
  const Rig& rig = scene.rig;
  const RigChain& chain = rig.chains[leg];
  const std::span<const JointPose> pose = scene.Pose(frames[f], 0);
  const float scale = frames[f].humanoids[0].scale;
  const glm::vec3 knee = pose[chain.joint[1]].position_ws;
  const glm::vec3 ankle = pose[chain.joint[chain.effector]].position_ws;
  const glm::vec3 toe_joint = pose[chain.joint[chain.effector + 1]].position_ws;
  const Sole sole = SoleOf(rig, leg, pose, scale);
  const glm::vec3 target = scene.Targets(frames[f], 0)[leg].position_ws;

  // The ground normal grounding used: at the animation's ankle target, tilted at most
  // max_ankle_angle from up (as in GroundFeet).
  const glm::vec3 ground_point(target.x, GroundAt(scene, target), target.z);
  glm::vec3 normal = TerrainNormal(rig.info, scene.terrain.heights, target.x, target.z);
  const bool clamped = normal.y < rig.info.max_ankle_cos;
  if (clamped) {
    const glm::vec3 across = glm::normalize(glm::vec3(normal.x, 0.0f, normal.z));
    normal = glm::vec3(across.x * rig.info.max_ankle_sin, rig.info.max_ankle_cos,
                       across.z * rig.info.max_ankle_sin);
  }

  Bounds b;
  // The step edge: the first point, going from the sole end over the lower tread toward the
  // other, where the ground reaches the higher tread (a millimetre at a time).
  const bool heel_low = GroundAt(scene, sole.heel) < GroundAt(scene, sole.toe);
  const glm::vec3 low_end = heel_low ? sole.heel : sole.toe, high_end = heel_low ? sole.toe : sole.heel;
  const float high = GroundAt(scene, high_end);
  const int steps = static_cast<int>(std::ceil(glm::length(high_end - low_end) * 1000.0f));
  glm::vec3 edge = high_end;
  for (int k = 0; k <= steps; ++k) {
    const glm::vec3 p = glm::mix(low_end, high_end, static_cast<float>(k) / static_cast<float>(steps));
    if (GroundAt(scene, p) >= high - 1e-4f) {
      edge = glm::vec3(p.x, high, p.z);
      break;
    }
  }
  const glm::vec3 thigh_end = knee + glm::normalize(pose[chain.joint[0]].position_ws - knee) * 0.1f;
  for (const glm::vec3 p : {thigh_end, knee, ankle, toe_joint, sole.heel, sole.toe, target,
                            ground_point, ground_point + normal * 0.12f})
    b.Add(p.x, p.y);
  b.Add(b.u_min - 0.08, std::min(sole.heel.y, sole.toe.y) - 0.12);
  const int width = 900, height = 1000;
  const View v = Fit(b, 0.06, 0, 1.0, 20.0, 70.0, width - 40.0, height - 130.0);
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  GroundAcross(cr, v, scene, target);

  Line(cr, v, thigh_end, knee, kBody, 6.0);  // the thigh's lowest 10 cm
  Line(cr, v, knee, ankle, kBody, 6.0);
  Line(cr, v, ankle, toe_joint, kBody, 5.0);
  Dashed(cr, true);
  Line(cr, v, sole.heel, sole.toe, kSole, 2.5);
  Line(cr, v, ankle, sole.heel, kSole, 1.5);
  Line(cr, v, ankle, sole.toe, kSole, 1.5);
  Dashed(cr, false);
  for (const glm::vec3 p : {knee, ankle, toe_joint}) Dot(cr, v, p, 6.0, kBody);
  Dot(cr, v, sole.heel, 6.0, kSole);
  Dot(cr, v, sole.toe, 6.0, kSole);
  Arrow(cr, v, ground_point, normal, 0.12f, kNormal, 3.0);
  Dot(cr, v, ground_point, 4.0, kNormal);
  Cross(cr, v, target, 7.0, kTarget);

  auto label = [&](glm::vec3 p, double dx, double dy, const std::string& text, Colour c) {
    const Px at = v(p);
    Label(cr, {at.x + dx, at.y + dy}, text, 15.0, c, dx < 0.0 ? 1.0 : 0.0);
  };
  label(thigh_end, 14.0, 5.0, "thigh", kBody);
  label(knee, 14.0, 5.0, "knee", kBody);
  label(edge, 10.0, 24.0, "step edge", kGroundEdge);
  label(0.5f * (knee + ankle), 14.0, 5.0, "shin (calf to ankle)", kBody);
  label(ankle, -14.0, -8.0, "ankle", kBody);
  label(toe_joint, 12.0, -10.0, "toe joint", kBody);
  label(sole.heel, -12.0, 20.0, "heel", kSole);
  label(sole.toe, 12.0, 20.0, "toe", kSole);
  const double max_ankle_degrees =
      std::atan2(rig.info.max_ankle_sin, rig.info.max_ankle_cos) * 180.0 / std::numbers::pi;
  label(ground_point + normal * 0.06f, -12.0, 5.0,
        clamped ? Format("ground normal (tilt clamped to %.0f deg)", max_ankle_degrees)
                : "ground normal at the ankle target", kNormal);
  label(target, -12.0, 22.0, "animation's ankle target", kTarget);

  const Px legend = {20.0, height - 40.0};
  Label(cr, legend,
        "Sole points: heel and toe, rotated with the ankle (dashed). Grounding lifts the ankle until "
        "neither is below the ground,", 13.0);
  Label(cr, {legend.x, legend.y + 20.0},
        "and tilts it to the flattest ground under heel, ankle and toe; the walk plants feet on treads. "
        "One 1 cm cell makes a riser.", 13.0);
  Title(cr, "A foot on a step edge (" + rig.chain_names[leg] + ", " + Format("%.2f s", static_cast<double>(f) / kFps) + " into the stairs walk)",
        "side view, x to the right, y up; close-up, 1 m = " + Format("%.0f px", v.scale) +
            "; solved by the Vulkan kernel");
  return canvas.Save(path);
}

// The box of the folded-leg scene, under the left foot of a humanoid standing at x = 1 (its left
// side is -z, heading along +x).
constexpr float kBoxHeight = 0.40f;
constexpr glm::vec3 kBoxMin{0.80f, 0.0f, -0.35f}, kBoxMax{1.30f, kBoxHeight, -0.04f};

// A flat terrain with the box on it.
Terrain BoxTerrain() {
  Terrain t = PlaneTerrain(3.0f, 2.0f, 0.01f);
  for (std::uint32_t z = 0; z < t.samples_z; ++z)
    for (std::uint32_t x = 0; x < t.samples_x; ++x) {
      const float wx = t.origin_ws.x + static_cast<float>(x) * t.cell;
      const float wz = t.origin_ws.z + static_cast<float>(z) * t.cell;
      if (wx >= kBoxMin.x && wx <= kBoxMax.x && wz >= kBoxMin.z && wz <= kBoxMax.z)
        t.heights[std::size_t{z} * t.samples_x + x] = kBoxHeight;
    }
  return t;
}

std::string FoldedLegPicture(const std::string& path, vk::HumanoidSolver& solver, PictureReport& report) {
  Scene scene(BoxTerrain(), solver, report);
  const Rig& rig = scene.rig;
  // Standing: the walk at the left leg's mid-stance (its cycle 0.25), the right foot set down
  // beside it instead of swinging.
  Walker w = Stroller(1.0f, 0.0f);
  w.phase = 0.25f;
  Frame frame;
  AnimateCrowd(rig, scene.terrain, {w}, 0.0f, 0.0f, frame.humanoids, frame.locals, frame.targets);
  const int left = rig.ChainIndex("leg_l"), right = rig.ChainIndex("leg_r");
  if (left < 0 || right < 0) return "the default rig has no leg_l and leg_r chains";
  HumanoidTarget& right_target = frame.targets[static_cast<std::size_t>(right)];
  right_target.position_ws = frame.targets[static_cast<std::size_t>(left)].position_ws;
  right_target.position_ws.z = -right_target.position_ws.z;
  frame.states.assign(1, GroundState{});
  if (std::string e = scene.Solve(frame); !e.empty()) return e;
  const std::span<const JointPose> pose = scene.Pose(frame, 0);
  const std::vector<JointPose> animated = AnimatedPose(rig, frame.humanoids[0], frame.locals);

  const int width = 1400, height = 900;
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  // Two panels: the side view (x right) and the front view (looking along -x: -z right).
  const double panel = (width - 60.0) / 2.0;
  struct Panel {
    int axis;
    double sign, left;
    const char* name;
  };
  for (const Panel& p : {Panel{0, 1.0, 20.0, "side view: the knee folds forward"},
                         Panel{2, -1.0, 40.0 + panel, "front view: the left foot on the box"}}) {
    Bounds b;
    for (std::size_t j = 0; j < pose.size(); ++j) {
      b.Add(p.sign * pose[j].position_ws[p.axis], pose[j].position_ws.y);
      b.Add(p.sign * animated[j].position_ws[p.axis], animated[j].position_ws.y);
    }
    b.Add(b.u_min, -0.1);
    const View v = Fit(b, 0.2, p.axis, p.sign, p.left, 100.0, panel, height - 170.0);
    const glm::vec3 left_foot = frame.targets[static_cast<std::size_t>(left)].position_ws;
    const glm::vec3 right_foot = frame.targets[static_cast<std::size_t>(right)].position_ws;
    // The side view: the cut through the left foot (the box) behind, lighter, and the one
    // through the right foot in front. The front view: the cut through both feet.
    if (p.axis == 0) GroundAcross(cr, v, scene, left_foot, 0.45);
    GroundAcross(cr, v, scene, p.axis == 0 ? right_foot : left_foot);
    const Px corner = v(glm::vec3(kBoxMax.x, kBoxHeight, kBoxMin.z));  // top right in both views
    Label(cr, {corner.x + 8.0, corner.y - 6.0}, Format("box %.2f m", kBoxHeight), 13.0, kGroundEdge);
    Label(cr, {p.left + 10.0, 95.0}, p.name, 15.0);
    Dashed(cr, true);
    Skeleton(cr, v, rig, animated, kAnimated, 1.0, 2.0, p.axis == 0);
    Dashed(cr, false);
    Skeleton(cr, v, rig, pose, kBody, 1.0, 3.5, p.axis == 0);
    const RigChain& leg = rig.chains[static_cast<std::size_t>(left)];
    const Px knee = v(pose[leg.joint[1]].position_ws);
    Label(cr, {knee.x + 12.0, knee.y + 4.0}, "left knee", 13.0, kBody);
  }
  const std::uint32_t flags = frame.statuses[0].flags;
  Title(cr, "A foot on a platform too high for a straight leg",
        Format("box %.2f m under the left foot", kBoxHeight) +
            "; the leg chain folds toward its chain direction (pole: knee forward); dashed: the "
            "animated input; humanoid flags: " +
            (flags == 0 ? std::string("none") : std::to_string(flags)) +
            ". Solved by the Vulkan kernel.");
  return canvas.Save(path);
}

}  // namespace

std::string WriteCrowdPictures(vk::HumanoidSolver& solver, const std::string& out_dir,
                               PictureReport& report) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return "cannot create " + out_dir + ": " + ec.message();
  auto file = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };

  // Two walkers on the course: one from before the stairs, one from the landing onto the slopes.
  Scene course(CourseTerrain(), solver, report);
  std::vector<Frame> frames;
  if (std::string e = Walk(course, {Stroller(1.0f, 0.0f), Stroller(4.6f, 0.0f)}, 480, frames);
      !e.empty())
    return e;
  for (const auto& [name, result] :
       {std::pair{"crowd_stairs.png", StairsPicture(file("crowd_stairs.png"), course, frames)},
        std::pair{"crowd_slope.png", SlopePicture(file("crowd_slope.png"), course, frames)},
        std::pair{"foot_step_edge.png", FootPicture(file("foot_step_edge.png"), course, frames)},
        std::pair{"folded_leg.png", FoldedLegPicture(file("folded_leg.png"), solver, report)}}) {
    if (!result.empty()) return result;
    report.files.push_back(file(name));
  }
  return {};
}

}  // namespace crowdik
