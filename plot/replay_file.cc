#include "plot/replay_file.h"

#include "plot/cairo_output.h"
#include "plot/timelapse.h"
#include "replay/replay_html.h"

namespace mg::plot {
namespace {

std::string extension_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot);
}

}  // namespace

Status check_replay_path(const std::string& out_path) {
  const std::string ext = extension_of(out_path);
  if (ext == ".svg" || ext == ".png" || ext == ".json" || ext == ".html") return Status::ok();
  return Status::invalid_argument("--out " + out_path + ": unknown extension \"" + ext +
                                  "\" (.svg, .png, .json or .html)");
}

Status write_trajectory(const replay::Trajectory& trajectory, const std::string& out_path) {
  MG_RETURN_IF_ERROR(check_replay_path(out_path));
  const std::string ext = extension_of(out_path);
  if (ext == ".svg") return write_timelapse(trajectory, out_path, PlotFormat::kSvg);
  if (ext == ".png") return write_timelapse(trajectory, out_path, PlotFormat::kPng);
  if (ext == ".json") return write_text_file(out_path, replay::trajectory_json(trajectory) + "\n");
  return write_text_file(out_path, replay::replay_html(trajectory));
}

Status write_replay(const coordinator::Store& store, std::int64_t individual_id, const std::string& out_path,
                    const replay::ReplayOptions& options) {
  MG_RETURN_IF_ERROR(check_replay_path(out_path));
  auto t = replay::replay_individual(store, individual_id, options);
  MG_RETURN_IF_ERROR(t);
  return write_trajectory(*t, out_path);
}

}  // namespace mg::plot
