// Text forms of a StatusReport (status.h) for people: the tables of
// `morphogrid status`, and what `morphogrid watch` shows (a screen with
// progress bars and the latest promotions, or one line per change).
//
// Fitness is printed with 4 decimals, "-" when there is none; an unknown
// value (a field the source does not carry) is "?".
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "coordinator/status/status.h"

namespace mg::coordinator {

// Per experiment a header line, then tables: tiers (grounds per tier,
// finished, tournaments), grounds, pools with their members, promotions;
// then the workers. Every ground's label appears.
std::string status_text(const StatusReport& report);

// "[#######-------]  45%": `width` cells filled in proportion done/total
// (total 0: empty bar). REQUIRES: width > 0.
std::string progress_bar(std::int64_t done, std::int64_t total, int width);

// A change between two reports of the same source, for `watch`: a new
// promotion, a ground that appeared or changed state, an experiment that
// ended.
struct StatusChange {
  enum class Kind : std::uint8_t { kPromotion, kGround, kExperiment };
  Kind kind = Kind::kGround;
  std::string text;  // one line, without a newline
};

// The changes from `before` to `after`, in experiment order: promotions
// not in `before` (by experiment, pool, ground and individual), grounds
// whose state differs or that are new, experiments whose status differs.
std::vector<StatusChange> status_changes(const StatusReport& before, const StatusReport& after);

// The watch screen: per experiment every ground with a progress bar,
// best and mean; then the latest promotion lines (`recent`, newest last;
// those at index >= `fresh_from` are marked new), then the workers.
// `width` is the terminal width in columns (at least 40 is used).
std::string watch_screen(const StatusReport& report, const std::deque<std::string>& recent, std::size_t fresh_from,
                         int width);

}  // namespace mg::coordinator
