#include "replay/replay_html.h"

#include <string_view>

#include "web/assets.h"
#include "web/xml_escape.h"

namespace mg::replay {
namespace {

// Script text inlined in <script>: "</script" must not occur in it.
std::string inline_script(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && text.substr(i, 8) == "</script") {
      out += "<\\/";
      ++i;
      continue;
    }
    out += text[i];
  }
  return out;
}

// JSON inside <script type="application/json">: every '<' (only ever in
// strings) as \u003c, so nothing in it can end the element.
std::string inline_json(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string asset_text(std::string_view name) {
  const std::optional<std::string_view> a = mg::web::asset(name);
  return a ? std::string(*a) : std::string();
}

}  // namespace

std::string replay_html(const Trajectory& trajectory) {
  const std::string title = "morphogrid replay: ground " + trajectory.ground + ", individual " +
                            std::to_string(trajectory.individual);
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + web::xml_escape(title) + "</title>\n";
  html += "<style>\n"
          "html, body { margin: 0; height: 100%; background: #f4f4f4; }\n"
          "#replay { position: absolute; inset: 0; }\n"
          "#mg-errors { position: absolute; top: 0; left: 0; right: 0; z-index: 10; background: #fdd;"
          " color: #700; font: 13px monospace; white-space: pre-wrap; padding: 4px; }\n"
          "#mg-errors:empty { display: none; }\n"
          "</style>\n";
  // First: errors are also written into the page, for tests and users without a console.
  html += "<script>\n"
          "(function () {\n"
          "  function note(text) {\n"
          "    var box = document.getElementById('mg-errors');\n"
          "    if (box) box.textContent += text + '\\n';\n"
          "    document.documentElement.dataset.replayErrors = String(Number(document.documentElement.dataset.replayErrors || 0) + 1);\n"
          "  }\n"
          "  window.addEventListener('error', function (e) { note('error: ' + e.message); });\n"
          "  var consoleError = console.error;\n"
          "  console.error = function () {\n"
          "    note('console.error: ' + Array.prototype.join.call(arguments, ' '));\n"
          "    return consoleError.apply(console, arguments);\n"
          "  };\n"
          "})();\n"
          "</script>\n";
  html += "</head>\n<body>\n<div id=\"mg-errors\"></div>\n<div id=\"replay\"></div>\n";
  html += "<script>\n" + inline_script(asset_text("three.min.js")) + "\n</script>\n";
  html += "<script>\n" + inline_script(asset_text("replay_viewer.js")) + "\n</script>\n";
  html += "<script type=\"application/json\" id=\"mg-trajectory\">" + inline_json(trajectory_json(trajectory)) +
          "</script>\n";
  html += "<script>\n"
          "window.mgReplay = MgReplay.mount(document.getElementById('replay'),\n"
          "    JSON.parse(document.getElementById('mg-trajectory').textContent), {autoplay: true});\n"
          "</script>\n";
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace mg::replay
