// Replays through the library (replay/replay.h): stored fitness reproduced
// exactly, frames and bodies as documented, the JSON format, light off,
// the SVG and HTML renderers, determinism and input errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plot/replay_file.h"
#include "plot/timelapse.h"
#include "replay/replay.h"
#include "replay/replay_html.h"
#include "replay/stored_individual.h"
#include "tests/integration/replay/replay_db.h"
#include "tests/support/chromium.h"
#include "tests/support/xml_check.h"
#include "worker/phenotype/phenotype.h"

namespace mg::testing {
namespace {

using coordinator::Store;

std::unique_ptr<Store> open_db() { return open_read_only(replay_db()); }

void save_artifact(const std::string& name, const std::string& text) {
  std::ofstream(artifact_path(name), std::ios::binary) << text;
}

TEST(Replay, ReproducesEveryStoredEvaluationOfTheBestIndividuals) {
  auto store = open_db();
  ASSERT_TRUE(store);
  for (std::int64_t ground : {replay_db().walk_ground, replay_db().light_ground}) {
    const BestIndividual best = best_individual(*store, ground);
    auto ind = replay::load_stored_individual(*store, best.id);
    ASSERT_TRUE(ind.ok()) << ind.status().message();
    ASSERT_FALSE(ind->evaluations.empty());
    for (const coordinator::EvaluationRow& e : ind->evaluations) {
      replay::ReplayOptions options;
      options.seed = e.env_seed;
      auto t = replay::replay_individual(*store, best.id, options);
      ASSERT_TRUE(t.ok()) << t.status().message();
      EXPECT_EQ(t->valid, e.valid) << "ground " << ground << " step " << e.step;
      EXPECT_EQ(t->fitness, e.fitness) << "ground " << ground << " step " << e.step;  // bit for bit
      ASSERT_TRUE(t->stored_fitness.has_value());
      EXPECT_EQ(*t->stored_fitness, e.fitness);
    }
  }
}

TEST(Replay, ReproducesOtherIndividualsOfTheLightGround) {
  auto store = open_db();
  ASSERT_TRUE(store);
  // Every individual of the light ground that was evaluated, first evaluation each.
  int checked = 0;
  for (std::uint64_t number = 1; number <= 40 && checked < 6; ++number) {
    auto ref = store->individual_ref(replay_db().light_ground, number);
    if (!ref.ok()) break;
    auto evals = store->evaluations_of(replay_db().light_ground, number);
    ASSERT_TRUE(evals.ok());
    if (evals->empty()) continue;
    replay::ReplayOptions options;
    options.seed = evals->front().env_seed;
    auto t = replay::replay_individual(*store, ref->id, options);
    ASSERT_TRUE(t.ok()) << t.status().message();
    EXPECT_EQ(t->fitness, evals->front().fitness) << "individual " << number;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(Replay, DefaultSeedIsThatOfTheBestEvaluation) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db().light_ground);
  auto t = replay::replay_individual(*store, best.id, {});
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ(t->seed, best.seed);
  EXPECT_EQ(t->seed_source, "best_evaluation");
  EXPECT_EQ(t->fitness, best.fitness);
  EXPECT_EQ(t->task, "light");
  EXPECT_EQ(t->vision, "sva,svd");
  EXPECT_EQ(t->ground, "follow");
  EXPECT_EQ(t->individual, best.id);
}

TEST(Replay, FramesCoverTheMeasurementAndBodiesArePhenotypeParts) {
  auto store = open_db();
  ASSERT_TRUE(store);
  for (std::int64_t ground : {replay_db().walk_ground, replay_db().light_ground}) {
    const BestIndividual best = best_individual(*store, ground);
    auto ind = replay::load_stored_individual(*store, best.id);
    ASSERT_TRUE(ind.ok());
    for (double interval : {1.0 / 30.0, 0.01, 0.25}) {
      replay::ReplayOptions options;
      options.frame_interval_s = interval;
      auto t = replay::replay_individual(*store, best.id, options);
      ASSERT_TRUE(t.ok());
      ASSERT_TRUE(t->valid);
      const double dt = ind->spec.physics.dt_s;
      const auto stride = std::max<std::int64_t>(1, std::llround(interval / dt));
      const auto steps = std::llround(ind->spec.task.eval_seconds / dt);
      EXPECT_DOUBLE_EQ(t->dt, static_cast<double>(stride) * dt);
      EXPECT_EQ(static_cast<std::int64_t>(t->frames.size()), (steps + stride - 1) / stride + 1)
          << "interval " << interval;
      EXPECT_EQ(t->frames.front().t, 0.0);
      EXPECT_NEAR(t->frames.back().t, ind->spec.task.eval_seconds, 1e-9);
      for (std::size_t i = 1; i + 1 < t->frames.size(); ++i) {
        EXPECT_NEAR(t->frames[i].t - t->frames[i - 1].t, t->dt, 1e-9);
      }
      auto phenotype = worker::build_phenotype(ind->genome, ind->spec.physics, ind->spec.budget);
      ASSERT_TRUE(phenotype.ok());
      ASSERT_EQ(t->bodies.size(), phenotype->parts.size());
      for (std::size_t b = 0; b < t->bodies.size(); ++b) {
        EXPECT_EQ(t->bodies[b].parent, phenotype->parts[b].parent);
        EXPECT_DOUBLE_EQ(t->bodies[b].size[0], 2.0 * phenotype->parts[b].half_extents.x());
      }
      for (const replay::TrajectoryFrame& f : t->frames) ASSERT_EQ(f.bodies.size(), t->bodies.size());
    }
  }
}

TEST(Replay, WalkFitnessIsTheRootsHorizontalDisplacement) {
  auto store = open_db();
  ASSERT_TRUE(store);
  auto t = replay::replay_individual(*store, best_individual(*store, replay_db().walk_ground).id, {});
  ASSERT_TRUE(t.ok());
  ASSERT_FALSE(t->light.has_value());
  const auto& a = t->frames.front().bodies.front().p;
  const auto& b = t->frames.back().bodies.front().p;
  EXPECT_NEAR(t->fitness, std::hypot(b[0] - a[0], b[1] - a[1]), 1e-12);
}

TEST(Replay, JsonHasTheDocumentedShape) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db().light_ground);
  auto text = replay::replay_trajectory_json(*store, best.id, {});
  ASSERT_TRUE(text.ok());
  const nlohmann::json j = nlohmann::json::parse(*text);
  EXPECT_EQ(j["format"], "morphogrid-trajectory/1");
  EXPECT_EQ(j["individual"], best.id);
  EXPECT_EQ(j["ground"], "follow");
  EXPECT_EQ(j["task"], "light");
  EXPECT_EQ(j["vision"], "sva,svd");
  EXPECT_EQ(j["seed"], best.seed);
  EXPECT_EQ(j["fitness"].get<double>(), best.fitness);
  EXPECT_EQ(j["valid"], true);
  EXPECT_GT(j["dt"].get<double>(), 0.0);
  ASSERT_TRUE(j["bodies"].is_array());
  ASSERT_FALSE(j["bodies"].empty());
  EXPECT_EQ(j["bodies"][0]["parent"], -1);
  EXPECT_EQ(j["bodies"][0]["size"].size(), 3u);
  ASSERT_TRUE(j["frames"].is_array());
  for (const auto& f : j["frames"]) {
    ASSERT_EQ(f["bodies"].size(), j["bodies"].size());
    EXPECT_EQ(f["bodies"][0]["p"].size(), 3u);
    const auto& q = f["bodies"][0]["q"];
    ASSERT_EQ(q.size(), 4u);
    const double n = std::sqrt(q[0].get<double>() * q[0].get<double>() + q[1].get<double>() * q[1].get<double>() +
                               q[2].get<double>() * q[2].get<double>() + q[3].get<double>() * q[3].get<double>());
    EXPECT_NEAR(n, 1.0, 1e-5);
  }
  ASSERT_TRUE(j["light"].is_object());
  EXPECT_EQ(j["light"]["position"].size(), 3u);
  // relocation_period 1 s over 2 s of measurement: one move, at t = 1 s.
  ASSERT_EQ(j["light"]["moves"].size(), 1u);
  EXPECT_NEAR(j["light"]["moves"][0]["t"].get<double>(), 1.0, 1e-9);
  // Light 3 m from the settled root, on the ground.
  const auto& lp = j["light"]["position"];
  const auto& r0 = j["frames"][0]["bodies"][0]["p"];
  EXPECT_NEAR(std::hypot(lp[0].get<double>() - r0[0].get<double>(), lp[1].get<double>() - r0[1].get<double>()),
              3.0, 1e-4);
  save_artifact("replay_follow.json", *text);
}

TEST(Replay, LightOffRemovesTheLightAndScoresTheWalk) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db().light_ground);
  replay::ReplayOptions off;
  off.light = false;
  auto dark = replay::replay_individual(*store, best.id, off);
  auto lit = replay::replay_individual(*store, best.id, {});
  ASSERT_TRUE(dark.ok() && lit.ok());
  EXPECT_TRUE(dark->light_off);
  EXPECT_FALSE(dark->light.has_value());
  EXPECT_TRUE(dark->light_moves.empty());
  EXPECT_EQ(dark->fitness_task, "walk");
  EXPECT_EQ(dark->task, "light");
  EXPECT_FALSE(dark->stored_fitness.has_value());
  ASSERT_TRUE(dark->valid);
  const auto& a = dark->frames.front().bodies.front().p;
  const auto& b = dark->frames.back().bodies.front().p;
  EXPECT_NEAR(dark->fitness, std::hypot(b[0] - a[0], b[1] - a[1]), 1e-12);
  const nlohmann::json j = nlohmann::json::parse(replay::trajectory_json(*dark));
  EXPECT_TRUE(j["light"].is_null());
  EXPECT_EQ(j["light_off"], true);
  // Without vision input the brain behaves differently, so does the body.
  EXPECT_NE(replay::trajectory_json(*dark), replay::trajectory_json(*lit));
  // Light off on a walking creature changes nothing.
  const std::int64_t walker = best_individual(*store, replay_db().walk_ground).id;
  auto w_off = replay::replay_individual(*store, walker, off);
  auto w_on = replay::replay_individual(*store, walker, {});
  ASSERT_TRUE(w_off.ok() && w_on.ok());
  EXPECT_FALSE(w_off->light_off);
  EXPECT_EQ(replay::trajectory_json(*w_off), replay::trajectory_json(*w_on));
}

TEST(Replay, IsDeterministic) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const std::int64_t id = best_individual(*store, replay_db().light_ground).id;
  auto a = replay::replay_individual(*store, id, {});
  auto b = replay::replay_individual(*store, id, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(replay::trajectory_json(*a), replay::trajectory_json(*b));
  auto svg_a = plot::timelapse_svg(*a);
  auto svg_b = plot::timelapse_svg(*b);
  ASSERT_TRUE(svg_a.ok() && svg_b.ok());
  EXPECT_EQ(*svg_a, *svg_b);
  EXPECT_EQ(replay::replay_html(*a), replay::replay_html(*b));
}

TEST(Replay, UnknownIdAndBadOptionsAreErrors) {
  auto store = open_db();
  ASSERT_TRUE(store);
  for (std::int64_t id : {0L, -3L, 1000000L}) {
    auto t = replay::replay_individual(*store, id, {});
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().code(), Status::Code::kNotFound);
    EXPECT_NE(t.status().message().find(std::to_string(id)), std::string::npos) << t.status().message();
  }
  const std::int64_t id = best_individual(*store, replay_db().walk_ground).id;
  for (double interval : {0.0, -1.0, 11.0, std::nan("")}) {
    replay::ReplayOptions o;
    o.frame_interval_s = interval;
    auto t = replay::replay_individual(*store, id, o);
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().code(), Status::Code::kInvalidArgument);
  }
}

TEST(WriteReplay, ChoosesTheFormatFromTheExtension) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const std::int64_t id = best_individual(*store, replay_db().walk_ground).id;
  const std::string dir = replay_db().dir;
  for (const char* ext : {".svg", ".png", ".json", ".html"}) {
    const std::string out = dir + "/w" + ext;
    ASSERT_TRUE(plot::write_replay(*store, id, out, {}).is_ok()) << ext;
    std::ifstream in(out, std::ios::binary);
    std::string head(16, '\0');
    in.read(head.data(), 16);
    const std::string e = ext;
    const std::string expected = e == ".svg" ? "<?xml" : e == ".png" ? "\x89PNG\r\n" : e == ".json" ? "{\"" : "<!DOCTYPE";
    EXPECT_EQ(head.substr(0, expected.size()), expected) << ext;
  }
  for (const char* bad : {"/x.gif", "/x", "/x.SVG", "/dir.svg/x"}) {
    const Status st = plot::write_replay(*store, id, dir + bad, {});
    ASSERT_FALSE(st.is_ok()) << bad;
    EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
    EXPECT_NE(st.message().find("extension"), std::string::npos) << st.message();
    EXPECT_FALSE(std::filesystem::exists(dir + bad));
  }
  const Status unwritable = plot::write_replay(*store, id, dir + "/no/such/dir/x.svg", {});
  EXPECT_EQ(unwritable.code(), Status::Code::kIoError) << unwritable.message();
}

TEST(TimelapseSvg, IsWellFormedWithPathLightScaleAndCaption) {
  auto store = open_db();
  ASSERT_TRUE(store);
  for (std::int64_t ground : {replay_db().walk_ground, replay_db().light_ground}) {
    const BestIndividual best = best_individual(*store, ground);
    auto t = replay::replay_individual(*store, best.id, {});
    ASSERT_TRUE(t.ok());
    auto drawn = plot::timelapse_svg(*t);
    ASSERT_TRUE(drawn.ok()) << drawn.status().message();
    const std::string& svg = *drawn;
    EXPECT_EQ(xml_wellformedness_error(svg), "");
    EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
    // Path and poses in both panels; the scale bar in metres; the caption
    // (cairo draws text as outlines: its words are in the groups' titles).
    std::size_t paths = 0, poses = 0;
    for (std::size_t at = svg.find("class=\"mg-path\""); at != std::string::npos; at = svg.find("class=\"mg-path\"", at + 1)) ++paths;
    for (std::size_t at = svg.find("class=\"mg-pose\""); at != std::string::npos; at = svg.find("class=\"mg-pose\"", at + 1)) ++poses;
    EXPECT_EQ(paths, 2u);
    EXPECT_EQ(poses, 2u * std::min<std::size_t>(8, t->frames.size()));
    EXPECT_NE(svg.find("class=\"mg-scale\""), std::string::npos);
    EXPECT_TRUE(svg.find(" m</title>") != std::string::npos || svg.find(" cm</title>") != std::string::npos);
    EXPECT_NE(svg.find("individual " + std::to_string(best.id)), std::string::npos);
    EXPECT_NE(svg.find("task " + t->task), std::string::npos);
    EXPECT_NE(svg.find("Ground " + t->ground), std::string::npos);
    const bool light = ground == replay_db().light_ground;
    EXPECT_EQ(svg.find("class=\"mg-light\"") != std::string::npos, light);
    save_artifact(light ? "timelapse_follow.svg" : "timelapse_walk.svg", svg);
  }
}

TEST(TimelapseSvg, LightOffHasNoLightMarker) {
  auto store = open_db();
  ASSERT_TRUE(store);
  replay::ReplayOptions off;
  off.light = false;
  auto t = replay::replay_individual(*store, best_individual(*store, replay_db().light_ground).id, off);
  ASSERT_TRUE(t.ok());
  auto drawn = plot::timelapse_svg(*t);
  ASSERT_TRUE(drawn.ok()) << drawn.status().message();
  const std::string& svg = *drawn;
  EXPECT_EQ(xml_wellformedness_error(svg), "");
  EXPECT_EQ(svg.find("class=\"mg-light\""), std::string::npos);
  EXPECT_NE(svg.find("light off"), std::string::npos);
}

TEST(TimelapseSvg, TrajectoryWithoutFramesSaysSo) {
  replay::Trajectory t;
  t.ground = "g<&>\"'";
  t.task = "walk";
  t.failure = "non_finite";
  t.detail = "part 2 (node 1): <nan>";
  t.bodies.push_back({{0.1, 0.2, 0.3}, -1});
  t.frames.push_back({});  // a frame without poses is skipped, not drawn
  auto drawn = plot::timelapse_svg(t);
  ASSERT_TRUE(drawn.ok()) << drawn.status().message();
  const std::string& svg = *drawn;
  EXPECT_EQ(xml_wellformedness_error(svg), "");
  EXPECT_NE(svg.find("no poses"), std::string::npos);
  EXPECT_NE(svg.find("g&lt;&amp;&gt;&quot;&apos;"), std::string::npos);
  EXPECT_EQ(svg.find("class=\"mg-path\""), std::string::npos);
}

TEST(ReplayHtml, InlinesThreeViewerAndTrajectory) {
  auto store = open_db();
  ASSERT_TRUE(store);
  auto t = replay::replay_individual(*store, best_individual(*store, replay_db().light_ground).id, {});
  ASSERT_TRUE(t.ok());
  const std::string html = replay::replay_html(*t);
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos);  // three.js r111
  EXPECT_NE(html.find("global.MgReplay"), std::string::npos);
  EXPECT_NE(html.find("\"format\":\"morphogrid-trajectory/1\""), std::string::npos);
  EXPECT_NE(html.find("MgReplay.mount("), std::string::npos);
  EXPECT_EQ(html.find("src=\""), std::string::npos);  // nothing loaded from elsewhere
  std::size_t opens = 0, closes = 0;
  for (std::size_t at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) ++opens;
  for (std::size_t at = html.find("</script"); at != std::string::npos; at = html.find("</script", at + 1)) ++closes;
  EXPECT_EQ(opens, 5u);
  EXPECT_EQ(closes, opens);
}

TEST(ReplayHtml, TextThatWouldEndAScriptIsEscaped) {
  replay::Trajectory t;
  t.ground = "</script><b>x</b>";
  t.task = "walk";
  const std::string html = replay::replay_html(t);
  EXPECT_EQ(html.find("</script><b>"), std::string::npos);
  EXPECT_NE(html.find("\\u003c/script>\\u003cb>"), std::string::npos);
}

}  // namespace
}  // namespace mg::testing
