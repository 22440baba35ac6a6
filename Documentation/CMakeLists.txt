# The API reference (Doxygen): `cmake --build build --target doc` writes
# build/Documentation/api/html/index.html. Not part of the default build.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_EXECUTABLE)
  message(STATUS "doxygen not found: no target doc (Debian package doxygen)")
  return()
endif()
set(FATIGUEIK_DOC_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/api)
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(doc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FATIGUEIK_DOC_OUTPUT}
  COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  COMMENT "API reference: ${FATIGUEIK_DOC_OUTPUT}/html/index.html"
  VERBATIM)

if(FATIGUEIK_BUILD_TESTING AND Python3_EXECUTABLE)
  # Runs doxygen; fails on any warning but a missing comment, on an undocumented class of the
  # VTK module, and when the core has more undocumented classes than it had (a ratchet).
  add_test(NAME doc.doxygen
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/Testing/Documentation/test_doxygen.py
            ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile ${FATIGUEIK_DOC_OUTPUT})
  set_tests_properties(doc.doxygen PROPERTIES LABELS "doc")
endif()
