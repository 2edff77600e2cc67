# Imported targets for the dependencies whose CMake packages define none (OMPL 1.5, TinyXML), so
# the layers link targets and the exported rearrangeTargets.cmake names them instead of absolute
# library paths of the build machine. Included by CMakeLists.txt after find_package(ompl), and by
# the installed rearrangeConfig.cmake after find_dependency(ompl), which resolves them again on
# the consumer's machine.

if(NOT TARGET rearrange_deps::ompl)
  # Debian's OMPL config appends Boost and ODE libraries it may not ship: libompl alone.
  set(_rearrange_ompl_libraries ${OMPL_LIBRARIES})
  list(FILTER _rearrange_ompl_libraries INCLUDE REGEX "libompl")
  add_library(rearrange_deps::ompl INTERFACE IMPORTED)
  set_target_properties(rearrange_deps::ompl PROPERTIES
    INTERFACE_LINK_LIBRARIES "${_rearrange_ompl_libraries}"
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}")
endif()

if(NOT TARGET rearrange_deps::tinyxml)
  # The XML parser urdfdom uses (the URDF joint-tree check and the SRDF reader use it too).
  find_library(REARRANGE_TINYXML_LIBRARY NAMES tinyxml)
  find_path(REARRANGE_TINYXML_INCLUDE_DIR NAMES tinyxml.h)
  if(NOT REARRANGE_TINYXML_LIBRARY OR NOT REARRANGE_TINYXML_INCLUDE_DIR)
    message(FATAL_ERROR "TinyXML not found (Debian: libtinyxml-dev)")
  endif()
  add_library(rearrange_deps::tinyxml UNKNOWN IMPORTED)
  set_target_properties(rearrange_deps::tinyxml PROPERTIES
    IMPORTED_LOCATION "${REARRANGE_TINYXML_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${REARRANGE_TINYXML_INCLUDE_DIR}")
endif()
