// Shared helpers of the fuzz targets (libFuzzer entry points, also built into a plain replay
// program for ctest). A finding is a crash: a sanitizer report, an uncaught exception that is
// not a fik::Error, a hang, or a failed FIK_FUZZ_CHECK (a consumer's output that is not
// finite, a written file that does not read back...).
#pragma once

#include "IK/Strategy.h"

#include <Eigen/Core>

#include <cstdio>
#include <cstdlib>
#include <string>

#define FIK_FUZZ_CHECK(cond, what)                                                                 \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      ::fik::fuzz::fail(__FILE__, __LINE__, #cond, what);                                          \
  } while (0)

namespace fik::fuzz {

[[noreturn]] inline void fail(const char* file, int line, const char* cond, const std::string& what)
{
  std::fprintf(stderr, "FUZZ FINDING %s:%d: %s (%s)\n", file, line, what.c_str(), cond);
  std::abort();
}

template<typename Derived>
bool finite(const Eigen::DenseBase<Derived>& m)
{
  return m.allFinite();
}

/// Not NaN (infinity allowed: a target load with zero strength is infinite by design).
template<typename Derived>
bool noNaN(const Eigen::DenseBase<Derived>& m)
{
  return !m.hasNaN();
}

/// A reach query cut short (a few iterations, no restarts): what a fuzzed file feeds into the
/// solver, at a bounded cost per input.
inline ReachResult boundedReach(const Model& model,
                                const ReachSetup& setup,
                                const Eigen::Vector3d& goal,
                                int maxIterations)
{
  SolverOptions o;
  o.maxIterations = maxIterations;
  o.restarts = 0;
  IKSolver solver(model, o);
  return reach(solver, setup, goal);
}

} // namespace fik::fuzz
