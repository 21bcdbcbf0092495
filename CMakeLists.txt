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
find_package(Torch REQUIRED)
find_package(Threads REQUIRED)
if(TUDP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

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

# tudp_add_library(name SOURCES ... DEPS ...): one static library of a layer, warnings on
function(tudp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SYSTEM_INCLUDES" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1;DISPLAY=;TUDP_ASSETS=${PROJECT_SOURCE_DIR}/assets"
               LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(sim)
add_subdirectory(tools)
if(TUDP_BUILD_TESTS)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()
