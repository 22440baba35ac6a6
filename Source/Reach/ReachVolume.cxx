#include "Reach/ReachVolume.h"

#include "Common/Error.h"
#include "Common/JsonReader.h"
#include "Fatigue/Simulation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace fik {

double ReachVolume::volume(int status) const
{
  double v = 0.0;
  for (const ReachLeaf& l : leaves)
    if (l.status == status)
      v += leafVolume(l);
  return v;
}

Eigen::AlignedBox3d defaultReachBounds(const ReachSetup& setup)
{
  const Model& m = setup.model();
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  // Centre: the reaching side's shoulder; half side: what the chain can add to the arm.
  const std::string side = setup.hand() == Hand::Right ? "r_" : "l_";
  const int upper = m.findSegment(side + "upperarm");
  const Eigen::Vector3d shoulder =
    upper >= 0 ? d.pose[static_cast<size_t>(upper)].translation() : d.com;
  const Eigen::Vector3d grip = sitePosition(m, d, setup.gripSite());
  double half = (grip - shoulder).norm() + 0.25; // the arm and the clavicle
  const std::string& chain = setup.chain();
  if (chain != "arm")
    half += 0.45; // the spine bends and turns the shoulder
  if (chain == "whole-body")
    half += 0.25; // hips and legs
  const Eigen::Vector3d h = Eigen::Vector3d::Constant(half);
  return Eigen::AlignedBox3d(shoulder - h, shoulder + h);
}

void checkReachOptions(const ReachVolumeOptions& o, const Model& model)
{
  auto need = [](bool ok, const std::string& what) {
    if (!ok)
      throw Error(what);
  };
  need(o.minDepth >= 0 && o.maxDepth >= 0 && o.minDepth <= o.maxDepth,
       "depths must satisfy 0 <= min-depth <= depth (got min " + std::to_string(o.minDepth) +
         ", max " + std::to_string(o.maxDepth) + ")");
  // Memory: in the worst case every lattice corner of the finest level is stored with its
  // posture; refuse what would not fit in a few GiB.
  need(o.maxDepth <= 9,
       "depth " + std::to_string(o.maxDepth) +
         " is too deep: at most 9 (a 512^3 lattice; depth 9 already may need "
         "tens of GiB in the worst case)");
  const double corners = std::pow(std::pow(2.0, o.maxDepth) + 1.0, 3.0);
  const double bytes = corners * (static_cast<double>(model.numDofs()) * 8.0 + 160.0);
  need(bytes <= 16.0 * 1024 * 1024 * 1024,
       "depth " + std::to_string(o.maxDepth) + " could need " +
         JsonReader::fmt(bytes / (1024.0 * 1024 * 1024)) +
         " GiB for its lattice (limit 16 GiB): use a smaller depth");
  if (!o.bounds.isEmpty()) {
    const Eigen::Vector3d s = o.bounds.sizes();
    need(o.bounds.min().allFinite() && o.bounds.max().allFinite(), "bounds must be finite");
    need(s.minCoeff() > 0, "bounds must have a positive size");
    need(std::abs(s.x() - s.y()) <= 1e-9 * s.x() && std::abs(s.x() - s.z()) <= 1e-9 * s.x(),
         "bounds must be a cube (equal sides), got " + JsonReader::fmt(s.x()) + " x " +
           JsonReader::fmt(s.y()) + " x " + JsonReader::fmt(s.z()) + " m");
    need(s.x() <= 20.0, "bounds larger than 20 m make no sense for a human reach");
  }
  need(std::isfinite(o.tolerance) && o.tolerance > 0 && o.tolerance <= 0.1,
       "tolerance must be in (0, 0.1] m");
  need(std::isfinite(o.load) && o.load >= 0 && o.load <= 200, "load must be in [0, 200] kg");
  need(std::isfinite(o.hold) && o.hold >= 0 && o.hold <= 86400.0, "hold must be in [0, 86400] s");
  need(std::isfinite(o.tonus) && o.tonus >= 0 && o.tonus <= 1, "tonus must be in [0, 1]");
  need(o.threads >= 0 && o.threads <= 1024, "threads must be in [0, 1024]");
  need(o.maxIterations >= 1 && o.maxIterations <= 100000,
       "IK iteration cap must be in [1, 100000]");
  need(o.stallIterations >= 1 && o.stallIterations <= 1000, "IK stall window must be in [1, 1000]");
  need(std::isfinite(o.handTolerance) && o.handTolerance >= 0 && o.handTolerance <= 1,
       "the hand tolerance fraction must be in [0, 1]");
  need(std::isfinite(o.projectedProgress) && o.projectedProgress >= 0,
       "IK projected-progress factor must be finite and >= 0");
  need(o.restarts >= 0 && o.restarts <= 100, "IK restarts must be in [0, 100]");
}

namespace {

using Lattice = std::array<int, 3>;

struct Builder
{
  const Model& model;
  const ReachSetup& setup;
  const ReachVolumeOptions& opt;
  ReachVolume& vol;
  const int N; // cells per side at the finest level
  std::unordered_map<std::uint64_t, int> index;
  std::vector<int> seedOf;     // per corner: the corner whose posture seeds it (-1: start posture)
  std::vector<char> evaluated; // per corner: solved at an earlier level

  std::uint64_t key(const Lattice& l) const
  {
    const std::uint64_t n = static_cast<std::uint64_t>(N) + 1;
    return (static_cast<std::uint64_t>(l[0]) * n + static_cast<std::uint64_t>(l[1])) * n +
           static_cast<std::uint64_t>(l[2]);
  }

  Eigen::Vector3d position(const Lattice& l) const
  {
    const double h = vol.bounds.sizes().x() / N;
    return vol.bounds.min() + h * Eigen::Vector3d(l[0], l[1], l[2]);
  }

  /// The corner's index, created (pending) if new; `seed` proposes a seed corner.
  int corner(const Lattice& l, std::vector<int>& pending, int seed)
  {
    const auto [it, fresh] = index.emplace(key(l), static_cast<int>(vol.corners.size()));
    if (fresh) {
      ReachCorner c;
      c.lattice = l;
      c.position = position(l);
      vol.corners.push_back(std::move(c));
      seedOf.push_back(seed);
      evaluated.push_back(0);
      pending.push_back(it->second);
    } else if (seed >= 0 && !evaluated[static_cast<size_t>(it->second)]) {
      // Keep the nearest proposed seed (ties: the lower index): deterministic.
      int& s = seedOf[static_cast<size_t>(it->second)];
      const Eigen::Vector3d& p = vol.corners[static_cast<size_t>(it->second)].position;
      if (s < 0)
        s = seed;
      else {
        const double ds = (vol.corners[static_cast<size_t>(s)].position - p).squaredNorm();
        const double dn = (vol.corners[static_cast<size_t>(seed)].position - p).squaredNorm();
        if (dn < ds || (dn == ds && seed < s))
          s = seed;
      }
    }
    return it->second;
  }
};

/// VTK_VOXEL corner order: x fastest, then y, then z.
Lattice cornerOf(const Lattice& o, int size, int c)
{
  return { o[0] + ((c & 1) ? size : 0), o[1] + ((c & 2) ? size : 0), o[2] + ((c & 4) ? size : 0) };
}

} // namespace

ReachVolume buildReachVolume(const Model& model,
                             const ReachSetup& setup,
                             const ReachVolumeOptions& opt)
{
  checkReachOptions(opt, model);
  const auto t0 = std::chrono::steady_clock::now();
  ReachVolume vol;
  vol.bounds = opt.bounds.isEmpty() ? defaultReachBounds(setup) : opt.bounds;
  vol.maxDepth = opt.maxDepth;
  vol.minDepth = opt.minDepth;
  const int D = opt.maxDepth, N = 1 << D;
  Builder b{ model, setup, opt, vol, N, {}, {}, {} };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  vol.threads = opt.threads > 0 ? opt.threads : static_cast<int>(hw);

  const PassiveTorques passive(model);
  const std::vector<int> contacts = setup.contactSegments();
  const std::vector<ExternalLoad> loads = { massAtSite(
    model, model.sites()[static_cast<size_t>(setup.gripSite())].name, opt.load) };
  Scenario adaptive; // for the adaptive hold
  if (opt.adaptiveHold) {
    adaptive.strategy = setup.strategy().source;
    adaptive.chain = setup.chain();
    adaptive.hand = toString(setup.hand());
    adaptive.hasGoal = true;
    adaptive.loads = { { model.sites()[static_cast<size_t>(setup.gripSite())].name, opt.load } };
    adaptive.duration = std::max(opt.hold, 1e-3);
    adaptive.dt = std::max(0.5, adaptive.duration / 120.0);
    adaptive.dt = std::min(adaptive.dt, adaptive.duration);
    adaptive.tonus = opt.tonus;
    adaptive.outputInterval = adaptive.duration;
  }

  // Solves the pending corners of one level, in parallel; results land by index.
  auto evaluate = [&](const std::vector<int>& pending, double levelBase, double levelShare) {
    std::atomic<size_t> next{ 0 };
    std::atomic<long> queries{ 0 };
    // An error in a worker (a bad model value, say) stops every worker and is rethrown here.
    std::exception_ptr failure;
    std::mutex failureMutex;
    std::function<void()> solveCorners;
    auto work = [&]() {
      try {
        solveCorners();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure)
          failure = std::current_exception();
        next.store(pending.size());
      }
    };
    solveCorners = [&]() {
      IKSolver solver(model);
      solver.options().restarts = opt.restarts;
      solver.options().maxIterations = opt.maxIterations;
      solver.options().stallIterations = opt.stallIterations;
      solver.options().projectedProgressFactor = opt.projectedProgress;
      Data scratch(model);
      for (size_t i; (i = next.fetch_add(1)) < pending.size();) {
        ReachCorner& c = vol.corners[static_cast<size_t>(pending[i])];
        if (opt.floorBlocks && c.position.y() < 0.0)
          continue; // below the floor: unreachable without asking
        const int s = b.seedOf[static_cast<size_t>(pending[i])];
        const Eigen::VectorXd seed =
          s >= 0 ? vol.corners[static_cast<size_t>(s)].posture : setup.startPosture();
        const double handTolerance =
          opt.handTolerance > 0 ? opt.handTolerance * opt.tolerance : 0.0;
        ReachResult r =
          reach(solver, setup, c.position, seed, opt.tolerance, opt.gazeRequired, handTolerance);
        if (!r.reached && r.insideSegment >= 0 && s >= 0) {
          // The neighbour's posture led the hand into the body (a crouch that puts a shin
          // where the goal is, say): ask once more from the start posture.
          ReachResult again = reach(solver,
                                    setup,
                                    c.position,
                                    setup.startPosture(),
                                    opt.tolerance,
                                    opt.gazeRequired,
                                    handTolerance);
          again.solve.iterations += r.solve.iterations;
          if (again.reached)
            r = std::move(again);
          else
            r.solve.iterations = again.solve.iterations;
        }
        queries.fetch_add(1);
        c.queried = true;
        c.reached = r.reached;
        c.positionError = r.positionError;
        c.iterations = r.solve.iterations;
        c.posture = r.posture;
        if (!c.reached || opt.hold <= 0)
          continue;
        if (opt.adaptiveHold) {
          Scenario sc = adaptive;
          sc.goal = c.position;
          const SimulationResult sim = simulate(model, sc);
          const SimulationFrame& f = sim.frames.back();
          c.fatigue = 0.0;
          for (const FatigueState& st : f.fatigue)
            c.fatigue = std::max(c.fatigue, st.MF);
          const HoldResult h =
            holdPosture(model, passive, f.q, contacts, loads, 0.0, 0.0, scratch, false);
          c.endurance = h.weakestEndurance;
          c.weakest = h.weakest;
        } else {
          const HoldResult h =
            holdPosture(model, passive, c.posture, contacts, loads, opt.hold, 0.0, scratch, false);
          c.fatigue = h.maxFatigue;
          c.endurance = h.weakestEndurance;
          c.weakest = h.weakest;
        }
      }
    };
    const int nthreads = static_cast<int>(
      std::min<size_t>(static_cast<size_t>(vol.threads), std::max<size_t>(1, pending.size())));
    std::vector<std::thread> pool;
    if (opt.progress && nthreads > 1) {
      // The workers solve; the calling thread reports progress (VTK progress events must
      // come from the thread that runs the pipeline).
      for (int t = 0; t < nthreads; ++t)
        pool.emplace_back(work);
      while (next.load() < pending.size()) {
        opt.progress(levelBase +
                     levelShare *
                       std::min(1.0, double(next.load()) / std::max<size_t>(1, pending.size())));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    } else {
      for (int t = 1; t < nthreads; ++t)
        pool.emplace_back(work);
      work();
    }
    for (auto& th : pool)
      th.join();
    if (failure)
      std::rethrow_exception(failure);
    if (opt.progress)
      opt.progress(levelBase + levelShare);
    vol.ikQueries += queries.load();
  };

  struct Voxel
  {
    Lattice o;
    int depth;
    std::array<int, 8> corners;
  };
  std::vector<int> pending;
  Voxel root{ { 0, 0, 0 }, 0, {} };
  for (int c = 0; c < 8; ++c)
    root.corners[static_cast<size_t>(c)] = b.corner(cornerOf(root.o, N, c), pending, -1);
  std::vector<Voxel> level = { root };
  for (int d = 0; d <= D; ++d) {
    // Share of the progress: later levels have more corners.
    const double base = (std::pow(8.0, d) - 1.0) / (std::pow(8.0, D + 1) - 1.0);
    const double share = std::pow(8.0, d) * 7.0 / (std::pow(8.0, D + 1) - 1.0);
    evaluate(pending, base, share);
    for (int c : pending)
      b.evaluated[static_cast<size_t>(c)] = 1;
    pending.clear();
    std::vector<Voxel> next;
    for (const Voxel& v : level) {
      int reached = 0;
      for (int c : v.corners)
        reached += vol.corners[static_cast<size_t>(c)].reached ? 1 : 0;
      const bool forced = d < opt.minDepth;
      const bool leaf = d == D || (!forced && (reached == 0 || reached == 8));
      if (leaf) {
        ReachLeaf l;
        l.origin = v.o;
        l.depth = d;
        l.status = reached == 8 ? 2 : reached == 0 ? 0 : 1;
        l.corners = v.corners;
        vol.leaves.push_back(l);
        continue;
      }
      // Split: children's new corners are seeded by the nearest reached corner of v.
      const int size = N >> (d + 1);
      for (int child = 0; child < 8; ++child) {
        Voxel cv;
        cv.o = cornerOf(v.o, size, child);
        cv.depth = d + 1;
        for (int c = 0; c < 8; ++c) {
          const Lattice l = cornerOf(cv.o, size, c);
          const Eigen::Vector3d p = b.position(l);
          int seed = -1;
          double best = 1e300;
          for (int pc : v.corners) {
            const ReachCorner& parent = vol.corners[static_cast<size_t>(pc)];
            if (!parent.reached)
              continue;
            const double dist = (parent.position - p).squaredNorm();
            if (dist < best || (dist == best && pc < seed)) {
              best = dist;
              seed = pc;
            }
          }
          cv.corners[static_cast<size_t>(c)] = b.corner(l, pending, seed);
        }
        next.push_back(cv);
      }
    }
    level = std::move(next);
  }
  if (opt.progress)
    opt.progress(1.0);
  vol.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return vol;
}

} // namespace fik
