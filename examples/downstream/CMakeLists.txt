# A program that uses an installed rcmik, as a downstream project would:
#   cmake --install <rcmik build> --prefix <P>
#   cmake -S examples/downstream -B <dir> -DCMAKE_PREFIX_PATH=<P> && cmake --build <dir>
#   <dir>/solve_one_point <rcmik source>/data/urdf/kc2.urdf
cmake_minimum_required(VERSION 3.22)
project(rcmik_downstream LANGUAGES CXX)

find_package(rcmik 0.1 REQUIRED)

add_executable(solve_one_point main.cc)
target_compile_features(solve_one_point PRIVATE cxx_std_17)
target_link_libraries(solve_one_point PRIVATE rcmik::rcmik)
