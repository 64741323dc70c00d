#include "dronecine_hw/command_queue.hpp"

#include <stdexcept>

#include "dronecine_hw/at_commands.hpp"

namespace dronecine::hw {

CommandQueue::CommandQueue(std::size_t max_bytes, uint32_t first_sequence) : max_bytes_(max_bytes), next_seq_(first_sequence) {
  if (first_sequence == 0 || first_sequence > static_cast<uint32_t>(at::kMaxSequence))
    throw std::invalid_argument("CommandQueue: first_sequence must be in [1, " + std::to_string(at::kMaxSequence) +
                                "], got " + std::to_string(first_sequence));
  if (max_bytes_ < 16) throw std::invalid_argument("CommandQueue: max_bytes must be >= 16, got " + std::to_string(max_bytes));
}

void CommandQueue::add(const std::function<std::string(uint32_t)>& build) {
  std::string cmd = build(next_seq_);
  if (cmd.size() > max_bytes_)
    throw std::invalid_argument("CommandQueue: command of " + std::to_string(cmd.size()) +
                                " bytes does not fit a datagram of " + std::to_string(max_bytes_) + " bytes: " +
                                cmd.substr(0, 40) + "...");
  // A 1 resets the drone's count (guide 6.2), so wrapping there keeps every number in the
  // drone's signed 32-bit range and every command accepted.
  next_seq_ = next_seq_ >= static_cast<uint32_t>(at::kMaxSequence) ? 1 : next_seq_ + 1;
  pending_.push_back(std::move(cmd));
}

std::vector<std::string> CommandQueue::take_datagrams() {
  std::vector<std::string> out;
  for (auto& cmd : pending_) {
    if (out.empty() || out.back().size() + cmd.size() > max_bytes_) out.emplace_back();
    out.back() += cmd;
  }
  pending_.clear();
  return out;
}

void CommandQueue::reset_sequence() {
  pending_.clear();
  next_seq_ = 1;
}

}  // namespace dronecine::hw
