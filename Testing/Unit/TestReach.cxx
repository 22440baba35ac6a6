#include "Body/DefaultHuman.h"
#include "Common/Error.h"
#include "Kinematics/BodyVolume.h"
#include "Reach/ReachHold.h"
#include "Reach/ReachVolume.h"

#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <random>
#include <set>

using namespace fik;
using Catch::Matchers::Contains;

namespace {

using test::human;

/// A two-link arm on a fixed base: a 3-DOF shoulder with full rotations and a 1-DOF elbow.
/// Its grip reaches exactly the spherical shell |L1 - L2| <= r <= L1 + L2 about the shoulder.
Model twoLinkArm(double L1, double L2)
{
  ModelDescription d;
  d.name = "two-link";
  HalfJoint h{ "motion", "general", Strength{ 10.0, {}, {}, "" } };
  HalfJoint none{ "", "base", Strength{} };
  auto segment = [&](const std::string& name,
                     int parent,
                     const Eigen::Vector3d& offset,
                     double mass,
                     const Eigen::Vector3d& com) {
    Segment s;
    s.name = name;
    s.parent = parent;
    s.joint = static_cast<int>(d.segments.size());
    s.mass = mass;
    s.com = com;
    Joint j;
    j.name = name + "_joint";
    j.parent = parent;
    j.child = s.joint;
    j.offset = offset;
    j.firstDof = static_cast<int>(d.dofs.size());
    d.segments.push_back(s);
    d.joints.push_back(j);
  };
  auto dof = [&](const std::string& name, DofType t, int axis, double lo, double hi, bool base) {
    Dof k;
    k.name = name;
    k.joint = static_cast<int>(d.joints.size()) - 1;
    k.type = t;
    k.axis = Eigen::Vector3d::Unit(axis);
    k.lower = lo;
    k.upper = hi;
    k.rest = std::min(std::max(0.0, lo), hi);
    k.positive = k.negative = base ? none : h;
    d.dofs.push_back(k);
    d.joints.back().numDofs++;
  };
  segment("pelvis", -1, Eigen::Vector3d(0, 1, 0), 1.0, Eigen::Vector3d::Zero());
  for (int a : { 0, 1, 2 })
    dof(std::string("base_t") + "xyz"[a], DofType::Prismatic, a, -1, 1, true);
  dof("base_yaw", DofType::Revolute, 1, -M_PI, M_PI, true);
  dof("base_tilt", DofType::Revolute, 2, -M_PI / 2, M_PI / 2, true);
  dof("base_obliquity", DofType::Revolute, 0, -M_PI / 2, M_PI / 2, true);
  segment("upper", 0, Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(0, -L1 / 2, 0));
  dof("sh_x", DofType::Revolute, 0, -M_PI, M_PI, false);
  dof("sh_y", DofType::Revolute, 1, -M_PI, M_PI, false);
  dof("sh_z", DofType::Revolute, 2, -M_PI, M_PI, false);
  segment("fore", 1, Eigen::Vector3d(0, -L1, 0), 1.0, Eigen::Vector3d(0, -L2 / 2, 0));
  dof("el_z", DofType::Revolute, 2, 0.0, M_PI, false);
  d.sites.push_back(Site{ "r_grip", 2, Eigen::Vector3d(0, -L2, 0), Eigen::Vector3d::Zero(), "" });
  return Model(d);
}

const char* kArmStrategy = R"({"format": "fatigueik-strategy", "version": 1, "name": "two-link",
  "root": "pelvis", "feet_on_floor": false, "chains": {"arm": ["sh_*", "el_*"]},
  "tasks": [{"type": "position", "site": "{side}_grip", "target": "goal", "level": 1,
             "tolerance": 0.0005, "max_step": 0.2}]})";

/// The volume the threading tests build, then compare with the same volume built another way:
/// depth 3, 1 kg held 30 s, on one thread.
ReachVolumeOptions threadedVolumeOptions()
{
  ReachVolumeOptions o;
  o.maxDepth = 3;
  o.hold.load = 1.0;
  o.hold.hold = 30;
  o.threads = 1;
  return o;
}

} // namespace

TEST_CASE("a two-link arm's reach volume matches the analytic spherical shell", "[reach]")
{
  const double L1 = 0.3, L2 = 0.2;
  const Model m = twoLinkArm(L1, L2);
  const Strategy st = readStrategyString(kArmStrategy, "two-link.json");
  const ReachSetup setup(m, st, "arm", Hand::Right);
  ReachVolumeOptions o;
  o.bounds =
    Eigen::AlignedBox3d(Eigen::Vector3d(-0.55, 0.45, -0.55), Eigen::Vector3d(0.55, 1.55, 0.55));
  o.minDepth = 2;
  o.maxDepth = 5;
  o.hold.hold = 0;
  o.query.ik.restarts = 2;
  o.query.floorBlocks = false;
  const ReachVolume v = buildReachVolume(m, setup, o);
  const double shell = 4.0 / 3.0 * M_PI * (std::pow(L1 + L2, 3) - std::pow(L1 - L2, 3));
  CAPTURE(v.volume(LeafStatus::Reachable), v.volume(LeafStatus::Boundary), shell);
  // The true volume lies between the reachable leaves and the reachable plus boundary leaves.
  CHECK(v.volume(LeafStatus::Reachable) <= shell);
  CHECK(v.volume(LeafStatus::Reachable) + v.volume(LeafStatus::Boundary) >= shell);
  // At this resolution (3.4 cm cells) the midpoint estimate is within 10 %.
  CHECK(std::abs(v.volume(LeafStatus::Reachable) + 0.5 * v.volume(LeafStatus::Boundary) - shell) <
        0.1 * shell);
  // The corner-share estimate lies between the bounds and closer to the truth than the
  // midpoint: a boundary cell of a smooth surface is cut in proportion to its reached corners.
  const double estimate = v.estimatedVolume();
  CAPTURE(estimate);
  CHECK(estimate >= v.volume(LeafStatus::Reachable));
  CHECK(estimate <= v.volume(LeafStatus::Reachable) + v.volume(LeafStatus::Boundary));
  CHECK(std::abs(estimate - shell) <
        std::abs(v.volume(LeafStatus::Reachable) + 0.5 * v.volume(LeafStatus::Boundary) - shell));
  CHECK(std::abs(estimate - shell) < 0.03 * shell);
  // Every corner's answer agrees with the shell (to a cell's tolerance at the surfaces).
  const Eigen::Vector3d centre(0, 1, 0);
  for (const ReachCorner& c : v.corners) {
    const double r = (c.position - centre).norm();
    if (r < L1 + L2 - 0.01 && r > L1 - L2 + 0.01)
      CHECK(c.reached);
    if (r > L1 + L2 + 0.01 || r < L1 - L2 - 0.01)
      CHECK_FALSE(c.reached);
  }
}

TEST_CASE("a reach ball is the chain's length from its fixed segment", "[reach][reject]")
{
  // The two-link arm: the fixed pelvis' origin is the shoulder, the path L1 then L2.
  const double L1 = 0.3, L2 = 0.2;
  const Model arm = twoLinkArm(L1, L2);
  const ReachSetup two(arm, readStrategyString(kArmStrategy, "two-link.json"), "arm", Hand::Right);
  const std::vector<ReachBall> balls = chainReachBalls(two);
  REQUIRE(balls.size() == 1); // the upper and fore arms move
  CHECK(balls[0].segment == arm.findSegment("pelvis"));
  CHECK((balls[0].centre - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK(balls[0].radius == Approx(L1 + L2).epsilon(1e-12));

  // The default man's feet, from the joint centres of the start posture: ankle, knee, hip,
  // vl5, vt10, sternoclavicular, shoulder, elbow, wrist (each the origin of the segment it
  // moves; consecutive ones on one segment: the tree below), then the grip.
  {
    const Model& m = human();
    const ReachSetup setup(m, loadStrategy("direct"), "whole-body", Hand::Right);
    Data d(m);
    forwardKinematics(m, d, setup.startPosture());
    const auto centre = [&](const char* segment) {
      return d.pose[static_cast<size_t>(m.findSegment(segment))].translation();
    };
    const auto parent = [&](const char* segment) {
      return m.segments()[static_cast<size_t>(m.findSegment(segment))].parent;
    };
    CHECK(parent("l_foot") == m.findSegment("l_calf"));
    CHECK(parent("l_calf") == m.findSegment("l_thigh"));
    CHECK(parent("l_thigh") == m.findSegment("pelvis"));
    CHECK(parent("abdomen") == m.findSegment("pelvis"));
    CHECK(parent("thorax") == m.findSegment("abdomen"));
    CHECK(parent("r_clavicle") == m.findSegment("thorax"));
    CHECK(parent("r_upperarm") == m.findSegment("r_clavicle"));
    CHECK(parent("r_forearm") == m.findSegment("r_upperarm"));
    CHECK(parent("r_hand") == m.findSegment("r_forearm"));
    const std::vector<Eigen::Vector3d> path = {
      centre("l_foot"),     centre("l_calf"),
      centre("l_thigh"),    centre("abdomen"),
      centre("thorax"),     centre("r_clavicle"),
      centre("r_upperarm"), centre("r_forearm"),
      centre("r_hand"),     sitePosition(m, d, setup.gripSite())
    };
    double length = 0.0;
    for (size_t i = 1; i < path.size(); ++i)
      length += (path[i] - path[i - 1]).norm();
    bool found = false;
    for (const ReachBall& b : chainReachBalls(setup))
      if (b.segment == m.findSegment("l_foot")) {
        found = true;
        // The solve's fixed root (the left foot: Strategy.cxx roots a floating pelvis with
        // supports at the first one), so no drift allowance.
        CHECK(b.radius == Approx(length).epsilon(1e-12));
        CHECK((b.centre - centre("l_foot")).norm() < 1e-12);
      }
    CHECK(found);
  }

  // The human: for postures drawn at random within the chain's limits, the grip stays within
  // each ball's radius of its fixed segment's origin (wherever that segment then is), and some
  // posture comes within 15 % of it (the bound is the chain's length, not a loose one).
  const Model& m = human();
  for (const char* strategy : { "direct", "crouch", "seated" })
    for (const char* chain : { "arm", "whole-body" }) {
      INFO(strategy << " " << chain);
      const ReachSetup setup(m, loadStrategy(strategy), chain, Hand::Right);
      const std::vector<ReachBall> b = chainReachBalls(setup);
      REQUIRE(!b.empty());
      std::mt19937 rng(7);
      Data d(m);
      std::vector<double> farthest(b.size(), 0.0);
      int outside = 0;
      for (int sample = 0; sample < 2000; ++sample) {
        Eigen::VectorXd q = setup.startPosture();
        for (int k : setup.activeDofs()) {
          const Dof& dof = m.dofs()[static_cast<size_t>(k)];
          if (dof.type == DofType::Revolute)
            q[k] = std::uniform_real_distribution<double>(dof.lower, dof.upper)(rng);
        }
        // Straight limbs now and then: the far end of the ranges.
        if (sample % 4 == 0)
          for (int k : setup.activeDofs())
            if (m.dofs()[static_cast<size_t>(k)].type == DofType::Revolute)
              q[k] = std::min(std::max(0.0, m.dofs()[static_cast<size_t>(k)].lower),
                              m.dofs()[static_cast<size_t>(k)].upper);
        forwardKinematics(m, d, q);
        const Eigen::Vector3d grip = sitePosition(m, d, setup.gripSite());
        const std::vector<Capsule> volumes = bodyCapsules(m, d);
        for (size_t i = 0; i < b.size(); ++i) {
          const Eigen::Vector3d o = d.pose[static_cast<size_t>(b[i].segment)].translation();
          const double r = (grip - o).norm();
          farthest[i] = std::max(farthest[i], r);
          outside += r > b[i].radius ? 1 : 0;
          // The moving segments' volumes stay within bodyRadius.
          for (const Capsule& c : volumes) {
            const bool kept = std::any_of(
              b.begin(), b.end(), [&](const ReachBall& x) { return x.segment == c.segment; });
            const double half = std::max({ c.radius, c.ua, c.wa, c.ub, c.wb, c.cap });
            const double far = std::max((c.a - o).norm(), (c.b - o).norm()) + half;
            outside += !kept && far > b[i].bodyRadius ? 1 : 0;
          }
        }
      }
      CHECK(outside == 0);
      // The balls' segments are those the solve keeps in place: after solves to goals all
      // round the body, each still has its origin at the ball's centre, the grip inside.
      IKSolver solver(m, PointQueryOptions::defaultIK());
      for (int g = 0; g < 6; ++g) {
        const Eigen::Vector3d goal(std::uniform_real_distribution<double>(-0.8, 0.9)(rng),
                                   std::uniform_real_distribution<double>(0.1, 2.0)(rng),
                                   std::uniform_real_distribution<double>(-0.8, 0.9)(rng));
        const ReachResult r = reach(solver, setup, goal);
        forwardKinematics(m, d, r.posture);
        const Eigen::Vector3d grip = sitePosition(m, d, setup.gripSite());
        for (const ReachBall& ball : b) {
          CAPTURE(goal.transpose(), m.segments()[static_cast<size_t>(ball.segment)].name);
          CHECK((d.pose[static_cast<size_t>(ball.segment)].translation() - ball.centre).norm() <
                1e-4);
          CHECK((grip - ball.centre).norm() <= ball.radius);
        }
      }
      // The tightest ball: some posture comes close to its edge.
      double best = 0.0;
      for (size_t i = 0; i < b.size(); ++i)
        best = std::max(best, farthest[i] / b[i].radius);
      CHECK(best > 0.85);
    }
}

TEST_CASE("a corner beyond every posture's reach is not reached, without IK", "[reach][reject]")
{
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "whole-body", Hand::Right);
  const PointHoldContext ctx(setup, HoldOptions{});
  IKSolver solver(m, PointQueryOptions::defaultIK());
  Data scratch(m);
  const Eigen::Vector3d far(0.0, 3.0, 0.2); // above any grip of a 1.75 m body, feet planted
  PointQueryOptions query;
  const PointAnswer rejected = reachAndHold(solver, scratch, ctx, far, Eigen::VectorXd(), query);
  CHECK(rejected.status == PointStatus::NotReached);
  CHECK_FALSE(rejected.queried);
  CHECK(rejected.iterations == 0);
  CHECK(rejected.posture.size() == 0);
  query.quickReject = false;
  const PointAnswer asked = reachAndHold(solver, scratch, ctx, far, Eigen::VectorXd(), query);
  CHECK(asked.status == PointStatus::NotReached);
  CHECK(asked.queried);
  CHECK(asked.iterations > 0);
  // The bound's error is a lower bound of the closest posture's.
  CHECK(rejected.positionError <= asked.positionError);
  CHECK(rejected.positionError > 0.5);
}

TEST_CASE("octree invariants: tiling, depths, corner labels, one query per corner", "[reach]")
{
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "arm", Hand::Right);
  ReachVolumeOptions o;
  o.minDepth = 2;
  o.maxDepth = 4;
  o.hold.hold = 0;
  const ReachVolume v = buildReachVolume(m, setup, o);
  const int N = 1 << o.maxDepth;
  std::vector<int> covered(static_cast<size_t>(N * N * N), 0);
  double total = 0;
  for (const ReachLeaf& l : v.leaves) {
    CHECK(l.depth <= o.maxDepth);
    CHECK(l.depth >= o.minDepth);
    const int size = N >> l.depth;
    for (int i = 0; i < size; ++i)
      for (int j = 0; j < size; ++j)
        for (int k = 0; k < size; ++k)
          ++covered[static_cast<size_t>(((l.origin[0] + i) * N + l.origin[1] + j) * N +
                                        l.origin[2] + k)];
    total += v.leafVolume(l);
    int reached = 0;
    for (int c : l.corners)
      reached += v.corners[static_cast<size_t>(c)].reached;
    if (l.status == LeafStatus::Reachable)
      CHECK(reached == 8);
    if (l.status == LeafStatus::Unreachable)
      CHECK(reached == 0);
    if (l.status == LeafStatus::Boundary) {
      CHECK(reached > 0);
      CHECK(reached < 8);
      CHECK(l.depth == o.maxDepth);
    }
  }
  CHECK(std::all_of(
    covered.begin(), covered.end(), [](int c) { return c == 1; })); // no gap, no overlap
  CHECK(total == Approx(std::pow(v.bounds.sizes().x(), 3)).epsilon(1e-12));
  std::set<std::array<int, 3>> unique;
  long queried = 0;
  for (const ReachCorner& c : v.corners) {
    unique.insert(c.lattice);
    queried += c.queried;
  }
  CHECK(unique.size() == v.corners.size());
  CHECK(queried == v.ikQueries);
  // An arm reaches a good part of a metre-wide sphere (0.298 m3 since the humerus' rotation
  // range took out the postures with the bent forearm turned backwards).
  CHECK(v.volume(LeafStatus::Reachable) > 0.25);
}

TEST_CASE("one thread and two threads give identical volumes", "[reach][threads]")
{
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "upper-body", Hand::Right);
  ReachVolumeOptions o = threadedVolumeOptions();
  const ReachVolume a = buildReachVolume(m, setup, o);
  o.threads = 2;
  const ReachVolume b = buildReachVolume(m, setup, o);
  REQUIRE(a.corners.size() == b.corners.size());
  REQUIRE(a.leaves.size() == b.leaves.size());
  for (size_t i = 0; i < a.corners.size(); ++i) {
    CHECK(a.corners[i].reached == b.corners[i].reached);
    CHECK(a.corners[i].posture == b.corners[i].posture);
    CHECK((a.corners[i].fatigue == b.corners[i].fatigue ||
           (std::isnan(a.corners[i].fatigue) && std::isnan(b.corners[i].fatigue))));
  }
}

TEST_CASE("corners solved elsewhere, in any order and chunks, give the same volume",
          "[reach][threads][ranks]")
{
  // How the ranks of an MPI run share one body's octree: each level's new corners are handed to
  // solveCorners, which here solves them in chunks of 5, last chunk first, with holdFatigueAt.
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "upper-body", Hand::Right);
  ReachVolumeOptions o = threadedVolumeOptions();
  o.query.tolerance = 0.02; // not the default: the hook must be given the volume's options
  const ReachVolume a = buildReachVolume(m, setup, o);
  long levels = 0;
  o.solveCorners = [&](const std::vector<Eigen::Vector3d>& goals) {
    ++levels;
    std::vector<PointAnswer> out(goals.size());
    for (size_t end = goals.size(); end > 0;) {
      const size_t begin = end >= 5 ? end - 5 : 0;
      const std::vector<Eigen::Vector3d> part(goals.begin() + static_cast<long>(begin),
                                              goals.begin() + static_cast<long>(end));
      const std::vector<PointAnswer> r = holdFatigueAt(setup, part, o.hold, o.query, 2);
      std::copy(r.begin(), r.end(), out.begin() + static_cast<long>(begin));
      end = begin;
    }
    return out;
  };
  const ReachVolume b = buildReachVolume(m, setup, o);
  CHECK(levels == 4); // depths 0..3
  REQUIRE(a.corners.size() == b.corners.size());
  REQUIRE(a.leaves.size() == b.leaves.size());
  CHECK(a.ikQueries == b.ikQueries);
  for (size_t i = 0; i < a.corners.size(); ++i) {
    CHECK(a.corners[i].lattice == b.corners[i].lattice);
    CHECK(a.corners[i].status == b.corners[i].status);
    CHECK(a.corners[i].posture == b.corners[i].posture);
    CHECK(a.corners[i].iterations == b.corners[i].iterations);
    CHECK((a.corners[i].fatigue == b.corners[i].fatigue ||
           (std::isnan(a.corners[i].fatigue) && std::isnan(b.corners[i].fatigue))));
  }
  for (size_t i = 0; i < a.leaves.size(); ++i) {
    CHECK(a.leaves[i].status == b.leaves[i].status);
    CHECK(a.leaves[i].corners == b.leaves[i].corners);
  }
  // A hook that answers the wrong number of corners is an error, not a wrong volume.
  o.solveCorners = [](const std::vector<Eigen::Vector3d>&) { return std::vector<PointAnswer>(); };
  CHECK_THROWS_WITH(buildReachVolume(m, setup, o), Contains("answered 0 of 8 corners"));
}

TEST_CASE("a heavier load gives higher fatigue on the same points", "[reach][fatigue]")
{
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "arm", Hand::Right);
  ReachVolumeOptions o;
  o.maxDepth = 3;
  o.hold.hold = 60;
  o.hold.load = 0.0;
  const ReachVolume light = buildReachVolume(m, setup, o);
  o.hold.load = 3.0;
  const ReachVolume heavy = buildReachVolume(m, setup, o);
  int compared = 0, higher = 0;
  double sumLight = 0, sumHeavy = 0;
  for (size_t i = 0; i < std::min(light.corners.size(), heavy.corners.size()); ++i) {
    const ReachCorner &a = light.corners[i], &b = heavy.corners[i];
    if (!a.reached || !b.reached || a.lattice != b.lattice)
      continue;
    ++compared;
    higher += b.fatigue > a.fatigue;
    sumLight += a.fatigue;
    sumHeavy += b.fatigue;
  }
  // The same postures (the load does not change the IK). Almost everywhere the load adds
  // fatigue; at a few points it offsets a passive moment and the most tired half-joint rests.
  CHECK(compared > 10);
  CHECK(higher > compared * 8 / 10);
  CHECK(sumHeavy > 1.5 * sumLight);
}

TEST_CASE("reach volumes relate across chains as the thesis' Fig. 5-8 describes", "[reach][chains]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  ReachVolumeOptions o;
  o.maxDepth = 3;
  o.hold.hold = 0;
  const ReachSetup wide(m, st, "whole-body", Hand::Right);
  o.bounds = defaultReachBounds(wide); // the same cube for all three
  auto lowest = [](const ReachVolume& v) {
    double y = 1e9;
    for (const ReachCorner& c : v.corners)
      if (c.reached)
        y = std::min(y, c.position.y());
    return y;
  };
  const ReachVolume arm = buildReachVolume(m, ReachSetup(m, st, "arm", Hand::Right), o);
  const ReachVolume upper = buildReachVolume(m, ReachSetup(m, st, "upper-body", Hand::Right), o);
  const ReachVolume whole = buildReachVolume(m, wide, o);
  auto count = [](const ReachVolume& v) {
    long n = 0;
    for (const ReachCorner& c : v.corners)
      n += c.reached;
    return n;
  };
  // (B) is larger than (A): the spine adds reach; (C) reaches lower than (B): the hips.
  CHECK(count(upper) > count(arm));
  CHECK(lowest(whole) < lowest(upper));
}

TEST_CASE("the body's own volume is not reachable", "[reach][body]")
{
  const Model& m = human();
  Data d(m);
  forwardKinematics(m, d, m.restPosture());
  // The segment volumes (ANSUR II sizes, Kinematics/BodyVolume.h; the equal-volume capsules
  // before them passed these bounds too): a trunk about as thick as a person's (chest depth
  // 0.2-0.25 m), a forearm a few centimetres.
  const int thorax = m.segmentIndex("thorax"), forearm = m.segmentIndex("r_forearm");
  CHECK(capsuleRadius(m, thorax) > 0.08);
  CHECK(capsuleRadius(m, thorax) < 0.16);
  CHECK(capsuleRadius(m, forearm) > 0.025);
  CHECK(capsuleRadius(m, forearm) < 0.05);

  const Strategy st = loadStrategy("direct");
  const ReachSetup arm(m, st, "arm", Hand::Right);
  IKSolver solver(m);
  const Eigen::Isometry3d& T = d.pose[static_cast<size_t>(thorax)];
  const Eigen::Vector3d mid = T * (0.5 * m.segments()[static_cast<size_t>(thorax)].end);
  const ReachResult inside = reach(solver, arm, mid);
  REQUIRE(inside.insideSegment >= 0); // the thorax, or the abdomen whose capsule overlaps it
  const std::string holder = m.segments()[static_cast<size_t>(inside.insideSegment)].name;
  CHECK((holder == "thorax" || holder == "abdomen"));
  CHECK_FALSE(inside.reached);
  const ReachResult front = reach(solver, arm, mid + Eigen::Vector3d(0.35, 0, 0.1));
  CHECK(front.insideSegment < 0);
  CHECK(front.reached);

  // No reached corner of an arm volume (the trunk does not move) lies within the trunk's
  // capsules at the rest posture; the grid is fine enough to put corners there.
  ReachVolumeOptions o;
  o.maxDepth = 4;
  o.hold.hold = 0;
  const ReachVolume v = buildReachVolume(m, arm, o);
  const std::vector<Capsule> body = bodyCapsules(m, d);
  int inTrunk = 0, trunkCorners = 0;
  for (const ReachCorner& c : v.corners) {
    const int s = segmentContaining(body, c.position);
    if (s < 0 || (m.segments()[static_cast<size_t>(s)].name != "thorax" &&
                  m.segments()[static_cast<size_t>(s)].name != "abdomen"))
      continue;
    ++trunkCorners;
    inTrunk += c.reached ? 1 : 0;
  }
  CHECK(trunkCorners > 0);
  CHECK(inTrunk == 0);
}

TEST_CASE("reach options are checked", "[reach][errors]")
{
  const Model& m = human();
  ReachVolumeOptions o;
  o.maxDepth = 12;
  REQUIRE_THROWS_WITH(checkReachOptions(o, m), Contains("too deep"));
  o.maxDepth = 3;
  o.minDepth = 4;
  REQUIRE_THROWS_WITH(checkReachOptions(o, m), Contains("min-depth"));
  o.minDepth = 1;
  o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 1));
  REQUIRE_THROWS_WITH(checkReachOptions(o, m), Contains("cube"));
  o.bounds.setEmpty();
  o.hold.load = -1;
  REQUIRE_THROWS_WITH(checkReachOptions(o, m), Contains("load"));
}

TEST_CASE("the shipped strategies' whole-body volumes are the same on 1 and 3 threads",
          "[reach][threads]")
{
  // Issue 18: results never depend on the thread count. Three threads on any machine: the
  // corners of a level are cut into other chunks than on one, and the workers finish in another
  // order. Depth 4 with the hold, so that every phase of a query (reach IK, effort task, hold)
  // is compared.
  const Model& m = human();
  for (const char* name : { "direct", "crouch", "seated" }) {
    CAPTURE(name);
    const ReachSetup setup(m, loadStrategy(name), "whole-body", Hand::Right);
    ReachVolumeOptions o;
    o.maxDepth = 4;
    o.hold.load = 2.0;
    o.hold.hold = 60;
    o.threads = 1;
    const ReachVolume a = buildReachVolume(m, setup, o);
    o.threads = 3;
    const ReachVolume b = buildReachVolume(m, setup, o);
    REQUIRE(a.corners.size() == b.corners.size());
    REQUIRE(a.leaves.size() == b.leaves.size());
    CHECK(a.ikQueries == b.ikQueries);
    CHECK(a.volume(LeafStatus::Reachable) > 0.5); // a whole-body volume, not an empty one
    int differing = 0;
    for (size_t i = 0; i < a.corners.size(); ++i) {
      const ReachCorner& x = a.corners[i];
      const ReachCorner& y = b.corners[i];
      const bool same =
        x.lattice == y.lattice && x.status == y.status && x.posture == y.posture &&
        x.iterations == y.iterations &&
        (x.fatigue == y.fatigue || (std::isnan(x.fatigue) && std::isnan(y.fatigue)));
      differing += same ? 0 : 1;
    }
    CHECK(differing == 0);
    for (size_t i = 0; i < a.leaves.size(); ++i)
      CHECK(a.leaves[i].status == b.leaves[i].status);
  }
}
