#include "proto/genome/json_codec.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "proto/genome/random_genome.h"
#include "proto/genome/validate.h"
#include "tests/unit/proto/genome_test_util.h"

namespace mg::proto {
namespace {

using testing::expect_error;
using testing::small_genome;
using Code = Status::Code;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A hand-written genome using the optional keys' defaults.
constexpr const char* kHandWritten = R"({
  "format": "morphogrid-genome/1",
  "nodes": [
    {
      "size": [0.4, 0.3, 0.2],
      "links": [
        {"child": 1, "face": "+y", "u": 0.5},
        {"child": 1, "face": "+y", "u": 0.5, "reflect": true}
      ],
      "brain": {
        "neurons": [{"kind": "joint_sensor"}, {"kind": "effector"}, {"kind": "oscillator"}],
        "links": [
          {"source": {"scope": "local", "neuron": 2}, "target": 1, "weight": 1.5},
          {"source": {"scope": "child", "index": 1, "neuron": 0}, "target": 1, "weight": -0.5}
        ]
      }
    },
    {
      "size": [0.1, 0.1, 0.5],
      "joint": {"axis": "y", "limit_lo": -0.8, "limit_hi": 0.9, "strength": 0.7},
      "recursion_limit": 2,
      "links": [{"child": 1, "face": "+z", "scale": 0.8}],
      "brain": {
        "neurons": [{"kind": "joint_sensor"}, {"kind": "effector"}, {"kind": "computational"}],
        "links": [
          {"source": {"scope": "parent", "neuron": 2}, "target": 2, "weight": 1},
          {"source": {"scope": "global", "neuron": 0}, "target": 1, "weight": 2},
          {"source": {"scope": "local", "neuron": 2}, "target": 1, "weight": 0.5}
        ]
      }
    }
  ],
  "global": {
    "neurons": [{"kind": "oscillator"}],
    "links": [{"source": {"scope": "node", "index": 1, "neuron": 0}, "target": 0, "weight": 0.25}]
  }
})";

TEST(GenomeJson, DecodesHandWrittenGenomeWithDefaults) {
  Result<Genome> g = parse_genome_json(kHandWritten);
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  EXPECT_EQ(*g, small_genome());
}

TEST(GenomeJson, TheExampleInTheDocsIsValid) {
  std::ifstream in(std::string(MG_SOURCE_DIR) + "/docs/genome.md");
  ASSERT_TRUE(in.good());
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = doc.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  Result<Genome> g = parse_genome_json(std::string_view(doc).substr(begin + 8, end - begin - 8));
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  EXPECT_EQ(*g, small_genome());
}

TEST(GenomeJson, EncodesEnumsByNameAndOmitsDefaults) {
  const std::string text = genome_to_json(small_genome(), -1);
  EXPECT_NE(text.find(R"("format":"morphogrid-genome/1")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"({"child":1,"face":"+y","u":0.5,"reflect":true})"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("joint":{"axis":"y","limit_lo":-0.8,"limit_hi":0.9,"strength":0.7})"),
            std::string::npos) << text;
  EXPECT_NE(text.find(R"({"scope":"child","index":1,"neuron":0})"), std::string::npos) << text;
  EXPECT_NE(text.find(R"({"kind":"joint_sensor"})"), std::string::npos) << text;
  EXPECT_EQ(text.find("terminal_only"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_NE(genome_to_json(small_genome()).find("\n  \"nodes\": ["), std::string::npos);
}

TEST(GenomeJson, RoundTripsRandomGenomesExactly) {
  Rng rng(Rng::derive(7, "json-round-trip"));
  for (int i = 0; i < 1000; ++i) {
    const Genome g = random_genome(rng);
    for (int indent : {-1, 2}) {
      Result<Genome> back = genome_from_json(genome_to_json(g, indent));
      ASSERT_TRUE(back.ok()) << back.status().to_string();
      ASSERT_EQ(*back, g) << "genome " << i;
    }
  }
}

TEST(GenomeJson, RoundTripsDoublesBitExactly) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -0.0,
                           5e-324,
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           std::nextafter(1.0, 2.0),
                           std::nextafter(0.3, 0.0),
                           123456789.123456789,
                           1e-300,
                           2.5,
                           -4.999999999999999};
  for (double v : values) {
    Genome g = small_genome();
    g.nodes[1].brain.links[0].weight = v;
    g.nodes[0].links[0].u = v;
    g.nodes[1].brain.neurons[2].bias = v;  // an optional key
    Result<Genome> back = genome_from_json(genome_to_json(g));
    ASSERT_TRUE(back.ok()) << back.status().to_string();
    EXPECT_EQ(bits(back->nodes[1].brain.links[0].weight), bits(v)) << v;
    EXPECT_EQ(bits(back->nodes[0].links[0].u), bits(v)) << v;
    EXPECT_EQ(bits(back->nodes[1].brain.neurons[2].bias), bits(v)) << v;
  }
}

TEST(GenomeJson, PrintsShortestForm) {
  Genome g = small_genome();
  g.nodes[1].brain.links[0].weight = 0.1;
  EXPECT_NE(genome_to_json(g, -1).find(R"("weight":0.1})"), std::string::npos);
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(GenomeJson, RejectsUnknownEnumNamesWithPath) {
  expect_error(genome_from_json(replace(kHandWritten, R"("face": "+z")", R"("face": "+w")")).status(),
               Code::kInvalidArgument, R"(nodes[1].links[0].face: unknown face "+w")");
  expect_error(genome_from_json(replace(kHandWritten, R"("axis": "y")", R"("axis": "Y")")).status(),
               Code::kInvalidArgument, R"(nodes[1].joint.axis: unknown axis "Y")");
  expect_error(genome_from_json(replace(kHandWritten, R"("kind": "computational")", R"("kind": "tanh")")).status(),
               Code::kInvalidArgument, R"(nodes[1].brain.neurons[2].kind: unknown neuron kind "tanh")");
  expect_error(genome_from_json(replace(kHandWritten, R"("scope": "node")", R"("scope": "sibling")")).status(),
               Code::kInvalidArgument, R"(global.links[0].source.scope: unknown scope "sibling")");
}

TEST(GenomeJson, RejectsUnknownAndMissingKeys) {
  expect_error(genome_from_json(replace(kHandWritten, R"("recursion_limit": 2,)",
                                        R"("recursion_limit": 2, "colour": "red",)")).status(),
               Code::kInvalidArgument, R"(nodes[1]: unknown key "colour")");
  expect_error(genome_from_json(replace(kHandWritten, R"("child": 1, "face": "+z", )", R"("child": 1, )")).status(),
               Code::kInvalidArgument, R"(nodes[1].links[0]: missing key "face")");
  expect_error(genome_from_json(replace(kHandWritten, R"("target": 0, "weight": 0.25)", R"("target": 0)")).status(),
               Code::kInvalidArgument, R"(global.links[0]: missing key "weight")");
  expect_error(genome_from_json(R"({"format": "morphogrid-genome/1"})").status(), Code::kInvalidArgument,
               R"(genome: missing key "nodes")");
  expect_error(genome_from_json(R"({"format": "morphogrid-genome/1", "nodes": [], "extra": 1})").status(),
               Code::kInvalidArgument, R"(genome: unknown key "extra")");
}

TEST(GenomeJson, RejectsWrongTypes) {
  expect_error(genome_from_json(replace(kHandWritten, R"("u": 0.5})", R"("u": "0.5"})")).status(),
               Code::kInvalidArgument, "nodes[0].links[0].u: must be a number, got string");
  expect_error(genome_from_json(replace(kHandWritten, R"("reflect": true)", R"("reflect": 1)")).status(),
               Code::kInvalidArgument, "nodes[0].links[1].reflect: must be true or false, got number");
  expect_error(genome_from_json(replace(kHandWritten, R"("recursion_limit": 2)", R"("recursion_limit": 2.0)")).status(),
               Code::kInvalidArgument, "nodes[1].recursion_limit: must be an integer, got number");
  expect_error(genome_from_json(replace(kHandWritten, R"([0.1, 0.1, 0.5])", R"([0.1, 0.1])")).status(),
               Code::kInvalidArgument, "nodes[1].size: must be an array of 3 numbers, got 2 elements");
  expect_error(genome_from_json(replace(kHandWritten, R"([0.1, 0.1, 0.5])", R"([0.1, null, 0.5])")).status(),
               Code::kInvalidArgument, "nodes[1].size[1]: must be a number, got null");
  expect_error(genome_from_json(replace(kHandWritten, R"("neurons": [{"kind": "oscillator"}])", R"("neurons": {})")).status(),
               Code::kInvalidArgument, "global.neurons: must be an array, got object");
  expect_error(genome_from_json("[]").status(), Code::kInvalidArgument, "genome: must be an object, got array");
}

TEST(GenomeJson, RejectsIntegersOutOfRange) {
  expect_error(genome_from_json(replace(kHandWritten, R"("child": 1, "face": "+z")", R"("child": 65536, "face": "+z")")).status(),
               Code::kInvalidArgument, "nodes[1].links[0].child: must be an integer in [0, 65535], got 65536");
  expect_error(genome_from_json(replace(kHandWritten, R"("target": 0)", R"("target": -1)")).status(),
               Code::kInvalidArgument, "global.links[0].target: must be an integer in [0, 65535], got -1");
  expect_error(genome_from_json(replace(kHandWritten, R"("recursion_limit": 2)",
                                        R"("recursion_limit": 18446744073709551615)")).status(),
               Code::kInvalidArgument, "nodes[1].recursion_limit: must be an integer in [");
}

TEST(GenomeJson, RejectsHugeNumberLiteralWithoutCrashing) {
  const Result<Genome> g = genome_from_json(replace(kHandWritten, R"("weight": 0.25)", R"("weight": 1e999)"));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), Code::kInvalidArgument);
  EXPECT_NE(g.status().message().find("1e999"), std::string::npos) << g.status().to_string();
}

TEST(GenomeJson, RejectsWrongFormat) {
  expect_error(genome_from_json(replace(kHandWritten, "morphogrid-genome/1", "morphogrid-genome/2")).status(),
               Code::kInvalidArgument,
               R"(format: unsupported format "morphogrid-genome/2" (expected "morphogrid-genome/1"))");
  expect_error(genome_from_json(R"({"nodes": []})").status(), Code::kInvalidArgument,
               R"(genome: missing key "format")");
}

TEST(GenomeJson, RejectsDuplicateKeys) {
  expect_error(genome_from_json(replace(kHandWritten, R"("u": 0.5})", R"("u": 0.5, "u": 0.7})")).status(),
               Code::kInvalidArgument, R"(genome JSON: duplicate key "u")");
}

TEST(GenomeJson, RejectsSyntaxErrors) {
  expect_error(genome_from_json("").status(), Code::kInvalidArgument, "genome JSON: ");
  expect_error(genome_from_json("{\"format\": ").status(), Code::kInvalidArgument, "genome JSON: ");
  expect_error(genome_from_json(std::string(kHandWritten) + " x").status(), Code::kInvalidArgument, "genome JSON: ");
  expect_error(genome_from_json("{\"format\": \"\xff\"}").status(), Code::kInvalidArgument, "genome JSON: ");
}

TEST(GenomeJson, RejectsEveryTruncatedPrefix) {
  const std::string text = genome_to_json(small_genome(), -1);
  for (std::size_t n = 0; n < text.size(); ++n) {
    const Result<Genome> g = genome_from_json(std::string_view(text).substr(0, n));
    ASSERT_FALSE(g.ok()) << "prefix of " << n << " bytes";
    EXPECT_EQ(g.status().code(), Code::kInvalidArgument);
  }
}

TEST(GenomeJson, NonFiniteValuesEncodeAsNullAndAreRejected) {
  Genome g = small_genome();
  g.nodes[0].links[0].roll = std::numeric_limits<double>::quiet_NaN();
  expect_error(genome_from_json(genome_to_json(g)).status(), Code::kInvalidArgument,
               "nodes[0].links[0].roll: must be a number, got null");
}

TEST(GenomeJson, ParseValidatesAfterDecoding) {
  const std::string text = replace(kHandWritten, R"("scale": 0.8)", R"("scale": 8)");
  EXPECT_TRUE(genome_from_json(text).ok());
  expect_error(parse_genome_json(text).status(), Code::kInvalidArgument,
               "nodes[1].links[0].scale: must be in [0.25, 2], got 8");
  GenomeBudget b;
  b.max_nodes = 1;
  expect_error(parse_genome_json(kHandWritten, b).status(), Code::kOverBudget, "nodes: 2 nodes");
}

}  // namespace
}  // namespace mg::proto
