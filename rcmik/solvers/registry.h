// Solvers by name. To add one: implement IkSolver in solvers/<family>/ and
// add a line to the table in registry.cc.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rcmik/solvers/solver.h"

namespace rcmik {

// Names of every registered solver, in registration order.
std::vector<std::string> SolverNames();

// The registered solvers that are built on no other one (the seven families
// of the comparison; not the restart and racing solvers of rcmik/solvers/global/,
// which run them): what `rcmik compare` runs when no --solvers is given.
std::vector<std::string> BackendSolverNames();

// Whether `name` is a registered solver of this build (the optional backends,
// rcmik/config.h, may be absent).
bool SolverAvailable(std::string_view name);

// One-line description of a solver ("" if unknown).
std::string SolverDescription(std::string_view name);

// A new solver; throws InputError listing the registered names if unknown, or
// naming the CMake option if the solver's backend is not in this build.
std::unique_ptr<IkSolver> CreateSolver(std::string_view name);

}  // namespace rcmik
