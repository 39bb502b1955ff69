// Progress of `morphogrid run` on standard error (docs/cli.md "run"),
// driven by the runner's events (coordinator/experiment/runner.h) and by
// reads of the store (tier, tournaments and evaluations of every ground).
//
// kBars (standard error is a terminal): one block per experiment and tier,
// one bar per ground with tournaments done/total, evaluations per second,
// ETA and best/mean, redrawn in place at most every kRedrawPeriod; ground
// starts, ends and promotions are printed above the block as they happen.
// kLines (not a terminal): the same start/finish/promotion lines, and one
// progress line per running ground at most every kLinePeriod. kQuiet:
// nothing.
//
// Rates: evaluations (and tournaments, for the ETA) per second over about
// the last kRateWindow, measured in this process (a resumed run starts
// from what is already in the database). Wall-clock time is only shown,
// never stored.
//
// Thread rules: one thread (the runner's); the store is read on it.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"

namespace mg::cli {

class Progress {
 public:
  enum class Mode : std::uint8_t { kQuiet, kLines, kBars };
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kRedrawPeriod{250};
  static constexpr std::chrono::seconds kLinePeriod{5};
  static constexpr std::chrono::seconds kRateWindow{10};

  // REQUIRES: store and out outlive the object.
  Progress(Mode mode, const coordinator::Store& store, std::ostream& out);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Registers an experiment to show (its grounds appear at once).
  void add_experiment(std::int64_t id);
  void on_event(const coordinator::RunnerEvent& ev, Clock::time_point now = Clock::now());
  // Redraws or prints what is due; call often (e.g. after every runner pass).
  void tick(Clock::time_point now = Clock::now());
  // A line of its own, above the bars.
  void message(const std::string& line);
  // Removes the bars (before the summary is printed).
  void finish();

  // "1:02:03", "4:05", "6 s" (for the ETA); exposed for tests.
  static std::string duration_text(double seconds);

 private:
  struct Sample {
    Clock::time_point at;
    std::int64_t tournaments = 0;
    std::int64_t evaluations = 0;
  };
  struct Ground {
    std::int64_t id = 0;
    std::string label;
    int tier = 1;
    coordinator::GroundStage stage = coordinator::GroundStage::kWaiting;
    std::int64_t tournaments = 0;
    std::int64_t total = 0;
    std::int64_t evaluations = 0;
    bool has_stats = false;
    double best = 0.0;
    double mean = 0.0;
    std::deque<Sample> samples;
    Clock::time_point last_line{};
  };
  struct Experiment {
    std::int64_t id = 0;
    std::string name;
    std::vector<Ground> grounds;  // by (ground_index, replica)
  };

  void refresh(Clock::time_point now);
  Ground* find(std::int64_t experiment, const std::string& label);
  std::pair<double, double> rates(const Ground& g) const;  // evaluations/s, tournaments/s
  std::string bar_line(const Ground& g, std::size_t label_width, int width) const;
  std::string plain_line(const Experiment& e, const Ground& g) const;
  void draw();
  void erase_bars();
  void print_promotions(const coordinator::RunnerEvent& ev);

  Mode mode_;
  const coordinator::Store& store_;
  std::ostream& out_;
  std::vector<Experiment> experiments_;
  Clock::time_point last_refresh_{};
  Clock::time_point last_draw_{};
  int drawn_lines_ = 0;
  bool dirty_ = true;
};

}  // namespace mg::cli
