# The Python package `wristlab`: the extension module wristlab._wristlab (src/) on the library
# and the Python part (wristlab/), laid out in <build>/python/wristlab so that
# PYTHONPATH=<build>/python imports it; `cmake --install` copies the package into the
# interpreter's site-packages. The bindings are a consumer of the library, like src/cli/.
file(GLOB WRISTLAB_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB WRISTLAB_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wristlab/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/wristlab/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/wristlab/py.typed)
set(WRISTLAB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/wristlab)

# NO_EXTRAS: no link-time optimisation (the loops call the library, which is not LTO-compiled).
pybind11_add_module(wristlab_python NO_EXTRAS ${WRISTLAB_PYTHON_SOURCES})
set_target_properties(wristlab_python PROPERTIES OUTPUT_NAME _wristlab
  LIBRARY_OUTPUT_DIRECTORY ${WRISTLAB_PYTHON_PACKAGE_DIR})
if(WRISTLAB_UNITY_BUILD)
  # Two translation units instead of one per source: pybind11's templates are compiled twice,
  # not nine times (94 s of compiler time down to about 20 s; docs/benchmarks.md).
  set_target_properties(wristlab_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
endif()
wristlab_link_program(wristlab_python)
foreach(file IN LISTS WRISTLAB_PYTHON_FILES)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${WRISTLAB_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# Relative to the install prefix, as Debian lays its packages out: with the prefix /usr it is
# where Debian's python3 looks; with another prefix P, PYTHONPATH=P/lib/python3/dist-packages.
set(WRISTLAB_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
  "Where `cmake --install` puts the wristlab package, relative to the install prefix")
install(TARGETS wristlab_python LIBRARY DESTINATION ${WRISTLAB_PYTHON_INSTALL_DIR}/wristlab COMPONENT python)
install(FILES ${WRISTLAB_PYTHON_FILES} DESTINATION ${WRISTLAB_PYTHON_INSTALL_DIR}/wristlab COMPONENT python)

# tests/python/test_*.py, one ctest test per file (so that ctest -j runs them side by side),
# and every example of examples/python/ (plots drawn off-screen into the build folder).
if(WRISTLAB_BUILD_TESTS)
  set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg"
    "WRISTLAB_CLI=$<TARGET_FILE:wristlab>" "WRISTLAB_BUILD_DIR=${PROJECT_BINARY_DIR}")
  file(GLOB tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test IN LISTS tests)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${env}")
  endforeach()
  # The browser test of report.html and the documentation site (tests/browser/; skipped, saying
  # why, without Chromium or a built site), and the package installed with pip and as a wheel
  # (tests/packaging/), reusing this build's extension and program.
  file(GLOB tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/browser/test_*.py
    ${PROJECT_SOURCE_DIR}/tests/packaging/test_*.py)
  foreach(test IN LISTS tests)
    get_filename_component(name ${test} NAME_WE)
    get_filename_component(kind ${test} DIRECTORY)
    get_filename_component(kind ${kind} NAME)
    add_test(NAME ${kind}.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${test}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${kind}.${name} PROPERTIES ENVIRONMENT
      "${env};WRISTLAB_DOCS_HTML=${PROJECT_BINARY_DIR}/docs/html")
  endforeach()
  file(GLOB examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(example IN LISTS examples)
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME python.example.${name}
      COMMAND ${Python_EXECUTABLE} ${example} --out ${PROJECT_BINARY_DIR}/python-examples/${name}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.example.${name} PROPERTIES ENVIRONMENT "${env}")
  endforeach()
endif()
