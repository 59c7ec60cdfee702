# NLP backend tests: the paper's four scenarios per backend, agreement of
# the constrained backends, unreachable targets.
rcmik_add_test(nlp_solver_test SOURCES nlp_solver_test.cc)
