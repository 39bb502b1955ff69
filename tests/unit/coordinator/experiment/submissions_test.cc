// The coordinator's handling of submit and cancel requests.
#include <string>

#include <gtest/gtest.h>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/submissions.h"
#include "coordinator/store/store.h"
#include "tests/support/test_dir.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

std::string topology(const std::string& name, int seed) {
  return "[experiment]\nname = \"" + name + "\"\nseed = " + std::to_string(seed) +
         "\n\n[[grounds]]\nname = \"walk\"\ntier = 1\ntask = \"walk\"\nreplicas = 2\npopulation = 6\n"
         "tournaments = 4\neval_seconds = 1\n";
}

struct Desk {
  mg::testing::TestDir dir;
  std::unique_ptr<Store> store = std::move(Store::open(dir.file("d.db"), Store::Mode::kReadWrite,
                                                       Store::Sync::kNormal).value());
  testing::FakeEvaluator eval;
  InProcessBackend backend{eval, "fake"};
  Runner runner{*store, backend};
  SubmissionDesk desk{runner};

  SubmitReply submit(const std::string& id, const std::string& text, const std::string& name = "x.toml") {
    return desk.submit({id, "tester@here", name, text});
  }
  std::int64_t experiments() { return *store->count_rows("experiments"); }
};

TEST(SubmissionDesk, AcceptsAValidTopologyAndNamesItsGrounds) {
  Desk d;
  const SubmitReply r = d.submit("r1", topology("a", 1));
  ASSERT_TRUE(r.accepted) << r.message;
  EXPECT_EQ(r.request_id, "r1");
  EXPECT_EQ(r.experiment, 1u);
  EXPECT_EQ(r.grounds, (std::vector<std::string>{"walk#0", "walk#1"}));
  EXPECT_TRUE(d.runner.has_work());
  ASSERT_TRUE(d.runner.run().is_ok());
  EXPECT_EQ(d.store->experiment(1)->status, ExperimentStage::kFinished);
}

TEST(SubmissionDesk, RejectsABadTopologyWithItsPositionAndStoresNothing) {
  Desk d;
  std::string bad = topology("a", 1);
  bad.replace(bad.find("population = 6"), 14, "population = \"six\"");
  const SubmitReply r = d.submit("r1", bad, "/home/u/bad.toml");
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.message, "/home/u/bad.toml:10:14: grounds[0].population: must be an integer, got a string");
  EXPECT_EQ(r.refusal, proto::Refusal::kInvalidTopology);
  EXPECT_EQ(d.experiments(), 0);
  const SubmitReply big = d.desk.submit({"r2", "", "big.toml", std::string(kMaxTopologyBytes + 1, '#')});
  EXPECT_FALSE(big.accepted);
  EXPECT_EQ(big.refusal, proto::Refusal::kOversized);
  const SubmitReply nameless = d.submit("", topology("a", 1));
  EXPECT_FALSE(nameless.accepted);
  EXPECT_EQ(nameless.message, "request_id: empty");
  EXPECT_EQ(nameless.refusal, proto::Refusal::kNoRequestId);
  EXPECT_EQ(d.experiments(), 0);
}

TEST(SubmissionDesk, ARepeatedRequestGetsTheSameReplyAndStartsNothingNew) {
  Desk d;
  const SubmitReply first = d.submit("same", topology("a", 1));
  const SubmitReply again = d.submit("same", topology("a", 1));
  EXPECT_EQ(again.experiment, first.experiment);
  EXPECT_EQ(d.experiments(), 1);
  EXPECT_EQ(d.submit("other", topology("a", 1)).experiment, 2u);
}

TEST(SubmissionDesk, SeveralSubmittedExperimentsAllFinish) {
  Desk d;
  ASSERT_TRUE(d.submit("a", topology("a", 1)).accepted);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(d.runner.poll().ok());
  ASSERT_TRUE(d.submit("b", topology("b", 2)).accepted);  // while the first runs
  ASSERT_TRUE(d.runner.run().is_ok());
  EXPECT_EQ(d.store->experiment(1)->status, ExperimentStage::kFinished);
  EXPECT_EQ(d.store->experiment(2)->status, ExperimentStage::kFinished);
}

TEST(SubmissionDesk, CancelsOneExperiment) {
  Desk d;
  ASSERT_TRUE(d.submit("a", topology("a", 1)).accepted);
  ASSERT_TRUE(d.submit("b", topology("b", 2)).accepted);
  ASSERT_TRUE(d.runner.poll().ok());
  const CancelReply c = d.desk.cancel({"c1", "tester", 1});
  EXPECT_TRUE(c.accepted) << c.message;
  EXPECT_EQ(d.desk.cancel({"c1", "tester", 1}).accepted, true);  // same request: same reply
  const CancelReply twice = d.desk.cancel({"c2", "tester", 1});
  EXPECT_FALSE(twice.accepted);
  EXPECT_EQ(twice.message, "experiment 1 has already ended (cancelled)");
  EXPECT_FALSE(twice.refusal.has_value()) << "a well-formed request answered no is not a refused message";
  const CancelReply unknown = d.desk.cancel({"c3", "tester", 9});
  EXPECT_FALSE(unknown.accepted);
  EXPECT_NE(unknown.message.find("no experiment with id 9"), std::string::npos) << unknown.message;
  EXPECT_EQ(unknown.refusal, proto::Refusal::kUnknownExperiment);
  ASSERT_TRUE(d.runner.run().is_ok());
  EXPECT_EQ(d.store->experiment(1)->status, ExperimentStage::kCancelled);
  EXPECT_EQ(d.store->experiment(2)->status, ExperimentStage::kFinished);
}

}  // namespace
}  // namespace mg::coordinator
