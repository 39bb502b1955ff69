// A small XML well-formedness check for the figures the tests produce:
// one root element, every element closed in order, attributes quoted,
// entity references known, no stray '<' or '&'. Declarations, comments and
// CDATA sections are skipped. Not a validating parser.
#pragma once

#include <string>

namespace mg::testing {

// "" when well formed, else the first problem and its byte offset.
std::string xml_problem(const std::string& text);

}  // namespace mg::testing
