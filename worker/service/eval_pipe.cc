#include "worker/service/eval_pipe.h"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <type_traits>

namespace mg::worker {
namespace {

static_assert(std::is_trivially_copyable_v<proto::EvalSettings>, "EvalSettings travels as bytes");
static_assert(std::is_trivially_copyable_v<Digest128>, "Digest128 travels as bytes");

template <typename T>
void put(std::vector<std::uint8_t>& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

class Cursor {
 public:
  explicit Cursor(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  template <typename T>
  bool get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool get_bytes(std::uint32_t n, std::vector<std::uint8_t>& out) {
    if (bytes_.size() - pos_ < n) return false;
    out.assign(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
               bytes_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    return true;
  }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

Status io_error(const char* what) { return Status::io_error(std::string(what) + ": " + std::strerror(errno)); }

}  // namespace

std::vector<std::uint8_t> encode_job(const EvalJob& job) {
  std::vector<std::uint8_t> out;
  out.reserve(sizeof(job.settings) + 12 + job.genome.size());
  put(out, job.settings);
  put(out, job.env_seed);
  put(out, static_cast<std::uint32_t>(job.genome.size()));
  out.insert(out.end(), job.genome.begin(), job.genome.end());
  return out;
}

Result<EvalJob> decode_job(const std::vector<std::uint8_t>& payload) {
  Cursor c(payload);
  EvalJob job;
  std::uint32_t n = 0;
  if (!c.get(job.settings) || !c.get(job.env_seed) || !c.get(n) || !c.get_bytes(n, job.genome) || !c.done()) {
    return Status::corruption("evaluator job: malformed frame of " + std::to_string(payload.size()) + " bytes");
  }
  return job;
}

std::vector<std::uint8_t> encode_eval_result(const proto::EvalResult& r) {
  std::vector<std::uint8_t> out;
  put(out, r.fitness);
  put(out, static_cast<std::uint8_t>(r.valid ? 1 : 0));
  put(out, r.failure);
  put(out, r.steps);
  put(out, r.settle_steps);
  put(out, r.bodies);
  put(out, r.state_digest);
  put(out, static_cast<std::uint32_t>(r.detail.size()));
  out.insert(out.end(), r.detail.begin(), r.detail.end());
  return out;
}

Result<proto::EvalResult> decode_eval_result(const std::vector<std::uint8_t>& payload) {
  Cursor c(payload);
  proto::EvalResult r;
  std::uint8_t valid = 0;
  std::uint32_t n = 0;
  std::vector<std::uint8_t> detail;
  if (!c.get(r.fitness) || !c.get(valid) || !c.get(r.failure) || !c.get(r.steps) ||
      !c.get(r.settle_steps) || !c.get(r.bodies) || !c.get(r.state_digest) || !c.get(n) ||
      !c.get_bytes(n, detail) || !c.done() || valid > 1) {
    return Status::corruption("evaluator result: malformed frame of " + std::to_string(payload.size()) + " bytes");
  }
  r.valid = valid == 1;
  r.detail.assign(detail.begin(), detail.end());
  return r;
}

Status write_frame(int fd, const std::vector<std::uint8_t>& payload) {
  if (payload.size() > kMaxFrameBytes) {
    return Status::invalid_argument("frame of " + std::to_string(payload.size()) + " bytes, more than " +
                                    std::to_string(kMaxFrameBytes));
  }
  std::vector<std::uint8_t> frame;
  frame.reserve(4 + payload.size());
  put(frame, static_cast<std::uint32_t>(payload.size()));
  frame.insert(frame.end(), payload.begin(), payload.end());
  std::size_t sent = 0;
  while (sent < frame.size()) {
    const ssize_t n = send(fd, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error("send");
    }
    sent += static_cast<std::size_t>(n);
  }
  return Status::ok();
}

namespace {

// Reads exactly n bytes. Returns the bytes read before end of stream.
Result<std::size_t> read_exact(int fd, std::uint8_t* out, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = recv(fd, out + got, n - got, 0);
    if (r < 0) {
      if (errno == EINTR) continue;
      return io_error("recv");
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

}  // namespace

Result<std::vector<std::uint8_t>> read_frame(int fd) {
  std::uint32_t size = 0;
  auto head = read_exact(fd, reinterpret_cast<std::uint8_t*>(&size), sizeof size);
  if (!head.ok()) return head.status();
  if (*head == 0) return Status::not_found("closed");
  if (*head != sizeof size) return Status::io_error("frame header cut short");
  if (size > kMaxFrameBytes) {
    return Status::corruption("frame of " + std::to_string(size) + " bytes, more than " +
                              std::to_string(kMaxFrameBytes));
  }
  std::vector<std::uint8_t> payload(size);
  auto body = read_exact(fd, payload.data(), size);
  if (!body.ok()) return body.status();
  if (*body != size) return Status::io_error("frame cut short");
  return payload;
}

}  // namespace mg::worker
