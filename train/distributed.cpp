#include "train/distributed.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "core/log.h"

#if defined(SA_HAVE_GLOO)
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif
#if defined(SA_HAVE_NCCL)
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

namespace sa {

struct Distributed::Group {
#if defined(SA_HAVE_GLOO) || defined(SA_HAVE_NCCL)
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroup> pg;
#endif
};

bool distributed_available() {
#if defined(SA_HAVE_GLOO) || defined(SA_HAVE_NCCL)
  return true;
#else
  return false;
#endif
}

Distributed::Distributed() = default;
Distributed::~Distributed() = default;
Distributed::Distributed(Distributed&&) noexcept = default;
Distributed& Distributed::operator=(Distributed&&) noexcept = default;

namespace {

int env_int(const char* name, int fallback, int lo, int hi) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < lo || x > hi) {
    throw InputError(
        fmt::format("environment {}: expected an integer in [{}, {}], got '{}'", name, lo, hi, v));
  }
  return static_cast<int>(x);
}

}  // namespace

Distributed Distributed::from_environment(bool cuda) {
  Distributed d;
  d.world_ = env_int("WORLD_SIZE", 1, 1, 65536);
  d.rank_ = env_int("RANK", 0, 0, d.world_ - 1);
  if (d.world_ == 1) return d;
#if defined(SA_HAVE_GLOO) || defined(SA_HAVE_NCCL)
  const char* addr = std::getenv("MASTER_ADDR");
  std::string host = addr && *addr ? addr : "127.0.0.1";
  int port = env_int("MASTER_PORT", 29500, 1, 65535);
  c10d::TCPStoreOptions opts;
  opts.port = static_cast<uint16_t>(port);
  opts.isServer = d.rank_ == 0;
  opts.numWorkers = d.world_;
  opts.timeout = std::chrono::minutes(5);
  d.group_ = std::make_unique<Group>();
  d.group_->store = c10::make_intrusive<c10d::TCPStore>(host, opts);
#if defined(SA_HAVE_NCCL)
  if (cuda) {
    d.group_->pg = c10::make_intrusive<c10d::ProcessGroupNCCL>(d.group_->store, d.rank_, d.world_);
  }
#endif
#if defined(SA_HAVE_GLOO)
  if (!d.group_->pg) {
    auto options = c10d::ProcessGroupGloo::Options::create();
    options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(host));
    d.group_->pg =
        c10::make_intrusive<c10d::ProcessGroupGloo>(d.group_->store, d.rank_, d.world_, options);
  }
#endif
  if (!d.group_->pg)
    throw InputError("WORLD_SIZE > 1, but this build has no c10d backend for this device");
  (void)cuda;
  log::info("distributed: rank {} of {} through {}:{}", d.rank_, d.world_, host, port);
  return d;
#else
  (void)cuda;
  throw InputError(
      fmt::format("WORLD_SIZE={}: this build has no c10d (Gloo/NCCL) support", d.world_));
#endif
}

void Distributed::average(const std::vector<at::Tensor>& tensors) {
  if (world_ == 1 || tensors.empty()) return;
#if defined(SA_HAVE_GLOO) || defined(SA_HAVE_NCCL)
  std::vector<at::Tensor> flat_parts;
  for (const auto& t : tensors) flat_parts.push_back(t.reshape({-1}));
  std::vector<at::Tensor> bufs{torch::cat(flat_parts)};
  group_->pg->allreduce(bufs)->wait();
  bufs[0].div_(world_);
  int64_t offset = 0;
  for (const auto& t : tensors) {
    t.copy_(bufs[0].narrow(0, offset, t.numel()).view_as(t));
    offset += t.numel();
  }
#endif
}

void Distributed::barrier() {
#if defined(SA_HAVE_GLOO) || defined(SA_HAVE_NCCL)
  if (world_ > 1) group_->pg->barrier()->wait();
#endif
}

}  // namespace sa
