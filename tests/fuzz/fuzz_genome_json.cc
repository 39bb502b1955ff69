// libFuzzer target: arbitrary text through the genome JSON decoder
// (proto/genome/json_codec.h) and the validator. Beyond "no crash, no
// sanitizer report": a decode error is kInvalidArgument (a message naming
// the key path, never an exception), and a genome that decodes survives
// genome_to_json -> genome_from_json unchanged, in both the compact and the
// indented form.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "proto/genome/json_codec.h"
#include "proto/genome/validate.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mg;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<proto::Genome> g = proto::genome_from_json(text);
  if (!g.ok()) {
    MG_FUZZ_CHECK(g.status().code() == Status::Code::kInvalidArgument,
                "genome_from_json error is not kInvalidArgument: " + g.status().to_string());
    return 0;
  }
  const Status valid = proto::validate_genome(*g);
  MG_FUZZ_CHECK(valid.is_ok() || valid.code() == Status::Code::kInvalidArgument ||
                  valid.code() == Status::Code::kOverBudget,
              "validate_genome gave another code: " + valid.to_string());
  for (int indent : {-1, 2}) {
    const Result<proto::Genome> back = proto::genome_from_json(proto::genome_to_json(*g, indent));
    MG_FUZZ_CHECK(back.ok(), "genome_to_json wrote JSON that does not decode: " + back.status().to_string());
    MG_FUZZ_CHECK(*back == *g, "JSON round trip changed the genome");
  }
  return 0;
}
