# cmake -DDEST=DIR -P fetch_paraview_python.cmake (run by every build: target paraview_python)
#
# ParaView's Python modules (Debian's python3-paraview) for pvbatch, unpacked privately into
# DEST: the package conflicts with python3-vtk9 (installing it would remove libvtk9-dev), so it
# is downloaded with `apt-get download` (the version of the installed paraview) and unpacked
# with `dpkg -x`. Then PYTHONPATH=DEST/usr/lib/python3/dist-packages pvbatch script.py works.
# Cached: nothing is done when DEST already holds the modules of that version. A failure
# (no network, stale package lists) is a warning, not a build error: the ParaView test then
# fails and says why.
set(site "${DEST}/usr/lib/python3/dist-packages")
execute_process(COMMAND dpkg-query -W "-f=\${Status}|\${Version}" paraview
  OUTPUT_VARIABLE status RESULT_VARIABLE rc ERROR_QUIET)
string(REGEX REPLACE "^.*\\|" "" version "${status}")
if(NOT rc EQUAL 0 OR NOT status MATCHES "install ok installed" OR version STREQUAL "")
  message(STATUS "paraview is not installed: ParaView's Python modules are not fetched")
  return()
endif()
if(EXISTS "${site}/paraview/simple.py" AND EXISTS "${DEST}/version.txt")
  file(READ "${DEST}/version.txt" have)
  if(have STREQUAL version)
    return()
  endif()
endif()

file(REMOVE_RECURSE "${DEST}")
file(MAKE_DIRECTORY "${DEST}/download")
message(STATUS "fetching python3-paraview=${version} into ${DEST}")
# apt-get download as root warns that the _apt user cannot write the folder; harmless.
execute_process(COMMAND apt-get download -q "python3-paraview=${version}"
  WORKING_DIRECTORY "${DEST}/download" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
file(GLOB deb "${DEST}/download/python3-paraview_*.deb")
if(NOT rc EQUAL 0 OR NOT deb)
  string(STRIP "${err}" err)
  message(WARNING "apt-get download python3-paraview=${version} failed (${err}); the ParaView "
    "test will fail until it works (apt-get update first, perhaps)")
  file(REMOVE_RECURSE "${DEST}")
  return()
endif()
execute_process(COMMAND dpkg -x ${deb} "${DEST}" RESULT_VARIABLE rc)
file(REMOVE_RECURSE "${DEST}/download")
if(NOT rc EQUAL 0 OR NOT EXISTS "${site}/paraview/simple.py")
  message(WARNING "dpkg -x of python3-paraview failed; the ParaView test will fail")
  file(REMOVE_RECURSE "${DEST}")
  return()
endif()
file(WRITE "${DEST}/version.txt" "${version}")
