// Skips the running test when `name` is not a solver of this build: the Ceres,
// NLopt and Ipopt backends are optional (rcmik/config.h, docs/library.md).
#pragma once

#include <gtest/gtest.h>

#include "rcmik/solvers/registry.h"

#define RCMIK_REQUIRE_SOLVER(name)                          \
  if (!::rcmik::SolverAvailable(name))                      \
  GTEST_SKIP() << "solver '" << (name)                      \
               << "' is not in this build (its backend is " \
                  "off)"
