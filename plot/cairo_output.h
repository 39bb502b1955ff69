// The cairo plumbing the figures share (fitness_figure.h, timelapse.h):
// RAII owners of surfaces and contexts, drawing into a PNG file, and SVG
// documents composed of parts that cairo rendered one by one, so that
// every part can be wrapped in an element of the figure's own (a class, a
// <title>) that tests and readers can find.
//
// Errors: kIoError naming the path when a file cannot be written;
// kInternal with cairo's message for any other cairo failure.
//
// Thread rules: none beyond cairo's (one context per thread).
#pragma once

#include <cairo.h>

#include <functional>
#include <memory>
#include <string>

#include "proto/status.h"

namespace mg::plot {

struct SurfaceCloser {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextCloser {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceCloser>;
using ContextPtr = std::unique_ptr<cairo_t, ContextCloser>;

using DrawFunction = std::function<void(cairo_t* cr)>;

// kInternal "what: cairo: <cairo's message>".
Status cairo_error(const std::string& what, cairo_status_t s);

// Draws onto a width x height px ARGB image and writes it to `path` as PNG.
Status write_png_file(int width, int height, const DrawFunction& draw, const std::string& path);

// Draws onto a fresh width x height SVG surface; the document's text.
Result<std::string> render_svg_part(double width, double height, const DrawFunction& draw);

// The children of a cairo SVG document's root element, every id in it
// (glyphs, clip paths, surfaces) and every reference to one prefixed by
// `prefix`, so that several parts can live in one document; cairo's
// process-wide surface numbers are dropped, so the text depends only on
// the drawing.
Result<std::string> svg_body(const std::string& svg, const std::string& prefix);

// The opening of a standalone SVG 1.1 document of width x height px with
// `title` (escaped) as its <title>; close it with "</svg>\n".
std::string svg_document_head(int width, int height, const std::string& title);

// Writes `text` to `path`, replacing it.
Status write_text_file(const std::string& path, const std::string& text);

}  // namespace mg::plot
