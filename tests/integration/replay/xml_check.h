// A minimal XML 1.0 well-formedness check for the SVG tests (no DTDs):
// one root element, every tag closed in order, names well formed,
// attributes quoted and unique per element, no raw '<' or stray '&' in
// text or attribute values, only the predefined and numeric entities.
#pragma once

#include <string>

namespace mg::testing {

// Empty when well formed, else the first problem and its byte offset.
std::string xml_wellformedness_error(const std::string& text);

}  // namespace mg::testing
