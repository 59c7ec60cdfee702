# Dense strictly convex QP backend: the in-house Goldfarb-Idnani solver, and
# the equality-only shortcut the IK solvers try first. The Ipopt reference
# they are checked against lives in tests/support (tests and benchmarks only,
# not part of the installed library).
target_sources(rcmik PRIVATE qp_problem.cc goldfarb_idnani.cc equality_qp.cc
                             dense_cholesky.cc)
