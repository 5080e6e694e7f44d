// SPDX-License-Identifier: MIT
#pragma once
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace xcsrr {

// A queue of entries, oldest first, in a ring of slots that keep their buffers from use
// to use (a step allocates nothing once the ring is as large as it needs to be): the
// agent's action sets awaiting the rest of their credit window and its decisions awaiting
// counterfactual credit.
template <class T>
class Ring {
 public:
  // capacity empty slots (their buffers sized by the caller through slots()), no entry.
  void assign(int capacity, const T& slot = T{}) {
    slots_.assign(static_cast<std::size_t>(capacity), slot);
    head_ = len_ = 0;
  }
  std::vector<T>& slots() { return slots_; }
  int capacity() const { return static_cast<int>(slots_.size()); }
  int size() const { return len_; }
  // Entry i, 0 the oldest.
  T& operator[](int i) { return slots_[(head_ + i) % slots_.size()]; }
  const T& operator[](int i) const { return slots_[(head_ + i) % slots_.size()]; }
  // ... with std::out_of_range(what) unless 0 <= i < size().
  const T& at(int i, const char* what) const {
    if (i < 0 || i >= len_) throw std::out_of_range(what);
    return (*this)[i];
  }
  // The slot after the newest entry becomes the newest entry (its old contents kept for
  // the caller to overwrite); a full ring first grows by a slot, its entries in order.
  T& push_back() {
    if (len_ == capacity()) {
      std::rotate(slots_.begin(), slots_.begin() + head_, slots_.end());
      head_ = 0;
      slots_.emplace_back();
    }
    return (*this)[len_++];
  }
  // The oldest entry leaves (its slot, and a reference to it, stay valid until the next
  // push_back).
  void pop_front() {
    head_ = (head_ + 1) % capacity();
    --len_;
  }
  void clear() { head_ = len_ = 0; }

 private:
  std::vector<T> slots_;
  int head_ = 0, len_ = 0;
};

}  // namespace xcsrr
