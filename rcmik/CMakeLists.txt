# The rcmik library: every header under rcmik/ is public and installed, so the
# project includes them the way its users do (#include "rcmik/kinematics/model.h").
add_subdirectory(kinematics)
add_subdirectory(problems)
add_subdirectory(tasks)
add_subdirectory(solvers)
