// The vision neurons a Tier-2 ground infuses (vision_infusion.h), as a
// typed list, and its one text form.
//
// A VisionList is canonical when its neurons are distinct and in enum order
// (sva, svd, svaz): parse_vision_list() and add_vision_neuron() keep it so,
// and infusion appends the neurons in that order. Its text form,
// format_vision_list(), is the names in that order joined by ','
// ("sva,svd", "" for none); that text is what grounds.vision stores and
// what the database digest hashes (docs/schema.md), so it must not change.
//
// Errors: an unknown or repeated name is kInvalidArgument naming the item
// ("vision[1]: ...").
//
// Thread rules: plain values and pure functions.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::coordinator {

enum class VisionNeuron : std::uint8_t { kSva = 0, kSvd = 1, kSvaz = 2 };
inline constexpr std::array<VisionNeuron, 3> kVisionNeurons = {VisionNeuron::kSva, VisionNeuron::kSvd,
                                                               VisionNeuron::kSvaz};

// Canonical: distinct, in enum order (see the top).
using VisionList = std::vector<VisionNeuron>;

std::string_view vision_neuron_name(VisionNeuron v);  // "sva", "svd", "svaz"
// The study's words: "alpha", "signed distance", "beta".
std::string_view vision_neuron_word(VisionNeuron v);
// The genome's neuron kind of it (kVisionAlpha, kVisionSignedDistance, kVisionBeta).
proto::NeuronKind vision_neuron_kind(VisionNeuron v);
// "sva", "svd" or "svaz" to its neuron; empty for anything else.
std::optional<VisionNeuron> vision_neuron_from_name(std::string_view name);

// Inserts `v` at its canonical place. kInvalidArgument "'svd' given twice"
// when the list has it already (the list is then unchanged).
// REQUIRES: `list` is canonical.
Status add_vision_neuron(VisionList& list, VisionNeuron v);
bool has_vision_neuron(const VisionList& list, VisionNeuron v);
// Distinct and in enum order.
bool is_canonical(const VisionList& list);

// Parses the text form: names separated by ',' in any order ("" or "none":
// empty), into a canonical list. Errors name the item ("vision[2]: unknown
// vision neuron 'eye' (expected sva, svd or svaz)", "vision[1]: 'sva'
// given twice"; an empty item is unknown).
Result<VisionList> parse_vision_list(std::string_view text);

// The text form: names in canonical order joined by ','; "" when empty.
// REQUIRES: `list` is canonical.
std::string format_vision_list(const VisionList& list);

}  // namespace mg::coordinator
