#include "proto/genome/names_internal.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>

namespace mg::proto::internal {
namespace {

constexpr std::array<std::string_view, kAxisCount> kAxisNames = {"x", "y", "z"};
constexpr std::array<std::string_view, kFaceCount> kFaceNames = {"+x", "-x", "+y", "-y", "+z", "-z"};
constexpr std::array<std::string_view, kNeuronKindCount> kKindNames = {
    "computational", "oscillator", "joint_sensor", "effector", "sva", "svd", "svaz"};
constexpr std::array<std::string_view, kScopeCount> kScopeNames = {"local", "parent", "child",
                                                                   "global", "node"};

template <typename Enum, std::size_t N>
std::string_view name_of(Enum value, const std::array<std::string_view, N>& names) {
  const auto raw = static_cast<std::size_t>(value);
  return raw < N ? names[raw] : std::string_view();
}

template <typename Enum, std::size_t N>
std::optional<Enum> parse_of(std::string_view s, const std::array<std::string_view, N>& names) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == s) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
std::string describe_of(Enum value, const std::array<std::string_view, N>& names) {
  const std::string_view name = name_of(value, names);
  if (!name.empty()) return std::string(name);
  return "<" + std::to_string(static_cast<unsigned>(value)) + ">";
}

}  // namespace

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string_view axis_name(Axis a) { return name_of(a, kAxisNames); }
std::string_view face_name(Face f) { return name_of(f, kFaceNames); }
std::string_view kind_name(NeuronKind k) { return name_of(k, kKindNames); }
std::string_view scope_name(Scope s) { return name_of(s, kScopeNames); }

std::optional<Axis> parse_axis(std::string_view s) { return parse_of<Axis>(s, kAxisNames); }
std::optional<Face> parse_face(std::string_view s) { return parse_of<Face>(s, kFaceNames); }
std::optional<NeuronKind> parse_kind(std::string_view s) { return parse_of<NeuronKind>(s, kKindNames); }
std::optional<Scope> parse_scope(std::string_view s) { return parse_of<Scope>(s, kScopeNames); }

std::string describe(Axis a) { return describe_of(a, kAxisNames); }
std::string describe(Face f) { return describe_of(f, kFaceNames); }
std::string describe(NeuronKind k) { return describe_of(k, kKindNames); }
std::string describe(Scope s) { return describe_of(s, kScopeNames); }

}  // namespace mg::proto::internal
