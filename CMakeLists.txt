cmake_minimum_required(VERSION 3.20)
project(fivebar-plan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FIVEBAR_WERROR "Treat warnings as errors" OFF)
option(FIVEBAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FIVEBAR_BUILD_TESTS "Build the tests" ON)
option(FIVEBAR_BUILD_BENCH "Build the benchmarks" ON)
option(FIVEBAR_BUILD_EXAMPLES "Build the examples (examples/, also a consumer of the installed package)" ON)
# libFuzzer harnesses of the readers (tests/fuzz, scripts/fuzz.sh): ON when the compiler is clang
# with libFuzzer; with another compiler the harnesses still replay their regression inputs in CTest.
include(CheckCXXSourceCompiles)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles("#include <cstdint>
#include <cstddef>
extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }" FIVEBAR_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
endif()
option(FIVEBAR_FUZZ "Build the libFuzzer targets (needs clang and libFuzzer)" ${FIVEBAR_HAVE_LIBFUZZER})
if(FIVEBAR_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
else()
  message(STATUS "fivebar: libFuzzer targets not built (they need clang with libFuzzer: scripts/fuzz.sh)")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(FIVEBAR_WERROR)
  add_compile_options(-Werror)
endif()
if(FIVEBAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)
# MuJoCo (docs/mujoco.md): an independent plant engine in the sim layer, ON when its CMake package
# is found (Debian: libmujoco-dev, whose package config also needs libqhull-dev and OpenGL).
find_package(mujoco CONFIG QUIET)
option(FIVEBAR_WITH_MUJOCO "Build the MuJoCo plant engine (sim/mujoco_engine.cpp)" ${mujoco_FOUND})
if(FIVEBAR_WITH_MUJOCO AND NOT mujoco_FOUND)
  find_package(mujoco CONFIG REQUIRED)  # asked for explicitly: say why it is missing
endif()
if(FIVEBAR_WITH_MUJOCO)
  message(STATUS "fivebar: MuJoCo engine built (mujoco ${mujoco_VERSION})")
else()
  message(STATUS "fivebar: MuJoCo engine not built (libmujoco-dev not found or FIVEBAR_WITH_MUJOCO=OFF)")
endif()

# Where the installed tools look for their bundled robot and examples.
set(FIVEBAR_DATA_INSTALL_DIR "${CMAKE_INSTALL_FULL_DATADIR}/fivebar-plan")
# The Debian packages (cmake/fivebar_package.cmake) install under /usr whatever the build's prefix:
# the library also looks there.
set(FIVEBAR_PACKAGE_PREFIX /usr)
set(FIVEBAR_DATA_PACKAGE_DIR "${FIVEBAR_PACKAGE_PREFIX}/${CMAKE_INSTALL_DATADIR}/fivebar-plan")

# One static library per layer (README "Layout"), each with a fivebar:: alias that is also its
# exported name. Public headers live in include/fivebar/<layer>/; headers beside the sources are
# private to the build tree.
function(fivebar_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(fivebar_${name} ${L_SOURCES})
  add_library(fivebar::${name} ALIAS fivebar_${name})
  # Position-independent (a consumer may link them into a shared object) without the cost of
  # -fPIC alone: GCC would treat every global function as interposable and stop inlining within
  # a unit (+2 % instructions on sampling, bench/README.md).
  set_target_properties(fivebar_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(fivebar_${name} PRIVATE -fno-semantic-interposition)
  endif()
  target_include_directories(fivebar_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_features(fivebar_${name} PUBLIC cxx_std_17)
  target_link_libraries(fivebar_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY FIVEBAR_LIBRARIES fivebar_${name})
endfunction()

# Install components: "tools" (the Debian package fivebar: tools, data, scripts, solver module)
# unless a rule says "dev" (libfivebar-dev: headers, static libraries, CMake and pkg-config files).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME tools)
add_subdirectory(model)
add_subdirectory(trajectory)
add_subdirectory(planner)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(problems)
add_subdirectory(io)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(apps)

# --- The installed package (README "Using the library"): libraries, headers, the CMake package
# fivebar (components = the layers), the tools, data/ and the plot scripts.
include(CMakePackageConfigHelpers)
set(FIVEBAR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fivebar)
get_property(fivebar_libraries GLOBAL PROPERTY FIVEBAR_LIBRARIES)
install(TARGETS ${fivebar_libraries} EXPORT fivebarTargets COMPONENT dev
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/fivebar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT fivebarTargets NAMESPACE fivebar:: DESTINATION ${FIVEBAR_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/fivebarConfig.cmake.in ${PROJECT_BINARY_DIR}/fivebarConfig.cmake
                              INSTALL_DESTINATION ${FIVEBAR_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fivebarConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fivebarConfig.cmake ${PROJECT_BINARY_DIR}/fivebarConfigVersion.cmake
        DESTINATION ${FIVEBAR_CMAKE_DIR} COMPONENT dev)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fivebar-plan)
# The plot scripts beside their module, and as fivebar-plot-* commands.
set(FIVEBAR_SCRIPTS_DIR ${CMAKE_INSTALL_DATADIR}/fivebar-plan/scripts)
install(PROGRAMS scripts/plot-trajectory scripts/plot-workspace scripts/plot-batch scripts/plot-robustness
                 scripts/sweep-robustness DESTINATION ${FIVEBAR_SCRIPTS_DIR})
install(FILES scripts/fivebar_plot.py DESTINATION ${FIVEBAR_SCRIPTS_DIR})
foreach(script plot-trajectory plot-workspace plot-batch plot-robustness sweep-robustness)
  install(CODE "file(MAKE_DIRECTORY \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    execute_process(COMMAND \${CMAKE_COMMAND} -E create_symlink ../${FIVEBAR_SCRIPTS_DIR}/${script}
                    \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/fivebar-${script}\")")
endforeach()

# Man pages, bash completion, pkg-config file, LICENSE, and the Debian packages (cpack -G DEB).
include(cmake/fivebar_package.cmake)

if(FIVEBAR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(FIVEBAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(tests/fuzz)
endif()
if(FIVEBAR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
