cmake_minimum_required(VERSION 3.22)
project(tudp_bench VERSION 0.1.0 DESCRIPTION "Benchmark harness for diffusion policies in robotic manipulation"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TUDP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TUDP_WERROR "Treat compiler warnings as errors" OFF)
# tools/sanitize.sh's build: every target with AddressSanitizer and UndefinedBehaviorSanitizer (any UB
# ends the process), and with TUDP_FUZZ the libFuzzer targets of tests/fuzz (clang only: GCC has no
# libFuzzer), the libraries instrumented for its coverage
option(TUDP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TUDP_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang and TUDP_SANITIZE)" OFF)
if(TUDP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TUDP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT TUDP_SANITIZE)
    message(FATAL_ERROR "TUDP_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14) and -DTUDP_SANITIZE=ON, "
                        "got ${CMAKE_CXX_COMPILER_ID} and TUDP_SANITIZE=${TUDP_SANITIZE}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# dependencies: Debian packages only (tools/setup.sh installs them)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)  # module mode: CMake's FindBullet (the config file yields broken paths)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)  # the robomimic export (Debian's serial libhdf5)
find_package(Torch REQUIRED)
find_package(Threads REQUIRED)
if(TUDP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# urdfdom's CMake config carries no version: ask pkg-config for it (for `info` only)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(URDFDOM_PC QUIET urdfdom)
endif()
set(urdfdom_VERSION "${URDFDOM_PC_VERSION}")

# Bullet extras are linked by name (FindBullet does not know them)
set(TUDP_BULLET_LIBS ${BULLET_LIBRARIES})

# the dependency versions, for `tudp-bench info` and every run's resolved config
string(TIMESTAMP TUDP_CONFIGURE_DATE "%Y-%m-%d" UTC)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/tools/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h @ONLY)

set(TUDP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(TUDP_WERROR)
  list(APPEND TUDP_WARNINGS -Werror)
endif()

include(GNUInstallDirs)
# where `cmake --install` puts the assets, relative to the prefix (the binary finds them from bin/)
set(TUDP_INSTALL_ASSETS_DIR ${CMAKE_INSTALL_DATADIR}/tudp-bench/assets)

# tudp_add_library(name SOURCES ... DEPS ...): one static library of a layer, warnings on. Installed,
# its headers are PREFIX/include/tudp/<layer>/*.h, included as in the tree ("sim/world.h").
function(tudp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SYSTEM_INCLUDES" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tudp>)
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM PUBLIC ${ARG_SYSTEM_INCLUDES})
  endif()
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${TUDP_WARNINGS})
endfunction()

# tudp_add_test(name SOURCES ... DEPS ... [LABELS ...]): one GoogleTest binary registered with ctest
function(tudp_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${TUDP_WARNINGS})
  target_compile_definitions(${name} PRIVATE TUDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # one value per property: CMake 3.25 writes a list value's items as separate arguments into the
  # generated set_tests_properties, which then reads them as property names (a four-item ENVIRONMENT
  # here once left every unit test without its label and timeout); OPENBLAS_NUM_THREADS is the only
  # variable the tests need set, tools/test.sh unsets DISPLAY and the tests find the assets from
  # TUDP_SOURCE_DIR
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1" LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(policy)
add_subdirectory(eval)
add_subdirectory(tools)

# The installable package: cmake --install BUILD --prefix P puts the four layers' static libraries,
# their headers, the binary, the assets and tudp-benchConfig.cmake (targets tudp::sim, tudp::tasks,
# tudp::policy, tudp::eval) under P; another project's find_package(tudp-bench) then links them
include(CMakePackageConfigHelpers)
foreach(layer sim tasks policy eval)
  set_target_properties(tudp_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tudp/${layer}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(TARGETS tudp_sim tudp_tasks tudp_policy tudp_eval EXPORT tudp-benchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tudp-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/ DESTINATION ${TUDP_INSTALL_ASSETS_DIR})
set(TUDP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tudp-bench)
install(EXPORT tudp-benchTargets NAMESPACE tudp:: DESTINATION ${TUDP_CMAKE_DIR})
configure_package_config_file(cmake/tudp-benchConfig.cmake.in ${PROJECT_BINARY_DIR}/tudp-benchConfig.cmake
                              INSTALL_DESTINATION ${TUDP_CMAKE_DIR} PATH_VARS TUDP_INSTALL_ASSETS_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tudp-benchConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tudp-benchConfig.cmake ${PROJECT_BINARY_DIR}/tudp-benchConfigVersion.cmake
        DESTINATION ${TUDP_CMAKE_DIR})

if(TUDP_BUILD_TESTS)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()
