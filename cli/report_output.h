// The forms of a study report (cli/report.h, docs/cli.md "report"): the
// terminal tables, one JSON object with everything, and a standalone HTML
// page (inline CSS, the figures as inline SVG, no network). Each is a pure
// function of the report, so the same report gives the same bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "cli/report.h"

namespace mg::cli::report {

// Tables readable at 100 columns, in the style of `status`.
std::string report_text(const Report& r);

// docs/cli.md "report --json".
nlohmann::ordered_json report_json(const Report& r);

// The page: the tables of report_text as HTML tables, then the figures.
// fitness_svg and assessment_svg are complete SVG documents (an XML
// declaration at their start is dropped); either may be empty, which the
// page then says.
std::string report_html(const Report& r, const std::string& fitness_svg, const std::string& assessment_svg);

}  // namespace mg::cli::report
