#include "plot/cairo_output.h"

#include <cairo-svg.h>

#include <fstream>
#include <string_view>

#include "web/xml_escape.h"

namespace mg::plot {
namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
}

}  // namespace

Status cairo_error(const std::string& what, cairo_status_t s) {
  return Status::internal(what + ": cairo: " + cairo_status_to_string(s));
}

Status write_png_file(int width, int height, const DrawFunction& draw, const std::string& path) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  ContextPtr cr(cairo_create(surface.get()));
  draw(cr.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return cairo_error(path, cairo_status(cr.get()));
  cairo_surface_flush(surface.get());
  const cairo_status_t s = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (s == CAIRO_STATUS_WRITE_ERROR || s == CAIRO_STATUS_FILE_NOT_FOUND) {
    return Status::io_error(path + ": cannot write the PNG file (" + cairo_status_to_string(s) + ")");
  }
  if (s != CAIRO_STATUS_SUCCESS) return cairo_error(path, s);
  return Status::ok();
}

Result<std::string> render_svg_part(double width, double height, const DrawFunction& draw) {
  std::string svg;
  {
    SurfacePtr surface(cairo_svg_surface_create_for_stream(append_to_string, &svg, width, height));
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get());
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return cairo_error("SVG", cairo_status(cr.get()));
    cr.reset();
    cairo_surface_finish(surface.get());
    const cairo_status_t s = cairo_surface_status(surface.get());
    if (s != CAIRO_STATUS_SUCCESS) return cairo_error("SVG", s);
  }
  return svg;
}

Result<std::string> svg_body(const std::string& svg, const std::string& prefix) {
  const std::size_t root = svg.find("<svg");
  const std::size_t open_end = root == std::string::npos ? root : svg.find('>', root);
  const std::size_t close = svg.rfind("</svg>");
  if (open_end == std::string::npos || close == std::string::npos || close < open_end) {
    return Status::internal("cairo wrote an SVG document without a root element");
  }
  std::string body = svg.substr(open_end + 1, close - open_end - 1);
  // cairo numbers its surfaces process-wide ("surface7"): the same drawing
  // would not give the same bytes twice.
  for (std::size_t at = body.find("id=\"surface"); at != std::string::npos; at = body.find("id=\"surface", at + 1)) {
    const std::size_t digits = at + 11;
    std::size_t end = digits;
    while (end < body.size() && body[end] >= '0' && body[end] <= '9') ++end;
    body.erase(digits, end - digits);
  }
  replace_all(body, "id=\"", "id=\"" + prefix);
  replace_all(body, "href=\"#", "href=\"#" + prefix);
  replace_all(body, "url(#", "url(#" + prefix);
  return body;
}

std::string svg_document_head(int width, int height, const std::string& title) {
  std::string doc = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  doc += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" ";
  doc += "width=\"" + std::to_string(width) + "px\" height=\"" + std::to_string(height) + "px\" ";
  doc += "viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) + "\">\n";
  doc += "<title>" + web::xml_escape(title) + "</title>\n";
  return doc;
}

Status write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::io_error(path + ": cannot open for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) return Status::io_error(path + ": write failed");
  return Status::ok();
}

}  // namespace mg::plot
