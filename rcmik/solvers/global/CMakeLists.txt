# Restarts and racing over the registered solvers (docs/global_ik.md).
find_package(Threads REQUIRED)
target_sources(rcmik PRIVATE global_solvers.cc)
target_link_libraries(rcmik PRIVATE Threads::Threads)
