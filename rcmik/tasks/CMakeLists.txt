# One file per task (docs/tasks.md): every tasks/*.cc is part of the library,
# so a new task needs no line here.
file(GLOB RCMIK_TASK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
target_sources(rcmik PRIVATE ${RCMIK_TASK_SOURCES})
