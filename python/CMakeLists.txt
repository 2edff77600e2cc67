# The Python package `rearrange`: a pybind11 module (_rearrange) over the whole library, with a
# pure-Python __init__.py, type stubs and py.typed, laid out in <build>/python/rearrange so that
# `PYTHONPATH=<build>/python python3 -c "import rearrange"` works, and installed into the
# prefix's site directory.

# The interpreter the module is built for and tested with: by default the first python3 that
# imports NumPy (the tests need it; a python3 earlier on PATH, a pyenv shim say, may lack it).
set(_python_doc
  "Python interpreter of the module (default: the first python3 on PATH, then /usr/bin/python3, that imports numpy)")
set(REARRANGE_PYTHON_EXECUTABLE "" CACHE FILEPATH "${_python_doc}")
if(NOT REARRANGE_PYTHON_EXECUTABLE)
  find_program(_python_found NAMES python3)
  set(_python_on_path "${_python_found}")
  unset(_python_found CACHE)  # asked again at the next configure, not remembered
  foreach(_candidate ${_python_on_path} /usr/bin/python3)
    if(EXISTS "${_candidate}")
      execute_process(COMMAND "${_candidate}" -c "import numpy" RESULT_VARIABLE _no_numpy
        OUTPUT_QUIET ERROR_QUIET)
      if(_no_numpy EQUAL 0)
        set(REARRANGE_PYTHON_EXECUTABLE "${_candidate}" CACHE FILEPATH "${_python_doc}" FORCE)
        break()
      endif()
    endif()
  endforeach()
  if(NOT REARRANGE_PYTHON_EXECUTABLE)
    message(FATAL_ERROR "no python3 that imports numpy: install python3-numpy (scripts/setup.sh), "
      "set REARRANGE_PYTHON_EXECUTABLE, or configure with -DREARRANGE_BUILD_PYTHON=OFF")
  endif()
endif()
set(PYTHON_EXECUTABLE "${REARRANGE_PYTHON_EXECUTABLE}")
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "pybind11 not found: install pybind11-dev (scripts/setup.sh) or configure "
    "with -DREARRANGE_BUILD_PYTHON=OFF")
endif()

# The prefix's site directory, relative to the prefix: the interpreter's platlib (Debian's
# scheme puts it under local/ for the system prefix /usr; under another prefix it is
# lib/python3.X/dist-packages).
execute_process(COMMAND "${REARRANGE_PYTHON_EXECUTABLE}" -c [=[
import sysconfig
scheme = (sysconfig.get_default_scheme() if hasattr(sysconfig, "get_default_scheme")
          else sysconfig._get_default_scheme())  # before Python 3.10
path = sysconfig.get_path("platlib", scheme, vars={"platbase": "/P", "base": "/P"})[len("/P/"):]
print(path[len("local/"):] if scheme == "posix_local" and path.startswith("local/") else path)
]=] OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _site_result)
if(NOT _site_result EQUAL 0 OR NOT _site)
  message(FATAL_ERROR "could not ask ${REARRANGE_PYTHON_EXECUTABLE} for its site directory")
endif()
set(REARRANGE_PYTHON_INSTALL_DIR "${_site}" CACHE PATH
  "Where cmake --install puts the package, relative to the prefix")

set(_package_dir "${PROJECT_BINARY_DIR}/python/rearrange")
# NO_EXTRAS: no link-time optimisation of the module (minutes on 2 cores for little gain).
pybind11_add_module(rearrange_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(rearrange_python PROPERTIES OUTPUT_NAME _rearrange
  LIBRARY_OUTPUT_DIRECTORY "${_package_dir}")
target_link_libraries(rearrange_python PRIVATE rearrange)
target_compile_options(rearrange_python PRIVATE ${REARRANGE_WARNINGS})

# The pure-Python files, copied (configure_file reruns CMake when one changes); _paths.py tells
# the package where its data folder is: the source tree's here, the prefix's once installed.
foreach(_file __init__.py __init__.pyi py.typed)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/rearrange/${_file}" "${_package_dir}/${_file}" COPYONLY)
endforeach()
set(REARRANGE_PACKAGE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
configure_file(rearrange/_paths.py.in "${_package_dir}/_paths.py" @ONLY)
file(RELATIVE_PATH REARRANGE_PACKAGE_DATA_DIR "/prefix/${REARRANGE_PYTHON_INSTALL_DIR}/rearrange"
  "/prefix/${CMAKE_INSTALL_DATADIR}/rearrange/data")
configure_file(rearrange/_paths.py.in "${PROJECT_BINARY_DIR}/python_install/_paths.py" @ONLY)

install(TARGETS rearrange_python LIBRARY DESTINATION "${REARRANGE_PYTHON_INSTALL_DIR}/rearrange")
install(FILES rearrange/__init__.py rearrange/__init__.pyi rearrange/py.typed
  "${PROJECT_BINARY_DIR}/python_install/_paths.py"
  DESTINATION "${REARRANGE_PYTHON_INSTALL_DIR}/rearrange")
