#include "cli/report_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "web/xml_escape.h"

namespace mg::cli::report {
namespace {

using Json = nlohmann::ordered_json;

// One table of the report: what the text and the page both show.
struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> notes;  // lines below it
};

// v with `digits` decimals; a rounded -0 is written 0.
std::string num(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}
std::string pval(const std::optional<double>& p) {
  if (!p) return "-";
  if (*p != 0.0 && *p < 1e-4) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2e", *p);
    return buf;
  }
  return num(*p);
}
std::string range(double lo, double hi, int digits = 4) {
  return "[" + num(lo, digits) + ", " + num(hi, digits) + "]";
}
std::string range(const std::optional<Interval>& i, int digits = 4) {
  return i ? range(i->lower, i->upper, digits) : "-";
}
std::string percent(double level) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g%%", level * 100.0);
  return buf;
}

// A Tier-1 baseline may be infused with vision too, so every group shows its list.
std::string vision_text(const Group& g) {
  return g.vision.empty() ? "none" : coordinator::format_vision_list(g.vision);
}

// Group names longer than this make the tables name groups by key (G1,
// G2, ...) with a legend, so that every line stays within 100 columns.
constexpr std::size_t kLongestInlineName = 16;

bool keyed(const Report& r) {
  return std::any_of(r.groups.begin(), r.groups.end(),
                     [](const Group& g) { return g.name.size() > kLongestInlineName; });
}

// How the tables name group i: its name, or its key when keyed(r).
std::string shown_name(const Report& r, std::size_t i) {
  return keyed(r) ? "G" + std::to_string(i + 1) : r.groups[i].name;
}

Table legend_table(const Report& r) {
  Table t{"groups by key (the names are long)", {"key", "group"}, {}, {}};
  for (std::size_t i = 0; i < r.groups.size(); ++i) t.rows.push_back({shown_name(r, i), r.groups[i].name});
  return t;
}

Table groups_table(const Report& r) {
  Table t{"groups: light following, one run per replica",
          {"group", "kind", "tier", "vision", "paired", "runs", "finished", "failed", "unfinished", "assessed"},
          {},
          {"failed = failed or cancelled: a loss (below every value in the rank tests and A12), left out",
           "of means, medians and intervals; unfinished (waiting, running): left out of every statistic"}};
  for (std::size_t i = 0; i < r.groups.size(); ++i) {
    const Group& g = r.groups[i];
    const Counts& c = r.stats[i].counts;
    t.rows.push_back({shown_name(r, i), std::string(group_kind_name(g.kind)), std::to_string(g.tier), vision_text(g),
                      g.kind == GroupKind::kSetting ? (g.paired ? "yes" : "no") : "-", std::to_string(c.runs),
                      std::to_string(c.finished), std::to_string(c.failed), std::to_string(c.unfinished),
                      std::to_string(c.assessed)});
  }
  return t;
}

Table summary_table(const Report& r, const std::string& what, const MeasureSummary GroupStats::*member) {
  Table t{what + ", over the finished runs with a value (" + percent(r.options.level) + " t interval of the mean)",
          {"group", "n", "mean", "interval", "median", "min..max"},
          {},
          {}};
  for (std::size_t i = 0; i < r.groups.size(); ++i) {
    const MeasureSummary& m = r.stats[i].*member;
    if (!m.summary) {
      t.rows.push_back({shown_name(r, i), "0", "-", "-", "-", "-"});
      continue;
    }
    const analysis::Summary& s = *m.summary;
    t.rows.push_back({shown_name(r, i), std::to_string(s.n), num(s.mean),
                      s.mean_ci ? range(s.mean_ci->lower, s.mean_ci->upper) : "-", num(s.median),
                      num(s.min) + ".." + num(s.max)});
  }
  return t;
}

std::string pair_name(const Report& r, const Comparison& c) {
  return shown_name(r, c.a) + " vs " + shown_name(r, c.b);
}

std::string measure_word(Measure m) { return m == Measure::kAssessment ? "assessment" : "final best"; }

void comparison_notes(const std::vector<Comparison>& family, Table& t) {
  t.notes.push_back("n: ended runs of a and b, losses included; p: two-sided, exact or normal approximation");
  for (std::size_t k = 0; k < family.size(); ++k) {
    const Comparison& c = family[k];
    const std::string id = std::to_string(k + 1) + ": ";
    t.notes.push_back(id + measure_word(c.measure) + " (" + c.measure_reason + ")");
    const auto& ind = c.independent;
    if (ind.min_possible_p && *ind.min_possible_p > 0.05) {
      t.notes.push_back(id + "with " + std::to_string(ind.x.values.size() + ind.x.losses) + " and " +
                        std::to_string(ind.y.values.size() + ind.y.losses) + " runs no U p-value below " +
                        pval(ind.min_possible_p) + " is possible");
    }
    for (const std::string& n : ind.notes) t.notes.push_back(id + n);
  }
}

Table independent_table(const Report& r, const std::vector<Comparison>& family, const std::string& title) {
  Table t{title + ": " + std::to_string(family.size()) + " comparisons, Mann-Whitney U (two-sided), Holm across the " +
              std::to_string(family.size()),
          {"#", "pair", "measure", "n", "losses", "U", "p", "Holm p"},
          {},
          {}};
  for (std::size_t k = 0; k < family.size(); ++k) {
    const Comparison& c = family[k];
    const auto& ind = c.independent;
    t.rows.push_back({std::to_string(k + 1), pair_name(r, c), measure_word(c.measure),
                      std::to_string(ind.x.values.size() + ind.x.losses) + " v " +
                          std::to_string(ind.y.values.size() + ind.y.losses),
                      std::to_string(ind.x.losses) + " v " + std::to_string(ind.y.losses),
                      ind.mann_whitney ? num(ind.mann_whitney->u1, 1) : "-",
                      ind.mann_whitney ? pval(ind.mann_whitney->p_value) + " " +
                                             std::string(analysis::p_value_method_name(ind.mann_whitney->method))
                                       : "-",
                      pval(ind.p_holm)});
  }
  comparison_notes(family, t);
  return t;
}

Table interval_table(const Report& r, const std::vector<Comparison>& family, const std::string& title) {
  Table t{title + ": effect sizes and bootstrap percentile intervals",
          {"#", "A12", "effect", "A12 interval", "mean difference", "interval"},
          {},
          {"A12: P(a > b), ties half, losses included; mean difference: a - b over the runs with a value",
           "intervals: bootstrap percentile, " + std::to_string(r.options.resamples) + " resamples, " +
               percent(r.options.level) + ", seed " + std::to_string(r.options.seed)}};
  for (std::size_t k = 0; k < family.size(); ++k) {
    const auto& ind = family[k].independent;
    t.rows.push_back({std::to_string(k + 1), ind.a12 ? num(*ind.a12, 3) : "-", ind.magnitude.empty() ? "-" : ind.magnitude,
                      range(ind.a12_interval, 3),
                      ind.mean_difference ? num(ind.mean_difference->estimate) : "-", range(ind.mean_difference)});
  }
  return t;
}

Table paired_table(const std::vector<Comparison>& family) {
  Table t{"paired settings: Wilcoxon signed-rank by replica (one seed creature per pair), Holm across them",
          {"#", "pairs", "dropped", "W+", "W-", "p", "Holm p", "rank-biserial", "mean diff", "interval"},
          {},
          {"dropped: pairs in which a run has no value (failed, unfinished or without one)"}};
  for (std::size_t k = 0; k < family.size(); ++k) {
    if (!family[k].paired) continue;
    const PairedAnalysis& p = *family[k].paired;
    const auto& w = p.wilcoxon;
    t.rows.push_back({std::to_string(k + 1), std::to_string(p.x.size()), std::to_string(p.dropped),
                      w ? num(w->w_plus, 1) : "-", w ? num(w->w_minus, 1) : "-",
                      w ? pval(w->p_value) + " " + std::string(analysis::p_value_method_name(w->method)) : "-",
                      pval(p.p_holm), w ? num(w->rank_biserial, 3) : "-",
                      p.mean_difference ? num(p.mean_difference->estimate) : "-", range(p.mean_difference)});
    if (p.min_possible_p && *p.min_possible_p > 0.05) {
      t.notes.push_back(std::to_string(k + 1) + ": with " + std::to_string(p.x.size()) +
                        " pairs no signed-rank p-value below " + pval(p.min_possible_p) + " is possible");
    }
    for (const std::string& n : p.notes) t.notes.push_back(std::to_string(k + 1) + ": " + n);
  }
  return t;
}

std::vector<Table> report_tables(const Report& r) {
  std::vector<Table> tables;
  if (keyed(r)) tables.push_back(legend_table(r));
  tables.push_back(groups_table(r));
  tables.push_back(summary_table(r, "final best of population", &GroupStats::final_best));
  tables.push_back(summary_table(r, "final mean of population", &GroupStats::final_mean));
  tables.push_back(summary_table(r, "held-out assessment mean", &GroupStats::assessment));
  if (r.setting_pairs.empty()) {
    tables.push_back({"settings compared: none (fewer than two Tier-2 settings)", {}, {}, {}});
  } else {
    tables.push_back(independent_table(r, r.setting_pairs, "settings compared"));
    tables.push_back(interval_table(r, r.setting_pairs, "settings compared"));
    if (std::any_of(r.setting_pairs.begin(), r.setting_pairs.end(), [](const Comparison& c) { return c.paired; })) {
      tables.push_back(paired_table(r.setting_pairs));
    }
  }
  if (r.baseline_comparisons.empty()) {
    tables.push_back({"settings against baselines: none (no Tier-1 light ground, or no setting)", {}, {}, {}});
  } else {
    tables.push_back(independent_table(r, r.baseline_comparisons, "settings against baselines"));
    tables.push_back(interval_table(r, r.baseline_comparisons, "settings against baselines"));
  }
  return tables;
}

std::string table_text(const Table& t) {
  std::string out = t.title + "\n";
  std::vector<std::size_t> width(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) width[c] = t.header[c].size();
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  const auto line = [&](const std::vector<std::string>& row) {
    std::string l = "  ";
    for (std::size_t c = 0; c < row.size(); ++c) {
      l += row[c];
      if (c + 1 < row.size()) l += std::string(width[c] - row[c].size() + 2, ' ');
    }
    return l + "\n";
  };
  if (!t.header.empty()) out += line(t.header);
  for (const auto& row : t.rows) out += line(row);
  for (const auto& n : t.notes) out += "  " + n + "\n";
  return out;
}

std::string header_line(const Report& r) {
  return "experiment " + std::to_string(r.experiment.id) + " \"" + r.experiment.name + "\": " +
         std::string(coordinator::status_name(r.experiment.status)) + ", seed " + std::to_string(r.experiment.seed) +
         ", evaluation " + std::string(coordinator::evaluation_mode_name(r.experiment.evaluation));
}

// ---- JSON

Json opt(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }
Json interval_json(const std::optional<Interval>& i) {
  if (!i) return nullptr;
  return Json{{"estimate", i->estimate}, {"lower", i->lower}, {"upper", i->upper}};
}

Json summary_json(const MeasureSummary& m) {
  if (!m.summary) return nullptr;
  const analysis::Summary& s = *m.summary;
  Json j{{"n", s.n}, {"mean", s.mean}, {"sd", opt(s.sd)}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
  j["ci"] = s.mean_ci ? Json{{"lower", s.mean_ci->lower}, {"upper", s.mean_ci->upper}} : Json(nullptr);
  return j;
}

Json run_json(const Run& run) {
  Json j{{"label", run.label},
         {"replica", run.replica},
         {"ground_id", run.ground_id},
         {"state", std::string(coordinator::status_name(run.stage))},
         {"error", run.error},
         {"final_tournaments", run.final_tournaments ? Json(*run.final_tournaments) : Json(nullptr)},
         {"final_best", opt(run.final_best)},
         {"final_mean", opt(run.final_mean)}};
  if (!run.assessment) {
    j["assessment"] = nullptr;
  } else {
    const RunAssessment& a = *run.assessment;
    j["assessment"] = Json{{"individual", a.individual}, {"placements", a.placements}, {"valid", a.valid},
                           {"seed", a.seed},             {"mean", opt(a.mean)},       {"assessed_at", a.assessed_at},
                           {"candidates", a.candidates}};
  }
  return j;
}

Json group_json(const Group& g, const GroupStats& s) {
  Json vision = Json::array();
  for (auto v : g.vision) vision.push_back(std::string(coordinator::vision_neuron_name(v)));
  Json runs = Json::array();
  for (const Run& run : g.runs) runs.push_back(run_json(run));
  return Json{{"name", g.name},
              {"label", group_label(g)},
              {"kind", std::string(group_kind_name(g.kind))},
              {"tier", g.tier},
              {"vision", vision},
              {"paired", g.paired},
              {"source_pool", g.source_pool.empty() ? Json(nullptr) : Json(g.source_pool)},
              {"counts",
               {{"runs", s.counts.runs},
                {"finished", s.counts.finished},
                {"failed", s.counts.failed},
                {"unfinished", s.counts.unfinished},
                {"assessed", s.counts.assessed}}},
              {"final_best", summary_json(s.final_best)},
              {"final_mean", summary_json(s.final_mean)},
              {"assessment", summary_json(s.assessment)},
              {"runs", runs}};
}

Json sample_json(const RankSample& s) { return Json{{"values", s.values}, {"losses", s.losses}}; }

Json comparison_json(const Report& r, const Comparison& c) {
  const IndependentAnalysis& ind = c.independent;
  Json j{{"a", r.groups[c.a].name},
         {"b", r.groups[c.b].name},
         {"measure", std::string(measure_name(c.measure))},
         {"measure_reason", c.measure_reason},
         {"x", sample_json(ind.x)},
         {"y", sample_json(ind.y)}};
  if (ind.mann_whitney) {
    const auto& u = *ind.mann_whitney;
    j["mann_whitney"] = Json{{"u1", u.u1},
                             {"u2", u.u2},
                             {"z", u.z},
                             {"p", u.p_value},
                             {"p_holm", opt(ind.p_holm)},
                             {"method", std::string(analysis::p_value_method_name(u.method))},
                             {"ties", u.has_ties},
                             {"min_possible_p", opt(ind.min_possible_p)}};
  } else {
    j["mann_whitney"] = nullptr;
  }
  j["a12"] = ind.a12 ? Json{{"value", *ind.a12}, {"magnitude", ind.magnitude}, {"interval", interval_json(ind.a12_interval)}}
                     : Json(nullptr);
  j["mean_difference"] = interval_json(ind.mean_difference);
  j["notes"] = ind.notes;
  if (!c.paired) {
    j["paired"] = nullptr;
    return j;
  }
  const PairedAnalysis& p = *c.paired;
  Json pj{{"replicas", p.replicas}, {"x", p.x}, {"y", p.y}, {"dropped", p.dropped}};
  if (p.wilcoxon) {
    const auto& w = *p.wilcoxon;
    pj["wilcoxon"] = Json{{"n", w.n},
                          {"zeros", w.zeros},
                          {"w_plus", w.w_plus},
                          {"w_minus", w.w_minus},
                          {"z", w.z},
                          {"p", w.p_value},
                          {"p_holm", opt(p.p_holm)},
                          {"method", std::string(analysis::p_value_method_name(w.method))},
                          {"ties", w.has_ties},
                          {"min_possible_p", opt(p.min_possible_p)}};
    pj["rank_biserial"] = w.rank_biserial;
  } else {
    pj["wilcoxon"] = nullptr;
    pj["rank_biserial"] = nullptr;
  }
  pj["mean_difference"] = interval_json(p.mean_difference);
  pj["notes"] = p.notes;
  j["paired"] = pj;
  return j;
}

std::string strip_xml_declaration(const std::string& svg) {
  if (svg.rfind("<?xml", 0) != 0) return svg;
  const std::size_t end = svg.find("?>");
  return end == std::string::npos ? svg : svg.substr(end + 2);
}

std::string table_html(const Table& t) {
  std::string out = "<h2>" + web::xml_escape(t.title) + "</h2>\n";
  if (!t.header.empty()) {
    out += "<table>\n<tr>";
    for (const auto& h : t.header) out += "<th>" + web::xml_escape(h) + "</th>";
    out += "</tr>\n";
    for (const auto& row : t.rows) {
      out += "<tr>";
      for (const auto& cell : row) out += "<td>" + web::xml_escape(cell) + "</td>";
      out += "</tr>\n";
    }
    out += "</table>\n";
  }
  for (const auto& n : t.notes) out += "<p class=\"note\">" + web::xml_escape(n) + "</p>\n";
  return out;
}

constexpr const char* kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;margin:24px;color:#222;max-width:1400px}"
    "h1{font-size:20px}h2{font-size:15px;margin-top:22px}"
    "table{border-collapse:collapse;font-size:13px}"
    "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;font-variant-numeric:tabular-nums}"
    "th{background:#f2f2f2}p.note{font-size:12px;color:#555;margin:3px 0}"
    "figure{margin:18px 0}figcaption{font-size:13px;color:#444}";

}  // namespace

std::string report_text(const Report& r) {
  std::string out = "report: " + header_line(r) + "\n";
  out += "database " + r.database + "\n";
  if (r.experiment.evaluation == coordinator::EvaluationMode::kStandIn) {
    out += std::string(coordinator::kStandInNote) + "\n";
  }
  for (const Table& t : report_tables(r)) out += "\n" + table_text(t);
  return out;
}

Json report_json(const Report& r) {
  Json groups = Json::array();
  for (std::size_t i = 0; i < r.groups.size(); ++i) groups.push_back(group_json(r.groups[i], r.stats[i]));
  Json pairs = Json::array();
  for (const Comparison& c : r.setting_pairs) pairs.push_back(comparison_json(r, c));
  Json baselines = Json::array();
  for (const Comparison& c : r.baseline_comparisons) baselines.push_back(comparison_json(r, c));
  return Json{{"format", "morphogrid-report/1"},
              {"database", r.database},
              {"experiment",
               {{"id", r.experiment.id},
                {"name", r.experiment.name},
                {"status", std::string(coordinator::status_name(r.experiment.status))},
                {"seed", r.experiment.seed},
                {"evaluation", std::string(coordinator::evaluation_mode_name(r.experiment.evaluation))}}},
              {"options", {{"level", r.options.level}, {"resamples", r.options.resamples}, {"seed", r.options.seed}}},
              {"failed_runs",
               "failed or cancelled runs, and finished runs without a value, are losses: -inf in the rank tests and "
               "A12 (counted in losses), left out of means, medians and intervals; waiting or running runs are left "
               "out of every statistic"},
              {"groups", groups},
              {"setting_comparisons", pairs},
              {"baseline_comparisons", baselines}};
}

std::string report_html(const Report& r, const std::string& fitness_svg, const std::string& assessment_svg) {
  const std::string title = "morphogrid report: " + r.experiment.name;
  std::string out = "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
                    "<meta charset=\"utf-8\"/>\n<title>" +
                    web::xml_escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>" + web::xml_escape(title) + "</h1>\n<p>" + web::xml_escape(header_line(r)) + "<br/>database " +
         web::xml_escape(r.database) + "</p>\n";
  if (r.experiment.evaluation == coordinator::EvaluationMode::kStandIn) {
    out += "<p class=\"note\"><strong>" + web::xml_escape(std::string(coordinator::kStandInNote)) + "</strong></p>\n";
  }
  for (const Table& t : report_tables(r)) out += table_html(t);
  const auto figure = [&](const std::string& id, const std::string& svg, const std::string& caption) {
    std::string f = "<figure id=\"" + id + "\">\n";
    f += svg.empty() ? "<p class=\"note\">(no figure: nothing to draw)</p>\n" : strip_xml_declaration(svg);
    return f + "<figcaption>" + web::xml_escape(caption) + "</figcaption>\n</figure>\n";
  };
  out += figure("fitness-figure", fitness_svg,
                "Fitness against tournaments, one panel per vision setting (as morphogrid plot --by vision draws it).");
  out += figure("assessment-figure", assessment_svg,
                "Held-out assessment: per group each run's assessment mean (a point), the mean over runs (a bar) and "
                "its " + percent(r.options.level) + " t interval.");
  return out + "</body>\n</html>\n";
}

}  // namespace mg::cli::report
