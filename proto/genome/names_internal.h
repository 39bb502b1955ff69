// Internal to proto/genome: the text names of the genome's enum values and
// number formatting, shared by validation messages and the JSON codec.
// The names are part of the JSON format (docs/genome.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "proto/genome/genome.h"

namespace mg::proto::internal {

// Shortest text that parses back to the same double ("0.1", "-0", "1e-07");
// "nan", "inf", "-inf" for non-finite values.
std::string format_double(double v);

// Names: "x" "y" "z"; "+x" "-x" "+y" "-y" "+z" "-z"; "computational"
// "oscillator" "joint_sensor" "effector" "sva" "svd" "svaz"; "local"
// "parent" "child" "global" "node". A value outside the enum (a cast
// integer) gives an empty view.
std::string_view axis_name(Axis a);
std::string_view face_name(Face f);
std::string_view kind_name(NeuronKind k);
std::string_view scope_name(Scope s);

std::optional<Axis> parse_axis(std::string_view s);
std::optional<Face> parse_face(std::string_view s);
std::optional<NeuronKind> parse_kind(std::string_view s);
std::optional<Scope> parse_scope(std::string_view s);

// The enum's name, or "<raw integer>" when out of range, for messages.
std::string describe(Axis a);
std::string describe(Face f);
std::string describe(NeuronKind k);
std::string describe(Scope s);

// Number of values of each enum (valid raw values are 0 .. count-1).
inline constexpr int kAxisCount = 3;
inline constexpr int kFaceCount = 6;
inline constexpr int kScopeCount = 5;

}  // namespace mg::proto::internal
