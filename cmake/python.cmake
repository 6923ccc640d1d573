# The Python module: `import julia4d` (src/python/, docs/python.md), built with Debian's
# pybind11-dev against the system interpreter. A package folder, in the build tree and installed:
#   julia4d/__init__.py, _julia4d.cpython-*.so, __init__.pyi, py.typed,
#   and the image and video modules (libjulia4d_oiio.so, libjulia4d_av.so), which the extension
#   loads from its own folder as the executable loads them from its own.
# Build tree: PYTHONPATH=build/python. Installed: JULIA4D_PYTHON_INSTALL_DIR under the prefix.

# The system Python (Debian's /usr/bin/python3, which has numpy), not whichever python3 comes first
# on PATH (a pyenv build without numpy, say): the tests run with the same interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the julia4d module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(J4D_PY_DIR ${PROJECT_BINARY_DIR}/python/julia4d)
file(GLOB J4D_PY_SOURCES CONFIGURE_DEPENDS src/python/*.cpp)
# The command-line pieces animate() shares with `julia4d animate` (its checks, the video options,
# the soundtrack), so both write the same files. NO_EXTRAS: no link-time optimisation (the
# library it links is built without it) and no stripping.
pybind11_add_module(julia4d_python MODULE NO_EXTRAS ${J4D_PY_SOURCES}
  src/cli/animate.cpp src/cli/common.cpp src/cli/outputs.cpp src/cli/render.cpp src/cli/soundtrack.cpp)
# Whole: the image and video modules call back into the extension (temporaries, atomic writes)
# for functions that nothing in the extension itself needs to pull out of the archive.
target_link_libraries(julia4d_python PRIVATE julia4d_headers julia4d_warnings
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,julia4d_lib>" TBB::tbb)
target_compile_options(julia4d_python PRIVATE -ffp-contract=off)
set_target_properties(julia4d_python PROPERTIES OUTPUT_NAME _julia4d LIBRARY_OUTPUT_DIRECTORY ${J4D_PY_DIR})
add_dependencies(julia4d_python julia4d_oiio julia4d_av)

set(J4D_PY_FILES __init__.py __init__.pyi py.typed)
foreach(f ${J4D_PY_FILES})
  configure_file(src/python/julia4d/${f} ${J4D_PY_DIR}/${f} COPYONLY)
endforeach()
foreach(module julia4d_oiio julia4d_av)
  add_custom_command(TARGET julia4d_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:${module}> ${J4D_PY_DIR}/$<TARGET_FILE_NAME:${module}>
    VERBATIM)
endforeach()

# Debian's interpreter reads /usr/local/lib/python3.X/dist-packages (the default prefix).
set(JULIA4D_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where `cmake --install` puts the julia4d package, relative to the prefix")
install(TARGETS julia4d_python LIBRARY DESTINATION ${JULIA4D_PYTHON_INSTALL_DIR}/julia4d)
install(TARGETS julia4d_oiio julia4d_av LIBRARY DESTINATION ${JULIA4D_PYTHON_INSTALL_DIR}/julia4d)
list(TRANSFORM J4D_PY_FILES PREPEND src/python/julia4d/ OUTPUT_VARIABLE J4D_PY_FILE_PATHS)
install(FILES ${J4D_PY_FILE_PATHS} DESTINATION ${JULIA4D_PYTHON_INSTALL_DIR}/julia4d)

# The tests (tests/python/, unittest), with the same interpreter and the build tree's package.
if(JULIA4D_BUILD_TESTS)
  file(GLOB J4D_PY_TESTS CONFIGURE_DEPENDS tests/python/test_*.py)
  foreach(t ${J4D_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    string(REPLACE "test_" "python_" name ${name})
    get_filename_component(module ${t} NAME_WE)
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${module}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;J4D_BINARY=$<TARGET_FILE:julia4d>;J4D_SOURCE_DIR=${PROJECT_SOURCE_DIR};J4D_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
