find_package(nlohmann_json 3 REQUIRED)

# How rcmik was built, for `rcmik compare`'s summary.json (cli/build_info.h):
# compiler, build type, flags and the library versions found above.
# The flags are the build type's plus the project-wide add_compile_options /
# add_compile_definitions (e.g. -march=native, sanitizers).
string(TOUPPER "${CMAKE_BUILD_TYPE}" rcmik_build_type_upper)
get_directory_property(rcmik_compile_options COMPILE_OPTIONS)
get_directory_property(rcmik_compile_definitions COMPILE_DEFINITIONS)
list(TRANSFORM rcmik_compile_definitions PREPEND "-D")
list(JOIN rcmik_compile_options " " rcmik_compile_options)
list(JOIN rcmik_compile_definitions " " rcmik_compile_definitions)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${rcmik_build_type_upper}} -std=c++${CMAKE_CXX_STANDARD} ${rcmik_compile_options} ${rcmik_compile_definitions}"
       RCMIK_BUILD_FLAGS)
# urdfdom's CMake config has no version; its pkg-config file does.
pkg_check_modules(RCMIK_URDFDOM_PC QUIET urdfdom)
set(urdfdom_VERSION "${RCMIK_URDFDOM_PC_VERSION}")
# A backend left out of this build reports "off", whatever is installed.
foreach(backend Ceres NLopt IPOPT)
  string(TOUPPER ${backend} backend_option)
  if(NOT RCMIK_WITH_${backend_option})
    set(${backend}_VERSION "off")
  endif()
endforeach()
configure_file(build_info_config.h.in ${PROJECT_BINARY_DIR}/generated/cli/build_info_config.h @ONLY)

# Subcommands are a library so tests can call them without a process.
add_library(rcmik_cli STATIC arguments.cc build_info.cc compare_command.cc kinematics_command.cc
                             compare_report.cc track_command.cc ik_command.cc
                             figure_script.cc)
target_include_directories(rcmik_cli PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(rcmik_cli PUBLIC rcmik::rcmik nlohmann_json::nlohmann_json
                                PRIVATE yaml-cpp)
rcmik_set_warnings(rcmik_cli)

add_executable(rcmik_app main.cc)
set_target_properties(rcmik_app PROPERTIES OUTPUT_NAME rcmik)
target_link_libraries(rcmik_app PRIVATE rcmik_cli CLI11::CLI11)
rcmik_set_warnings(rcmik_app)
