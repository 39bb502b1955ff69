// An XML 1.0 well-formedness check for the figures the tests read (SVG
// from cairo and from the replay renderer). No DTDs: a <!DOCTYPE> or other
// markup declaration is refused.
//
// Accepted: an XML declaration at the very start; comments and processing
// instructions anywhere; exactly one root element; every element closed in
// order; names that start with a letter, '_' or ':'; attributes separated
// by white space, quoted, unique per element, without a raw '<'; CDATA
// sections inside the root; in text and attribute values only the
// predefined (&amp; &lt; &gt; &quot; &apos;) and numeric entities; no
// text but white space outside the root; no raw '<' in text.
#pragma once

#include <string>

namespace mg::testing {

// "" when `text` is well formed, else the first problem and its byte offset.
std::string xml_wellformedness_error(const std::string& text);

}  // namespace mg::testing
