#pragma once
// Hands out AT sequence numbers and packs commands into datagrams. The drone drops any
// command whose number is not above the last one it ran, so numbers are consumed in the order
// commands are queued and datagrams leave in that order; a command is never split.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dronecine::hw {

class CommandQueue {
 public:
  // `max_bytes` per datagram; the AR.Drone's limit is 1024 (at::kMaxDatagramBytes).
  // `first_sequence` in [1, at::kMaxSequence]; after kMaxSequence numbering wraps to 1.
  explicit CommandQueue(std::size_t max_bytes = 1024, uint32_t first_sequence = 1);

  // Calls build(seq) with the next sequence number and queues the string it returns.
  // Throws std::invalid_argument if the command alone is longer than a datagram (the number
  // is then not consumed).
  void add(const std::function<std::string(uint32_t)>& build);

  // Queued commands packed greedily into datagrams of at most max_bytes, oldest first.
  std::vector<std::string> take_datagrams();

  bool empty() const { return pending_.empty(); }
  std::size_t pending() const { return pending_.size(); }
  uint32_t next_sequence() const { return next_seq_; }
  // Starts numbering at 1 again, as after the drone was told to reset (AT*REF with seq 1).
  void reset_sequence();

 private:
  std::size_t max_bytes_;
  uint32_t next_seq_ = 1;
  std::vector<std::string> pending_;
};

}  // namespace dronecine::hw
