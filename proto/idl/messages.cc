#include "proto/idl/messages.h"

namespace mg::proto {

std::string worker_partition(std::string_view worker_id) {
  return "mg.worker." + std::string(worker_id);
}

std::string_view worker_state_name(WorkerState s) {
  switch (s) {
    case WorkerState::kServing: return "serving";
    case WorkerState::kDraining: return "draining";
  }
  return "unknown";
}

std::string_view ground_state_name(GroundState s) {
  switch (s) {
    case GroundState::kWaiting: return "waiting";
    case GroundState::kRunning: return "running";
    case GroundState::kFinished: return "finished";
    case GroundState::kFailed: return "failed";
  }
  return "unknown";
}

std::size_t creature_count(const BatchAssignment& batch) {
  std::size_t n = 0;
  for (const BatchTournament& t : batch.tournaments) n += t.creatures.size();
  return n;
}

std::size_t genome_bytes(const BatchAssignment& batch) {
  std::size_t n = 0;
  for (const BatchTournament& t : batch.tournaments) {
    for (const BatchCreature& c : t.creatures) n += c.genome.size();
  }
  return n;
}

BatchResult error_result(const BatchAssignment& batch, std::string_view worker_id,
                         std::string error) {
  BatchResult r;
  r.worker_id = std::string(worker_id);
  r.session = batch.session;
  r.batch_id = batch.batch_id;
  r.attempt = batch.attempt;
  r.ok = false;
  r.error = std::move(error);
  r.stand_in = batch.stand_in;
  return r;
}

std::string truncate_detail(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return std::string(text);
  std::size_t cut = max_chars;
  // Back off continuation bytes (10xxxxxx) so a UTF-8 sequence is not split.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0U) == 0x80U) --cut;
  return std::string(text.substr(0, cut));
}

}  // namespace mg::proto
