target_sources(rcmik PRIVATE solver.cc registry.cc restoration.cc tracking.cc start_search.cc
                             seed_predictor.cc secant_model.cc nsp/null_space_solver.cc
                             hqp/hierarchical_qp_solver.cc)

foreach(family qp nlp global)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
