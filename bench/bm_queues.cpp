// The queues between the control thread and the senders, against raw boost::lockfree::spsc_queue
// in the same binary (STYLE 13). Claim (RT issue): push + pop through the project's wrapper within
// 1.2x of the raw queue. Also the command queue's push + drain (its drop-oldest merge) and the
// latest box, and a two-thread round trip, each reported with its ratio to the raw queue.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include <archangel/rt/queue.hpp>
#include <boost/lockfree/spsc_queue.hpp>

#include "support/compare.hpp"

namespace {

using archangel::shm::Command;

Command command(std::uint64_t seq) {
  Command c;
  c.kind = archangel::shm::CommandKind::velocity;
  c.sequence = seq;
  c.vx = 100;
  return c;
}

void BM_RawSpsc_PushPop(benchmark::State& state) {
  boost::lockfree::spsc_queue<Command, boost::lockfree::capacity<16>> q;
  Command c = command(1);
  Command out;
  for (auto _ : state) {
    q.push(c);
    q.pop(out);
    benchmark::DoNotOptimize(out);
    ++c.sequence;
  }
}
BENCHMARK(BM_RawSpsc_PushPop);

void BM_SpscQueue_PushPop(benchmark::State& state) {
  archangel::rt::SpscQueue<Command, 16> q;
  Command c = command(1);
  Command out;
  for (auto _ : state) {
    (void)q.try_push(c);
    (void)q.try_pop(out);
    benchmark::DoNotOptimize(out);
    ++c.sequence;
  }
}
BENCHMARK(BM_SpscQueue_PushPop);

void BM_CommandQueue_PushDrain(benchmark::State& state) {
  archangel::rt::CommandQueue<16> q;
  Command c = command(1);
  Command out;
  for (auto _ : state) {
    q.push(c);
    q.drain([&](const Command& x) { out = x; });
    benchmark::DoNotOptimize(out);
    ++c.sequence;
  }
}
BENCHMARK(BM_CommandQueue_PushDrain);

void BM_LatestBox_PublishTake(benchmark::State& state) {
  archangel::rt::LatestBox<Command> box;
  Command c = command(1);
  Command out;
  for (auto _ : state) {
    box.publish(c);
    (void)box.take(out);
    benchmark::DoNotOptimize(out);
    ++c.sequence;
  }
}
BENCHMARK(BM_LatestBox_PublishTake);

// Two threads: a producer pushing as fast as the consumer frees room; time per item.
template <typename Push, typename Pop>
void two_threads(benchmark::State& state, Push push, Pop pop) {
  constexpr std::uint64_t kBatch = 100'000;
  for (auto _ : state) {
    std::thread producer([&] {
      for (std::uint64_t i = 1; i <= kBatch; ++i) {
        while (!push(command(i))) {
        }
      }
    });
    Command out;
    for (std::uint64_t got = 0; got < kBatch;) {
      if (pop(out)) ++got;
    }
    producer.join();
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kBatch));
  state.counters["ns/item"] = benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_RawSpsc_TwoThreads(benchmark::State& state) {
  boost::lockfree::spsc_queue<Command, boost::lockfree::capacity<256>> q;
  two_threads(state, [&](const Command& c) { return q.push(c); }, [&](Command& c) { return q.pop(c); });
}
BENCHMARK(BM_RawSpsc_TwoThreads)->UseRealTime();

void BM_SpscQueue_TwoThreads(benchmark::State& state) {
  archangel::rt::SpscQueue<Command, 256> q;
  two_threads(state, [&](const Command& c) { return q.try_push(c); }, [&](Command& c) { return q.try_pop(c); });
}
BENCHMARK(BM_SpscQueue_TwoThreads)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  return archangel::bench::run_and_compare(argc, argv,
                                           {{"BM_SpscQueue_PushPop", "BM_RawSpsc_PushPop", 1.2},
                                            {"BM_CommandQueue_PushDrain", "BM_RawSpsc_PushPop", 0},
                                            {"BM_LatestBox_PublishTake", "BM_RawSpsc_PushPop", 0},
                                            {"BM_SpscQueue_TwoThreads/real_time", "BM_RawSpsc_TwoThreads/real_time", 1.2}},
                                           {});
}
