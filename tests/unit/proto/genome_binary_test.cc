#include "proto/genome/binary_codec.h"

#include <bit>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/random_genome.h"
#include "tests/unit/proto/genome_test_util.h"

namespace mg::proto {
namespace {

using testing::expect_error;
using testing::neuron;
using testing::small_genome;
using Code = Status::Code;
using Bytes = std::vector<std::uint8_t>;

// The layout of docs/genome.md, written out by hand for a one-node genome.
void put_u16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_f64(Bytes& b, std::uint64_t ieee_bits) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(ieee_bits >> (8 * i)));
}

Genome one_node_genome() {
  Genome g;
  g.nodes.resize(1);  // size 0.3^3, joint x [-1, 1] 0.5, recursion 1
  g.nodes[0].brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector)};
  g.nodes[0].brain.links = {NeuralLink{NeuronRef{Scope::kLocal, 0, 0}, 1, -2.0}};
  return g;
}

Bytes one_node_bytes() {
  Bytes b = {'M', 'G', 'G', 1};
  put_u16(b, 1);                                         // nodes
  for (int k = 0; k < 3; ++k) put_f64(b, 0x3FD3333333333333);  // size 0.3
  b.push_back(0);                                        // joint.axis x
  put_f64(b, 0xBFF0000000000000);                        // limit_lo -1
  put_f64(b, 0x3FF0000000000000);                        // limit_hi 1
  put_f64(b, 0x3FE0000000000000);                        // strength 0.5
  b.insert(b.end(), {1, 0, 0, 0});                       // recursion_limit (i32)
  put_u16(b, 0);                                         // links
  put_u16(b, 2);                                         // brain.neurons
  for (int kind : {2, 3}) {
    b.push_back(static_cast<std::uint8_t>(kind));
    put_f64(b, 0);                   // bias
    put_f64(b, 0x3FF0000000000000);  // frequency 1
    put_f64(b, 0);                   // phase
    put_f64(b, 0x3FF0000000000000);  // amplitude 1
  }
  put_u16(b, 1);                     // brain.links
  b.insert(b.end(), {0, 0, 0, 0, 0}); // source scope local, index 0, neuron 0
  put_u16(b, 1);                     // target
  put_f64(b, 0xC000000000000000);    // weight -2
  put_u16(b, 0);                     // global.neurons
  put_u16(b, 0);                     // global.links
  return b;
}

TEST(GenomeBinary, EncodesTheDocumentedLayout) {
  EXPECT_EQ(one_node_bytes().size(), 150u);
  EXPECT_EQ(encode_genome(one_node_genome()), one_node_bytes());
  Result<Genome> g = decode_genome(one_node_bytes());
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  EXPECT_EQ(*g, one_node_genome());
}

TEST(GenomeBinary, RoundTripsRandomGenomesExactly) {
  Rng rng(Rng::derive(7, "binary-round-trip"));
  for (int i = 0; i < 1000; ++i) {
    const Genome g = random_genome(rng);
    const Bytes bytes = encode_genome(g);
    Result<Genome> back = decode_and_validate_genome(bytes);
    ASSERT_TRUE(back.ok()) << back.status().to_string();
    ASSERT_EQ(*back, g) << "genome " << i;
    ASSERT_EQ(encode_genome(*back), bytes);
  }
}

// The layout of docs/genome.md, one field at a time: what the encoder's
// single-allocation writer must reproduce byte for byte.
class ReferenceWriter {
 public:
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  void net(const Subnetwork& n) {
    u16(static_cast<std::uint16_t>(n.neurons.size()));
    for (const Neuron& x : n.neurons) {
      u8(static_cast<std::uint8_t>(x.kind));
      f64(x.bias), f64(x.frequency), f64(x.phase), f64(x.amplitude);
    }
    u16(static_cast<std::uint16_t>(n.links.size()));
    for (const NeuralLink& l : n.links) {
      u8(static_cast<std::uint8_t>(l.source.scope));
      u16(l.source.index), u16(l.source.neuron), u16(l.target), f64(l.weight);
    }
  }
  Bytes genome(const Genome& g) {
    out = {'M', 'G', 'G', kGenomeFormatVersion};
    u16(static_cast<std::uint16_t>(g.nodes.size()));
    for (const Node& n : g.nodes) {
      for (double s : n.size) f64(s);
      u8(static_cast<std::uint8_t>(n.joint.axis));
      f64(n.joint.limit_lo), f64(n.joint.limit_hi), f64(n.joint.strength);
      i32(n.recursion_limit);
      u16(static_cast<std::uint16_t>(n.links.size()));
      for (const Link& l : n.links) {
        u16(l.child);
        u8(static_cast<std::uint8_t>(l.face));
        f64(l.u), f64(l.v), f64(l.roll), f64(l.pitch), f64(l.yaw), f64(l.scale);
        u8(l.reflect ? 1 : 0), u8(l.terminal_only ? 1 : 0);
      }
      net(n.brain);
    }
    net(g.global);
    return out;
  }
  Bytes out;

 private:
  void put(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

TEST(GenomeBinary, EncoderMatchesAFieldByFieldReference) {
  Rng rng(Rng::derive(11, "binary-reference"));
  ReferenceWriter ref;
  for (int i = 0; i < 500; ++i) {
    Genome g = random_genome(rng);
    // Arbitrary bit patterns and extreme integers too, not only legal values.
    g.nodes[0].recursion_limit = i % 2 == 0 ? -1 : std::numeric_limits<std::int32_t>::max();
    g.nodes[0].joint.limit_lo = std::bit_cast<double>(rng.next_u64());
    if (!g.nodes[0].brain.links.empty()) g.nodes[0].brain.links[0].source.index = 0xFFFF;
    ASSERT_EQ(encode_genome(g), ref.genome(g)) << "genome " << i;
  }
  ASSERT_EQ(encode_genome(Genome{}), ref.genome(Genome{}));
}

TEST(GenomeBinary, RoundTripsEveryDoubleBitPattern) {
  Genome g = small_genome();
  const double values[] = {-0.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(), std::bit_cast<double>(0x7FF0000000000123ULL),
                           5e-324};
  for (double v : values) {
    g.nodes[0].links[0].pitch = v;
    Result<Genome> back = decode_genome(encode_genome(g));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back->nodes[0].links[0].pitch), std::bit_cast<std::uint64_t>(v));
  }
}

TEST(GenomeBinary, RejectsEveryTruncatedPrefix) {
  Rng rng(Rng::derive(7, "binary-prefixes"));
  std::vector<Genome> genomes = {small_genome(), one_node_genome()};
  for (int i = 0; i < 5; ++i) genomes.push_back(random_genome(rng));
  for (const Genome& genome : genomes) {
    const Bytes bytes = encode_genome(genome);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const Result<Genome> g = decode_genome(std::span(bytes).first(n));
      ASSERT_FALSE(g.ok()) << "prefix of " << n << " bytes";
      expect_error(g.status(), Code::kCorruption, "genome bytes: truncated at offset ");
    }
  }
}

TEST(GenomeBinary, NamesOffsetAndFieldOfATruncation) {
  const Bytes bytes = one_node_bytes();
  // recursion_limit occupies offsets 55..58.
  expect_error(decode_genome(std::span(bytes).first(57)).status(), Code::kCorruption,
               "genome bytes: truncated at offset 55 reading nodes[0].recursion_limit");
  expect_error(decode_genome(std::span(bytes).first(2)).status(), Code::kCorruption,
               "genome bytes: truncated at offset 2 reading magic");
  const Bytes small = encode_genome(small_genome());
  // After the 6-byte header, nodes[0] takes 55 bytes up to its link count, 2 links x 53,
  // neurons (2 + 3 x 33) and neural links (2 + 2 x 15); nodes[1].links[0].scale follows
  // 55 bytes of nodes[1] and 43 bytes of its link.
  const std::size_t scale_at = 6 + (55 + 2 * 53 + 2 + 3 * 33 + 2 + 2 * 15) + 55 + 43;
  expect_error(decode_genome(std::span(small).first(scale_at + 3)).status(), Code::kCorruption,
               "genome bytes: truncated at offset " + std::to_string(scale_at) +
                   " reading nodes[1].links[0].scale");
}

TEST(GenomeBinary, RejectsWrongMagicAndVersion) {
  Bytes bytes = one_node_bytes();
  bytes[1] = 'X';
  expect_error(decode_genome(bytes).status(), Code::kCorruption, "genome bytes: bad magic (expected \"MGG\")");
  bytes = one_node_bytes();
  bytes[3] = 2;
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: unsupported format version 2 (expected 1)");
  bytes[3] = 0;
  expect_error(decode_genome(bytes).status(), Code::kCorruption, "genome bytes: unsupported format version 0");
}

TEST(GenomeBinary, RejectsTrailingBytes) {
  Bytes bytes = one_node_bytes();
  const std::size_t size = bytes.size();
  bytes.push_back(0);
  bytes.push_back(0);
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: 2 trailing bytes at offset " + std::to_string(size));
}

TEST(GenomeBinary, RejectsCountsOverTheWireLimitBeforeAllocating) {
  Bytes bytes = one_node_bytes();
  bytes[4] = 0xFF;
  bytes[5] = 0xFF;
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: count 65535 at offset 4 for nodes exceeds 1024");
  // A count within the limit but past the end of the input is a truncation.
  bytes[4] = 0x00;
  bytes[5] = 0x04;
  expect_error(decode_genome(bytes).status(), Code::kCorruption, "genome bytes: truncated at offset ");
}

TEST(GenomeBinary, RejectsUnknownEnumValuesAndFlags) {
  Bytes bytes = one_node_bytes();
  bytes[30] = 7;
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: bad value 7 at offset 30 for nodes[0].joint.axis (0..2)");
  bytes = one_node_bytes();
  bytes[63] = 9;  // the first neuron's kind
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: bad value 9 at offset 63 for nodes[0].brain.neurons[0].kind (0..6)");
  bytes = one_node_bytes();
  bytes[63 + 2 * 33 + 2] = 5;  // the neural link's scope
  expect_error(decode_genome(bytes).status(), Code::kCorruption,
               "genome bytes: bad value 5 at offset 131 for nodes[0].brain.links[0].source.scope (0..4)");
  Genome g = small_genome();
  const Bytes small = encode_genome(g);
  Bytes flipped = small;
  const std::size_t reflect_at = 6 + 55 + 53 + 51;  // nodes[0].links[1].reflect
  ASSERT_EQ(flipped[reflect_at], 1);
  flipped[reflect_at] = 2;
  expect_error(decode_genome(flipped).status(), Code::kCorruption,
               "genome bytes: bad value 2 at offset " + std::to_string(reflect_at) +
                   " for nodes[0].links[1].reflect (0..1)");
  flipped[reflect_at] = 0;
  Result<Genome> unreflected = decode_genome(flipped);
  ASSERT_TRUE(unreflected.ok());
  g.nodes[0].links[1].reflect = false;
  EXPECT_EQ(*unreflected, g);
}

TEST(GenomeBinary, DecodeAndValidateReportsValidationErrors) {
  Genome g = one_node_genome();
  g.nodes[0].brain.links[0].target = 0;  // the joint sensor
  expect_error(decode_and_validate_genome(encode_genome(g)).status(), Code::kInvalidArgument,
               "nodes[0].brain.links[0].target: neuron 0 is a joint_sensor sensor");
  GenomeBudget b;
  b.max_links_per_subnetwork = 0;
  expect_error(decode_and_validate_genome(encode_genome(one_node_genome()), b).status(), Code::kOverBudget,
               "nodes[0].brain.links: 1 links");
}

}  // namespace
}  // namespace mg::proto
