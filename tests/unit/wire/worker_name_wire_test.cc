// Worker names and ids on the wire (proto/worker_name.h):
// a sample whose name or id holds a list separator, white space or a
// control character is rejected, naming the field.
#include <string>

#include <gtest/gtest.h>

#include "proto/idl/wire.h"
#include "proto/worker_name.h"

namespace mg::proto::wire {
namespace {

WorkerStatus sample_status() {
  WorkerStatus s;
  s.worker_id = "lab-7.host.example.org.4242.00ff00ff00ff00ff";
  s.name = "lab-7";
  s.host = "host.example.org";
  s.capacity = 2;
  return s;
}

BatchResult sample_result() {
  BatchResult r;
  r.worker_id = "lab-7.host.4242.00ff00ff00ff00ff";
  r.batch_id = 3;
  r.ok = true;
  return r;
}

TEST(WorkerNameWire, AcceptsPlainNamesAndIds) {
  const WorkerStatus s = sample_status();
  const WorkerStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->name, "lab-7");
  EXPECT_EQ(back->worker_id, s.worker_id);
  const BatchResult r = sample_result();
  const BatchResultView rview(r);
  auto rback = from_wire(*rview.sample());
  ASSERT_TRUE(rback.ok()) << rback.status().message();
  EXPECT_EQ(rback->worker_id, r.worker_id);
}

TEST(WorkerNameWire, RejectsStatusWhoseNameHoldsASeparator) {
  WorkerStatus s = sample_status();
  s.name = "a,b";
  const WorkerStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(back.status().message().rfind("name: 'a,b': ',' at byte 1", 0), 0U) << back.status().message();
}

TEST(WorkerNameWire, RejectsStatusWhoseIdHoldsAControlCharacter) {
  WorkerStatus s = sample_status();
  s.worker_id = "lab\n7.host.1.00";
  const WorkerStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().message().rfind("worker_id: 'lab\\x0A7.host.1.00': control character \\x0A at byte 3", 0),
            0U)
      << back.status().message();
}

TEST(WorkerNameWire, RejectsEmptyName) {
  WorkerStatus s = sample_status();
  s.name.clear();
  const WorkerStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().message(), "name: empty worker name");
}

TEST(WorkerNameWire, RejectsResultWhoseWorkerIdHoldsASeparator) {
  for (const std::string bad : {"a;b.h.1.0", "a b.h.1.0", "a*.h.1.0", "a,b.h.1.0"}) {
    BatchResult r = sample_result();
    r.worker_id = bad;
    const BatchResultView view(r);
    auto back = from_wire(*view.sample());
    ASSERT_FALSE(back.ok()) << bad;
    EXPECT_EQ(back.status().message().rfind("worker_id: '" + bad + "': ", 0), 0U) << back.status().message();
  }
}

TEST(WorkerNameCheck, NamesTheFieldValueAndCharacter) {
  EXPECT_TRUE(check_worker_name("--name", "lab-7_b.2").is_ok());
  const Status s = check_worker_name("--name", "a,b");
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.message(),
            "--name: 'a,b': ',' at byte 1 (a worker name may not contain control characters, spaces or any of "
            ", ; * ? \\)");
  EXPECT_NE(check_worker_name("--name", "a b").message().find("a space at byte 1"), std::string::npos);
  EXPECT_EQ(check_worker_name("--name", std::string(kMaxWorkerNameBytes + 1, 'x')).message(),
            "--name: 65 bytes, more than 64 for a worker name");
  EXPECT_TRUE(check_worker_name("--name", std::string(kMaxWorkerNameBytes, 'x')).is_ok());
  EXPECT_TRUE(check_worker_id("worker_id", std::string(kMaxWorkerNameBytes + 1, 'x')).is_ok());
}

}  // namespace
}  // namespace mg::proto::wire
