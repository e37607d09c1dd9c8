// The lock-free primitives, one thread: capacity, full policies, counters, order.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <archangel/rt/queue.hpp>

namespace archangel::rt {
namespace {

shm::Command cmd(std::uint64_t seq) {
  shm::Command c;
  c.kind = shm::CommandKind::velocity;
  c.sequence = seq;
  c.vx = static_cast<float>(seq);
  return c;
}

TEST(SpscQueue, HoldsExactlyItsCapacityAndCountsRejects) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.counters().pushed.load(), 4u);
  EXPECT_EQ(q.counters().rejected.load(), 1u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_EQ(q.counters().popped.load(), 4u);
  EXPECT_EQ(q.size(), 0u);
}

TEST(LatestBox, GivesTheNewestValueAndSaysWhetherItIsNew) {
  LatestBox<int> box;
  int v = 0;
  bool fresh = true;
  EXPECT_FALSE(box.take(v, &fresh));  // nothing yet
  EXPECT_FALSE(fresh);
  box.publish(1);
  box.publish(2);
  box.publish(3);
  ASSERT_TRUE(box.take(v, &fresh));
  EXPECT_EQ(v, 3);
  EXPECT_TRUE(fresh);
  ASSERT_TRUE(box.take(v, &fresh));  // the same value again, not new
  EXPECT_EQ(v, 3);
  EXPECT_FALSE(fresh);
  box.write_slot() = 4;
  box.publish();
  ASSERT_TRUE(box.take(v, &fresh));
  EXPECT_EQ(v, 4);
  EXPECT_TRUE(fresh);
  EXPECT_EQ(box.published(), 4u);
}

TEST(CommandQueue, DeliversInOrder) {
  CommandQueue<4> q;
  for (std::uint64_t s = 1; s <= 3; ++s) q.push(cmd(s));
  std::vector<std::uint64_t> got;
  EXPECT_EQ(q.drain([&](const shm::Command& c) { got.push_back(c.sequence); }), 3u);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(q.drain([&](const shm::Command&) { FAIL(); }), 0u);
  EXPECT_EQ(q.pushed(), 3u);
  EXPECT_EQ(q.delivered(), 3u);
  EXPECT_EQ(q.overflowed(), 0u);
}

TEST(CommandQueue, WhenFullTheNewestStillArrivesAndOlderOnesAreDropped) {
  CommandQueue<4> q;
  for (std::uint64_t s = 1; s <= 7; ++s) q.push(cmd(s));  // the sender stalled for 7 cycles
  EXPECT_EQ(q.overflowed(), 3u);
  std::vector<std::uint64_t> got;
  q.drain([&](const shm::Command& c) { got.push_back(c.sequence); });
  // At most 4 delivered, oldest first, ending with the newest: 2, 3, 4 queued, 7 from overflow.
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got.back(), 7u);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  EXPECT_EQ(got, (std::vector<std::uint64_t>{2, 3, 4, 7}));
  EXPECT_EQ(q.dropped(), 1u);  // 1 (5 and 6 were replaced in the overflow box)
  EXPECT_EQ(q.pushed(), 7u);
}

TEST(CommandQueue, AfterAnOverflowTheNextDrainContinuesInOrder) {
  // (The interleavings where an overflowed command overtakes queued ones need two threads: see
  // the stress test, which checks that sequence numbers only ever rise.)
  CommandQueue<2> q;
  q.push(cmd(1));
  q.push(cmd(2));
  q.push(cmd(3));  // full: to the overflow box
  std::vector<std::uint64_t> got;
  q.drain([&](const shm::Command& c) { got.push_back(c.sequence); });
  q.push(cmd(4));
  q.drain([&](const shm::Command& c) { got.push_back(c.sequence); });
  EXPECT_EQ(got, (std::vector<std::uint64_t>{2, 3, 4}));
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
}

TEST(RecordRing, RecordsArriveWholeAndAFullRingDropsTheNewOne) {
  RecordRing<64> ring;
  const char a[20] = "first record";
  const char b[30] = "second";
  EXPECT_TRUE(ring.try_push(a, sizeof a));  // 24 bytes used
  EXPECT_TRUE(ring.try_push(b, sizeof b));  // 58
  EXPECT_FALSE(ring.try_push(a, sizeof a)); // needs 24, 6 left
  EXPECT_EQ(ring.dropped(), 1u);
  char out[64] = {};
  ASSERT_EQ(ring.try_pop(out, sizeof out), sizeof a);
  EXPECT_STREQ(out, "first record");
  // A record larger than the reader's buffer is skipped, not cut.
  ASSERT_EQ(ring.try_pop(out, 10), 0u);
  EXPECT_EQ(ring.oversized(), 1u);
  EXPECT_EQ(ring.try_pop(out, sizeof out), 0u);
  EXPECT_TRUE(ring.try_push(b, sizeof b));
  ASSERT_EQ(ring.try_pop(out, sizeof out), sizeof b);
  EXPECT_STREQ(out, "second");
  EXPECT_EQ(ring.pushed(), 3u);
  EXPECT_EQ(ring.popped(), 2u);
}

}  // namespace
}  // namespace archangel::rt
