find_package(nlohmann_json 3 REQUIRED)

# Subcommands are a library so tests can call them without a process.
add_library(rcmik_cli STATIC arguments.cc kinematics_command.cc track_command.cc)
target_link_libraries(rcmik_cli PUBLIC rcmik::rcmik nlohmann_json::nlohmann_json)
rcmik_set_warnings(rcmik_cli)

add_executable(rcmik_app main.cc)
set_target_properties(rcmik_app PROPERTIES OUTPUT_NAME rcmik)
target_link_libraries(rcmik_app PRIVATE rcmik_cli CLI11::CLI11)
rcmik_set_warnings(rcmik_app)
