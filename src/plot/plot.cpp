#include "conav/plot/plot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace conav::plot {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFont = "DejaVu Sans";

void set(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

void dash(cairo_t* cr, double d) {
  if (d > 0) {
    const double pattern[2] = {d, 0.7 * d};
    cairo_set_dash(cr, pattern, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

// ---- Painter ----------------------------------------------------------------------------------

void Painter::line(double x0, double y0, double x1, double y1, Rgb c, double width, double d) {
  set(cr_, c);
  cairo_set_line_width(cr_, width);
  dash(cr_, d);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
  dash(cr_, 0);
}

void Painter::polyline(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, double width, double d) {
  set(cr_, c);
  cairo_set_line_width(cr_, width);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  dash(cr_, d);
  bool pen = false;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      pen = false;
      continue;
    }
    if (pen) cairo_line_to(cr_, xs[i], ys[i]);
    else cairo_move_to(cr_, xs[i], ys[i]);
    pen = true;
  }
  cairo_stroke(cr_);
  dash(cr_, 0);
}

void Painter::rect(const Box& b, Rgb fill) {
  set(cr_, fill);
  cairo_rectangle(cr_, b.x, b.y, b.w, b.h);
  cairo_fill(cr_);
}

void Painter::frame(const Box& b, Rgb c, double width) {
  set(cr_, c);
  cairo_set_line_width(cr_, width);
  cairo_rectangle(cr_, b.x, b.y, b.w, b.h);
  cairo_stroke(cr_);
}

void Painter::disc(double x, double y, double r, Rgb fill, double alpha) {
  set(cr_, fill, alpha);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, std::max(0.0, r), 0, 2 * M_PI);
  cairo_fill(cr_);
}

void Painter::ring(double x, double y, double r, Rgb c, double width) {
  set(cr_, c);
  cairo_set_line_width(cr_, width);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, std::max(0.0, r), 0, 2 * M_PI);
  cairo_stroke(cr_);
}

void Painter::arrow(double x0, double y0, double x1, double y1, Rgb c, double width, double head) {
  const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (!(len > 0.5)) return;
  const double ux = dx / len, uy = dy / len, h = std::min(head, 0.6 * len);
  line(x0, y0, x1 - 0.6 * h * ux, y1 - 0.6 * h * uy, c, width);
  set(cr_, c);
  cairo_move_to(cr_, x1, y1);
  cairo_line_to(cr_, x1 - h * ux + 0.45 * h * uy, y1 - h * uy - 0.45 * h * ux);
  cairo_line_to(cr_, x1 - h * ux - 0.45 * h * uy, y1 - h * uy + 0.45 * h * ux);
  cairo_close_path(cr_);
  cairo_fill(cr_);
}

double Painter::textWidth(const std::string& s, double size, bool bold) const {
  cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, s.c_str(), &e);
  return e.x_advance;
}

double Painter::text(double x, double y, const std::string& s, double size, Rgb c, Align align, bool bold) {
  const double w = textWidth(s, size, bold);
  const double x0 = align == Align::Left ? x : align == Align::Centre ? x - w / 2 : x - w;
  set(cr_, c);
  cairo_move_to(cr_, x0, y);
  cairo_show_text(cr_, s.c_str());
  cairo_new_path(cr_);
  return w;
}

void Painter::clip(const Box& b) {
  cairo_save(cr_);
  cairo_rectangle(cr_, b.x, b.y, b.w, b.h);
  cairo_clip(cr_);
}

void Painter::unclip() { cairo_restore(cr_); }

// ---- Axes ---------------------------------------------------------------------------------------

double niceStep(double range, int max_ticks) {
  if (!(range > 0) || max_ticks < 1) return 1.0;
  const double raw = range / max_ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10 * p;
}

Axes::Axes(Box box, double x0, double x1, double y0, double y1, bool equal)
    : box_(box), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  if (!(x1_ > x0_)) x1_ = x0_ + 1;
  if (!(y1_ > y0_)) y1_ = y0_ + 1;
  sx_ = box.w / (x1_ - x0_);
  sy_ = box.h / (y1_ - y0_);
  ox_ = box.x;
  oy_ = box.y + box.h;
  if (equal) {
    const double s = std::min(sx_, sy_);
    ox_ = box.x + (box.w - (x1_ - x0_) * s) / 2;
    oy_ = box.y + box.h - (box.h - (y1_ - y0_) * s) / 2;
    sx_ = sy_ = s;
  }
}

void Axes::draw(Painter& p, const std::string& xlabel, const std::string& ylabel, const char* xfmt,
                const char* yfmt, int xticks, int yticks) const {
  const double left = X(x0_), right = X(x1_), top = Y(y1_), bottom = Y(y0_);
  const double xs = niceStep(x1_ - x0_, xticks), ys = niceStep(y1_ - y0_, yticks);
  int guard = 0;  // a range far from 0 (v + step == v) must not loop for ever
  for (double v = std::ceil(x0_ / xs - 1e-9) * xs; v <= x1_ + 1e-9 * xs && guard < 200; v += xs, ++guard) {
    p.line(X(v), top, X(v), bottom, colors::kGrid, 0.5);
    p.line(X(v), bottom, X(v), bottom + 3, colors::kAxis, 0.8);
    p.text(X(v), bottom + 12, fmt(xfmt, std::abs(v) < 1e-12 ? 0.0 : v), 7.5, colors::kAxis, Align::Centre);
  }
  guard = 0;
  for (double v = std::ceil(y0_ / ys - 1e-9) * ys; v <= y1_ + 1e-9 * ys && guard < 200; v += ys, ++guard) {
    p.line(left, Y(v), right, Y(v), colors::kGrid, 0.5);
    p.line(left - 3, Y(v), left, Y(v), colors::kAxis, 0.8);
    p.text(left - 5, Y(v) + 2.6, fmt(yfmt, std::abs(v) < 1e-12 ? 0.0 : v), 7.5, colors::kAxis, Align::Right);
  }
  p.frame({left, top, right - left, bottom - top}, colors::kAxis, 0.8);
  if (!xlabel.empty()) p.text((left + right) / 2, bottom + 24, xlabel, 8, colors::kText, Align::Centre);
  if (!ylabel.empty()) {
    cairo_t* cr = p.raw();
    cairo_save(cr);
    cairo_translate(cr, left - 26, (top + bottom) / 2);
    cairo_rotate(cr, -M_PI / 2);
    p.text(0, 0, ylabel, 8, colors::kText, Align::Centre);
    cairo_restore(cr);
  }
}

// ---- files --------------------------------------------------------------------------------------

const char* extension(Format f) {
  switch (f) {
    case Format::Png: return ".png";
    case Format::Pdf: return ".pdf";
    case Format::Svg: return ".svg";
  }
  return ".png";
}

std::vector<fs::path> writeFigure(const fs::path& stem, double width, double height,
                                  const std::function<void(Painter&)>& draw, const std::vector<Format>& formats,
                                  double png_scale) {
  if (!(width > 0 && height > 0 && width < 20000 && height < 20000 && png_scale > 0 && png_scale <= 8))
    throw PlotError("figure " + stem.string() + ": size " + fmt("%g", width) + " x " + fmt("%g", height) +
                    " pt at scale " + fmt("%g", png_scale) + " (each side in (0, 20000) pt, scale in (0, 8])");
  std::vector<fs::path> written;
  for (const Format f : formats) {
    const fs::path path = fs::path(stem.string() + extension(f));
    const fs::path partial = fs::path(path.string() + ".partial");
    cairo_surface_t* surface = nullptr;
    if (f == Format::Png) {
      surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::lround(width * png_scale)),
                                           static_cast<int>(std::lround(height * png_scale)));
    } else if (f == Format::Pdf) {
      surface = cairo_pdf_surface_create(partial.c_str(), width, height);
      // Same figure, same bytes: no creation date in the file.
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "");
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "conav");
    } else {
      surface = cairo_svg_surface_create(partial.c_str(), width, height);
    }
    if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
      const std::string why = cairo_status_to_string(cairo_surface_status(surface));
      cairo_surface_destroy(surface);
      throw PlotError("cannot write " + path.string() + ": " + why);
    }
    cairo_t* cr = cairo_create(surface);
    if (f == Format::Png) cairo_scale(cr, png_scale, png_scale);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    Painter painter(cr);
    try {
      draw(painter);
    } catch (...) {
      cairo_destroy(cr);
      cairo_surface_destroy(surface);
      std::error_code ec;
      fs::remove(partial, ec);
      throw;
    }
    const cairo_status_t drawn = cairo_status(cr);
    cairo_destroy(cr);
    cairo_status_t status = drawn;
    if (f == Format::Png && status == CAIRO_STATUS_SUCCESS) status = cairo_surface_write_to_png(surface, partial.c_str());
    cairo_surface_finish(surface);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    std::error_code ec;
    if (status != CAIRO_STATUS_SUCCESS) {
      fs::remove(partial, ec);
      throw PlotError("cannot write " + path.string() + ": " + cairo_status_to_string(status));
    }
    fs::rename(partial, path, ec);
    if (ec) throw PlotError("cannot write " + path.string() + ": " + ec.message());
    written.push_back(path);
  }
  return written;
}

}  // namespace conav::plot
