cmake_minimum_required(VERSION 3.20)
project(flexgait VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

option(FLEXGAIT_BUILD_TESTS "Build the Catch2 tests" ON)
option(FLEXGAIT_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(FLEXGAIT_BUILD_PYTHON "Build the pybind11 module (set by scikit-build-core)" OFF)
option(FLEXGAIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(FLEXGAIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/flexgait/version.hpp @ONLY)

add_library(flexgait
  src/affine.cpp
  src/sampled.cpp
  src/feedforward_table.cpp
  src/floquet.cpp
  src/fourier.cpp
  src/intermittent.cpp
  src/joint_reference.cpp
  src/model.cpp
  src/monodromy.cpp
  src/parameters.cpp
  src/periodic_orbit.cpp
  src/provisional.cpp
  src/reference_cycle.cpp
  src/simulation.cpp
  src/standing.cpp
  src/sundials_info.cpp
)
add_library(flexgait::flexgait ALIAS flexgait)
set_target_properties(flexgait PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(flexgait PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(flexgait PUBLIC cxx_std_17)
target_link_libraries(flexgait
  PUBLIC Eigen3::Eigen Threads::Threads SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(flexgait PRIVATE -Wall -Wextra -Wpedantic)

# Installed C++ package: find_package(flexgait) and link flexgait::flexgait.
if(NOT FLEXGAIT_BUILD_PYTHON)
  install(TARGETS flexgait EXPORT flexgaitTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/flexgait DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/flexgait/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexgait)
  install(EXPORT flexgaitTargets NAMESPACE flexgait:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexgait)
  configure_package_config_file(cmake/flexgaitConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/flexgaitConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexgait)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexgaitConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexgaitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/flexgaitConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexgait)
  # The shipped gaits, for C++ apps: load_gait(<prefix>/share/flexgait/gaits/normative.json) (the
  # Python layer's default, flexgait.gait.DEFAULT_GAIT_NAME; docs/gait.md, "Named gaits").
  install(FILES python/flexgait/gaits/designed.json python/flexgait/gaits/impact_landing.json
                python/flexgait/gaits/normative.json
          DESTINATION ${CMAKE_INSTALL_DATADIR}/flexgait/gaits)
endif()

if(FLEXGAIT_BUILD_TESTS AND NOT FLEXGAIT_BUILD_PYTHON)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(FLEXGAIT_BUILD_BENCH AND NOT FLEXGAIT_BUILD_PYTHON)
  add_subdirectory(bench)
endif()

if(FLEXGAIT_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE python/src/bindings.cpp python/src/bind_gait.cpp python/src/bind_options.cpp python/src/bind_intermittent.cpp
                    python/src/bind_optimize.cpp)
  target_link_libraries(_core PRIVATE flexgait::flexgait)
  install(TARGETS _core LIBRARY DESTINATION flexgait)
endif()
