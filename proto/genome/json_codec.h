// The readable JSON form of a genome, documented field by field in
// docs/genome.md. Decoding is strict: unknown keys, missing keys, wrong
// types and unknown enum names are errors naming the key path. Decoding
// does not check ranges or references; call validate_genome() (or
// parse_genome_json(), which does both).
#pragma once

#include <string>
#include <string_view>

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/status.h"

namespace mg::proto {

// Pretty-printed with `indent` spaces (indent < 0: one line). Doubles are
// printed with enough digits to round-trip exactly.
std::string genome_to_json(const Genome& genome, int indent = 2);

// Decodes JSON text into a genome (format checks only).
Result<Genome> genome_from_json(std::string_view text);

// genome_from_json followed by validate_genome.
Result<Genome> parse_genome_json(std::string_view text, const GenomeBudget& budget = {});

}  // namespace mg::proto
