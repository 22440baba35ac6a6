#include "Reach/ReachHold.h"

#include "Common/Error.h"
#include "Common/Parallel.h"

#include <algorithm>
#include <chrono>

namespace fik {

const char* toString(PointStatus s)
{
  switch (s) {
    case PointStatus::NotReached:
      return "not reached";
    case PointStatus::Reached:
      return "reached";
    case PointStatus::InsideBody:
      return "inside the body";
    case PointStatus::BelowFloor:
      return "below the floor";
    case PointStatus::ReachedOverloaded:
      return "reached, overloaded";
  }
  return "?";
}

SolverOptions PointQueryOptions::defaultIK()
{
  SolverOptions o;
  o.restarts = 0;
  o.maxIterations = 100;
  o.stallIterations = 6;
  // Patience near the reach boundary (Documentation/Method.md, "Reach queries"): a distant
  // target that needs the legs (weight 300) is approached slowly, and the extrapolated stop
  // with a factor of 1 and the damping's fade from 5 cm left a third of the corners that a
  // 300-iteration solve reaches as "not reached".
  o.projectedProgressFactor = 2.0;
  o.dampingErrorScale = 0.5;
  return o;
}

PointHoldContext::PointHoldContext(const ReachSetup& setup, const HoldOptions& hold)
  : setup_(&setup), hold_(hold), passive_(setup.model()),
    loadCase_{ setup.contactSegments(),
               { massAtSite(setup.model(),
                            setup.model().sites()[static_cast<size_t>(setup.gripSite())].name,
                            hold.load) } },
    balls_(chainReachBalls(setup))
{
  const Model& m = setup.model();
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  startVolumes_ = bodyCapsules(m, d);
  for (int s = 0; s < m.numSegments(); ++s)
    if (std::none_of(
          balls_.begin(), balls_.end(), [s](const ReachBall& b) { return b.segment == s; }))
      moving_.push_back(s);
}

std::vector<ReachBall> chainReachBalls(const ReachSetup& setup)
{
  const Model& m = setup.model();
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  const Site& grip = m.sites()[static_cast<size_t>(setup.gripSite())];
  std::vector<char> inChain(static_cast<size_t>(m.numDofs()), 0);
  for (int k : setup.activeDofs())
    inChain[static_cast<size_t>(k)] = 1;
  const auto segment = [&](int s) -> const Segment& {
    return m.segments()[static_cast<size_t>(s)];
  };
  const auto inboard = [&](int s) -> const Joint& {
    return m.joints()[static_cast<size_t>(segment(s).joint)];
  };
  const auto hasDof = [&](int s, bool slidingOnly) {
    const Joint& j = inboard(s);
    for (int k = j.firstDof; k < j.firstDof + j.numDofs; ++k)
      if (inChain[static_cast<size_t>(k)] &&
          (!slidingOnly || m.dofs()[static_cast<size_t>(k)].type == DofType::Prismatic))
        return true;
    return false;
  };
  // The tree path between segments a and b: the segments from a up to their common ancestor
  // (excluded) and from b up to it; the inboard joints of these are the path's joints.
  struct Path
  {
    std::vector<int> up, down;
  };
  const auto path = [&](int a, int b) {
    Path p;
    int c = b;
    while (!m.isAncestorOrSelf(c, a)) {
      p.down.push_back(c);
      c = segment(c).parent;
    }
    for (int s = a; s != c; s = segment(s).parent)
      p.up.push_back(s);
    return p;
  };
  const auto moves = [&](const Path& p) {
    for (int s : p.up)
      if (hasDof(s, false))
        return true;
    for (int s : p.down)
      if (hasDof(s, false))
        return true;
    return false;
  };
  // What the solve keeps in place: the fixed root, the floating pelvis when no base DOF is in
  // the chain, and every segment joined to one of these by joints without a DOF of the chain
  // (exactly, to the bit); and the supports, held to 1e-5 m. (A strategy rooted elsewhere, a
  // support say, moves the pelvis through the legs.) Segments joined to a support only are
  // left out: the support's drift is measured at its origin, and their centres would move with
  // its rotation.
  std::vector<int> anchors;
  if (!setup.root().floating())
    anchors.push_back(setup.root().segment);
  bool baseMoves = false;
  for (int k : setup.activeDofs())
    baseMoves = baseMoves || k < Model::kBaseDofs;
  if (setup.root().floating() && !baseMoves)
    anchors.push_back(m.rootSegment());
  std::vector<int> fixed;
  for (int s = 0; s < m.numSegments(); ++s)
    for (int a : anchors)
      if (!moves(path(a, s))) {
        fixed.push_back(s);
        break;
      }
  std::vector<char> isFixed(static_cast<size_t>(m.numSegments()), 0);
  for (int s : fixed)
    isFixed[static_cast<size_t>(s)] = 1;
  std::vector<int> held; // the supports not already fixed
  for (const auto& sp : setup.supportPoses())
    if (!isFixed[static_cast<size_t>(sp.first)] &&
        std::find(held.begin(), held.end(), sp.first) == held.end())
      held.push_back(sp.first);
  // How far a segment's volume reaches beyond its origin (rigid: from the start posture).
  std::vector<double> extent(static_cast<size_t>(m.numSegments()), 0.0);
  for (const Capsule& c : bodyCapsules(m, d)) {
    const Eigen::Vector3d o = d.pose[static_cast<size_t>(c.segment)].translation();
    const double half = std::max({ c.radius, c.ua, c.wa, c.ub, c.wb, c.cap });
    double& e = extent[static_cast<size_t>(c.segment)];
    e = std::max(e, std::max((c.a - o).norm(), (c.b - o).norm()) + half);
  }
  // The length of the tree path from F's origin to the point `to` of segment `last`: each step
  // between two points of one rigid segment adds their distance (the triangle inequality
  // along the path). Infinite when a sliding DOF of the chain lies on it.
  const auto length = [&](int F, int last, const Eigen::Vector3d& to) {
    const Path p = path(F, last);
    double r = 0.0;
    bool slide = false;
    Eigen::Vector3d at = Eigen::Vector3d::Zero(); // F's origin, its inboard joint's centre
    for (int s : p.up) {
      r += at.norm(); // to this segment's origin, its inboard joint's centre
      slide = slide || hasDof(s, true);
      at = inboard(s).offset; // the same point in the parent's frame
    }
    for (auto it = p.down.rbegin(); it != p.down.rend(); ++it) {
      r += (at - inboard(*it).offset).norm(); // to the child's centre, in this frame
      slide = slide || hasDof(*it, true);
      at.setZero(); // the child's origin
    }
    r += (at - to).norm();
    return slide ? std::numeric_limits<double>::infinity() : r;
  };
  std::vector<ReachBall> out;
  for (int pass = 0; pass < 2; ++pass)
    for (int F : pass == 0 ? fixed : held) {
      ReachBall b;
      b.segment = F;
      b.centre = d.pose[static_cast<size_t>(F)].translation();
      // A support is held to within 1e-5 m (the solve's drift allowance): room for it.
      const double drift = pass == 0 ? 0.0 : 1e-5;
      b.radius = length(F, grip.segment, grip.position) + drift;
      b.bodyRadius = 0.0;
      for (int s = 0; s < m.numSegments(); ++s)
        if (!isFixed[static_cast<size_t>(s)])
          b.bodyRadius = std::max(b.bodyRadius,
                                  length(F, s, Eigen::Vector3d::Zero()) +
                                    extent[static_cast<size_t>(s)] + drift);
      out.push_back(b);
    }
  return out;
}

namespace {
/// The adaptive hold's run: fatigue minimization for the hold time, at a step of a 120th of
/// it (at least 0.5 s), recording only the end.
SimulationOptions adaptiveRun(const HoldOptions& h)
{
  SimulationOptions o;
  o.duration = std::max(h.hold, 1e-3);
  o.dt = std::min(std::max(0.5, o.duration / 120.0), o.duration);
  o.tonus = h.tonus;
  o.outputInterval = o.duration;
  return o;
}

double maxOf(const Eigen::VectorXd& v)
{
  return v.size() ? v.maxCoeff() : 0.0;
}

/// The effort task (Documentation/Method.md, "Effort-aware reach"): from the reached posture,
/// a few IK steps whose lowest level is one posture task over the chain asking for the rest
/// posture's usual pull plus -effortGain * grad E (E = sum of squared target loads,
/// effortGradient); the higher levels (hand, gaze, balance) and the hard constraints keep
/// their priority. The steps stop when E falls by less than 0.5 % in one. The new posture is
/// kept only if the query still counts it as reached and its largest target load is lower.
void lowerEffort(IKSolver& solver,
                 Data& scratch,
                 const PointHoldContext& ctx,
                 const Eigen::Vector3d& goal,
                 const PointQueryOptions& query,
                 double handTolerance,
                 ReachResult& r,
                 PointAnswer& a)
{
  const ReachSetup& setup = ctx.setup();
  const Model& model = setup.model();
  IKProblem p = setup.problem(goal);
  int lowest = 1;
  for (Task& t : p.tasks) {
    if (!query.gazeRequired && t.type == TaskType::LookAt)
      t.optional = true;
    if (handTolerance > 0 && t.type == TaskType::Position && t.target == goal)
      t.tolerance = handTolerance;
    lowest = std::max(lowest, t.level);
  }
  // The rest posture's pull joins the effort task's request (one posture task over the chain
  // at the lowest level instead of two: the same least-squares target, half the rows).
  bool hasRest = false;
  Task rest;
  std::vector<Task> kept;
  for (const Task& t : p.tasks) {
    if (!hasRest && t.type == TaskType::Posture && t.level == lowest && t.dofs == p.activeDofs) {
      rest = t;
      hasRest = true;
    } else {
      kept.push_back(t);
    }
  }
  p.tasks = kept;
  Task effort;
  effort.type = TaskType::Posture;
  effort.name = "effort";
  effort.level = lowest;
  effort.gain = 1.0;
  effort.maxStep = ctx.hold().effortMaxStep;
  effort.optional = true;
  effort.dofs = p.activeDofs;
  effort.reference.assign(p.activeDofs.size(), 0.0);
  p.tasks.push_back(effort);
  Task& e = p.tasks.back();

  Eigen::VectorXd q = r.posture, grad;
  JointLoads jl;
  double E = effortGradient(model, ctx.passive(), q, ctx.loadCase(), scratch, grad, &jl);
  const double before = maxOf(jl.targetLoad);
  a.maxTargetLoadBefore = a.maxTargetLoad = before;
  if (!(E > 0) || !(before >= ctx.hold().effortThreshold))
    return;
  for (int i = 0; i < ctx.hold().effortIterations; ++i) {
    ++a.effortIterations;
    for (size_t j = 0; j < p.activeDofs.size(); ++j) {
      const int k = p.activeDofs[j];
      const double pull =
        hasRest ? std::clamp(rest.gain * (rest.reference[j] - q[k]), -rest.maxStep, rest.maxStep)
                : 0.0;
      e.reference[j] = q[k] + pull - ctx.hold().effortGain * grad[k];
    }
    solver.step(p, q, solver.options().dt);
    const double next = effortGradient(model, ctx.passive(), q, ctx.loadCase(), scratch, grad);
    const bool slow = next > (1.0 - 5e-3) * E;
    E = next;
    if (slow)
      break;
  }
  // The query's own verdict on the new posture (a solve from it: nothing to do when the hand
  // is still there).
  ReachResult again =
    reach(solver, setup, goal, q, query.tolerance, query.gazeRequired, handTolerance);
  a.effortIterations += again.solve.iterations;
  if (!again.reached)
    return;
  const double after =
    maxOf(jointLoads(model, ctx.passive(), again.posture, ctx.loadCase(), scratch).targetLoad);
  if (!(after < before))
    return;
  again.solve.iterations += r.solve.iterations;
  again.solve.phases = r.solve.phases; // the reach's own (the re-solve's are effortIterations)
  r = std::move(again);
  a.maxTargetLoad = after;
}

void annotate(PointAnswer& a,
              const PointHoldContext& ctx,
              const Eigen::Vector3d& goal,
              Data& scratch)
{
  const Model& model = ctx.setup().model();
  const HoldOptions& hold = ctx.hold();
  if (hold.adaptiveHold) {
    const SimulationResult sim =
      simulate(model, ctx.setup().problem(goal), ctx.loadCase(), a.posture, adaptiveRun(hold));
    const SimulationFrame& f = sim.frames.back();
    a.fatigue = 0.0;
    for (const FatigueState& st : f.fatigue)
      a.fatigue = std::max(a.fatigue, st.MF);
    const HoldResult h =
      holdPosture(model, ctx.passive(), f.q, ctx.loadCase(), 0.0, 0.0, scratch, false);
    a.endurance = h.weakestEndurance;
    a.weakest = h.weakest;
  } else {
    const HoldResult h =
      holdPosture(model, ctx.passive(), a.posture, ctx.loadCase(), hold.hold, 0.0, scratch, false);
    a.fatigue = h.maxFatigue;
    a.endurance = h.weakestEndurance;
    a.weakest = h.weakest;
  }
}
} // namespace

PointAnswer reachAndHold(IKSolver& solver,
                         Data& scratch,
                         const PointHoldContext& ctx,
                         const Eigen::Vector3d& goal,
                         const Eigen::VectorXd& seed,
                         const PointQueryOptions& query)
{
  PointAnswer a;
  if (query.floorBlocks && goal.y() < 0.0) {
    a.status = PointStatus::BelowFloor;
    return a; // below the floor: unreachable without asking
  }
  if (query.quickReject && goal.allFinite()) {
    // Beyond the chain's length from a segment kept in place, and beyond every moving
    // segment's volume: no posture gets the grip within the tolerance, and the point can only
    // lie in the body where the body does not move. The error is at least the distance beyond
    // the ball.
    double beyond = 0.0;
    for (const ReachBall& b : ctx.reachBalls()) {
      const double r = (goal - b.centre).norm();
      if (r > b.bodyRadius)
        beyond = std::max(beyond, r - b.radius);
    }
    if (beyond > query.tolerance) {
      // Inside a segment that the chain does not move, as the solve would have found it.
      a.insideSegment = segmentContaining(ctx.startVolumes(), goal, ctx.movingSegments());
      a.status = a.insideSegment >= 0 ? PointStatus::InsideBody : PointStatus::NotReached;
      a.positionError = beyond;
      return a;
    }
  }
  const ReachSetup& setup = ctx.setup();
  const double handTolerance =
    query.handTolerance > 0 ? query.handTolerance * query.tolerance : 0.0;
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  auto t0 = Clock::now();
  ReachResult r =
    reach(solver, setup, goal, seed, query.tolerance, query.gazeRequired, handTolerance);
  if (!r.reached && r.insideSegment >= 0 && seed.size() > 0) {
    // The neighbour's posture led the hand into the body (a crouch that puts a shin where the
    // goal is, say): ask once more from the start posture.
    ReachResult again = reach(solver,
                              setup,
                              goal,
                              setup.startPosture(),
                              query.tolerance,
                              query.gazeRequired,
                              handTolerance);
    again.solve.iterations += r.solve.iterations;
    again.solve.phases += r.solve.phases;
    if (again.reached) {
      r = std::move(again);
    } else {
      r.solve.iterations = again.solve.iterations;
      r.solve.phases = again.solve.phases;
    }
  }
  a.seconds.reach = since(t0);
  t0 = Clock::now();
  if (r.reached && ctx.hold().hold > 0 && ctx.hold().effortAware)
    lowerEffort(solver, scratch, ctx, goal, query, handTolerance, r, a);
  a.seconds.effort = since(t0);
  a.queried = true;
  a.reached = r.reached;
  a.status = r.reached              ? PointStatus::Reached
             : r.insideSegment >= 0 ? PointStatus::InsideBody
                                    : PointStatus::NotReached;
  a.insideSegment = r.insideSegment;
  a.positionError = r.positionError;
  a.iterations = r.solve.iterations;
  a.phases = r.solve.phases;
  a.posture = std::move(r.posture);
  if (a.reached && ctx.hold().hold > 0) {
    t0 = Clock::now();
    annotate(a, ctx, goal, scratch);
    a.seconds.hold = since(t0);
    // The weakest half-joint gives out before the hold ends: reached, but overloaded.
    if (a.endurance < ctx.hold().hold)
      a.status = PointStatus::ReachedOverloaded;
  }
  return a;
}

std::vector<PointAnswer> holdFatigueAt(const ReachSetup& setup,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const HoldOptions& hold,
                                       const PointQueryOptions& query,
                                       int threads,
                                       const std::function<void(double)>& progress)
{
  const Model& model = setup.model();
  const PointHoldContext ctx(setup, hold);
  std::vector<PointAnswer> answers(points.size());
  struct Worker
  {
    IKSolver solver;
    Data scratch;
  };
  parallelFor(
    points.size(),
    threads,
    [&]() {
      return Worker{ IKSolver(model, query.ik), Data(model) };
    },
    [&](Worker& w, std::size_t i) {
      answers[i] = reachAndHold(w.solver, w.scratch, ctx, points[i], Eigen::VectorXd(), query);
    },
    progress);
  return answers;
}

HeldPosture holdAt(const ReachSetup& setup,
                   const Eigen::Vector3d& goal,
                   const HoldOptions& hold,
                   double sampleDt,
                   const Eigen::VectorXd& prescribed)
{
  const Model& m = setup.model();
  const PointHoldContext context(setup, hold);
  PointQueryOptions query;
  query.quickReject = false; // a target out of reach still gets its closest posture
  IKSolver solver(m, query.ik);
  Data scratch(m);
  HeldPosture out;
  if (prescribed.size() == 0) {
    out.answer = reachAndHold(solver, scratch, context, goal, Eigen::VectorXd(), query);
    if (out.answer.posture.size() == 0) // decided without IK: nothing to hold
      throw Error("the target is " + std::string(toString(out.answer.status)) +
                  ": no posture to hold");
  } else {
    if (prescribed.size() != m.numDofs())
      throw Error("a prescribed posture needs " + std::to_string(m.numDofs()) + " values");
    // Placed from the strategy's root: the seat stays under a seated body, crouch's left foot
    // on the floor.
    forwardKinematics(m, scratch, prescribed, setup.root());
    out.answer.posture = scratch.q;
    out.answer.reached = true;
  }
  out.comInSupport = solver.evaluate(setup.problemWithoutGoal(), out.answer.posture).comInSupport;
  out.hold = holdPosture(
    m, context.passive(), out.answer.posture, context.loadCase(), hold.hold, sampleDt, scratch);
  return out;
}

} // namespace fik
