#include "cli/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mg::cli {
namespace {

constexpr int kBarCells = 24;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

int terminal_width() {
  winsize ws{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) return ws.ws_col;
  return 100;
}

// At most `width` bytes of `s`, without splitting an ANSI-free UTF-8 text
// (the bars use ASCII only).
std::string clip(std::string s, int width) {
  if (static_cast<int>(s.size()) > width) s.resize(static_cast<std::size_t>(width));
  return s;
}

}  // namespace

Progress::Progress(Mode mode, const coordinator::Store& store, std::ostream& out)
    : mode_(mode), store_(store), out_(out) {}

Progress::~Progress() { finish(); }

std::string Progress::duration_text(double seconds) {
  if (!(seconds >= 0.0) || seconds > 360000.0) return "?";
  const auto s = static_cast<long>(std::lround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld s", s);
  }
  return buf;
}

void Progress::add_experiment(std::int64_t id) {
  if (mode_ == Mode::kQuiet) return;
  for (const Experiment& e : experiments_) {
    if (e.id == id) return;
  }
  Experiment e;
  e.id = id;
  if (auto row = store_.experiment(id); row.ok()) e.name = row->name;
  experiments_.push_back(std::move(e));
  refresh(Clock::now());
}

Progress::Ground* Progress::find(std::int64_t experiment, const std::string& label) {
  for (Experiment& e : experiments_) {
    if (e.id != experiment) continue;
    for (Ground& g : e.grounds) {
      if (g.label == label) return &g;
    }
  }
  return nullptr;
}

void Progress::refresh(Clock::time_point now) {
  last_refresh_ = now;
  for (Experiment& e : experiments_) {
    auto rows = store_.grounds(e.id);
    if (!rows.ok()) continue;  // shown as it was; the runner reports store errors
    std::vector<Ground> grounds;
    for (const coordinator::GroundRow& r : *rows) {
      Ground g;
      if (Ground* old = find(e.id, r.label)) g = std::move(*old);
      g.id = r.id;
      g.label = r.label;
      g.tier = r.tier;
      g.stage = r.status;
      g.tournaments = r.tournaments_done;
      g.total = r.tournaments_total;
      g.evaluations = r.evaluations;
      if (g.stage == coordinator::GroundStage::kRunning) {
        g.samples.push_back({now, g.tournaments, g.evaluations});
        while (g.samples.size() > 2 && now - g.samples[1].at >= kRateWindow) g.samples.pop_front();
      } else {
        g.samples.clear();
      }
      grounds.push_back(std::move(g));
    }
    e.grounds = std::move(grounds);
  }
  dirty_ = true;
}

std::pair<double, double> Progress::rates(const Ground& g) const {
  if (g.samples.size() < 2) return {0.0, 0.0};
  const Sample& a = g.samples.front();
  const Sample& b = g.samples.back();
  const double dt = std::chrono::duration<double>(b.at - a.at).count();
  if (dt < 1.0) return {0.0, 0.0};
  return {static_cast<double>(b.evaluations - a.evaluations) / dt,
          static_cast<double>(b.tournaments - a.tournaments) / dt};
}

std::string Progress::bar_line(const Ground& g, std::size_t label_width, int width) const {
  std::ostringstream line;
  line << "  " << g.label << std::string(label_width - g.label.size(), ' ') << " ";
  const double frac = g.total > 0 ? std::clamp(static_cast<double>(g.tournaments) / static_cast<double>(g.total), 0.0, 1.0)
                                  : (g.stage == coordinator::GroundStage::kFinished ? 1.0 : 0.0);
  const int cells = static_cast<int>(std::floor(frac * kBarCells));
  line << "[" << std::string(static_cast<std::size_t>(cells), '#')
       << std::string(static_cast<std::size_t>(kBarCells - cells), '.') << "] " << g.tournaments << "/" << g.total;
  switch (g.stage) {
    case coordinator::GroundStage::kWaiting: line << "  waiting for its pool"; break;
    case coordinator::GroundStage::kFinished: line << "  done"; break;
    case coordinator::GroundStage::kFailed: line << "  FAILED"; break;
    case coordinator::GroundStage::kCancelled: line << "  cancelled"; break;
    case coordinator::GroundStage::kRunning: {
      const auto [eps, tps] = rates(g);
      if (eps > 0.0) {
        line << "  " << fixed(eps, eps < 10.0 ? 1 : 0) << " ev/s";
      } else {
        line << "  -- ev/s";
      }
      if (tps > 0.0) line << "  ETA " << duration_text(static_cast<double>(g.total - g.tournaments) / tps);
      break;
    }
  }
  if (g.has_stats) line << "  best " << fixed(g.best, 3) << "  mean " << fixed(g.mean, 3);
  return clip(line.str(), width - 1);
}

std::string Progress::plain_line(const Experiment& e, const Ground& g) const {
  std::ostringstream line;
  line << "[" << e.name << "] " << g.label << ": tournament " << g.tournaments << "/" << g.total;
  const auto [eps, tps] = rates(g);
  if (eps > 0.0) line << ", " << fixed(eps, 1) << " evaluations/s";
  if (tps > 0.0) line << ", ETA " << duration_text(static_cast<double>(g.total - g.tournaments) / tps);
  if (g.has_stats) line << ", best " << fixed(g.best, 4) << ", mean " << fixed(g.mean, 4);
  return line.str();
}

void Progress::erase_bars() {
  if (drawn_lines_ == 0) return;
  out_ << "\r\x1b[" << drawn_lines_ << "A\x1b[J";
  drawn_lines_ = 0;
}

void Progress::draw() {
  const int width = terminal_width();
  std::ostringstream block;
  int lines = 0;
  for (const Experiment& e : experiments_) {
    std::size_t label_width = 4;
    for (const Ground& g : e.grounds) label_width = std::max(label_width, g.label.size());
    std::vector<int> tiers;
    for (const Ground& g : e.grounds) {
      if (std::find(tiers.begin(), tiers.end(), g.tier) == tiers.end()) tiers.push_back(g.tier);
    }
    std::sort(tiers.begin(), tiers.end());
    for (int tier : tiers) {
      block << clip("[" + e.name + "] tier " + std::to_string(tier), width - 1) << "\n";
      ++lines;
      for (const Ground& g : e.grounds) {
        if (g.tier != tier) continue;
        block << bar_line(g, label_width, width) << "\n";
        ++lines;
      }
    }
  }
  erase_bars();
  out_ << block.str();
  out_.flush();
  drawn_lines_ = lines;
  dirty_ = false;
}

void Progress::message(const std::string& line) {
  if (mode_ == Mode::kQuiet) return;
  if (mode_ == Mode::kBars) {
    erase_bars();
    out_ << line << "\n";
    draw();
    last_draw_ = Clock::now();
    return;
  }
  out_ << line << std::endl;
}

void Progress::print_promotions(const coordinator::RunnerEvent& ev) {
  auto grounds = store_.grounds(ev.experiment);
  auto pools = store_.pools(ev.experiment);
  auto promotions = store_.promotions(ev.experiment);
  if (!grounds.ok() || !pools.ok() || !promotions.ok()) return;
  std::int64_t ground_id = 0;
  for (const coordinator::GroundRow& g : *grounds) {
    if (g.label == ev.ground) ground_id = g.id;
  }
  for (const coordinator::PromotionRow& p : *promotions) {
    if (p.ground_id != ground_id) continue;
    std::string pool;
    for (const coordinator::PoolRow& r : *pools) {
      if (r.id == p.pool_id) pool = r.name;
    }
    message("[" + ev.experiment_name + "] promoted individual " + std::to_string(p.individual_id) + " (fitness " + fixed(p.fitness, 4) +
            ") from " + ev.ground + " into pool " + pool);
  }
}

void Progress::on_event(const coordinator::RunnerEvent& ev, Clock::time_point now) {
  using Kind = coordinator::RunnerEvent::Kind;
  if (mode_ == Mode::kQuiet) return;
  const std::string who = "[" + ev.experiment_name + "] ";
  if (ev.kind == Kind::kExperimentFinished) {
    message(who + "experiment " + ev.message);
    return;
  }
  if (ev.kind == Kind::kGroundStarted || ev.kind == Kind::kGroundFinished || ev.kind == Kind::kGroundFailed) {
    refresh(now);  // its state changed in the store
  }
  if (Ground* g = find(ev.experiment, ev.ground)) {
    g->tournaments = ev.tournaments;
    g->total = ev.total_tournaments;
    if (ev.stats.valid > 0) {
      g->has_stats = true;
      g->best = ev.stats.best;
      g->mean = ev.stats.mean;
    }
    dirty_ = true;
  }
  switch (ev.kind) {
    case Kind::kGroundStarted: message(who + ev.ground + ": started, " + ev.message); break;
    case Kind::kGroundFinished:
      message(who + ev.ground + ": finished, " + ev.message);
      print_promotions(ev);
      break;
    case Kind::kGroundFailed: message(who + ev.ground + ": FAILED: " + ev.message); break;
    case Kind::kStepCommitted:
    case Kind::kExperimentFinished: break;
  }
  tick(now);
}

void Progress::tick(Clock::time_point now) {
  if (mode_ == Mode::kQuiet) return;
  if (mode_ == Mode::kBars) {
    if (now - last_draw_ < kRedrawPeriod) return;
    refresh(now);
    draw();
    last_draw_ = now;
    return;
  }
  if (now - last_refresh_ >= std::chrono::seconds(1)) refresh(now);
  for (Experiment& e : experiments_) {
    for (Ground& g : e.grounds) {
      if (g.stage != coordinator::GroundStage::kRunning) continue;
      if (g.last_line == Clock::time_point{}) {
        g.last_line = now;  // its start (or the resume) was just printed
        continue;
      }
      if (now - g.last_line < kLinePeriod) continue;
      g.last_line = now;
      out_ << plain_line(e, g) << "\n";
    }
  }
  out_.flush();
}

void Progress::finish() {
  if (mode_ != Mode::kBars) return;
  if (drawn_lines_ > 0 || dirty_) {
    refresh(Clock::now());
    draw();  // the final state stays on the screen
  }
  drawn_lines_ = 0;
  dirty_ = false;
  mode_ = Mode::kQuiet;
}

}  // namespace mg::cli
