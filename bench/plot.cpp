#include "plot.h"

#include <crowdik/write_file.h>

#include <cairo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>

namespace crowdik::bench {

namespace {

constexpr int kWidth = 900, kHeight = 560;
constexpr double kLeft = 90, kRight = 200, kTop = 50, kBottom = 60;  // margins, pixels
constexpr double kColours[][3] = {{0.80, 0.30, 0.10}, {0.95, 0.60, 0.10}, {0.20, 0.45, 0.80},
                                  {0.10, 0.20, 0.50}, {0.30, 0.60, 0.30}, {0.50, 0.50, 0.50}};

// The decades [lo, hi] that hold every value of one axis.
std::pair<int, int> Decades(const std::vector<Series>& series, bool y) {
  double lo = INFINITY, hi = 0.0;
  for (const Series& s : series)
    for (const auto& [px, py] : s.points) {
      lo = std::min(lo, y ? py : px);
      hi = std::max(hi, y ? py : px);
    }
  if (!(hi > 0.0)) return {0, 1};
  const int a = static_cast<int>(std::floor(std::log10(lo))),
            b = static_cast<int>(std::ceil(std::log10(hi)));
  return {a, std::max(b, a + 1)};
}

void Text(cairo_t* cr, double x, double y, const std::string& s, double align_x, double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - e.width * align_x - e.x_bearing, y - e.height * align_y - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

// The plot's area and its log-log mapping from values to pixels.
struct Axes {
  int x0, x1, y0, y1;  // the decades shown
  double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;

  double X(double v) const { return kLeft + (std::log10(v) - x0) / (x1 - x0) * plot_w; }
  double Y(double v) const { return kTop + plot_h - (std::log10(v) - y0) / (y1 - y0) * plot_h; }
};

// Grid and axes: a line per decade, labelled 1e<k>, and the frame around the plot.
void DrawGrid(cairo_t* cr, const Axes& a) {
  cairo_set_font_size(cr, 13);
  cairo_set_line_width(cr, 1);
  for (int d = a.x0; d <= a.x1; ++d) {
    const double x = a.X(std::pow(10.0, d));
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, x, kTop);
    cairo_line_to(cr, x, kTop + a.plot_h);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, x, kTop + a.plot_h + 8, "1e" + std::to_string(d), 0.5, 0.0);
  }
  for (int d = a.y0; d <= a.y1; ++d) {
    const double y = a.Y(std::pow(10.0, d));
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, kLeft, y);
    cairo_line_to(cr, kLeft + a.plot_w, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, kLeft - 8, y, "1e" + std::to_string(d), 1.0, 0.5);
  }
  cairo_rectangle(cr, kLeft, kTop, a.plot_w, a.plot_h);
  cairo_stroke(cr);
}

// The axis labels (the y label turned upright) and the title above the plot.
void DrawLabels(cairo_t* cr, const Axes& a, const std::string& title, const std::string& x_label,
                const std::string& y_label) {
  Text(cr, kLeft + a.plot_w / 2, kHeight - 12, x_label, 0.5, 1.0);
  cairo_save(cr);
  cairo_translate(cr, 22, kTop + a.plot_h / 2);
  cairo_rotate(cr, -M_PI / 2);
  Text(cr, 0, 0, y_label, 0.5, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, 15);
  Text(cr, kLeft + a.plot_w / 2, 18, title, 0.5, 0.0);
}

// The k-th series: a line with a dot per point, and its line in the legend on the right.
void DrawSeries(cairo_t* cr, const Axes& a, const Series& s, std::size_t k) {
  const double* c = kColours[k % std::size(kColours)];
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_set_line_width(cr, 2.5);
  const std::vector<std::pair<double, double>>& points = s.points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = a.X(points[i].first), y = a.Y(points[i].second);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
  for (const auto& [px, py] : points) {
    cairo_arc(cr, a.X(px), a.Y(py), 4, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  const double ly = kTop + 20 + 26 * static_cast<double>(k);
  cairo_move_to(cr, kLeft + a.plot_w + 16, ly);
  cairo_line_to(cr, kLeft + a.plot_w + 46, ly);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, kLeft + a.plot_w + 54, ly, s.name, 0.0, 0.5);
}

}  // namespace

Error WriteLogLogPlot(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<Series>& series) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const auto [x0, x1] = Decades(series, false);
  const auto [y0, y1] = Decades(series, true);
  const Axes axes{x0, x1, y0, y1};
  DrawGrid(cr, axes);
  DrawLabels(cr, axes, title, x_label, y_label);
  cairo_set_font_size(cr, 13);
  for (std::size_t k = 0; k < series.size(); ++k) DrawSeries(cr, axes, series[k], k);
  cairo_destroy(cr);

  Error written = WriteWhole(path, [&](const std::string& to) -> Error {
    errno = 0;
    const cairo_status_t status = cairo_surface_write_to_png(surface, to.c_str());
    if (status == CAIRO_STATUS_SUCCESS) return {};
    if (errno != 0) return IoError("write", to);
    return {ErrorCode::kIo, "cannot write " + to + ": " + cairo_status_to_string(status)};
  });
  cairo_surface_destroy(surface);
  return written;
}

}  // namespace crowdik::bench
