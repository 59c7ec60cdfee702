# Dense strictly convex QP backends: the in-house Goldfarb-Idnani solver and
# the Ipopt reference (tests and benchmarks only).
target_sources(rcmik PRIVATE qp_problem.cc goldfarb_idnani.cc ipopt_qp_solver.cc)
target_link_libraries(rcmik PRIVATE PkgConfig::IPOPT)
