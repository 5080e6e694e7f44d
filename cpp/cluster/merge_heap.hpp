// SPDX-License-Identifier: MIT
// Internal: min-heap of candidate merges keyed (distance, s1, s2), with lazy deletion.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace xcsrr::cluster_detail {

// One candidate merge: key (d, s1, s2); owner c holds it, stamp tells if it is current
// (the entry is stale once alive[c] is 0 or stamp[c] moved on).
struct MergeEntry {
  double d;
  int s1, s2;
  int c;
  std::uint32_t stamp;
};

class MergeHeap {
 public:
  void reserve(std::size_t n) { heap_.reserve(4 * n + 16); }
  // Empties the heap for a run on n clusters.
  void start(int n);
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  // Pushes e; at 4n + 16 entries, first compacts away the stale ones.
  void push(const MergeEntry& e, int n, const std::vector<std::uint8_t>& alive,
            const std::vector<std::uint32_t>& stamp);
  // Removes and returns the least key.
  MergeEntry pop();
  // Heap order: x after y when y's key is less (the least key on top).
  static bool after(const MergeEntry& x, const MergeEntry& y);

 private:
  std::vector<MergeEntry> heap_;
};

}  // namespace xcsrr::cluster_detail
