// The daemon's watch on robots standing for want of vision: said once a standstill has lasted its
// time (from the start, or from the last fresh frame), not for a shorter one, and its end said once.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <archangel/drivers/control_pc.hpp>
#include <archangel/drivers/vision_receiver.hpp>

namespace archangel::drivers {
namespace {

using Change = StandstillWatch::Change;
constexpr std::int64_t kMs = 1'000'000;

// Feeds the watch cycles of 10 ms from `from_ms` to `to_ms` (every 5 ms, as the daemon's main
// thread), fresh or not; keeps each change with its time and how long the robots had stood.
struct Feed {
  StandstillWatch watch{2000 * kMs};
  std::uint64_t cycles = 0, stale = 0;
  struct Said {
    std::int64_t at_ms;
    Change change;
    std::int64_t stood_ns;
  };
  std::vector<Said> changes;
  void run(std::int64_t from_ms, std::int64_t to_ms, bool fresh) {
    for (std::int64_t t = from_ms; t < to_ms; t += 5) {
      if (t % 10 == 0) {
        ++cycles;
        if (!fresh) ++stale;
      }
      if (const Change c = watch.update(cycles, stale, t * kMs); c != Change::none) {
        changes.push_back({t, c, watch.stood_ns()});
      }
    }
  }
};

TEST(StandstillWatch, NoFrameSinceTheStartIsSaidOnceAfterItsTime) {
  Feed f;
  f.run(0, 5000, false);
  ASSERT_EQ(f.changes.size(), 1U);
  EXPECT_EQ(f.changes[0].at_ms, 2000);
  EXPECT_EQ(f.changes[0].change, Change::stopped);
  EXPECT_FALSE(f.watch.ever_fresh());
  EXPECT_EQ(f.watch.stood_ns(), 2000 * kMs);
}

TEST(StandstillWatch, AShortStandstillIsNotSaidALongOneIsAndItsEndToo) {
  Feed f;
  f.run(0, 1000, true);
  f.run(1000, 2900, false);  // 1.9 s: not said
  f.run(2900, 3000, true);
  EXPECT_TRUE(f.changes.empty());
  f.run(3000, 6000, false);  // the last fresh cycle at 2990 ms: said 2 s later
  f.run(6000, 6100, true);
  ASSERT_EQ(f.changes.size(), 2U);
  EXPECT_EQ(f.changes[0].at_ms, 4990);
  EXPECT_EQ(f.changes[0].change, Change::stopped);
  EXPECT_EQ(f.changes[0].stood_ns, 2000 * kMs);
  EXPECT_EQ(f.changes[1].at_ms, 6000);
  EXPECT_EQ(f.changes[1].change, Change::driving);
  EXPECT_EQ(f.changes[1].stood_ns, (6000 - 2990) * kMs);  // how long they stood, at its end
  EXPECT_EQ(f.watch.stood_ns(), (6000 - 2990) * kMs);    // until the next change
  EXPECT_TRUE(f.watch.ever_fresh());
}

TEST(StandstillWatch, HowLongTheRobotsStandIsKnownBeforeItIsSaid) {
  // What `archangel status` shows: from the last fresh frame, said or not yet; 0 while they drive,
  // also between two cycles (the main thread looks every 5 ms, a cycle comes every 10 ms).
  Feed f;
  f.run(0, 1000, true);
  EXPECT_EQ(f.watch.standing_ns(1000 * kMs), 0);
  f.run(1000, 1500, false);  // the last fresh cycle at 990 ms
  EXPECT_TRUE(f.changes.empty()) << "not said yet";
  EXPECT_EQ(f.watch.standing_ns(1500 * kMs), (1500 - 990) * kMs);
  f.run(1500, 4000, false);
  EXPECT_EQ(f.watch.standing_ns(4000 * kMs), (4000 - 990) * kMs);
  f.run(4000, 4005, true);  // one fresh cycle (at 4000 ms) ...
  EXPECT_EQ(f.watch.standing_ns(4005 * kMs), 0);
  f.run(4005, 4010, true);  // ... then an update with no cycle: they still drive
  EXPECT_EQ(f.watch.standing_ns(4010 * kMs), 0);
  // Since the start, when no fresh frame has come.
  Feed never;
  never.run(0, 700, false);
  EXPECT_EQ(never.watch.standing_ns(700 * kMs), 700 * kMs);
}

TEST(StandstillWatch, NothingIsSaidWhileNoCycleRuns) {
  // The control thread not running (stopped, or not started yet) is not vision's fault.
  StandstillWatch w(2000 * kMs);
  EXPECT_EQ(w.update(5, 0, 0), Change::none);
  EXPECT_EQ(w.update(5, 0, 10'000 * kMs), Change::none);
  EXPECT_FALSE(w.standing());
  EXPECT_EQ(w.update(6, 1, 10'005 * kMs), Change::stopped);  // a stale cycle after 10 s
  EXPECT_FALSE(w.fresh());
  EXPECT_TRUE(w.standing());
  EXPECT_EQ(w.update(7, 2, 10'010 * kMs), Change::none);   // said once
  EXPECT_TRUE(w.standing());
  EXPECT_EQ(w.update(8, 2, 10'015 * kMs), Change::driving);
  EXPECT_FALSE(w.standing());
  EXPECT_EQ(w.update(9, 2, 10'020 * kMs), Change::none);
}

// The watch on a link whose far end answers every command: a write every 10 ms, answered or not,
// fed every 5 ms; each change with its time, the writes unanswered and how long it was quiet.
struct AnswerFeed {
  AnswerWatch watch{2000 * kMs};
  std::uint64_t writes = 0, answers = 0;
  struct Said {
    std::int64_t at_ms;
    AnswerWatch::Change change;
    std::uint64_t unanswered;
    std::int64_t quiet_ns;
  };
  std::vector<Said> changes;
  void run(std::int64_t from_ms, std::int64_t to_ms, bool answered) {
    for (std::int64_t t = from_ms; t < to_ms; t += 5) {
      if (t % 10 == 0) {
        ++writes;
        if (answered) ++answers;
      }
      if (const auto c = watch.update(writes, answers, t * kMs); c != AnswerWatch::Change::none) {
        changes.push_back({t, c, watch.unanswered(), watch.quiet_ns()});
      }
    }
  }
};

// Why the robots stand, from what the receiver heard since the last fresh frame (or the start):
// each cause in the order the daemon tries them, and nothing when none explains it.
TEST(StandstillWhy, EachCauseOfWhatWasHeardIsSaidAndNoneWhenNoneExplainsIt) {
  VisionHeard h;
  h.at = "UDP 224.5.23.2:10020";
  h.foreign = "192.168.1.7 sends too";
  h.nothing_heard = "is grSim sending there?";
  h.then = {7, 100, 4, 1, 0};
  h.now = h.then;
  EXPECT_EQ(why_from_heard(h, false), "nothing has come on UDP 224.5.23.2:10020: is grSim sending there?");
  EXPECT_EQ(why_from_heard(h, true), "nothing has come on UDP 224.5.23.2:10020 since the last fresh frame: the "
                                     "vision system (ssl-vision, grSim) stopped sending, or the network between");
  h.now.foreign += 5;
  EXPECT_EQ(why_from_heard(h, true), "only datagrams of another sender came on UDP 224.5.23.2:10020: 192.168.1.7 sends too");
  h.now.packets += 10;
  h.now.bad += 10;
  EXPECT_EQ(why_from_heard(h, true), "none of the 10 datagrams on UDP 224.5.23.2:10020 was an SSL-Vision packet "
                                     "(malformed or oversized): is another program sending to this port?");
  h.now.bad -= 2;
  h.now.unpublished += 3;
  EXPECT_EQ(why_from_heard(h, true).rfind("3 frames found no shared-memory chunk: RouDi's pools are used up", 0), 0U);
  h.now.unpublished = h.then.unpublished;
  h.now.unfitted += 8;  // <vision scale="0"> and no geometry yet
  EXPECT_EQ(why_from_heard(h, true), "8 detections came on UDP 224.5.23.2:10020 but no geometry packet to fit them onto "
                                     "the behaviour field (<vision scale=\"0\">): they are dropped until one comes. "
                                     "grSim sends its geometry every 120 frames; does the vision system send it? Else "
                                     "give <vision scale>");
  h.now.unfitted = h.then.unfitted;
  EXPECT_EQ(why_from_heard(h, true), "10 SSL-Vision packets came on UDP 224.5.23.2:10020 but none with a detection "
                                     "(geometry only: is ssl-vision's capture running?)");
  h.cameras = 0b11;
  h.cameras_silent = 0b11;
  EXPECT_EQ(why_from_heard(h, true), describe_silent_cameras(0b11, 0b11, 1000));
  EXPECT_NE(why_from_heard(h, true), "");
  h.cameras_silent = 0b01;  // camera 1 still sends: what was heard does not explain the standstill
  EXPECT_EQ(why_from_heard(h, true), "");
}

TEST(AnswerWatch, AFarEndThatNeverAnswersIsSaidOnceAfterItsTime) {
  AnswerFeed f;
  f.run(0, 10'000, false);
  ASSERT_EQ(f.changes.size(), 1U);
  EXPECT_EQ(f.changes[0].at_ms, 2010) << "2 s after the first write after the first update";
  EXPECT_EQ(f.changes[0].change, AnswerWatch::Change::silent);
  EXPECT_EQ(f.changes[0].unanswered, 201U) << "the writes since the first update";
  EXPECT_EQ(f.changes[0].quiet_ns, 2000 * kMs);
  EXPECT_TRUE(f.watch.silent());
}

TEST(AnswerWatch, AShortSilenceIsNotSaidALongOneIsAndItsEndToo) {
  AnswerFeed f;
  f.run(0, 1000, true);
  f.run(1000, 2500, false);  // 1.5 s without an answer: not said
  f.run(2500, 3000, true);
  EXPECT_TRUE(f.changes.empty());
  f.run(3000, 6000, false);
  f.run(6000, 6100, true);
  ASSERT_EQ(f.changes.size(), 2U);
  EXPECT_EQ(f.changes[0].change, AnswerWatch::Change::silent);
  EXPECT_EQ(f.changes[0].at_ms, 5000) << "2 s after the first write not answered, at 3000 ms";
  EXPECT_EQ(f.changes[0].unanswered, 201U);
  EXPECT_EQ(f.changes[1].change, AnswerWatch::Change::answers);
  EXPECT_EQ(f.changes[1].at_ms, 6000);
  EXPECT_EQ(f.changes[1].quiet_ns, 3000 * kMs);
  EXPECT_FALSE(f.watch.silent());
}

TEST(AnswerWatch, NothingIsSaidWhileNothingIsSent) {
  AnswerWatch w{2000 * kMs};
  EXPECT_EQ(w.update(5, 5, 0), AnswerWatch::Change::none);
  EXPECT_EQ(w.update(5, 5, 10'000 * kMs), AnswerWatch::Change::none) << "no write since the last answer";
  EXPECT_EQ(w.update(6, 5, 10'005 * kMs), AnswerWatch::Change::none) << "a write, long after the last answer";
  EXPECT_EQ(w.update(9, 5, 12'000 * kMs), AnswerWatch::Change::none);
  EXPECT_EQ(w.update(9, 5, 12'005 * kMs), AnswerWatch::Change::silent) << "2 s after that write";
  EXPECT_EQ(w.unanswered(), 4U);
}

}  // namespace
}  // namespace archangel::drivers
