// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <vector>

#include "xcsrr/params.hpp"

namespace xcsrr {

// The population [P]: a fixed set of slots holding macro-classifiers as a structure of
// arrays (conditions by input, [i * cap + slot]; actions by slot, [slot * na + k]), a
// stack of free slots and an index of the alive slots by their genes. Capacity is fixed
// at allocation, so nothing here allocates afterwards. The stages of the agent (matching,
// covering, update, GA, deletion) read and write these arrays directly, as a simulator's
// stages share one state.
class Population {
 public:
  // Slots for a population bound of N micro-classifiers: N, plus the two GA children
  // staged before deletion brings the population back within N.
  static int capacity_for(int N) { return N + 2; }

  void allocate(int capacity, int n_inputs, int n_actions, Condition condition);
  void clear();  // every slot free, the index empty

  int alloc_slot();  // throws std::logic_error when every slot is taken
  void free_slot(int slot);
  // Genes of a slot and the interval they encode (the condition's reading).
  void set_genes(int slot, const double* g1, const double* g2);
  // The interval [lo, hi] that the two genes of one input encode.
  void decode(double a, double b, double& lo, double& hi) const;
  void remove_micro(int slot);  // one micro-classifier less; frees the slot at 0
  bool valid(int slot, std::uint32_t generation) const {
    return alive[slot] && gen[slot] == generation;
  }
  // Keeps the members of set whose slot still holds the same classifier.
  void filter_valid(std::vector<int>& set, const std::vector<std::uint32_t>& generations) const;
  // Whether slot g's condition contains slot s's, strictly somewhere.
  bool more_general(int g, int s) const;

  // Index of alive slots by their genes (condition and action), for the identity test of
  // GA children: hash chains threaded through the slots, no allocation.
  void index_add(int slot);
  void index_remove(int slot);
  void rebuild_index();  // from the alive flags (also recomputes hw)
  // The lowest alive slot other than s with the genes of s, or -1.
  int find_identical(int s) const;

  int cap = 0, d = 0, na = 0;
  Condition condition = Condition::LowerUpper;
  std::vector<double> g1, g2, lo, hi, act;
  std::vector<double> W;     // action slopes by slot ([(slot * na + k) * d + i])
  std::vector<double> V;     // prediction slopes by slot ([slot * d + i])
  std::vector<double> Q;     // offsets of the linear predictions by slot
  std::vector<double> best;  // best-action map: share of steps in a best cluster of [M]
  // Recursive least squares (supervised trials, fit_update = rls): each slot's gain
  // matrix over the regressors (1, z), (d + 1)^2 values at [slot * (d + 1)^2]; empty
  // unless allocate_gains() was called.
  std::vector<double> gain;
  void allocate_gains() { gain.assign(static_cast<std::size_t>(cap) * (d + 1) * (d + 1), 0.0); }
  // Local credit (action_credit = local): each slot's model of the payoff around its set's
  // mean action, the offset and na gradient components (each d + 1 linear coefficients), a
  // curvature and the mean squared residuals of the model and of its offset, at
  // [slot * ((na + 1) (d + 1) + 3)]; empty otherwise.
  std::vector<double> pgrad;
  // Self-adaptive mutation (m_adapt > 0): each slot's own condition mutation step, a
  // fraction of each input range; empty otherwise.
  std::vector<double> mstep;
  std::vector<double> pred, err, fit, exp, ts, as;
  std::vector<int> num;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint32_t> gen;  // slot generations: bumped when a slot is freed
  std::vector<int> free;           // stack of free slots
  int alive_count = 0, micro = 0;
  int hw = 0;  // slots >= hw have never been used since clear(): scans stop there

 private:
  std::uint64_t gene_hash(int slot) const;
  bool same_genes(int a, int b) const;
  std::vector<int> hhead_, hnext_, hprev_;  // gene index: buckets, chains
  std::vector<std::uint64_t> hval_;         // gene hash by slot
};

}  // namespace xcsrr
