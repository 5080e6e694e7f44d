// SPDX-License-Identifier: MIT
// Standalone benchmark: per-step cost of the XCSRR loop (act + reward) on a learned
// population, and of the simulated plants. Prints one JSON object.
// Usage: xcsrr_bench [--quick] [--train STEPS] [--fill MAX_STEPS] [--measure STEPS] [--N SIZE]
//                    [--cut-sets K] [--overlap K] [--param NAME=VALUE]
//        xcsrr_bench --cut FILE DIM THRESHOLD METHOD REPEATS
// The second form times threshold cuts alone on the points of FILE (raw float64 rows of
// DIM values, as numpy's tofile writes them) and prints one JSON object.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>
#include <string>
#include <vector>

#include "cluster/cluster.hpp"
#include "xcsrr/agent.hpp"
#ifdef XCSRR_WITH_SIM
#include "sim/ballscrew.hpp"
#include "sim/ode_init.hpp"
#include "sim/plant.hpp"
#include "sim/torso.hpp"
#endif

using Clock = std::chrono::steady_clock;

// Every heap allocation of the process is counted, to check that a step allocates nothing.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Prints "xcsrr_bench: <message>" on one line and exits with status 2.
[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "xcsrr_bench: %s\n", message.c_str());
  std::exit(2);
}

// The whole decimal integer s in [lo, hi], else fail() naming what.
int arg_int(const char* s, const char* what, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (!*s || *end || errno == ERANGE || v < lo || v > hi)
    fail(std::string(what) + " needs an integer in [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "], got '" + s + "'");
  return static_cast<int>(v);
}

// The whole finite number s, else fail() naming what.
double arg_real(const char* s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (!*s || *end || !std::isfinite(v))
    fail(std::string(what) + " needs a finite number, got '" + s + "'");
  return v;
}

// A 3-input, 3-action problem whose best action is a smooth function of the input.
void target(const double* x, double* a) {
  a[0] = 0.5 + 0.4 * std::sin(3.0 * x[0] + x[1]);
  a[1] = x[1] * x[2];
  a[2] = 1.0 - 0.5 * (x[0] + x[2]);
}

double reward_of(const double* x, const double* a) {
  double t[3], d2 = 0.0;
  target(x, t);
  for (int k = 0; k < 3; ++k) d2 += (a[k] - t[k]) * (a[k] - t[k]);
  return 10.0 * std::max(0.0, 1.0 - std::sqrt(d2 / 3.0));
}

double pct(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

// train steps, then (fill > train) more until the population holds N micro-classifiers or
// fill steps have run in all; the measured steps learn on.
// The threshold cut alone on `sets` match sets of the trained agent (fresh inputs): each
// set cut three times by one reused Clusterer, the fastest kept. Returns JSON fields.
std::string cut_sets_case(const xcsrr::Agent& agent, xcsrr::Rng& env, int sets) {
  const int na = agent.n_actions(), d = agent.n_inputs();
  std::vector<std::vector<double>> pts(sets), wts(sets);
  std::vector<double> x(d);
  for (int q = 0; q < sets; ++q) {
    for (double& v : x) v = env.uniform();
    for (int s = 0; s < agent.capacity(); ++s) {
      if (!agent.alive(s)) continue;
      bool in = true;
      for (int i = 0; i < d && in; ++i) in = agent.lower(s, i) <= x[i] && x[i] <= agent.upper(s, i);
      if (!in) continue;
      // Scaled as the agent scales them (the bench's action bounds are [0, 1]).
      for (int k = 0; k < na; ++k) {
        const double lo = agent.action_bounds()(k, 0), hi = agent.action_bounds()(k, 1);
        pts[q].push_back((agent.action(s, k) - lo) / (hi - lo));
      }
      wts[q].push_back(agent.numerosity(s));
    }
  }
  xcsrr::Clusterer c;
  c.reserve(agent.capacity(), na);
  std::vector<int> labels(agent.capacity());
  std::vector<double> best(sets, 1e300);
  double points = 0, clusters = 0;
  for (int rep = 0; rep < 3; ++rep)
    for (int q = 0; q < sets; ++q) {
      const int n = static_cast<int>(wts[q].size());
      const auto s = Clock::now();
      const int k = c.cut(pts[q].data(), n, na, wts[q].data(), agent.params().cluster_threshold,
                          agent.params().linkage, labels.data());
      best[q] =
          std::min(best[q], std::chrono::duration<double, std::micro>(Clock::now() - s).count());
      if (rep == 0) {
        points += n;
        clusters += k;
      }
    }
  double mean = 0;
  for (double v : best) mean += v;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                ", \"cut_sets\": %d, \"cut_mean_points\": %.1f, \"cut_mean_clusters\": %.1f, "
                "\"cut_median_us\": %.3f, \"cut_mean_us\": %.3f, \"cut_p90_us\": %.3f, "
                "\"cut_p99_us\": %.3f, \"cut_max_us\": %.3f",
                sets, points / sets, clusters / sets, pct(best, 0.5), mean / sets, pct(best, 0.9),
                pct(best, 0.99), pct(best, 1.0));
  return buf;
}

// How much of a match set the previous step's already held: `steps` more learning steps
// (fresh inputs), each with [M] found by its own scan (the rules whose conditions hold x),
// the share of its rules that were in the previous step's [M] with the same action genes
// (the points the cut clusters), and the share of [M]'s rules whose action genes the step
// changed. Returns JSON fields.
std::string overlap_case(xcsrr::Agent& agent, xcsrr::Rng& env, int steps) {
  const int na = agent.n_actions(), d = agent.n_inputs();
  const std::size_t cap = static_cast<std::size_t>(agent.capacity());
  std::vector<double> x(d);
  // Action genes of the previous step's [M] after that step, by slot (NaN: not in it).
  std::vector<double> prev(cap * na, std::nan("")), before(cap * na);
  std::vector<int> in_m;
  auto gene = [&](std::vector<double>& v, int s, int k) -> double& {
    return v[static_cast<std::size_t>(s) * na + k];
  };
  double shared = 0, moved = 0, sizes = 0;
  int counted = 0;
  for (int t = 0; t <= steps; ++t) {
    for (double& v : x) v = env.uniform();
    in_m.clear();
    for (int s = 0; s < agent.capacity(); ++s) {
      if (!agent.alive(s)) continue;
      bool in = true;
      for (int i = 0; i < d && in; ++i) in = agent.lower(s, i) <= x[i] && x[i] <= agent.upper(s, i);
      if (in) in_m.push_back(s);
    }
    int same = 0;
    for (const int s : in_m) {
      bool eq = true;
      for (int k = 0; k < na; ++k) {
        gene(before, s, k) = agent.action(s, k);
        eq = eq && gene(prev, s, k) == agent.action(s, k);
      }
      same += eq;
    }
    const double* a = agent.act(x.data(), true, true);
    agent.reward(reward_of(x.data(), a), true);
    std::fill(prev.begin(), prev.end(), std::nan(""));
    int changed = 0;
    for (const int s : in_m) {
      bool eq = agent.alive(s);
      for (int k = 0; k < na && eq; ++k) eq = agent.action(s, k) == gene(before, s, k);
      changed += !eq;
      if (agent.alive(s))
        for (int k = 0; k < na; ++k) gene(prev, s, k) = agent.action(s, k);
    }
    if (t > 0 && !in_m.empty()) {  // step 0 has no previous [M]
      shared += static_cast<double>(same) / in_m.size();
      moved += static_cast<double>(changed) / in_m.size();
      sizes += in_m.size();
      ++counted;
    }
  }
  const double c = std::max(counted, 1);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                ", \"overlap_steps\": %d, \"overlap_mean_match\": %.1f, "
                "\"overlap_shared\": %.3f, \"overlap_moved\": %.3f",
                counted, sizes / c, shared / c, moved / c);
  return buf;
}

struct MeasureSums {
  double msize = 0, clusters = 0, covered = 0, ga = 0;
};

// The measured learning steps (act + reward, each timed into lat), out of line so that a
// profile can select them (bench/profile_step.py keeps the samples under this function).
__attribute__((noinline)) void measured_steps(xcsrr::Agent& agent, xcsrr::Rng& env,
                                              std::vector<double>& lat, MeasureSums& sums) {
  double x[3];
  for (std::size_t t = 0; t < lat.size(); ++t) {
    for (double& v : x) v = env.uniform();
    const auto s = Clock::now();
    const double* a = agent.act(x, true, true);
    agent.reward(reward_of(x, a), true);
    lat[t] = std::chrono::duration<double, std::micro>(Clock::now() - s).count();
    sums.msize += agent.last_stats().match_size;
    sums.clusters += agent.last_stats().clusters;
    sums.covered += agent.last_stats().covered;
    sums.ga += agent.last_stats().ga_runs;
  }
}

std::string agent_case(int N, int train, int fill, int measure, int sets, int overlap,
                       const xcsrr::Params& base) {
  xcsrr::Params p = base;
  p.N = N;
  p.gamma = 0.0;
  Eigen::MatrixX2d b(3, 2);
  b << 0, 1, 0, 1, 0, 1;
  xcsrr::Agent agent(p, b, b, 42);
  xcsrr::Rng env(7);
  double x[3];
  const auto t0 = Clock::now();
  int trained = 0;
  for (; trained < train || (trained < fill && agent.micro_size() < N); ++trained) {
    for (double& v : x) v = env.uniform();
    const double* a = agent.act(x, true, true);
    agent.reward(reward_of(x, a), true);
  }
  const int micro_trained = agent.micro_size();
  const double train_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double> lat(measure), lat_test(measure);
  MeasureSums sums;
  const long alloc0 = g_allocations.load();
  measured_steps(agent, env, lat, sums);
  const long allocs = g_allocations.load() - alloc0;
  double err = 0;
  const double msize = sums.msize, clusters = sums.clusters, covered = sums.covered, ga = sums.ga;
  for (int t = 0; t < measure; ++t) {
    for (double& v : x) v = env.uniform();
    const auto s = Clock::now();
    const double* a = agent.act(x, false, false);
    lat_test[t] = std::chrono::duration<double, std::micro>(Clock::now() - s).count();
    err += 10.0 - reward_of(x, a);
  }
  double total = 0;
  for (double v : lat) total += v;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\"N\": %d, \"train_steps\": %d, \"micro_after_training\": %d, "
                "\"micro_after_measure\": %d, \"train_seconds\": %.3f, \"measure_steps\": %d, "
                "\"steps_per_second\": %.1f, \"median_us\": %.3f, \"p90_us\": %.3f, "
                "\"p99_us\": %.3f, \"max_us\": %.3f, \"exploit_median_us\": %.3f, "
                "\"mean_match_size\": %.1f, \"mean_clusters\": %.1f, \"macro_size\": %d, "
                "\"covered_per_step\": %.3f, \"ga_per_step\": %.3f, "
                "\"exploit_regret\": %.4f, \"allocations_per_step\": %.4f}",
                N, trained, micro_trained, agent.micro_size(), train_s, measure,
                1e6 * measure / total, pct(lat, 0.5), pct(lat, 0.9), pct(lat, 0.99), pct(lat, 1.0),
                pct(lat_test, 0.5), msize / measure, clusters / measure, agent.macro_size(),
                covered / measure, ga / measure, err / measure,
                static_cast<double>(allocs) / measure);
  std::string out = buf;
  if (sets > 0) {
    out.pop_back();  // the closing brace
    out += cut_sets_case(agent, env, sets) + "}";
  }
  if (overlap > 0) {
    out.pop_back();
    out += overlap_case(agent, env, overlap) + "}";
  }
  return out;
}

// Threshold cuts of the points in `path` by one reused, reserved Clusterer (the agent's
// path): one cut to warm up, then `repeats` timed together. Returns the exit status.
int cut_file_case(const char* path, int dim, double threshold, const std::string& method,
                  int repeats) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(std::string("--cut cannot read FILE '") + path + "'");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t row = sizeof(double) * static_cast<std::size_t>(dim);
  if (bytes.size() % row != 0)
    fail(std::string("--cut: the size of ") + path + " is not a whole number of rows");
  const int n = static_cast<int>(bytes.size() / row);
  std::vector<double> pts(static_cast<std::size_t>(n) * dim);
  if (!bytes.empty()) std::memcpy(pts.data(), bytes.data(), bytes.size());
  xcsrr::Linkage link;
  try {
    link = xcsrr::linkage_from_string(method);
  } catch (const std::exception& e) {
    fail(std::string("--cut METHOD: ") + e.what());
  }
  xcsrr::Clusterer c;
  c.reserve(n, dim);
  std::vector<int> labels(n > 0 ? n : 1);
  int k = c.cut(pts.data(), n, dim, nullptr, threshold, link, labels.data());
  const long alloc0 = g_allocations.load();
  const auto s = Clock::now();
  for (int r = 0; r < repeats; ++r)
    k = c.cut(pts.data(), n, dim, nullptr, threshold, link, labels.data());
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - s).count();
  const long allocs = g_allocations.load() - alloc0;
  std::printf(
      "{\"benchmark\": \"xcsrr_bench_cut\", \"n\": %d, \"dim\": %d, \"threshold\": %.17g, "
      "\"method\": \"%s\", \"repeats\": %d, \"clusters\": %d, \"cut_us\": %.3f, "
      "\"allocations_per_cut\": %.4f}\n",
      n, dim, threshold, method.c_str(), repeats, k, us / repeats,
      static_cast<double>(allocs) / repeats);
  return 0;
}

#ifdef XCSRR_WITH_SIM
// Mean wall time of one plant step (microseconds) over steps steps of a slow sine
// command after warmup steps, from reset(seed).
double plant_step_us(xcsrr::sim::Plant& plant, int steps, int warmup = 1000,
                     std::uint64_t seed = 1) {
  plant.reset(seed);
  std::vector<double> a(plant.n_act());
  auto command = [&](int k) {
    for (int j = 0; j < plant.n_act(); ++j) a[j] = 0.8 * std::sin(0.01 * k + j);
  };
  for (int k = 0; k < warmup; ++k) command(k), plant.step(a.data());
  const auto t0 = Clock::now();
  for (int k = 0; k < steps; ++k) command(k), plant.step(a.data());
  const auto t1 = Clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / std::max(1, steps);
}
#endif

// The measured configuration from the command line (everything but --cut).
struct BenchArgs {
  int train = 100000, measure = 20000, fill = 0, sets = 0, overlap = 0;
  std::vector<int> sizes = {2000, 7000};
  xcsrr::Params base;
  std::string overrides;  // the --param overrides as JSON members
  bool help = false;
};

// --param NAME=VALUE (choices by name, e.g. selection=tournament) into a.base, checked.
void add_param(BenchArgs& a, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
    fail("--param needs NAME=VALUE, got '" + kv + "'");
  const std::string name = kv.substr(0, eq), value = kv.substr(eq + 1);
  try {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end && *end == '\0') {
      if (!std::isfinite(v)) fail("--param " + name + " needs a finite value, got " + value);
      xcsrr::set_param(a.base, name, v);
    } else {
      xcsrr::set_param(a.base, name, xcsrr::choice_index(name, value));
    }
    a.base.validate();
  } catch (const std::exception& e) {
    std::string m = e.what();
    for (char& c : m)
      if (c == '\n') c = ' ';
    fail("--param " + kv + ": " + m);
  }
  a.overrides += (a.overrides.empty() ? "\"" : ", \"") + name + "\": \"" + value + "\"";
}

BenchArgs parse_args(int argc, char** argv) {
  BenchArgs a;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--param") && i + 1 < argc) {
      add_param(a, argv[++i]);
    } else if (!std::strcmp(argv[i], "--quick")) {
      a.train = 5000;
      a.measure = 2000;
    } else if (!std::strcmp(argv[i], "--train") && i + 1 < argc) {
      a.train = arg_int(argv[++i], "--train", 0, 1000000000);
    } else if (!std::strcmp(argv[i], "--cut-sets") && i + 1 < argc) {
      a.sets = arg_int(argv[++i], "--cut-sets", 0, 1000000);
    } else if (!std::strcmp(argv[i], "--overlap") && i + 1 < argc) {
      a.overlap = arg_int(argv[++i], "--overlap", 0, 1000000);
    } else if (!std::strcmp(argv[i], "--fill") && i + 1 < argc) {
      a.fill = arg_int(argv[++i], "--fill", 0, 1000000000);
    } else if (!std::strcmp(argv[i], "--measure") && i + 1 < argc) {
      a.measure = arg_int(argv[++i], "--measure", 1, 100000000);
    } else if (!std::strcmp(argv[i], "--N") && i + 1 < argc) {
      a.sizes = {arg_int(argv[++i], "--N", 1, 10000000)};
    } else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      a.help = true;
      return a;
    } else {
      const bool known = !std::strcmp(argv[i], "--train") || !std::strcmp(argv[i], "--fill") ||
                         !std::strcmp(argv[i], "--measure") || !std::strcmp(argv[i], "--N") ||
                         !std::strcmp(argv[i], "--cut-sets") ||
                         !std::strcmp(argv[i], "--overlap") || !std::strcmp(argv[i], "--param");
      fail(known ? std::string(argv[i]) + " needs a value"
                 : "unknown argument '" + std::string(argv[i]) + "' (--help lists them)");
    }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "--cut")) {
    if (argc != 7) fail("usage: xcsrr_bench --cut FILE DIM THRESHOLD METHOD REPEATS");
    const double threshold = arg_real(argv[4], "--cut THRESHOLD");
    if (threshold < 0) fail("--cut THRESHOLD must be >= 0");
    return cut_file_case(argv[2], arg_int(argv[3], "--cut DIM", 1, 1000000), threshold, argv[5],
                         arg_int(argv[6], "--cut REPEATS", 1, 1000000000));
  }
  const BenchArgs a = parse_args(argc, argv);
  if (a.help) {
    std::printf(
        "usage: %s [--quick] [--train STEPS] [--fill MAX_STEPS] [--measure STEPS] "
        "[--N SIZE] [--cut-sets K] [--overlap K] [--param NAME=VALUE]\n"
        "       %s --cut FILE DIM THRESHOLD METHOD REPEATS\n"
        "  --fill: train on after --train steps until the population holds N\n"
        "          micro-classifiers (at most MAX_STEPS training steps in all)\n"
        "  --cut-sets: also time the clustering alone on K match sets\n"
        "  --overlap: K more steps, the share of [M] the previous step's [M] held\n"
        "  --cut: time threshold cuts alone on the float64 rows of FILE\n",
        argv[0], argv[0]);
    return 0;
  }
  std::printf(
      "{\"benchmark\": \"xcsrr_bench\", \"inputs\": 3, \"actions\": 3, "
      "\"overrides\": {%s}, \"agent\": [\n",
      a.overrides.c_str());
  for (std::size_t k = 0; k < a.sizes.size(); ++k)
    std::printf(
        "  %s%s\n",
        agent_case(a.sizes[k], a.train, a.fill, a.measure, a.sets, a.overlap, a.base).c_str(),
        k + 1 < a.sizes.size() ? "," : "");
  std::printf("]");
#ifdef XCSRR_WITH_SIM
  xcsrr::sim::ensure_ode();
  xcsrr::sim::Torso torso;
  xcsrr::sim::BallScrew rig;
  xcsrr::sim::TorsoParams xz;
  xz.drive_z = true;
  xcsrr::sim::Torso torso_xz(xz);
  const int steps = std::max(2000, a.measure);
  std::printf(
      ",\n\"sim\": {\"torso_step_us\": %.3f, \"ballscrew_step_us\": %.3f, "
      "\"torso_xz_step_us\": %.3f}",
      plant_step_us(torso, steps), plant_step_us(rig, steps), plant_step_us(torso_xz, steps));
#endif
  std::printf("\n}\n");
  return 0;
}
