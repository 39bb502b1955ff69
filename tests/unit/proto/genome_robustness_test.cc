// Garbage in, Status out: the decoders and the validator never crash on
// random or corrupted input (run under the asan preset to catch memory errors).
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/binary_codec.h"
#include "proto/genome/json_codec.h"
#include "proto/genome/random_genome.h"
#include "proto/genome/validate.h"

namespace mg::proto {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Outcome {
  int decoded = 0;
  int valid = 0;
};

// Decodes and, when decoding succeeds, validates; a failure must carry a message.
void check_binary(const Bytes& bytes, Outcome& out) {
  const Result<Genome> g = decode_genome(bytes);
  if (!g.ok()) {
    ASSERT_EQ(g.status().code(), Status::Code::kCorruption);
    ASSERT_FALSE(g.status().message().empty());
    return;
  }
  ++out.decoded;
  const Status s = validate_genome(*g);
  if (s.is_ok()) ++out.valid;
  // A decoded genome re-encodes to the same bytes: nothing is lost or invented.
  ASSERT_EQ(encode_genome(*g), bytes);
}

void check_json(const std::string& text, Outcome& out) {
  const Result<Genome> g = genome_from_json(text);
  if (!g.ok()) {
    ASSERT_EQ(g.status().code(), Status::Code::kInvalidArgument);
    ASSERT_FALSE(g.status().message().empty());
    return;
  }
  ++out.decoded;
  if (validate_genome(*g).is_ok()) ++out.valid;
}

TEST(GenomeRobustness, RandomBytesNeverCrashTheBinaryDecoder) {
  Rng rng(Rng::derive(11, "random-bytes"));
  Outcome out;
  for (int i = 0; i < 10000; ++i) {
    Bytes bytes(rng.below(400));
    for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(rng.below(256));
    // Half of them get a valid header and small counts, so decoding gets further.
    if (i % 2 == 0 && bytes.size() >= 6) {
      bytes[0] = 'M';
      bytes[1] = 'G';
      bytes[2] = 'G';
      bytes[3] = kGenomeFormatVersion;
      bytes[4] = static_cast<std::uint8_t>(rng.below(4));
      bytes[5] = 0;
    }
    check_binary(bytes, out);
  }
  EXPECT_EQ(out.valid, 0);  // random bytes essentially never form a valid genome
}

TEST(GenomeRobustness, SingleByteFlipsGiveAStatusOrAGenome) {
  Rng rng(Rng::derive(11, "byte-flips"));
  Outcome out;
  int cases = 0;
  for (int genome = 0; genome < 12; ++genome) {
    const Bytes valid = encode_genome(random_genome(rng));
    for (std::size_t at = 0; at < valid.size(); ++at) {
      Bytes bytes = valid;
      bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ (1 + rng.below(255)));
      check_binary(bytes, out);
      ++cases;
    }
  }
  EXPECT_GT(cases, 10000);
  // Most flips land in a double and decode; some of those still validate.
  EXPECT_GT(out.decoded, cases / 2);
  EXPECT_GT(out.valid, 0);
  EXPECT_LT(out.valid, out.decoded);
}

TEST(GenomeRobustness, RandomTextNeverCrashesTheJsonDecoder) {
  Rng rng(Rng::derive(11, "random-text"));
  const std::string alphabet = "{}[]\":,0123456789.eE+-truefalsnl \n\\\x01\xff";
  Outcome out;
  for (int i = 0; i < 10000; ++i) {
    std::string text(rng.below(200), ' ');
    for (char& c : text) c = alphabet[rng.below(alphabet.size())];
    check_json(text, out);
  }
  EXPECT_EQ(out.valid, 0);
}

TEST(GenomeRobustness, JsonCharacterMutationsGiveAStatusOrAGenome) {
  Rng rng(Rng::derive(11, "json-mutations"));
  const std::string replacements = "{}[]\":,01-e.x \\";
  Outcome out;
  for (int genome = 0; genome < 4; ++genome) {
    const std::string valid = genome_to_json(random_genome(rng), -1);
    for (int m = 0; m < 2500; ++m) {
      std::string text = valid;
      const std::size_t at = rng.below(text.size());
      switch (rng.below(3)) {
        case 0: text[at] = replacements[rng.below(replacements.size())]; break;
        case 1: text.erase(at, 1); break;
        default: text.insert(at, 1, replacements[rng.below(replacements.size())]); break;
      }
      check_json(text, out);
    }
  }
  EXPECT_GT(out.decoded, 0);
  EXPECT_LT(out.decoded, 10000);
}

TEST(GenomeRobustness, DeepNestingIsAnErrorNotAStackOverflow) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_FALSE(genome_from_json(deep).ok());
  const std::string nested_node =
      R"({"format": "morphogrid-genome/1", "nodes": )" + std::string(50000, '[') + std::string(50000, ']') + "}";
  EXPECT_FALSE(genome_from_json(nested_node).ok());
}

}  // namespace
}  // namespace mg::proto
