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
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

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

# What every part of julia4d compiles against: src/ on the include path, the version, GLM, fmt.
add_library(julia4d_headers INTERFACE)
target_include_directories(julia4d_headers INTERFACE src)
target_compile_definitions(julia4d_headers INTERFACE JULIA4D_VERSION="${PROJECT_VERSION}")
target_link_libraries(julia4d_headers INTERFACE glm::glm fmt::fmt)

# OpenImageIO and FFmpeg reach about 260 shared libraries, whose loading cost every process
# 0.3-0.8 s, so they are kept out of the executables: the code that calls them is built into two
# modules loaded on first use (src/io/modules.h), and the executables export their own symbols
# (ENABLE_EXPORTS) for the modules' calls back into them.
file(GLOB J4D_OIIO_MODULE_SOURCES CONFIGURE_DEPENDS src/io/image_oiio*.cpp)
file(GLOB J4D_AV_MODULE_SOURCES CONFIGURE_DEPENDS src/io/av_*.cpp)
# OpenVDB (julia4d mesh, .vdb volumes) reaches 18 shared libraries: a module too.
file(GLOB J4D_VDB_MODULE_SOURCES CONFIGURE_DEPENDS src/io/vdb_*.cpp)
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)

file(GLOB J4D_LIB_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/math/*.cpp src/scene/*.cpp src/fractal/*.cpp
  src/render/*.cpp src/timeline/*.cpp src/io/*.cpp src/pipeline/*.cpp)
list(REMOVE_ITEM J4D_LIB_SOURCES ${J4D_OIIO_MODULE_SOURCES} ${J4D_AV_MODULE_SOURCES} ${J4D_VDB_MODULE_SOURCES})
add_library(julia4d_lib STATIC ${J4D_LIB_SOURCES})
# No fused multiply-add contraction: the same frame must come out bit for bit on every machine
# of a render farm, whatever instruction set Highway picks there (tests/render/render_test.cpp).
target_compile_options(julia4d_lib PRIVATE -ffp-contract=off)
# Position-independent, for the Python module (a shared object) to link it too; without semantic
# interposition the compiler still inlines and binds the library's own calls as in an executable.
set_target_properties(julia4d_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(julia4d_lib PRIVATE -fno-semantic-interposition)
# The refinement marks and the rows of primary rays take square roots: without errno (which sqrt
# of a clamped value or a sum of squares never sets) those loops vectorise (the refinement's sample
# rays and the close-up's double normals too). Same bits.
set_source_files_properties(src/render/sampling.cpp src/render/camera.cpp src/render/refiner.cpp src/render/march.cpp src/render/normals.cpp src/render/precision.cpp src/render/surface_color.cpp src/render/lighting.cpp src/render/blur.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(julia4d_lib
  PUBLIC julia4d_headers TBB::tbb Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE julia4d_warnings ${J4D_YAML} PkgConfig::MUPARSER PkgConfig::PNG hwy::hwy nlohmann_json::nlohmann_json)

# The modules, written beside the executables (where src/io/modules.cpp looks for them). They
# link no julia4d code: what they use of it (temporaries, atomic writes) they find in the
# executable that loads them, so there is one registry of temporaries per process.
add_library(julia4d_oiio MODULE ${J4D_OIIO_MODULE_SOURCES})
target_link_libraries(julia4d_oiio PRIVATE julia4d_headers julia4d_warnings PkgConfig::OIIO)
add_library(julia4d_av MODULE ${J4D_AV_MODULE_SOURCES})
# hwy: the RGB to YUV conversion in SIMD packets (io/av_dither.cpp).
target_link_libraries(julia4d_av PRIVATE julia4d_headers julia4d_warnings PkgConfig::LIBAV hwy::hwy)
add_library(julia4d_vdb MODULE ${J4D_VDB_MODULE_SOURCES})
target_include_directories(julia4d_vdb SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
target_link_libraries(julia4d_vdb PRIVATE julia4d_headers julia4d_warnings ${OPENVDB_LIBRARY} TBB::tbb)
# Under ThreadSanitizer the OpenVDB module stays uninstrumented, as libopenvdb itself is: its
# templates (volume-to-mesh, the fog conversion) run on oneTBB, whose hand-overs TSan cannot see
# (render/tiles.h), and instrumented they would read as races inside OpenVDB.
if(JULIA4D_TSAN)
  target_compile_options(julia4d_vdb PRIVATE -fno-sanitize=thread)
endif()
foreach(module julia4d_oiio julia4d_av julia4d_vdb)
  target_compile_options(${module} PRIVATE -ffp-contract=off)
  set_target_properties(${module} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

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
file(GLOB J4D_STUDIO_MODULE_SOURCES CONFIGURE_DEPENDS src/studio/http_*.cpp)
list(REMOVE_ITEM J4D_STUDIO_SOURCES ${J4D_STUDIO_MODULE_SOURCES})
add_library(julia4d_studio STATIC ${J4D_STUDIO_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cpp)
target_link_libraries(julia4d_studio PUBLIC julia4d_lib nlohmann_json::nlohmann_json PRIVATE julia4d_warnings)
# The HTTP server, a module too: cpp-httplib brings OpenSSL, zlib and brotli (5 ms per start).
add_library(julia4d_studio_http MODULE ${J4D_STUDIO_MODULE_SOURCES})
target_link_libraries(julia4d_studio_http PRIVATE julia4d_headers julia4d_warnings PkgConfig::HTTPLIB)
set_target_properties(julia4d_studio_http PROPERTIES OUTPUT_NAME julia4d_studio
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

file(GLOB J4D_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(julia4d ${J4D_CLI_SOURCES})
target_link_libraries(julia4d PRIVATE julia4d_lib julia4d_warnings nlohmann_json::nlohmann_json)
set_target_properties(julia4d PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(julia4d julia4d_oiio julia4d_av julia4d_vdb)
# Whole: the studio module calls the session and the edits, which nothing else here uses (the
# options come before the objects on the link line; the archive's second mention adds nothing).
target_link_libraries(julia4d PRIVATE julia4d_studio)
target_link_options(julia4d PRIVATE "LINKER:--whole-archive,$<TARGET_FILE:julia4d_studio>,--no-whole-archive")
add_dependencies(julia4d julia4d_studio_http)
# bench --povray renders bench/povray-julia.pov, embedded so the bench needs no source tree.
file(READ ${PROJECT_SOURCE_DIR}/bench/povray-julia.pov J4D_POVRAY_SCENE)
configure_file(cmake/povray_scene.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/povray_scene.h @ONLY)
target_include_directories(julia4d PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(TARGET CLI11::CLI11)
  target_link_libraries(julia4d PRIVATE CLI11::CLI11)
endif()

if(JULIA4D_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  include(CTest)
  include(Catch)
  # tests/MODULE/*_test.cpp mirror src/MODULE; tests/main.cpp and the shared tests/util.h on top.
  file(GLOB_RECURSE J4D_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(julia4d_tests ${J4D_TEST_SOURCES})
  target_include_directories(julia4d_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The tests reach images and video through the modules too (they sit beside julia4d_tests).
  target_link_libraries(julia4d_tests PRIVATE julia4d_lib julia4d_warnings Catch2::Catch2 ${J4D_YAML})
  set_target_properties(julia4d_tests PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_definitions(julia4d_tests PRIVATE
    J4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    J4D_BINARY="$<TARGET_FILE:julia4d>")
  add_dependencies(julia4d_tests julia4d)
  catch_discover_tests(julia4d_tests)
  # Render-farm tests: a real local SLURM cluster, and GNU parallel (exit 77 = skipped, loudly).
  add_test(NAME slurm_e2e COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/slurm_e2e.sh $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  add_test(NAME parallel_e2e COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/parallel_e2e.sh $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_e2e parallel_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150 RUN_SERIAL TRUE)
  # The studio in a real headless Chromium (exit 77 = skipped where Chromium is missing).
  target_link_libraries(julia4d_tests PRIVATE julia4d_studio nlohmann_json::nlohmann_json)
  add_test(NAME studio_browser COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/studio/studio_browser.py
           $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studio_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
  add_test(NAME studio_keys_browser COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/studio/studio_keys_browser.py
           $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studio_keys_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
  # Its graph editor, look panel, formula and audio tracks (tests/studio/studio_graph_browser.py).
  add_test(NAME studio_graph_browser COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/studio/studio_graph_browser.py
           $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studio_graph_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
  # The studio's server as an attacker tries it: raw sockets against the real server (about 10 s).
  add_test(NAME studio_security COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/studio/studio_security.py $<TARGET_FILE:julia4d>)
  set_tests_properties(studio_security PROPERTIES TIMEOUT 180)
  # Blender 3.4 headless as the reader of julia4d mesh's PLY/OBJ/STL/VDB and of the EXR passes
  # (exit 77 = skipped where Blender is missing).
  add_test(NAME blender_export COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/pipeline/blender_export.py
           $<TARGET_FILE:julia4d> ${PROJECT_SOURCE_DIR})
  set_tests_properties(blender_export PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
  # The default H.264 keeps the background gradient (scripts/measure-banding.py on a real clip).
  add_test(NAME video_banding COMMAND bash ${PROJECT_SOURCE_DIR}/tests/io/banding_test.sh $<TARGET_FILE:julia4d>
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(video_banding PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
  # The CI guards themselves (scripts/check-layering.sh, scripts/check-test-names.sh), and the
  # guards on this checkout, so a plain ctest holds the module walls and the test names as CI does.
  add_test(NAME ci_scripts COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ci_scripts_test.sh ${PROJECT_SOURCE_DIR})
  add_test(NAME layering COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR}/src)
  add_test(NAME test_names COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-test-names.sh $<TARGET_FILE:julia4d_tests>)
endif()

# The Python module (src/python/, docs/python.md), its tests among the others.
option(JULIA4D_PYTHON "Build the Python module (import julia4d)" ON)
if(JULIA4D_PYTHON)
  include(cmake/python.cmake)
endif()

# libFuzzer targets: scene text, timeline text, --set overrides, the studio's requests, audio
# files, frames read back. Run them with .ci/run or scripts/fuzz.sh; the seed corpora come from
# examples/, timelines/ and fuzz/seeds-* at run time.
if(JULIA4D_FUZZ)
  foreach(target scene timeline set studio audio image)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE julia4d_lib julia4d_warnings ${J4D_YAML})
    target_compile_definitions(fuzz_${target} PRIVATE J4D_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # The studio's routes are the module's source, built in; audio and images load the modules
  # (beside the target, which exports what they call back, as julia4d does).
  target_sources(fuzz_studio PRIVATE ${J4D_STUDIO_MODULE_SOURCES})
  target_link_libraries(fuzz_studio PRIVATE julia4d_studio PkgConfig::HTTPLIB)
  set_target_properties(fuzz_audio fuzz_image PROPERTIES ENABLE_EXPORTS ON)
  add_dependencies(fuzz_audio julia4d_av)
  add_dependencies(fuzz_image julia4d_oiio)
endif()
