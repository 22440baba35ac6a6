# cmake -DBUILD_DIR=... -DPREFIX=... [-DCLEAN="dir|..."] -P install_prefix.cmake: a fresh
# install of BUILD_DIR into PREFIX (the old one removed first, and the CLEAN folders: what the
# tests built from an earlier install).
string(REPLACE "|" ";" CLEAN "${CLEAN}")
file(REMOVE_RECURSE "${PREFIX}" ${CLEAN})
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
  OUTPUT_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed (${rc})")
endif()
foreach(f bin/fatigueik lib/cmake/FatigueIK/FatigueIKConfig.cmake
    lib/cmake/FatigueIK/FatigueIKConfigVersion.cmake lib/python3/dist-packages/fatigueik/__init__.py
    share/fatigueik/Strategies/direct.json share/fatigueik/ParaView/reach_view.py
    include/fatigueik/IK/Strategy.h include/fatigueik/vtk/vtkReachVolume.h)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
message(STATUS "installed into ${PREFIX}")
