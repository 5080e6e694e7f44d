# SPDX-License-Identifier: MIT
"""Mutation testing by hand-picked mutations: each one replaces a piece of source text (that
must occur exactly once), rebuilds, runs the tests and restores the file (always, even on
Ctrl-C). A mutation is caught when the tests fail; one that survives points at a missing
test. Prints a table: mutation, caught or survived, seconds.

    python tools/mutate.py --build /tmp/bld [--only NAME ...] [--test "CMD"] [--list]

The build directory is configured once with the extension and the C++ tests:
``cmake -S . -B /tmp/bld -G Ninja -DCMAKE_BUILD_TYPE=Release -DXCSRR_PYTHON=ON
-DXCSRR_TESTS=ON -DPython_EXECUTABLE=$(which python) -Dnanobind_DIR=$(python -m nanobind
--cmake_dir)``.

The default test command runs the C++ unit tests (ctest in the build directory) and then a
fast subset of the Python tests (stopping at the first failure), with XCSRR_CORE_DIR set
to the build directory. Exit status 1 when any mutation survives."""
import argparse
import os
import pathlib
import shlex
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]

# (name, file, old text, new text)
MUTATIONS = [
    ("supervised: covering ignores the target", "cpp/xcsrr/match.cpp",
     "for (int k = 0; k < na_; ++k) a[k] = fit_target_[k];", ""),
    ("supervised: the RLS gain matrix never shrinks", "cpp/xcsrr/supervised.cpp",
     "for (int j = 0; j < n; ++j) P[i * n + j] -= kg[i] * Pz[j];", ""),
    ("supervised: no action at x before the update", "cpp/xcsrr/supervised.cpp",
     "    rule_action(s, x, out, false);\n    if (evaluate) {",
     "    if (evaluate) {"),
    ("supervised: a held-out row trains too", "cpp/xcsrr/supervised.cpp",
     "train = role != FitRole::Evaluate;", "train = true;"),
    ("supervised: a training row of a split measures too", "cpp/xcsrr/supervised.cpp",
     "const bool evaluate = role != FitRole::Train,", "const bool evaluate = true,"),
    ("supervised: the estimate weighted by numerosity", "cpp/xcsrr/supervised.cpp",
     "o[k] = wf > 0.0 ? o[k] / wf : eq2_num_[k] / wn;", "o[k] = eq2_num_[k] / wn;"),
    ("deletion: no fitness factor in the vote", "cpp/xcsrr/deletion.cpp",
     "if (fm < low) v *= fbar / std::max(fm, 1e-300);", ""),
    ("ga: offspring fitness 0.1 F -> F", "cpp/xcsrr/ga.cpp",
     "0.1 * o.fit[c]", "o.fit[c]"),
    ("ga: no prediction averaging in crossover", "cpp/xcsrr/ga.cpp",
     "  o.pred[0] = o.pred[1] = 0.5 * (pop_.pred[p1] + pop_.pred[p2]);\n", ""),
    ("ga: GA subsumption without the accuracy/experience check", "cpp/xcsrr/ga.cpp",
     "if (could_subsume(q) && pop_.more_general(q, s) && same_action(q, s)) {",
     "if (pop_.more_general(q, s) && same_action(q, s)) {"),
    ("ga: action-set subsumption without the generality check", "cpp/xcsrr/ga.cpp",
     "if (s != best && pop_.more_general(best, s)) {", "if (s != best) {"),
    ("update: epsilon_0 in payoff units whatever epsilon_units", "cpp/xcsrr/update.cpp",
     "if (p_.epsilon_units == EpsilonUnits::Range && range > 0.0) return p_.epsilon_0 * range;",
     ""),
    ("update: the payoff range never widens downward", "cpp/xcsrr/agent.hpp",
     "if (!payoff_seen_ || P < payoff_lo_) payoff_lo_ = P;",
     "if (!payoff_seen_) payoff_lo_ = P;"),
    ("ga: subsumption's accuracy in payoff units", "cpp/xcsrr/ga.cpp",
     "pop_.err[s] < epsilon_threshold();", "pop_.err[s] < p_.epsilon_0;"),
    ("deletion: no best-action factor in the vote", "cpp/xcsrr/deletion.cpp",
     "if (bad > 0.0) v *= 1.0 + bad * (1.0 - best);", ""),
    ("agent: best-action shares ignore the margin", "cpp/xcsrr/agent.cpp",
     "b += p_.best_action_rate * ((pa_[labels_[j]] >= floor ? 1.0 : 0.0) - b);",
     "b += p_.best_action_rate * ((pa_[labels_[j]] >= mx ? 1.0 : 0.0) - b);"),
    ("action_set: linear actions clustered at x whatever cluster_by", "cpp/xcsrr/action_set.cpp",
     "const bool by_offset = p_.cluster_by == ClusterBy::Offset;", "const bool by_offset = false;"),
    ("update: the action update reads the clipped linear action", "cpp/xcsrr/update.cpp",
     "rule_action(s, x.data(), out, false);", "rule_action(s, x.data(), out);"),
    ("sim: the rig's disturbance estimate without the carriage's inertia", "cpp/sim/ballscrew.cpp",
     "out[0] = force_[0] + p_.carriage_mass * acc_;", "out[0] = force_[0];"),
    ("update: no fitness sharing by numerosity", "cpp/xcsrr/update.cpp",
     "return paper ? accuracy_at(s, e0) : accuracy_at(s, e0) * pop_.num[s];",
     "return accuracy_at(s, e0);"),
    ("update: no MAM rate", "cpp/xcsrr/update.cpp",
     "const double lr = pop_.exp[s] < 1.0 / p_.beta ? 1.0 / pop_.exp[s] : p_.beta;",
     "const double lr = p_.beta;"),
    ("action_set: the prediction array reads the average payoff", "cpp/xcsrr/action_set.cpp",
     "    if (clamp) p = std::min(phi, std::max(plo, p));",
     "    p = pop_.pred[s];\n    if (clamp) p = std::min(phi, std::max(plo, p));"),
    ("update: the first payoff through NLMS", "cpp/xcsrr/update.cpp",
     "if (lin && pop_.exp[s] <= 1.0) {", "if (lin && pop_.exp[s] < 0.0) {"),
    ("update: the error of the linear model in every mode", "cpp/xcsrr/update.cpp",
     "p_.prediction_model == PredictionModel::Xcsf ? rule_prediction(s, x.data()) : pop_.pred[s];",
     "rule_prediction(s, x.data());"),
    ("ga: children without the parent's prediction slopes", "cpp/xcsrr/ga.cpp",
     "  std::copy_n(w + na_ * d_, d_, pop_.V.begin() + static_cast<std::size_t>(s) * d_);\n",
     ""),
    ("match: open interval", "cpp/xcsrr/match.cpp",
     "_mm_and_pd(_mm_cmple_pd(_mm_loadu_pd(lo + s), xv[0]),\n"
     "                            _mm_cmple_pd(xv[0], _mm_loadu_pd(hi + s)));",
     "_mm_and_pd(_mm_cmplt_pd(_mm_loadu_pd(lo + s), xv[0]),\n"
     "                            _mm_cmplt_pd(xv[0], _mm_loadu_pd(hi + s)));"),
    ("action_set: Eq. 2's weights swapped", "cpp/xcsrr/agent.hpp",
     "const double n = pop_.num[s], f = by_fitness ? pop_.fit[s] : n;",
     "const double n = pop_.fit[s], f = by_fitness ? pop_.num[s] : n;"),
    ("experiment: the 65% verdict inverted", "python/xcsrr/experiment/aggregate.py",
     'bool(x["mean"] >= PAPER_REDUCTION)', 'bool(x["mean"] < PAPER_REDUCTION)'),
    ("cluster: tie rule on the higher index", "cpp/cluster/kernels.hpp",
     "  if (a1 != a2) return a1 < a2;\n", "  if (a1 != a2) return a1 > a2;\n"),
    ("cluster: median merges off the midpoint", "cpp/cluster/generic_grid.cpp",
     "merge_center(C(a), C(b), dim, median ? 0.5 : size[b] / (size[a] + size[b]));",
     "merge_center(C(a), C(b), dim, median ? 0.4 : size[b] / (size[a] + size[b]));"),
    ("cluster: centroid weights ignored", "cpp/cluster/dense.cpp",
     "merge_center(C(a), C(b), dim, median ? 0.5 : size[b] / (size[a] + size[b]));",
     "merge_center(C(a), C(b), dim, 0.5);"),
    ("cluster: cut at < t instead of <= t", "cpp/cluster/sorted_1d.cpp",
     "if (!(d <= t)) return;", "if (!(d < t)) return;"),
    ("cluster: grid cells of side t / 2", "cpp/cluster/grid.cpp",
     "h_ = std::max({t, span / 1048576.0", "h_ = std::max({0.5 * t, span / 1048576.0"),
    ("cluster: overflowed distances within a finite t", "cpp/cluster/kernels.hpp",
     "    if (!(lo >= std::numeric_limits<double>::min() && hi < kInf)) {",
     "    if (!(lo >= std::numeric_limits<double>::min())) {"),
    ("cluster: duplicates not summed into weights", "cpp/cluster/duplicates.cpp",
     "uweights_[uid_[i]] += weights ? weights[i] : 1.0;",
     "uweights_[uid_[i]] = weights ? weights[i] : 1.0;"),
    ("cluster: adaptive threshold without the sample-size factor", "cpp/cluster/threshold.cpp",
     "const double t = k * sigma * std::pow(wsum, -1.0 / (dim + 4));",
     "const double t = k * sigma;"),
    ("credit window: each set credited after one reward", "cpp/xcsrr/agent.cpp",
     "(done || (p_.gamma == 0.0 && pending_.window[0].count >= window_))",
     "(done || (p_.gamma == 0.0 && pending_.window[0].count >= 1))"),
    ("q_window: not read", "cpp/xcsrr/agent.cpp",
     "(p_.gamma != 0.0 ? p_.q_window : 1)", "1"),
    ("q_window: read where gamma is 0 too", "cpp/xcsrr/agent.cpp",
     "(p_.gamma != 0.0 ? p_.q_window : 1)", "p_.q_window"),
    ("q_window: its windows cut at exploration", "cpp/xcsrr/agent.cpp",
     "  window_cut_ = p_.credit_window > 1;\n", "  window_cut_ = true;\n"),
    ("credit window: done does not flush", "cpp/xcsrr/agent.cpp",
     "(done || (p_.gamma == 0.0 && pending_.window[0].count >= window_))",
     "((p_.gamma == 0.0 && pending_.window[0].count >= window_))"),
    ("n-step Q credit: the rewards undiscounted", "cpp/xcsrr/agent.cpp",
     "e.sum += p_.gamma == 0.0 ? r : std::pow(p_.gamma, e.count) * r;", "e.sum += r;"),
    ("n-step Q credit: the bootstrap discounted once, not gamma^W", "cpp/xcsrr/agent.cpp",
     "payoff += std::pow(p_.gamma, e.count) * *value -", "payoff += p_.gamma * *value -"),
    ("n-step Q credit: a non-greedy decision does not cut", "cpp/xcsrr/agent.cpp",
     "(cut || pending_.window[0].count >= window_)",
     "(pending_.window[0].count >= window_)"),
    ("n-step Q credit: a truncation does not bootstrap", "cpp/xcsrr/agent.cpp",
     "if (pending_.window.capacity() > 0 && p_.gamma == 0.0) return reward(r, true);",
     "if (pending_.window.capacity() > 0) return reward(r, true);"),
    ("loop: the estimate input is the last step's, not the decision's mean",
     "cpp/loop/loop.cpp", "for (int j = 0; j < na_; ++j) est_[j] = est_sum_[j] / held_;", ";"),
    ("controller: the action box half the cancelling range",
     "python/xcsrr/plants/torso.py",
     "ends = [cancel_command(plant.params, j, f) for f in (lo, hi)]",
     "ends = [0.5 * cancel_command(plant.params, j, f) for f in (lo, hi)]"),
    ("loop: the axes' payoff of one axis counted twice", "python/xcsrr/loop.py",
     "total += np.asarray(m.payoff(np.ascontiguousarray(c[:, k:k + 1]), e[k:k + 1]),",
     "total += np.asarray(m.payoff(np.ascontiguousarray(c[:, :1]), e[:1]),"),
    ("controller: both motors' axes on the first axis's channels",
     "python/xcsrr/controllers/classifier.py",
     'o["load"] = 3 * k + int(options["load"])', 'o["load"] = int(options["load"])'),
    ("loop: an interrupted counterfactual run keeps its decisions", "cpp/loop/credit.cpp",
     "  agent.counterfactual_cancel();\n", ""),
    ("nn: the step does not decay", "python/xcsrr/controllers/nn.py",
     "lr /= 1.0 + self.t_adam / float(o[\"lr_decay\"])", "pass"),
    ("sim: the force drive ignores the step's implicit gain", "cpp/sim/ballscrew.cpp",
     "out[0] = clampd((f / implicit_gain() + coulomb", "out[0] = clampd((f + coulomb"),
    ("sim: the force drive does not break away from rest", "cpp/sim/ballscrew.cpp",
     "clampd(s + (1.0 - std::fabs(s)) * force[0] / p_.drive_breakaway, -1.0, 1.0);",
     "clampd(s, -1.0, 1.0);"),
    ("loop: drive='force' hands the force to the plant as its action", "cpp/loop/loop.cpp",
     "      plant_.force_drive(cmd_, applied_.data());\n",
     "      applied_.assign(cmd_, cmd_ + na_);\n"),
    ("update: the error learnt on the noisy steps too", "cpp/xcsrr/update.cpp",
     "const bool learn_error = !(noisy && p_.noise_share < 1.0);",
     "const bool learn_error = true;"),
    ("agent: noise on every explore step whatever noise_share", "cpp/xcsrr/agent.cpp",
     "if (noisy && p_.noise_share < 1.0) noisy =", "if (false) noisy ="),
    ("ga: re-centring leaves the action offsets", "cpp/xcsrr/ga.cpp",
     "g[gk] = std::min(Ub, std::max(Lb, g[gk] + shift(w + k * d_, cen[src])));",
     "g[gk] = std::min(Ub, std::max(Lb, g[gk]));"),
    ("ga: the first near rule absorbs, not the nearest", "cpp/xcsrr/ga.cpp",
     "(best < 0 || d < best_d)", "best < 0"),
    ("ga: the absorb radius in the input range, not the rule's width", "cpp/xcsrr/ga.cpp",
     "const double w = std::max(hq - lq, 1e-6 * (in_b_(i, 1) - in_b_(i, 0)));",
     "const double w = in_b_(i, 1) - in_b_(i, 0);"),
    ("ga: a near rule of another action absorbs", "cpp/xcsrr/ga.cpp",
     "if (p_.action_levels >= 2 ? scaled_action_distance(q, s) > 0.0 : !same_action(q, s))",
     "if (false)"),
    ("ga: near children never absorbed", "cpp/xcsrr/ga.cpp",
     "if (near >= 0) return absorb(near);", "(void)near;"),
    ("action set: the support margin ignores fitness", "cpp/xcsrr/action_set.cpp",
     "choice_[c] >= floor && pa_fsum_[c] > pa_fsum_[chosen]", "false"),
    ("action set: the support margin in payoff units, not the error threshold's",
     "cpp/xcsrr/action_set.cpp", "choice_[best] - p_.support_margin * epsilon_threshold()",
     "choice_[best] - p_.support_margin"),
    ("action set: no pessimism", "cpp/xcsrr/action_set.cpp",
     "choice[c] += (p - k * err[s]) * f;", "choice[c] += p * f;"),
    ("action set: max PA reads the pessimistic choice", "cpp/xcsrr/agent.cpp",
     "const double mx = *std::max_element(pa_.begin(), pa_.begin() + nclusters_);",
     "const double mx = *std::max_element(choice_.begin(), choice_.begin() + nclusters_);"),
    ("action set: predictions clipped from above only", "cpp/xcsrr/action_set.cpp",
     "std::min(phi, std::max(plo, p))", "std::min(phi, p)"),
    ("ga: GA subsumption searches the current step's set", "cpp/xcsrr/ga.cpp",
     "    for (int q : set) {\n      if (q == s || !pop_.alive[q]) continue;\n      if (could",
     "    for (int q : A_) {\n      if (q == s || !pop_.alive[q]) continue;\n      if (could"),
    ("sim: the torso's hindsight moment adds the disturbance's the wrong way",
     "cpp/sim/torso.cpp", "* stroke - h * disturbance[k];", "* stroke + h * disturbance[k];"),
    ("sim: the torso's hindsight command unclipped", "cpp/sim/torso.cpp",
     "clampd(command[k], -1.0, 1.0) * stroke", "command[k] * stroke"),
    ("sim: the rig's hindsight force without the rotor's reflected mass",
     "cpp/sim/ballscrew.cpp", "mc * command[0] / (mc + reflected_mass())", "command[0]"),
    ("loop: the hindsight reward credited as the measured one", "cpp/loop/loop.cpp",
     "      racc_ += rh_;\n", "      racc_ += r_;\n"),
    ("update: epsilon_niche's threshold ignores the set's lowest error", "cpp/xcsrr/update.cpp",
     "std::min(e0, p_.epsilon_niche * emin)", "e0"),
    ("update: local credit leaves the curvature out of a rule's own payoff",
     "cpp/xcsrr/update.cpp", "own_pay_[j] = payoff + trust * (shift - g[w - 3] * (jj - vv));",
     "own_pay_[j] = payoff + trust * shift;"),
    ("local credit: the model's shift always trusted",
     "cpp/xcsrr/update.cpp",
     "const double trust = g[w - 1] > 0.0 ? std::max(0.0, 1.0 - g[w - 2] / g[w - 1]) : 0.0;",
     "const double trust = 1.0;"),
    ("local credit: local_first ignored (the model's first residual the payoff's level)",
     "cpp/xcsrr/update.cpp", "if (p_.local_first && pop_.exp[s] <= 0.0) {", "if (false) {"),
    ("update: epsilon_niche_trust's gate left open", "cpp/xcsrr/update.cpp",
     "      !trust_at_least(set, p_.epsilon_niche_trust))", "      false)"),
    ("update: epsilon_niche_trust's gate always closed", "cpp/xcsrr/update.cpp",
     "      !trust_at_least(set, p_.epsilon_niche_trust))", "      true)"),
    ("action_set: cluster_merge joins clusters that are not neighbours",
     "cpp/xcsrr/action_set.cpp",
     "if (c != a && c != b && dist2(a, c) + dist2(b, c) < dab) adjacent = false;", ""),
    ("action_set: cluster_merge's inaccurate rules vouch", "cpp/xcsrr/action_set.cpp",
     "if (pop_.exp[s] > p_.theta_sub && pop_.err[s] < e0) {", "if (pop_.exp[s] > p_.theta_sub) {"),
    ("action_set: cluster_merge chains along a slope", "cpp/xcsrr/action_set.cpp",
     "    if (!(h - l <= tol)) continue;\n", ""),
    ("action_set: cluster_merge joins discrete action levels", "cpp/xcsrr/action_set.cpp",
     "  if (K < 2 || p_.action_levels >= 2) return;", "  if (K < 2) return;"),
    ("agent: a truncated episode bootstraps on the clusters before cluster_merge",
     "cpp/xcsrr/agent.cpp", "    if (p_.cluster_merge > 0.0) merge_clusters(false);\n", ""),
    ("ga: absorb_accurate lets an inaccurate rule absorb", "cpp/xcsrr/ga.cpp",
     "if (p_.absorb_accurate && !could_subsume(q)) continue;", ""),
    ("ga: m_decades' step drawn uniformly", "cpp/xcsrr/ga.cpp",
     "m * std::pow(10.0, -p_.m_decades * rng_.uniform())", "m * rng_.uniform()"),
    ("ga: m_adapt's children mutate by m, not their own step", "cpp/xcsrr/ga.cpp",
     "  mutate_genes(ga_.genes1.data(), o.step[0]);\n  mutate_genes(ga_.genes2.data(), o.step[1]);",
     "  mutate_genes(ga_.genes1.data(), p_.m);\n  mutate_genes(ga_.genes2.data(), p_.m);"),
    ("ga: m_adapt's step not inherited (drawn from m)", "cpp/xcsrr/ga.cpp",
     "adapt_step(pop_.mstep[o.parent[c]])", "adapt_step(p_.m)"),
    ("ga: m_adapt_absorb's radius not shrunk", "cpp/xcsrr/ga.cpp",
     "p_.absorb_radius * std::min(1.0, step / p_.m)", "p_.absorb_radius"),
    ("update: beta_action_min's rate ignores the rule's experience", "cpp/xcsrr/update.cpp",
     "std::min(p_.beta_action, 1.0 / pop_.exp[s])", "p_.beta_action"),
    ("action set: test_experience ignored", "cpp/xcsrr/action_set.cpp",
     "if (!(kexp > 1.0)) return f;", "return f;"),
    ("action set: test_experience discounts the learning decisions too",
     "cpp/xcsrr/action_set.cpp", "const double kexp = test ? p_.test_experience : 0.0;",
     "const double kexp = p_.test_experience;"),
    ("action set: clip_test ignored", "cpp/xcsrr/action_set.cpp",
     "(p_.clip_prediction || (test && p_.clip_test))", "p_.clip_prediction"),
    ("agent: clip_test clips the learning decisions too", "cpp/xcsrr/agent.cpp",
     "build_prediction_array(!learn);", "build_prediction_array(true);"),
    ("action set: support_prior ignored", "cpp/xcsrr/action_set.cpp",
     "choice_[c] = (choice_[c] + f0 * m0) / (pa_fsum_[c] + f0);", "choice_[c] /= pa_fsum_[c];"),
    ("action set: explore_thin ignored (uniform random clusters)", "cpp/xcsrr/action_set.cpp",
     "if (!(p_.explore_thin > 0.0)) return", "if (true) return"),
    ("action set: test_experience_optimism ignored (the plain discount)",
     "cpp/xcsrr/action_set.cpp", "if (opt && phi > plo)", "if (false)"),
    ("action set: explore_ipw reads explore_thin's draw as uniform", "cpp/xcsrr/action_set.cpp",
     "p_.explore_thin > 0.0 ? p_.epsilon * thin_share(c) : p_.epsilon / nclusters_",
     "p_.epsilon / nclusters_"),
    ("update: explore_ipw's weight ignored by the error", "cpp/xcsrr/update.cpp",
     "pop_.err[s] += lr * weight * (dev - pop_.err[s]);",
     "pop_.err[s] += lr * (dev - pop_.err[s]);"),
    ("action set: test_support_prior ignored", "cpp/xcsrr/action_set.cpp",
     "test ? p_.support_prior + p_.test_support_prior : p_.support_prior",
     "p_.support_prior"),
    ("action set: test_support_prior read by the learning decisions too",
     "cpp/xcsrr/action_set.cpp",
     "test ? p_.support_prior + p_.test_support_prior : p_.support_prior",
     "p_.support_prior + p_.test_support_prior"),
    ("cluster: the 1-D chain merges its top pair without the local-minimum check",
     "cpp/cluster/sorted_1d.cpp",
     "      if (!(top < right || (top == right && tie_less(st[sh - 2], st[sh - 1], st[sh - 1], "
     "c)))) {",
     "      if (false) {"),
    ("cluster: the 1-D chain's barrier keeps the stack", "cpp/cluster/sorted_1d.cpp",
     "        st[0] = st[sh - 1];\n", "        break;\n"),
    ("agent: explore_ipw's multi-step credit reads the current set's weight",
     "cpp/xcsrr/agent.cpp", "credit_weight_ = pending_.prev_weight;",
     "credit_weight_ = pending_.cur_weight;"),
    ("agent: explore_ipw's n-step credit weighs nothing", "cpp/xcsrr/agent.cpp",
     "e.weight = pending_.cur_weight;", "e.weight = 1.0;"),
    ("agent: advantage's action gap always 0", "cpp/xcsrr/agent.cpp",
     "pending_.cur_gap = mx - pa_[chosen_];", "pending_.cur_gap = 0.0;"),
    ("agent: advantage's multi-step credit reads the current set's gap", "cpp/xcsrr/agent.cpp",
     "p_.advantage * pending_.prev_gap", "p_.advantage * pending_.cur_gap"),
    ("agent: advantage's n-step credit takes no gap", "cpp/xcsrr/agent.cpp",
     " - p_.advantage * e.gap;", ";"),
    ("agent: advantage on final payoffs too", "cpp/xcsrr/agent.cpp",
     "    credit(pending_.cur_noisy, pending_.cur, r, pending_.cur_applied, pending_.cur_x,",
     "    credit(pending_.cur_noisy, pending_.cur, r - p_.advantage * pending_.cur_gap,"
     " pending_.cur_applied, pending_.cur_x,"),
    ("agent: advantage's windows add no gap of the decisions they run on through",
     "cpp/xcsrr/agent.cpp",
     "e.sum += std::pow(p_.gamma, e.count) * (1.0 - p_.advantage) * pending_.cur_gap;", ""),
    ("serialize: a window's reward sum bound without the gaps", "cpp/xcsrr/serialize.cpp",
     "a.p_.advantage > 0.0 ? 2.0 * kMaxPrediction : 0.0", "0.0"),
    ("serialize: advantage's pending gaps not restored", "cpp/xcsrr/serialize.cpp",
     "      a.pending_.cur_gap = gap();\n", "      gap();\n"),
    ("agent: noise_steps greedy puts noise on the random draws too", "cpp/xcsrr/agent.cpp",
     "  if (noisy && p_.noise_steps == NoiseSteps::Greedy) noisy = c == greedy_cluster();\n",
     ""),
    ("action set: support_target mean shrinks toward the lowest payoff",
     "cpp/xcsrr/action_set.cpp", "    m0 = csum / fsum;\n", ""),
    ("agent: mate_binary's gate ignored (mates on any payoff)", "cpp/xcsrr/agent.hpp",
     "(!p_.mate_binary || !payoff_seen_ || payoff_two_)", "true"),
    ("agent: a third payoff value keeps the payoff binary", "cpp/xcsrr/agent.hpp",
     "      payoff_two_ = false;\n", "      {}\n"),
    ("serialize: the binary-payoff flag not restored", "cpp/xcsrr/serialize.cpp",
     "    a.payoff_two_ = (seen & 3) == 2;\n", ""),
    ("serialize: the bootstrap flag not restored", "cpp/xcsrr/serialize.cpp",
     "    a.bootstrap_seen_ = (seen & 4) != 0;\n", ""),
    ("cluster: the sweep's sure pairs without the test of every candidate",
     "cpp/cluster/components.cpp", "    if (!unsure) {", "    if (true) {"),
    ("cluster: a group within the diameter without its pairs' test",
     "cpp/cluster/components.cpp", "  if (squared_distance(hi, lo, dim) <= lim) return true;",
     "  return true;"),
    ("loop: the hindsight reward of the lagged command, not the target", "cpp/loop/loop.cpp",
     "model_->payoff(a_.data(), 1, step_est_.data(), &rh_);",
     "model_->payoff(u_.data(), 1, step_est_.data(), &rh_);"),
    ("update: the counterfactual action update compares with the prediction",
     "cpp/xcsrr/update.cpp", "if (!(payoff > (baseline ? *baseline : pre_pred_[j]))) continue;",
     "if (!(payoff > pre_pred_[j])) continue;"),
    ("agent: counterfactual credit of the chosen cluster only", "cpp/xcsrr/agent.cpp",
     "    if (set.empty()) continue;\n    const double P = plain[c];",
     "    if (set.empty() || c != chosen_) continue;\n    const double P = plain[c];"),
    ("agent: counterfactual probes without noise", "cpp/xcsrr/agent.cpp",
     "p_.action_noise > 0.0\n              ? std::min", "false\n              ? std::min"),
    ("loop: the look-ahead weights flat", "cpp/loop/credit.cpp",
     "sum += (weights_[i] = std::pow(1.0 - 1.0 / ahead, i));", "sum += (weights_[i] = 1.0);"),
    ("credit: restore drops the open rows", "cpp/loop/credit.cpp",
     "  std::copy(rows.begin(), rows.end(), ring_.begin());\n  head_ = 0;\n"
     "  open_ = width_ > 0 ? static_cast<int>(rows.size() / width_) : 0;",
     "  head_ = 0;\n  open_ = 0;"),
    ("loop: counterfactual learning commands the plant with exploration", "cpp/loop/credit.cpp",
     "if (!learns_next()) return agent.act(x, false, false);",
     "if (!learns_next()) return agent.act(x, true, false);"),
    ("agent: the counterfactual GA in the last act's cluster", "cpp/xcsrr/agent.cpp",
     "  if (e.chosen >= 0 && e.chosen < K && !e.sets[e.chosen].empty()) {\n"
     "    std::vector<int>& set = e.sets[e.chosen];",
     "  if (chosen_ >= 0 && chosen_ < K && !e.sets[chosen_].empty()) {\n"
     "    std::vector<int>& set = e.sets[chosen_];"),
    ("agent: a zero-fitness cluster's counterfactual action at 0", "cpp/xcsrr/agent.hpp",
     "out[k] = wf > 0.0 ? out[k] / wf : wn > 0.0 ? num[k] / wn : num[k];",
     "out[k] = wf > 0.0 ? out[k] / wf : 0.0;"),
    ("loop: the counterfactual stride ignored", "cpp/loop/credit.hpp",
     "bool learns_next() const { return phase_ == 0; }",
     "bool learns_next() const { return true; }"),
    ("loop: a waiting decision credited with its clusters as they were", "cpp/loop/credit.cpp",
     "const int K = agent.refresh_counterfactual();", "const int K = agent.waiting_clusters(0);"),
    ("agent: the newest waiting decision credited first", "cpp/xcsrr/agent.cpp",
     "  Waiting& e = cf_.waiting[0];\n  if (!e.ready)",
     "  Waiting& e = cf_.waiting[cf_.waiting.size() - 1];\n  if (!e.ready)"),
    ("agent: a refreshed probe draws no noise", "cpp/xcsrr/agent.cpp",
     "a[k] + e.noise[c * na_ + k] * p_.action_noise", "a[k] + 0.0 * p_.action_noise"),
    ("controllers: xcsrr_table1 on the rig in the paper's formulation",
     "python/xcsrr/plants/ballscrew.py",
     '        "xcsrr_table1": Formulation(FORMULATION, TABLE1_PARAMS),\n', ""),
    ("cluster: 1-D duplicates keep one point's weight", "cpp/cluster/sorted_1d.cpp",
     "    size[p] += w ? w[i] : 1.0;", "    size[p] = w ? w[i] : 1.0;"),
    ("cluster: 1-D duplicate groups numbered in sorted order", "cpp/cluster/sorted_1d.cpp",
     "      slot[p] = rank[i];", "      slot[p] = p;"),
    ("agent: a decision left to the refresh credited unrefreshed", "cpp/xcsrr/agent.cpp",
     "  if (!e.ready)\n    throw", "  if (false)\n    throw"),
    ("population: more_general refuses only when both ends are outside",
     "cpp/xcsrr/population.cpp",
     "if (lg > ls || hg < hs) return false;", "if (lg > ls && hg < hs) return false;"),
    ("ga: the tournament picks the least fit", "cpp/xcsrr/ga.cpp",
     "if (in && pop_.fit[s] / pop_.num[s] > bf) {",
     "if (in && (best < 0 || pop_.fit[s] / pop_.num[s] < bf)) {"),
    ("serialize: the waiting decisions' inputs not saved", "cpp/xcsrr/serialize.cpp",
     "      for (double v : e.x) w.f64(v);\n      for (auto* v",
     "      for (double v : e.x) w.f64(0.0 * v);\n      for (auto* v"),
    ("update: a bootstrapped payoff judged against its set's own threshold",
     "cpp/xcsrr/update.cpp",
     "  if (credit_bootstrap_ && !p_.epsilon_niche_bootstrap) return e0;\n", ""),
    ("agent: the edge step never taken", "cpp/xcsrr/agent.cpp",
     "    edge_step(c);\n", "    ;\n"),
    ("agent: the edge step before any payoff bootstrapped", "cpp/xcsrr/agent.cpp",
     "learn && bootstrap_seen_ && p_.action_levels", "learn && p_.action_levels"),
    ("agent: the edge step on discrete action levels too", "cpp/xcsrr/agent.cpp",
     "bootstrap_seen_ && p_.action_levels < 2 && nclusters_", "bootstrap_seen_ && nclusters_"),
    ("agent: the edge step at test decisions too", "cpp/xcsrr/agent.cpp",
     "p_.edge_step > 0.0 && learn && ", "p_.edge_step > 0.0 && "),
    ("agent: the bootstrap mark of the multi-step credit not kept", "cpp/xcsrr/agent.cpp",
     "    bootstrap_seen_ = true;\n    credit_bootstrap_ = true;\n    credit(pending_.prev_noisy",
     "    credit_bootstrap_ = true;\n    credit(pending_.prev_noisy"),
    ("action set: the edge step toward the next cluster", "cpp/xcsrr/action_set.cpp",
     "p_.edge_step * (ub - next)", "p_.edge_step * (next - ub)"),
    ("agent: the multi-step credit not marked bootstrapped", "cpp/xcsrr/agent.cpp",
     "    credit_bootstrap_ = true;\n    credit(pending_.prev_noisy",
     "    credit(pending_.prev_noisy"),
    ("agent: the truncated credit not marked bootstrapped", "cpp/xcsrr/agent.cpp",
     "  credit_bootstrap_ = true;\n  credit(pending_.cur_noisy", "  credit(pending_.cur_noisy"),
    ("update: the bootstrapped mark kept after the credit", "cpp/xcsrr/update.cpp",
     "  run_ga(set, local && mates_from_match_set(set) ? &niche : nullptr);\n"
     "  credit_bootstrap_ = false;\n",
     "  run_ga(set, local && mates_from_match_set(set) ? &niche : nullptr);\n"),
    ("ga: mate_trust's mates ignored (both parents from the action set)", "cpp/xcsrr/ga.cpp",
     "select_parent(mates && !mates->empty() ? *mates : set)", "select_parent(set)"),
    ("update: mate_trust's gate inverted", "cpp/xcsrr/update.cpp",
     "  return !trust_at_least(set, p_.mate_trust);",
     "  return trust_at_least(set, p_.mate_trust);"),
    ("agent: the pending set's match set not kept for the GA's mates", "cpp/xcsrr/agent.cpp",
     "  if (p_.fitness_niche == FitnessNiche::MatchSet || mates_possible()) {",
     "  if (p_.fitness_niche == FitnessNiche::MatchSet) {"),
]

MUTATIONS += [
    ("payoff: the identified estimate keeps the load's inertial part", "cpp/loop/payoff.cpp",
     "const double rest = obs_[o_.load] - acceleration_response() * acc;",
     "const double rest = obs_[o_.load];"),
    ("payoff: the other channels' acceleration responses left out", "cpp/loop/payoff.cpp",
     "for (std::size_t i = 0; i < phi_o_.size(); ++i) G += th_[2 + i] * phi_o_[i];", ""),
    ("payoff: the dither does not instrument the load's fit", "cpp/loop/payoff.cpp",
     "      z_[1] = dither_now_;\n", ""),
    ("payoff: the rig's estimate holds the applied command", "cpp/loop/payoff.cpp",
     "    u = -rest / g;", "    u = command - obs_[o_.load] / g;"),
    ("payoff: the reward map learns a constant", "cpp/loop/payoff.cpp",
     "cnt_[b] += 1.0, ysum_[b] += y, rsum_[b] += reward;",
     "cnt_[b] += 1.0, ysum_[b] += y, rsum_[b] += 5.0;"),
    ("payoff: the reward map's knot on the wrong side", "cpp/loop/payoff.cpp",
     "    if (y >= kb) {\n      left = b;", "    if (y < kb) {\n      left = b;"),
    ("payoff: the servo's static gain left out of the counterfactual load", "cpp/loop/payoff.cpp",
     "return (o_.acceleration ? acceleration_response() : th_[0]) * k_[0];",
     "return o_.acceleration ? acceleration_response() * k_[0] : th_[0];"),
    ("loop: the payoff model never learns", "cpp/loop/loop.cpp",
     "model_->update(plant_, cmd_, r_, opt_.learn, step_est_.data());",
     "model_->update(plant_, cmd_, r_, false, step_est_.data());"),
    ("loop: the payoff model learns in test runs", "cpp/loop/loop.cpp",
     "model_->update(plant_, cmd_, r_, opt_.learn, step_est_.data());",
     "model_->update(plant_, cmd_, r_, true, step_est_.data());"),
    ("loop: the probes credited with the actions' payoffs", "cpp/loop/credit.cpp",
     "model.payoff(cp, K, mean_.data(), probe_.data());",
     "model.payoff(ca, K, mean_.data(), probe_.data());"),
    ("bindings: a Python model's payoffs in reverse order", "cpp/bindings/loop/loop.cpp",
     "            out[i] = v[i];", "            out[i] = v[n - 1 - i];"),
    ("loop: the look-ahead weights reversed", "cpp/loop/credit.cpp",
     "mean_[j] += weights_[i] * e[j];", "mean_[j] += weights_[H - 1 - i] * e[j];"),
    ("controllers: xcsrr_reward on the plant's own model", "python/xcsrr/controllers/classifier.py",
     "reward=self.reward, credit=self.credit, model=self.model)",
     "reward=self.reward, credit=self.credit, model=None)"),
    ("serialize: a parameter the file does not list at Params()'s default",
     "cpp/xcsrr/serialize.cpp", "    a.p_ = table1_params();\n", ""),
    ("estimators: no row held out", "python/xcsrr/estimators.py",
     "held = rng.random_sample(X.shape[0]) < validation_fraction",
     "held = rng.random_sample(X.shape[0]) < 0.0"),
    ("estimators: the held-out rows never learnt", "python/xcsrr/estimators.py",
     "    agent.fit(X, Y, np.flatnonzero(held))\n", ""),
    ("estimators: validation_fraction='auto' holds a fifth out on every data set",
     "python/xcsrr/estimators.py",
     "return AUTO_SHARE if noise_share(X, Y) >= AUTO_NOISE - AUTO_TIE else 0.0",
     "return AUTO_SHARE"),
    ("estimators: noise_share takes each row for its own nearest neighbour",
     "python/xcsrr/estimators.py",
     "nn = np.where(idx[:, 0] == q, idx[:, 1], idx[:, 0])", "nn = idx[:, 0]"),
]

FAST_TESTS = ["tests/test_payoff.py", "tests/test_mechanisms.py", "tests/test_agent.py",
              "tests/test_cluster.py", "tests/test_experiment.py", "tests/test_serialize.py",
              "tests/test_properties.py", "tests/test_formulation.py",
              "tests/test_controllers.py", "tests/test_force_drive.py", "tests/test_loop.py",
              "tests/test_supervised.py", "tests/test_estimators.py",
              "tests/test_learning.py::"
              "test_long_corridor_needs_a_long_discount_and_e0_for_bootstrapped_payoffs"]


def default_test(build: pathlib.Path) -> str:
    pytest = " ".join([shlex.quote(sys.executable), "-m", "pytest", "-q", "-x", "-p",
                       "no:cacheprovider", *FAST_TESTS])
    return f"ctest --test-dir {shlex.quote(str(build))} --stop-on-failure && {pytest}"


def run(cmd: str, env) -> bool:
    return subprocess.run(cmd, shell=True, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", type=pathlib.Path, help="a configured build directory (ninja)")
    ap.add_argument("--test", help="test command (default: ctest and a fast pytest subset)")
    ap.add_argument("--only", nargs="*", default=None, help="names (substrings) to run")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = ap.parse_args()
    chosen = [m for m in MUTATIONS
              if args.only is None or any(o in m[0] for o in args.only)]
    if args.list:
        for name, path, _, _ in chosen:
            print(f"{name}  ({path})")
        return 0
    if args.build is None:
        ap.error("--build is required")
    build = args.build.resolve()
    env = dict(os.environ, XCSRR_CORE_DIR=str(build),
               PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT / "python"),
                                                        os.environ.get("PYTHONPATH")])))
    test = args.test or default_test(build)
    # Every mutation must apply before any is run.
    for name, path, old, _ in chosen:
        n = (ROOT / path).read_text().count(old)
        if n != 1:
            print(f"mutation {name!r}: the text occurs {n} times in {path}", file=sys.stderr)
            return 2
    building = f"ninja -C {shlex.quote(str(build))}"
    if not run(building, env):
        print("the unmutated build fails: nothing to measure", file=sys.stderr)
        return 2
    # Without the extension in the build, Python would import another copy of it and
    # every mutation would survive the Python tests.
    if args.test is None and not (list(build.glob("_core*.so")) and
                                  list(build.glob("**/CTestTestfile.cmake"))):
        print(f"{build} has no extension module or no C++ tests: configure it with "
              "-DXCSRR_PYTHON=ON -DXCSRR_TESTS=ON (see --help)", file=sys.stderr)
        return 2
    if not run(test, env):
        print("the unmutated build or its tests fail: nothing to measure", file=sys.stderr)
        return 2
    rows = []
    for name, path, old, new in chosen:
        f = ROOT / path
        original = f.read_bytes()
        t0 = time.perf_counter()
        try:
            f.write_bytes(original.replace(old.encode(), new.encode(), 1))
            caught = not run(building, env) or not run(test, env)
        finally:
            f.write_bytes(original)
        rows.append((name, "caught" if caught else "SURVIVED", time.perf_counter() - t0))
        print(f"  {rows[-1][1]:8} {rows[-1][2]:6.1f} s  {name}", file=sys.stderr, flush=True)
    # Restore the build of the unmutated sources.
    run(building, env)
    width = max(len(r[0]) for r in rows)
    print(f"| {'mutation':{width}} | result   | time (s) |")
    print(f"|{'-' * (width + 2)}|----------|----------|")
    for name, result, secs in rows:
        print(f"| {name:{width}} | {result:8} | {secs:8.1f} |")
    survived = sum(r[1] == "SURVIVED" for r in rows)
    print(f"\n{len(rows) - survived} of {len(rows)} caught")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
