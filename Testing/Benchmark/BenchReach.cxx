// Reach-volume benchmark (prints figures; ctest does not run it): the whole-body `direct`
// strategy of the default human, right hand, with fatigue annotation (2 kg held 60 s), at the
// depths given on the command line (default 5 6), on 1 thread and on all cores.
//
// Usage: fatigueik_bench_reach [depth ...] [--chain NAME] [--threads N] [--stats]
//   --threads N: only that thread count (default: 1 and all cores)
//   --stats:     where the time goes (the queries' phases: reach IK, effort task, hold fatigue;
//                the reach solves' iterations by phase: approach, lower levels, settling;
//                the rest of the threads' wall time: octree, scheduling, idle), where the IK
//                iterations go (reached / unreached corners) and a histogram of iterations
//                per query
#include "Body/DefaultHuman.h"
#include "Reach/ReachVolume.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {
double peakMemoryMiB()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0; // kilobytes on Linux
}
} // namespace

int main(int argc, char** argv)
{
  std::vector<int> depths;
  std::string chain = "whole-body";
  int onlyThreads = 0;
  bool stats = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--chain" && i + 1 < argc)
      chain = argv[++i];
    else if (a == "--threads" && i + 1 < argc)
      onlyThreads = std::atoi(argv[++i]);
    else if (a == "--stats")
      stats = true;
    else if (a == "-h" || a == "--help") {
      std::printf("usage: %s [depth ...] [--chain arm|upper-body|whole-body]\n", argv[0]);
      return 0;
    } else
      depths.push_back(std::atoi(argv[i]));
  }
  if (depths.empty())
    depths = { 5, 6 };
  const fik::Model m = fik::buildDefaultHuman();
  const fik::ReachSetup setup(m, fik::loadStrategy("direct"), chain, fik::Hand::Right);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("reach volume: default human, strategy direct, chain %s, right hand, 2 kg held 60 s,"
              " min depth 2\n",
              chain.c_str());
  std::printf("%5s %7s %10s %10s %11s %9s %9s %12s %12s\n",
              "depth",
              "threads",
              "ik_queries",
              "q_per_s",
              "wall_s",
              "speedup",
              "peak_MiB",
              "uniform_grid",
              "reach_m3");
  for (int d : depths) {
    double wall1 = 0;
    std::vector<int> counts = { 1, cores };
    if (onlyThreads > 0)
      counts = { onlyThreads };
    for (int threads : counts) {
      if (threads == cores && cores == 1 && wall1 > 0)
        break;
      fik::ReachVolumeOptions o;
      o.maxDepth = d;
      o.hold.load = 2.0;
      o.hold.hold = 60.0;
      o.threads = threads;
      const fik::ReachVolume v = fik::buildReachVolume(m, setup, o);
      if (threads == 1)
        wall1 = v.seconds;
      const double grid = std::pow(std::pow(2.0, d) + 1.0, 3.0);
      std::printf("%5d %7d %10ld %10.0f %11.2f %9.2f %9.1f %12.0f %12.3f\n",
                  d,
                  threads,
                  v.ikQueries,
                  v.ikQueries / v.seconds,
                  v.seconds,
                  wall1 / v.seconds,
                  peakMemoryMiB(),
                  grid,
                  v.volume(fik::LeafStatus::Reachable));
      std::fflush(stdout);
      if (stats) {
        // Iterations of reached and of unreached corners: which ones cost the time.
        for (bool reached : { true, false }) {
          std::vector<int> it;
          for (const fik::ReachCorner& c : v.corners)
            if (c.queried && c.reached == reached)
              it.push_back(c.iterations);
          std::sort(it.begin(), it.end());
          long sum = 0;
          for (int i : it)
            sum += i;
          const auto pct = [&](double p) {
            return it.empty() ? 0 : it[static_cast<size_t>(p * double(it.size() - 1))];
          };
          std::printf("      %-9s corners %6zu  iterations: total %8ld mean %6.1f median %4d "
                      "p90 %4d max %4d\n",
                      reached ? "reached" : "unreached",
                      it.size(),
                      sum,
                      it.empty() ? 0.0 : double(sum) / double(it.size()),
                      pct(0.5),
                      pct(0.9),
                      it.empty() ? 0 : it.back());
        }
        // The threads' time: the queries' phases, and the rest (octree bookkeeping, the
        // level barriers' idle time, scheduling).
        double reachS = 0, effortS = 0, holdS = 0;
        for (const fik::ReachCorner& c : v.corners) {
          reachS += c.seconds.reach;
          effortS += c.seconds.effort;
          holdS += c.seconds.hold;
        }
        const double total = v.seconds * v.threads;
        const auto share = [&](double x) { return 100.0 * x / total; };
        std::printf("      thread time %.2f s: reach IK %.1f %%, effort task %.1f %%, hold fatigue "
                    "%.1f %%, octree/idle/other %.1f %%\n",
                    total,
                    share(reachS),
                    share(effortS),
                    share(holdS),
                    share(total - reachS - effortS - holdS));
        // Iterations per query (all attempts and the effort task's re-solve), in bins of 10.
        std::vector<long> bins(11, 0);
        for (const fik::ReachCorner& c : v.corners)
          if (c.queried)
            ++bins[static_cast<size_t>(std::min(10, c.iterations / 10))];
        std::printf("      iterations per query:");
        for (size_t b = 0; b + 1 < bins.size(); ++b)
          std::printf(" %zu-%zu:%ld", 10 * b, 10 * b + 9, bins[b]);
        std::printf(" %zu+:%ld", 10 * (bins.size() - 1), bins.back());
        std::printf("\n");
        // The reach solves' iterations by phase (IterationPhases), for reached and unreached
        // corners, and the effort task's steps and verifying solves.
        for (bool reached : { true, false }) {
          fik::IterationPhases ph;
          long effort = 0, n = 0;
          for (const fik::ReachCorner& c : v.corners)
            if (c.queried && c.reached == reached) {
              ph += c.phases;
              effort += c.effortIterations;
              ++n;
            }
          const double per = n ? 1.0 / double(n) : 0.0;
          std::printf("      %-9s per query: approach %.1f (%.0f %% cut by the joint-step bound; "
                      "the hand got %.0f %% of the promised decrease), lower levels and "
                      "constraints %.1f, settling %.1f, taken back %.1f, effort task %.1f; "
                      "%.1f active-set rows entered per reach step\n",
                      reached ? "reached" : "unreached",
                      ph.approach * per,
                      ph.approach ? 100.0 * ph.bounded / ph.approach : 0.0,
                      ph.promised > 0 ? 100.0 * ph.gained / ph.promised : 0.0,
                      ph.lowerLevels * per,
                      ph.settling * per,
                      ph.takenBack * per,
                      double(effort) * per,
                      ph.approach + ph.lowerLevels + ph.settling + ph.takenBack > 0
                        ? double(ph.activeSetLoops) /
                            double(ph.approach + ph.lowerLevels + ph.settling + ph.takenBack)
                        : 0.0);
        }
      }
    }
  }
  return 0;
}
