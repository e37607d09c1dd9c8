// Two threads hammering each primitive (CTest label "stress"; CI runs it under ThreadSanitizer).
// Every item is checked: nothing lost where nothing may be, nothing torn, nothing out of order.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstring>
#include <thread>

#include <archangel/rt/queue.hpp>

namespace archangel::rt {
namespace {

constexpr std::uint64_t kItems = 200'000;

TEST(QueueStress, SpscQueueLosesNothingAndKeepsOrder) {
  SpscQueue<std::uint64_t, 64> q;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kItems; ++i) {
      while (!q.try_push(i)) std::this_thread::yield();
    }
  });
  std::uint64_t expect = 1;
  std::uint64_t v = 0;
  while (expect <= kItems) {
    if (q.try_pop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  }
  producer.join();
  EXPECT_EQ(q.counters().pushed.load(), kItems);
  EXPECT_EQ(q.counters().popped.load(), kItems);
  EXPECT_GT(q.counters().rejected.load() + 1, 0u);  // may be anything; must be readable
}

struct Wide {
  std::array<std::uint64_t, 16> v{};
};

TEST(QueueStress, LatestBoxValuesAreNeverTornAndNeverGoBack) {
  LatestBox<Wide> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t k = 1; k <= kItems; ++k) {
      Wide& w = box.write_slot();
      for (auto& x : w.v) x = k;
      box.publish();
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  std::uint64_t reads = 0;
  Wide w;
  while (!done.load() || last < kItems) {
    if (!box.take(w)) continue;
    for (auto x : w.v) ASSERT_EQ(x, w.v[0]) << "torn value";
    ASSERT_GE(w.v[0], last);
    last = w.v[0];
    ++reads;
  }
  writer.join();
  EXPECT_EQ(last, kItems);  // the newest value is what stays
  EXPECT_GT(reads, 0u);
}

TEST(QueueStress, CommandQueueDeliversRisingSequencesEndingWithTheNewest) {
  CommandQueue<16> q;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t s = 1; s <= kItems; ++s) {
      shm::Command c;
      c.sequence = s;
      q.push(c);
      if (s % 64 == 0) std::this_thread::yield();  // bursts, so the queue both fills and empties
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  std::uint64_t delivered = 0;
  const auto take = [&](const shm::Command& c) {
    ASSERT_GT(c.sequence, last);
    last = c.sequence;
    ++delivered;
  };
  while (!done.load()) q.drain(take);
  producer.join();
  while (q.drain(take) != 0) {
  }
  EXPECT_EQ(last, kItems);  // the newest command always gets through
  EXPECT_EQ(q.pushed(), kItems);
  EXPECT_EQ(q.delivered(), delivered);
  EXPECT_LE(delivered + q.dropped(), kItems);
}

TEST(QueueStress, RecordRingRecordsArriveWholeAndInOrder) {
  RecordRing<4096> ring;
  std::thread producer([&] {
    std::array<std::uint8_t, 300> buf{};
    for (std::uint64_t k = 1; k <= kItems / 4; ++k) {
      const auto size = static_cast<std::uint32_t>(8 + k % 290);
      std::memcpy(buf.data(), &k, sizeof k);
      for (std::uint32_t i = 8; i < size; ++i) buf[i] = static_cast<std::uint8_t>(k + i);
      while (!ring.try_push(buf.data(), size)) std::this_thread::yield();
    }
  });
  std::array<std::uint8_t, 300> got{};
  std::uint64_t expect = 1;
  while (expect <= kItems / 4) {
    const std::uint32_t n = ring.try_pop(got.data(), static_cast<std::uint32_t>(got.size()));
    if (n == 0) continue;
    std::uint64_t k = 0;
    std::memcpy(&k, got.data(), sizeof k);
    ASSERT_EQ(k, expect);
    ASSERT_EQ(n, 8 + k % 290);
    for (std::uint32_t i = 8; i < n; ++i) ASSERT_EQ(got[i], static_cast<std::uint8_t>(k + i));
    ++expect;
  }
  producer.join();
  EXPECT_EQ(ring.popped(), kItems / 4);
}

}  // namespace
}  // namespace archangel::rt
