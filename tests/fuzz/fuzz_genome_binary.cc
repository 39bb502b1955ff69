// libFuzzer target: arbitrary bytes through the binary genome codec
// (proto/genome/binary_codec.h), the form genomes take on the wire and in
// the store. Beyond "no crash, no sanitizer report": a decode error is
// kCorruption; a genome that decodes re-encodes to exactly the input bytes
// (the codec is canonical), and decoding that again gives the same genome,
// compared bit for bit (a NaN field equals itself); decode_and_validate
// agrees with decode followed by validate.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "proto/genome/binary_codec.h"
#include "proto/genome/validate.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mg;
  const std::span<const std::uint8_t> bytes(data, size);
  const Result<proto::Genome> g = proto::decode_genome(bytes);
  if (!g.ok()) {
    MG_FUZZ_CHECK(g.status().code() == Status::Code::kCorruption,
                "decode_genome error is not kCorruption: " + g.status().to_string());
    return 0;
  }
  const std::vector<std::uint8_t> again = proto::encode_genome(*g);
  MG_FUZZ_CHECK(std::vector<std::uint8_t>(bytes.begin(), bytes.end()) == again,
              "decode_genome -> encode_genome is not the identity");
  const Result<proto::Genome> twice = proto::decode_genome(again);
  MG_FUZZ_CHECK(twice.ok(), "the re-encoded genome does not decode");
  // Bit for bit: the encodings of the two decoded genomes are equal.
  MG_FUZZ_CHECK(proto::encode_genome(*twice) == again, "decode(encode(g)) differs from g");
  const Status valid = proto::validate_genome(*g);
  const Result<proto::Genome> checked = proto::decode_and_validate_genome(bytes);
  MG_FUZZ_CHECK(checked.ok() == valid.is_ok(), "decode_and_validate_genome disagrees with validate_genome");
  if (!valid.is_ok()) {
    MG_FUZZ_CHECK(valid.code() == Status::Code::kInvalidArgument || valid.code() == Status::Code::kOverBudget,
                "validate_genome gave another code: " + valid.to_string());
  }
  return 0;
}
