cmake_minimum_required(VERSION 3.20)
project(julia4d VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JULIA4D_BUILD_TESTS "Build the Catch2 test suite" ON)
option(JULIA4D_WERROR "Treat warnings as errors" OFF)
option(JULIA4D_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(JULIA4D_TSAN "Build with ThreadSanitizer" OFF)
option(JULIA4D_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies ASan + UBSan)" OFF)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(hwy CONFIG REQUIRED)
# julia4d bench --json / --compare
find_package(nlohmann_json CONFIG REQUIRED)
# Debian's OpenImageIOConfig.cmake points at a missing /usr/include/opencv4, so use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale libswresample)
# Expression tracks (timeline/expr.cpp) evaluate formulas with muparser.
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

if(TARGET yaml-cpp::yaml-cpp)
  set(J4D_YAML yaml-cpp::yaml-cpp)
else()
  set(J4D_YAML yaml-cpp)
endif()

add_library(julia4d_warnings INTERFACE)
target_compile_options(julia4d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(JULIA4D_WERROR)
  target_compile_options(julia4d_warnings INTERFACE -Werror)
endif()
# Sanitizer builds (.ci/run): every undefined-behaviour report is fatal (-fno-sanitize-recover),
# so a finding fails the test that triggers it instead of scrolling past.
if(JULIA4D_SANITIZE AND JULIA4D_TSAN)
  message(FATAL_ERROR "JULIA4D_SANITIZE and JULIA4D_TSAN cannot be combined")
endif()
if(JULIA4D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "JULIA4D_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation for the library; the targets add -fsanitize=fuzzer (libFuzzer's main).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(JULIA4D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(JULIA4D_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

file(GLOB J4D_LIB_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/math/*.cpp src/scene/*.cpp src/fractal/*.cpp
  src/render/*.cpp src/timeline/*.cpp src/io/*.cpp src/pipeline/*.cpp)
add_library(julia4d_lib STATIC ${J4D_LIB_SOURCES})
target_include_directories(julia4d_lib PUBLIC src)
target_compile_definitions(julia4d_lib PUBLIC JULIA4D_VERSION="${PROJECT_VERSION}")
# No fused multiply-add contraction: the same frame must come out bit for bit on every machine
# of a render farm, whatever instruction set Highway picks there (tests/render_test.cpp).
target_compile_options(julia4d_lib PRIVATE -ffp-contract=off)
target_link_libraries(julia4d_lib
  PUBLIC glm::glm fmt::fmt TBB::tbb Threads::Threads
  PRIVATE julia4d_warnings ${J4D_YAML} PkgConfig::OIIO PkgConfig::LIBAV PkgConfig::MUPARSER hwy::hwy)

# The studio (src/studio/): an HTTP server and its page, whose files are embedded at build time.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB J4D_STUDIO_WEB CONFIGURE_DEPENDS src/studio/web/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cpp
          -DDIR=${PROJECT_SOURCE_DIR}/src/studio/web -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${J4D_STUDIO_WEB} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the studio page" VERBATIM)
file(GLOB J4D_STUDIO_SOURCES CONFIGURE_DEPENDS src/studio/*.cpp)
add_library(julia4d_studio STATIC ${J4D_STUDIO_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cpp)
target_link_libraries(julia4d_studio PUBLIC julia4d_lib PRIVATE julia4d_warnings PkgConfig::HTTPLIB)

file(GLOB J4D_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(julia4d ${J4D_CLI_SOURCES})
target_link_libraries(julia4d PRIVATE julia4d_lib julia4d_warnings nlohmann_json::nlohmann_json)
target_link_libraries(julia4d PRIVATE julia4d_studio)
if(TARGET CLI11::CLI11)
  target_link_libraries(julia4d PRIVATE CLI11::CLI11)
endif()

if(JULIA4D_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  include(CTest)
  include(Catch)
  file(GLOB J4D_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(julia4d_tests ${J4D_TEST_SOURCES})
  target_link_libraries(julia4d_tests PRIVATE julia4d_lib julia4d_warnings Catch2::Catch2
    ${J4D_YAML} PkgConfig::OIIO PkgConfig::LIBAV)
  target_compile_definitions(julia4d_tests PRIVATE
    J4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    J4D_BINARY="$<TARGET_FILE:julia4d>")
  add_dependencies(julia4d_tests julia4d)
  catch_discover_tests(julia4d_tests)
  # Render-farm tests: a real local SLURM cluster, and GNU parallel (exit 77 = skipped, loudly).
  add_test(NAME slurm_e2e COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm_e2e.sh $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  add_test(NAME parallel_e2e COMMAND bash ${PROJECT_SOURCE_DIR}/tests/parallel_e2e.sh $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_e2e parallel_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150 RUN_SERIAL TRUE)
  # The studio in a real headless Chromium (exit 77 = skipped where Chromium is missing).
  target_link_libraries(julia4d_tests PRIVATE julia4d_studio)
  add_test(NAME studio_browser COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/studio_browser.py
           $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studio_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
  # The CI guards themselves (scripts/check-layering.sh, scripts/check-test-names.sh).
  add_test(NAME ci_scripts COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ci_scripts_test.sh ${PROJECT_SOURCE_DIR})
endif()

# libFuzzer targets: scene text, timeline text, --set overrides. Run them with .ci/run or
# scripts/fuzz.sh; the seed corpora come from examples/ and timelines/ at run time.
if(JULIA4D_FUZZ)
  foreach(target scene timeline set)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE julia4d_lib julia4d_warnings ${J4D_YAML})
    target_compile_definitions(fuzz_${target} PRIVATE J4D_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
