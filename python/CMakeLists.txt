# The Python module heliwake (docs/python.md): the compiled extension heliwake._core (every call
# into the C++ libraries is in src/core.cpp) and the pure-Python layer heliwake/*.py, laid out
# together in build/<preset>/python/heliwake/ so that PYTHONPATH=build/release/python imports it.
pybind11_add_module(_core MODULE src/core.cpp)
target_link_libraries(_core PRIVATE heliwake_app)
heliwake_target_defaults(_core)
set(HELIWAKE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/heliwake)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HELIWAKE_PYTHON_DIR})

file(GLOB HELIWAKE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/heliwake/*.py)
set(HELIWAKE_PY_OUTPUTS)
foreach(src ${HELIWAKE_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${HELIWAKE_PYTHON_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                             ${HELIWAKE_PYTHON_DIR}/${name}
                     DEPENDS ${src} COMMENT "heliwake Python layer: ${name}" VERBATIM)
  list(APPEND HELIWAKE_PY_OUTPUTS ${HELIWAKE_PYTHON_DIR}/${name})
endforeach()
add_custom_target(heliwake_python ALL DEPENDS ${HELIWAKE_PY_OUTPUTS})
add_dependencies(_core heliwake_python)

# pip install . (scikit-build-core, pyproject.toml): the wheel holds heliwake/*.py (wheel.packages)
# and this extension.
if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION heliwake)
endif()

if(HELIWAKE_BUILD_TESTS)
  # pytest (tests/python) against this build, and the CLI it compares with.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HELIWAKE_CLI=$<TARGET_FILE:heliwake>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900)
endif()
