// The compact binary form of a genome, used on the wire and in the store.
//
// Layout (all integers little-endian): magic "MGG" (3 bytes), format
// version (u8, currently kGenomeFormatVersion), then the genome's fields in
// declaration order; doubles as IEEE-754 binary64, counts as u16, enums and
// flags as u8. The full layout is in docs/genome.md.
//
// Decoding never reads past the input and never allocates more than the
// input can describe; truncated input, trailing bytes, a wrong magic or
// version, an unknown enum value and a count over kMaxWireCount are errors
// (Status::Code::kCorruption) naming the offset and field path. Decoding
// does not check ranges or references; decode_and_validate_genome() does.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/status.h"

namespace mg::proto {

inline constexpr std::uint8_t kGenomeFormatVersion = 1;
// No count in a well-formed genome comes near this; larger counts are
// rejected before anything is allocated.
inline constexpr std::uint16_t kMaxWireCount = 1024;

std::vector<std::uint8_t> encode_genome(const Genome& genome);
Result<Genome> decode_genome(std::span<const std::uint8_t> bytes);
Result<Genome> decode_and_validate_genome(std::span<const std::uint8_t> bytes,
                                          const GenomeBudget& budget = {});

}  // namespace mg::proto
