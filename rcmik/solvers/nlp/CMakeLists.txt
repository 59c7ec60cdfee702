# Nonlinear programming backends: one NLP per path point (point_nlp) solved
# with Ipopt, NLopt's SLSQP, or as bounded least squares with Ceres. Each
# backend is optional (RCMIK_WITH_IPOPT, RCMIK_WITH_NLOPT, RCMIK_WITH_CERES);
# the shared NLP and its base class are always built.
target_sources(rcmik PRIVATE nlp_solver_base.cc point_nlp.cc)
if(RCMIK_WITH_NLOPT)
  target_sources(rcmik PRIVATE nlopt_solver.cc)
  target_link_libraries(rcmik PRIVATE NLopt::nlopt)
endif()
if(RCMIK_WITH_CERES)
  target_sources(rcmik PRIVATE ceres_solver.cc)
  target_link_libraries(rcmik PRIVATE Ceres::ceres)
endif()
if(RCMIK_WITH_IPOPT)
  target_sources(rcmik PRIVATE ipopt_solver.cc)
  target_link_libraries(rcmik PRIVATE PkgConfig::IPOPT)
endif()
