# Dense strictly convex QP backend: the in-house Goldfarb-Idnani solver. The
# Ipopt reference it is checked against lives in tests/support (tests and
# benchmarks only, not part of the installed library).
target_sources(rcmik PRIVATE qp_problem.cc goldfarb_idnani.cc)
