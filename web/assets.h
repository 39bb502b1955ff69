// The web assets built into the binary (web/CMakeLists.txt): every file in
// web/ by its file name, plus "three.min.js" (three.js r111) and
// "chart.min.js" (Chart.js 3.9) from Debian's packages.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace mg::web {

// The bytes of an asset; empty when there is none of that name.
std::optional<std::string_view> asset(std::string_view name);
// Every asset's name, in build order.
std::vector<std::string_view> asset_names();

}  // namespace mg::web
