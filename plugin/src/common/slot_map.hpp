#pragma once
// Generation-checked slots: the storage behind every id the C ABI hands out (obstacles,
// drones, targets). A removed slot is reused with a new generation, so a stale id is an
// error, never another object. Index 0 / generation 0 is "none".
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace dronecine::common {

struct SlotId {
  int32_t index = 0;  // 1-based
  uint32_t generation = 0;
  bool operator==(const SlotId&) const = default;
};

template <typename T>
class SlotMap {
 public:
  explicit SlotMap(std::string kind) : kind_(std::move(kind)) {}

  SlotId add(T value) {
    int32_t index;
    if (!free_.empty()) {
      index = free_.back();
      free_.pop_back();
    } else {
      slots_.push_back({});
      index = static_cast<int32_t>(slots_.size());
    }
    Slot& s = slots_[index - 1];
    s.value = std::move(value);
    s.alive = true;
    ++s.generation;
    ++live_;
    return {index, s.generation};
  }

  void remove(SlotId id) {
    Slot& s = slot(id);
    s.alive = false;
    s.value = T{};
    free_.push_back(id.index);
    --live_;
  }

  T& get(SlotId id) { return slot(id).value; }
  const T& get(SlotId id) const { return const_cast<SlotMap*>(this)->slot(id).value; }
  bool contains(SlotId id) const {
    return id.index > 0 && id.index <= static_cast<int32_t>(slots_.size()) && slots_[id.index - 1].alive &&
           slots_[id.index - 1].generation == id.generation;
  }
  // Live value by index (as returned by queries); no generation check.
  const T& at_index(int32_t index) const { return slots_.at(index - 1).value; }
  SlotId id_at_index(int32_t index) const { return {index, slots_.at(index - 1).generation}; }
  int32_t count() const { return live_; }

  // f(SlotId, T&) over live slots in index order (deterministic).
  template <typename F>
  void for_each(F&& f) {
    for (size_t i = 0; i < slots_.size(); ++i)
      if (slots_[i].alive) f(SlotId{static_cast<int32_t>(i + 1), slots_[i].generation}, slots_[i].value);
  }
  template <typename F>
  void for_each(F&& f) const {
    for (size_t i = 0; i < slots_.size(); ++i)
      if (slots_[i].alive) f(SlotId{static_cast<int32_t>(i + 1), slots_[i].generation}, slots_[i].value);
  }

 private:
  struct Slot {
    T value{};
    uint32_t generation = 0;
    bool alive = false;
  };
  Slot& slot(SlotId id) {
    if (id.index <= 0 || id.index > static_cast<int32_t>(slots_.size()))
      fail(Status::UnknownId, kind_, " id {index ", id.index, ", generation ", id.generation, "} was never issued");
    Slot& s = slots_[id.index - 1];
    if (!s.alive || s.generation != id.generation)
      fail(Status::UnknownId, kind_, " id {index ", id.index, ", generation ", id.generation,
           "} is stale (removed; current generation ", s.generation, ")");
    return s;
  }
  std::string kind_;
  std::vector<Slot> slots_;
  std::vector<int32_t> free_;
  int32_t live_ = 0;
};

}  // namespace dronecine::common
