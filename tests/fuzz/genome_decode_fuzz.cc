// libFuzzer target: arbitrary bytes through both genome decoders and the
// validator. Beyond "no crash, no sanitizer report" it checks that whatever
// decodes re-encodes losslessly:
// - binary: a decoded genome re-encodes to exactly the input bytes;
// - JSON: a decoded genome survives genome_to_json -> genome_from_json.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>
#include <vector>

#include "proto/genome/binary_codec.h"
#include "proto/genome/json_codec.h"
#include "proto/genome/validate.h"

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "genome_decode_fuzz: %s\n", what);
  std::abort();
}

void check_binary(std::span<const std::uint8_t> bytes) {
  const mg::Result<mg::proto::Genome> g = mg::proto::decode_genome(bytes);
  if (!g.ok()) {
    if (g.status().code() != mg::Status::Code::kCorruption) fail("binary error is not kCorruption");
    return;
  }
  (void)mg::proto::validate_genome(*g);
  const std::vector<std::uint8_t> again = mg::proto::encode_genome(*g);
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) {
    fail("binary decode/encode is not the identity");
  }
}

void check_json(std::string_view text) {
  const mg::Result<mg::proto::Genome> g = mg::proto::genome_from_json(text);
  if (!g.ok()) return;
  (void)mg::proto::validate_genome(*g);
  const mg::Result<mg::proto::Genome> back =
      mg::proto::genome_from_json(mg::proto::genome_to_json(*g, -1));
  if (!back.ok() || !(*back == *g)) fail("JSON round trip changed the genome");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_binary(std::span(data, size));
  check_json(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
