// Whether text is well-formed UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF): the rule for every string that
// enters a process from the network (proto/idl/wire.h), since the text and
// JSON forms that show those strings (`morphogrid status --json`, the
// dashboard) need it.
//
// Thread rules: pure functions.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace mg::proto {

// The byte offset of the first byte that does not start a well-formed
// sequence, or nothing when all of `text` is well formed.
std::optional<std::size_t> first_invalid_utf8(std::string_view text);

}  // namespace mg::proto
