// The drawing helpers of crowdik's pictures (`crowdik crowd`, crowd_pictures.h, and `crowdik
// picture`): colours, an orthographic view of the world, one cairo canvas written as PNG or
// SVG, lines, dots, arrows and labels.
#pragma once

#include <crowdik/write_file.h>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace crowdik::figures {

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

inline Colour Mix(Colour a, Colour b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// The colour of a frame `age` through a sequence (0 oldest, 1 latest): matplotlib's viridis
// from green (0.8) back to dark purple (0), so that overlaid figures stay apart.
inline Colour FrameColour(double age) {
  constexpr Colour kStops[] = {{0.478, 0.820, 0.318},
                               {0.133, 0.659, 0.518},
                               {0.165, 0.471, 0.557},
                               {0.255, 0.267, 0.529},
                               {0.267, 0.005, 0.329}};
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
inline View Fit(const Bounds& b, double margin, int axis, double sign, double left, double top,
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

// A white page of width x height pixels; Save writes it as PNG (an ARGB image) or as SVG
// (cairo's vector surface, kept in memory until Save).
enum class CanvasFormat { kPng, kSvg };
class Canvas {
 public:
  Canvas(int width, int height, CanvasFormat format = CanvasFormat::kPng)
      : format_(format),
        surface_(format == CanvasFormat::kPng
                     ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)
                     : cairo_svg_surface_create_for_stream(AppendSvg, &svg_, width, height)),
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
  // Writes the picture to `path` (kIo naming it and the reason on failure). An SVG canvas is
  // finished by it: save it once.
  Error Save(const std::string& path) {
    if (format_ == CanvasFormat::kSvg) cairo_surface_finish(surface_);
    cairo_surface_flush(surface_);
    const cairo_status_t drawn = cairo_surface_status(surface_);
    if (drawn != CAIRO_STATUS_SUCCESS)
      return {ErrorCode::kIo, "cannot draw " + path + ": " + cairo_status_to_string(drawn)};
    if (format_ == CanvasFormat::kSvg) return WriteBytes(path, svg_);
    return WriteWhole(path, [&](const std::string& to) -> Error {
      errno = 0;
      const cairo_status_t status = cairo_surface_write_to_png(surface_, to.c_str());
      if (status == CAIRO_STATUS_SUCCESS) return {};
      if (errno != 0) return IoError("write", to);
      return {ErrorCode::kIo, "cannot write " + to + ": " + cairo_status_to_string(status)};
    });
  }

 private:
  static cairo_status_t AppendSvg(void* svg, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(svg)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  }

  CanvasFormat format_;
  std::string svg_;  // the SVG surface's output, until Save
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

inline void SetColour(cairo_t* cr, Colour c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

inline void Line(cairo_t* cr, const View& v, glm::vec3 a, glm::vec3 b, Colour c, double width,
                 double alpha = 1.0) {
  const Px pa = v(a), pb = v(b);
  SetColour(cr, c, alpha);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, pa.x, pa.y);
  cairo_line_to(cr, pb.x, pb.y);
  cairo_stroke(cr);
}

inline void Dot(cairo_t* cr, const View& v, glm::vec3 p, double radius, Colour c,
                double alpha = 1.0) {
  const Px at = v(p);
  SetColour(cr, c, alpha);
  cairo_arc(cr, at.x, at.y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

// An arrow from `from` along `direction` for `length` metres, the head 10 px long.
inline void Arrow(cairo_t* cr, const View& v, glm::vec3 from, glm::vec3 direction, float length,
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

inline void Cross(cairo_t* cr, const View& v, glm::vec3 p, double half, Colour c) {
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
inline void Label(cairo_t* cr, Px at, const std::string& text, double size, Colour c = kInk,
                  double anchor = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  SetColour(cr, c);
  cairo_move_to(cr, at.x - anchor * extents.x_advance, at.y);
  cairo_show_text(cr, text.c_str());
}

inline void Title(cairo_t* cr, const std::string& title, const std::string& subtitle) {
  Label(cr, {16.0, 28.0}, title, 18.0);
  Label(cr, {16.0, 50.0}, subtitle, 13.0, Mix(kInk, Colour{1, 1, 1}, 0.35));
}

inline std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

inline void Dashed(cairo_t* cr, bool on) {
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, on ? 2 : 0, 0.0);
}

}  // namespace crowdik::figures
