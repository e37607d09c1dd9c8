#pragma once
// The lock-free primitives between threads (rt/README.md has the table of which flow uses which).
// None allocates after construction, none blocks, none takes a lock; every method says which side
// may call it. Counters are atomics either side may read at any time.
//
//   SpscQueue<T, N>   every item, in order, one producer -> one consumer (boost::lockfree)
//   LatestBox<T>      the latest value only (a triple buffer): the writer never waits, the reader
//                     always gets the newest complete value
//   CommandQueue<N>   a robot's commands, control thread -> its sender: a queue whose full policy
//                     is drop-oldest (the newest command always gets through)
//   RecordRing<N>     variable-size records (cycle reports) from the control thread to a non-RT
//                     writer; full -> the new record is dropped and counted (the RT side never waits)
#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include <boost/lockfree/spsc_queue.hpp>

#include <archangel/shm/messages.hpp>

namespace archangel::rt {

inline constexpr std::size_t kCacheLine = 64;

// Counters of one queue; written by one side each, read by anyone. The producer's and the
// consumer's live on different cache lines so that counting does not bounce a line between the
// two cores (the queue's own indices are padded the same way).
struct QueueCounters {
  alignas(kCacheLine) std::atomic<std::uint64_t> pushed{0};  // producer
  std::atomic<std::uint64_t> rejected{0};                     // producer: a push found the queue full
  alignas(kCacheLine) std::atomic<std::uint64_t> popped{0};  // consumer
};

template <typename T, std::size_t Capacity>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "queued items are copied between threads: PODs only");
  static_assert(Capacity >= 1);

 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Producer. False when full: the item is not queued and `rejected` counts it.
  [[nodiscard]] bool try_push(const T& item) noexcept {
    if (!queue_.push(item)) {
      bump(counters_.rejected);
      return false;
    }
    bump(counters_.pushed);
    return true;
  }
  // Consumer. False when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    if (!queue_.pop(out)) return false;
    bump(counters_.popped);
    return true;
  }
  // Either side: a snapshot (exact for the side that calls it, a lower bound for the other).
  [[nodiscard]] std::size_t size() const noexcept {
    const auto pushed = counters_.pushed.load(std::memory_order_acquire);
    const auto popped = counters_.popped.load(std::memory_order_acquire);
    return pushed >= popped ? static_cast<std::size_t>(pushed - popped) : 0;
  }
  [[nodiscard]] const QueueCounters& counters() const noexcept { return counters_; }

 private:
  static void bump(std::atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  boost::lockfree::spsc_queue<T, boost::lockfree::capacity<Capacity>> queue_;
  QueueCounters counters_;
};

// A triple buffer: three slots, one being written, one holding the latest complete value, one
// being read. publish() swaps the written slot with the latest; take() swaps the latest with the
// one it reads when something new was published. One writer thread, one reader thread.
template <typename T>
class LatestBox {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // Writer: the slot to fill (valid until publish()).
  [[nodiscard]] T& write_slot() noexcept { return slots_[write_]; }
  // Writer: makes the filled slot the latest value.
  void publish() noexcept {
    const std::uint8_t prev = latest_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel);
    write_ = prev & kIndex;
    published_.store(published_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  void publish(const T& value) noexcept {
    write_slot() = value;
    publish();
  }
  // Reader: copies the latest value into `out`. False when nothing was ever published; `fresh`
  // (optional) tells whether it is newer than what the last take() returned.
  [[nodiscard]] bool take(T& out, bool* fresh = nullptr) noexcept {
    if ((latest_.load(std::memory_order_acquire) & kFresh) != 0) {
      const std::uint8_t prev = latest_.exchange(read_, std::memory_order_acq_rel);
      read_ = prev & kIndex;
      have_ = true;
      if (fresh != nullptr) *fresh = true;
    } else if (fresh != nullptr) {
      *fresh = false;
    }
    if (!have_) return false;
    out = slots_[read_];
    return true;
  }
  // Any thread.
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_acquire); }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  // Writer's line, the shared index, reader's line: neither side's bookkeeping bounces the other's.
  alignas(kCacheLine) std::uint8_t write_ = 0;  // writer's slot
  std::atomic<std::uint64_t> published_{0};
  alignas(kCacheLine) std::atomic<std::uint8_t> latest_{1};  // latest slot | kFresh when not yet taken
  alignas(kCacheLine) std::uint8_t read_ = 2;                // reader's slot
  bool have_ = false;                                        // reader: something was taken once
};

// A robot's command queue with the drop-oldest policy. The producer cannot remove the oldest item
// of an SPSC queue, so when the queue is full the newest command goes to an overflow box instead;
// the consumer, which drains everything each interval, merges the two by sequence number (the
// controller numbers each robot's commands) and delivers the newest `Capacity` in order. So the
// newest command always gets through, the ones lost are older ones, and order is kept.
template <std::size_t Capacity>
class CommandQueue {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Producer (control thread). Never fails and never waits.
  void push(const shm::Command& c) noexcept {
    if (queue_.try_push(c)) return;
    overflow_.publish(c);
  }

  // Consumer (sender thread): calls `deliver(const shm::Command&)` for each command that arrived
  // since the last drain, oldest first, at most Capacity of them. Returns how many.
  template <typename Deliver>
  std::size_t drain(Deliver&& deliver) noexcept {
    auto& got = scratch_;
    std::size_t n = 0;
    shm::Command c;
    while (n < Capacity && queue_.try_pop(c)) got[n++] = c;
    bool fresh = false;
    if (overflow_.take(c, &fresh) && fresh) got[n++] = c;
    // The queue holds sequence order; an overflowed command is newer than what was queued before
    // it overflowed, older than what was queued after. Insert it in place (n is small).
    if (n >= 2 && fresh) {
      for (std::size_t i = n - 1; i > 0 && got[i].sequence < got[i - 1].sequence; --i) std::swap(got[i], got[i - 1]);
    }
    std::size_t first = n > Capacity ? n - Capacity : 0;
    std::size_t delivered = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i < first || (have_last_ && got[i].sequence <= last_sequence_)) {
        bump(dropped_);  // superseded: an older command than one already delivered or kept
        continue;
      }
      have_last_ = true;
      last_sequence_ = got[i].sequence;
      deliver(got[i]);
      ++delivered;
    }
    delivered_.store(delivered_.load(std::memory_order_relaxed) + delivered, std::memory_order_release);
    return delivered;
  }

  // Any thread. `pushed`: every push; `overflowed`: pushes that found the queue full; `delivered`
  // and `dropped`: what the consumer passed on and discarded as superseded. pushed - delivered -
  // dropped are still in flight (or were replaced in the overflow box).
  [[nodiscard]] std::uint64_t pushed() const noexcept {
    return queue_.counters().pushed.load(std::memory_order_acquire) + overflowed();
  }
  [[nodiscard]] std::uint64_t overflowed() const noexcept { return overflow_.published(); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t delivered() const noexcept { return delivered_.load(std::memory_order_acquire); }

 private:
  static void bump(std::atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  SpscQueue<shm::Command, Capacity> queue_;
  LatestBox<shm::Command> overflow_;
  // Consumer side.
  alignas(kCacheLine) std::array<shm::Command, Capacity + 1> scratch_{};
  bool have_last_ = false;
  std::uint64_t last_sequence_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> delivered_{0};
};

// Variable-size records over a byte queue: [u32 size][size bytes]. The producer checks the room for
// the whole record before writing any of it, so the payload always follows its header; the
// consumer may see a header before its payload has landed and then waits for it on a later call
// (remembering the size), so it never hands out half a record and never blocks.
template <std::size_t Bytes>
class RecordRing {
 public:
  // Producer. False (counted in `dropped`) when there is no room for the whole record.
  [[nodiscard]] bool try_push(const void* data, std::uint32_t size) noexcept {
    if (bytes_.write_available() < sizeof size + size) {
      bump(dropped_);
      return false;
    }
    bytes_.push(reinterpret_cast<const unsigned char*>(&size), sizeof size);
    bytes_.push(static_cast<const unsigned char*>(data), size);
    bump(pushed_);
    return true;
  }
  // Producer: one record made of two parts, `a` then `b` (a report and the frame it used).
  [[nodiscard]] bool try_push(const void* a, std::uint32_t a_size, const void* b, std::uint32_t b_size) noexcept {
    const std::uint32_t size = a_size + b_size;
    if (bytes_.write_available() < sizeof size + size) {
      bump(dropped_);
      return false;
    }
    bytes_.push(reinterpret_cast<const unsigned char*>(&size), sizeof size);
    bytes_.push(static_cast<const unsigned char*>(a), a_size);
    bytes_.push(static_cast<const unsigned char*>(b), b_size);
    bump(pushed_);
    return true;
  }
  // Consumer. Copies the next complete record into `out` (at most `capacity` bytes) and returns
  // its size; 0 when no complete record is waiting. A record larger than `capacity` is skipped
  // and counted.
  [[nodiscard]] std::uint32_t try_pop(void* out, std::uint32_t capacity) noexcept {
    while (true) {
      if (!have_header_) {
        if (bytes_.read_available() < sizeof(std::uint32_t)) return 0;
        bytes_.pop(reinterpret_cast<unsigned char*>(&size_), sizeof size_);
        have_header_ = true;
      }
      if (bytes_.read_available() < size_) return 0;  // its payload is still being written
      have_header_ = false;
      if (size_ > capacity) {
        for (std::uint32_t left = size_; left > 0;) {
          unsigned char sink[256];
          left -= static_cast<std::uint32_t>(bytes_.pop(sink, std::min<std::uint32_t>(left, sizeof sink)));
        }
        bump(oversized_);
        continue;
      }
      bytes_.pop(static_cast<unsigned char*>(out), size_);
      bump(popped_);
      return size_;
    }
  }
  [[nodiscard]] std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t popped() const noexcept { return popped_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t oversized() const noexcept { return oversized_.load(std::memory_order_acquire); }

 private:
  static void bump(std::atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  boost::lockfree::spsc_queue<unsigned char, boost::lockfree::capacity<Bytes>> bytes_;
  alignas(kCacheLine) std::atomic<std::uint64_t> pushed_{0};  // producer
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer side: a header read whose payload has not all arrived, and its counters.
  alignas(kCacheLine) bool have_header_ = false;
  std::uint32_t size_ = 0;
  std::atomic<std::uint64_t> popped_{0};
  std::atomic<std::uint64_t> oversized_{0};
};

}  // namespace archangel::rt
