find_package(benchmark REQUIRED)
add_executable(bench_rhs bench_rhs.cpp)
target_link_libraries(bench_rhs PRIVATE flexgait::flexgait benchmark::benchmark)
add_executable(bench_simulate bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE flexgait::flexgait)
add_executable(bench_floquet bench_floquet.cpp)
target_link_libraries(bench_floquet PRIVATE flexgait::flexgait)
foreach(_b bench_rhs bench_simulate)
  target_compile_definitions(${_b} PRIVATE FLEXGAIT_DESIGNED_GAIT="${PROJECT_SOURCE_DIR}/python/flexgait/gaits/designed.json")
endforeach()

option(FLEXGAIT_BENCH_PINOCCHIO "Build bench_pinocchio when Pinocchio is found" ON)
if(NOT FLEXGAIT_BENCH_PINOCCHIO)
  return()
endif()

# Optional peer benchmark against Pinocchio. The PyPI wheel `pin` ships the C++ headers and a
# CMake package under <site-packages>/cmeel.prefix; its dependencies (Boost, coal, urdfdom, ...)
# live in the same prefix, so the prefix goes on CMAKE_PREFIX_PATH (directory scope only).
set(FLEXGAIT_PINOCCHIO_PREFIX "" CACHE PATH
  "Prefix containing lib/cmake/pinocchio (default: <python3 site-packages>/cmeel.prefix)")

set(_pin_prefixes "")
if(FLEXGAIT_PINOCCHIO_PREFIX)
  list(APPEND _pin_prefixes "${FLEXGAIT_PINOCCHIO_PREFIX}")
else()
  find_program(FLEXGAIT_PYTHON3 NAMES python3)
  if(FLEXGAIT_PYTHON3)
    execute_process(
      COMMAND "${FLEXGAIT_PYTHON3}" -c
        "import site; print(';'.join(site.getsitepackages() + [site.getusersitepackages()]))"
      OUTPUT_VARIABLE _site_dirs OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _site_rc)
    if(_site_rc EQUAL 0)
      foreach(_dir IN LISTS _site_dirs)
        if(IS_DIRECTORY "${_dir}/cmeel.prefix")
          list(APPEND _pin_prefixes "${_dir}/cmeel.prefix")
        endif()
      endforeach()
    endif()
  endif()
endif()
list(PREPEND CMAKE_PREFIX_PATH ${_pin_prefixes})

# pinocchioConfig.cmake calls find_dependency(... REQUIRED) for each dependency, so a missing one
# is a fatal error even under QUIET. urdfdom_headers is needed only by pinocchio_parsers, and the
# runtime wheels do not ship it (it is a build-time extra): stand in an empty target for it.
find_package(urdfdom_headers CONFIG QUIET)
if(NOT urdfdom_headers_FOUND)
  set(_shim "${CMAKE_CURRENT_BINARY_DIR}/pinocchio-shim")
  file(WRITE "${_shim}/urdfdom_headersConfig.cmake"
    "if(NOT TARGET urdfdom_headers::urdfdom_headers)\n"
    "  add_library(urdfdom_headers::urdfdom_headers INTERFACE IMPORTED)\n"
    "endif()\n")
  set(urdfdom_headers_DIR "${_shim}")
endif()
# Boost through its own BoostConfig.cmake (cmeel ships one), not the deprecated FindBoost module.
if(POLICY CMP0167)
  cmake_policy(SET CMP0167 NEW)
endif()
find_package(pinocchio CONFIG QUIET HINTS ${_pin_prefixes})

if(NOT pinocchio_FOUND)
  message(STATUS "Pinocchio not found (searched: ${_pin_prefixes}); bench_pinocchio is not built. "
                 "Set FLEXGAIT_PINOCCHIO_PREFIX to a prefix with lib/cmake/pinocchio to enable it.")
  return()
endif()
message(STATUS "Pinocchio ${pinocchio_VERSION}: ${pinocchio_DIR}; bench_pinocchio uses it header-only "
               "with Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")

# Header-only use of Pinocchio: pinocchio::pinocchio_headers, without
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION and without libpinocchio_default.so. The wheel's
# shared libraries were compiled against cmeel-eigen, a build-time-only requirement (>= 3.4.1 per
# the eigenpy wheel metadata), while flexgait and this executable see Debian's Eigen 3.4.0, and
# Pinocchio's headers branch on EIGEN_VERSION_AT_LEAST(3, 4, 90). Calling the prebuilt explicit
# instantiations would mix two Eigens in one program (ODR); instantiating every Pinocchio
# template in this translation unit keeps the whole executable on one Eigen. The only shared
# library of the wheel that gets loaded is Boost.Serialization (via pinocchio_headers), which
# does not involve Eigen and matches the Boost headers used here.
add_executable(bench_pinocchio bench_pinocchio.cpp)
target_link_libraries(bench_pinocchio PRIVATE flexgait::flexgait pinocchio::pinocchio_headers benchmark::benchmark)
