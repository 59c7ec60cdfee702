cmake_minimum_required(VERSION 3.22)
project(rcmik VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RCMIK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RCMIK_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(RCMIK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RCMIK_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(RCMIK_NATIVE_ARCH "Compile for this machine's CPU (-march=native without AVX-512)" ON)
# `rcmik suite` over MPI ranks (docs/suite.md): on when an MPI (Debian: libopenmpi-dev) is found.
find_package(MPI QUIET COMPONENTS CXX)
option(RCMIK_WITH_MPI "Build rcmik suite with MPI (on when MPI is found)" ${MPI_CXX_FOUND})
if(RCMIK_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "RCMIK_WITH_MPI is on but no MPI was found (install libopenmpi-dev)")
endif()
message(STATUS "rcmik: RCMIK_WITH_MPI=${RCMIK_WITH_MPI}")

# ---- Dependencies (all Debian 12 packages, see README) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

# Optional solver backends (docs/library.md): each is on when its library is
# found; the kinematics, the QP family (hqp, hqp3, wqp, nsp) and the command
# line build with any subset. The README's commands install all three.
find_package(Ceres QUIET)
find_package(NLopt QUIET)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
set(rcmik_ipopt_found OFF)
if(TARGET PkgConfig::IPOPT)
  set(rcmik_ipopt_found ON)
endif()
option(RCMIK_WITH_CERES "Build the Ceres solvers (on when Ceres is found)" ${Ceres_FOUND})
option(RCMIK_WITH_NLOPT "Build the NLopt solvers (on when NLopt is found)" ${NLopt_FOUND})
option(RCMIK_WITH_IPOPT "Build the Ipopt solver (on when Ipopt is found)" ${rcmik_ipopt_found})
set(rcmik_backend_package_CERES "libceres-dev")
set(rcmik_backend_package_NLOPT "libnlopt-cxx-dev")
set(rcmik_backend_package_IPOPT "coinor-libipopt-dev")
foreach(backend CERES NLOPT IPOPT)
  if(RCMIK_WITH_${backend})
    if((backend STREQUAL "CERES" AND NOT Ceres_FOUND) OR (backend STREQUAL "NLOPT" AND NOT NLopt_FOUND)
       OR (backend STREQUAL "IPOPT" AND NOT rcmik_ipopt_found))
      message(FATAL_ERROR "RCMIK_WITH_${backend} is on but the library was not found "
                          "(apt-get install ${rcmik_backend_package_${backend}})")
    endif()
  endif()
  message(STATUS "rcmik: RCMIK_WITH_${backend}=${RCMIK_WITH_${backend}}")
endforeach()

# Python bindings (python/, README "Python"): on when pybind11 (Debian:
# pybind11-dev, python3-pybind11) and the Python headers are found, against
# Debian's /usr/bin/python3 unless Python3_EXECUTABLE says otherwise. Off
# under RCMIK_SANITIZE: an ASan-built extension cannot be loaded into
# Debian's (uninstrumented) python3 without LD_PRELOADing libasan, so the
# sanitizer pass neither builds nor tests it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT RCMIK_SANITIZE)
  set(rcmik_python_default ON)
else()
  set(rcmik_python_default OFF)
endif()
option(RCMIK_BUILD_PYTHON "Build the Python bindings (on when pybind11 is found)"
       ${rcmik_python_default})
if(RCMIK_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "RCMIK_BUILD_PYTHON is on but pybind11 or the Python 3 headers were not "
                      "found (install pybind11-dev python3-pybind11 python3-dev)")
endif()
if(RCMIK_BUILD_PYTHON AND RCMIK_SANITIZE)
  message(FATAL_ERROR "RCMIK_BUILD_PYTHON and RCMIK_SANITIZE: an ASan-built module cannot be "
                      "loaded into python3 without preloading libasan")
endif()
if(NOT pybind11_FOUND)
  message(STATUS "rcmik: RCMIK_BUILD_PYTHON=OFF (pybind11 not found: apt-get install "
                 "pybind11-dev python3-pybind11)")
else()
  message(STATUS "rcmik: RCMIK_BUILD_PYTHON=${RCMIK_BUILD_PYTHON}")
endif()

if(RCMIK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# rcmik is built from source where it runs, so by default it uses the CPU's
# vector units (AVX2 + FMA here: the QP and kinematics kernels gain ~25 %,
# docs/qp_backend.md). AVX-512 stays off (GCC 12 warns falsely on Eigen's
# AVX-512 kernels), and with AVX GCC 12 reports Eigen's packet loops on
# fixed-size vectors as -Warray-bounds although Eigen checks the size first
# (GCC PR 106247, Eigen issue 2506), so that one warning is off; the sanitizer build in
# tools/run_sanitizer_tests.sh checks bounds for real. Eigen's alignment stays at
# the 16 bytes of Debian's generic builds (Ceres, KDL), so objects that
# cross into those libraries keep one memory layout.
if(RCMIK_NATIVE_ARCH)
  add_compile_options(-march=native -mno-avx512f)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-array-bounds)
  endif()
endif()

if(RCMIK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RCMIK_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings are errors in rcmik's own code; dependencies come in as SYSTEM.
function(rcmik_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Werror)
endfunction()

# ---- The library: every solver links rcmik::rcmik ----
add_library(rcmik STATIC)
add_library(rcmik::rcmik ALIAS rcmik)
include(GNUInstallDirs)
target_include_directories(rcmik PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rcmik PUBLIC Eigen3::Eigen
                            PRIVATE urdfdom::urdfdom_model yaml-cpp)
# Carried to every consumer (PUBLIC), so that rcmik and the code that
# includes its headers agree on Eigen's memory whatever -march either is
# compiled with (docs/library.md): EIGEN_MAX_ALIGN_BYTES=16 gives fixed-size
# members one layout (AVX would raise it to 32); EIGEN_MALLOC_ALREADY_ALIGNED=0
# makes every side allocate dynamic storage with Eigen's own aligned malloc,
# whose free does not depend on the alignment used (Eigen 3.4 aligns heap
# storage to 32 under AVX even with the cap, and frees it with a plain
# free() where it assumes malloc's 16: a VectorX made in rcmik and freed in
# a generic-x86-64 consumer crashed).
target_compile_definitions(rcmik PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
# rcmik/config.h: which optional backends this build has.
foreach(backend CERES NLOPT IPOPT)
  if(RCMIK_WITH_${backend})
    set(RCMIK_HAVE_${backend} 1)
  else()
    set(RCMIK_HAVE_${backend} 0)
  endif()
endforeach()
configure_file(rcmik/config.h.in ${PROJECT_BINARY_DIR}/generated/rcmik/config.h @ONLY)
target_include_directories(rcmik PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
rcmik_set_warnings(rcmik)

add_subdirectory(rcmik)
add_subdirectory(cli)
add_subdirectory(suite)

if(RCMIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RCMIK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RCMIK_BUILD_PYTHON)  # after enable_testing: it registers the pytest run
  add_subdirectory(python)
endif()
if(RCMIK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- Install and export: find_package(rcmik) + rcmik::rcmik (docs/library.md) ----
include(CMakePackageConfigHelpers)
set(rcmik_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rcmik)
install(TARGETS rcmik EXPORT rcmikTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY rcmik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/generated/rcmik/config.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rcmik)
install(EXPORT rcmikTargets NAMESPACE rcmik:: DESTINATION ${rcmik_cmake_dir})
configure_package_config_file(cmake/rcmikConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/generated/rcmikConfig.cmake
                              INSTALL_DESTINATION ${rcmik_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/rcmikConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/rcmikConfig.cmake
              ${PROJECT_BINARY_DIR}/generated/rcmikConfigVersion.cmake
        DESTINATION ${rcmik_cmake_dir})
