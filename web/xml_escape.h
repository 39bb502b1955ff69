// Text made safe inside XML, SVG and HTML (element text and quoted
// attribute values): & < > " ' replaced by entities. Used by the pages and
// figures written from these assets (replay/replay_html.h, plot/).
#pragma once

#include <string>
#include <string_view>

namespace mg::web {

std::string xml_escape(std::string_view text);

}  // namespace mg::web
