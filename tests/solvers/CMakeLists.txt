add_subdirectory(qp)
