// SPDX-License-Identifier: MIT
#include "cluster/merge_heap.hpp"

#include <algorithm>

#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

bool MergeHeap::after(const MergeEntry& x, const MergeEntry& y) {
  return key_less(y.d, y.s1, y.s2, x.d, x.s1, x.s2);
}

void MergeHeap::start(int n) {
  heap_.clear();
  heap_.reserve(static_cast<std::size_t>(4 * n + 16));
}

void MergeHeap::push(const MergeEntry& e, int n, const std::vector<std::uint8_t>& alive,
                     const std::vector<std::uint32_t>& stamp) {
  if (heap_.size() >= static_cast<std::size_t>(4 * n + 16)) {
    std::size_t keep = 0;
    for (const MergeEntry& x : heap_)
      if (alive[x.c] && x.stamp == stamp[x.c]) heap_[keep++] = x;
    heap_.resize(keep);
    std::make_heap(heap_.begin(), heap_.end(), after);
  }
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), after);
}

MergeEntry MergeHeap::pop() {
  std::pop_heap(heap_.begin(), heap_.end(), after);
  const MergeEntry e = heap_.back();
  heap_.pop_back();
  return e;
}

}  // namespace xcsrr::cluster_detail
