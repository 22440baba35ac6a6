"""FatigueIK: where a person can reach, in which posture, and how tiring it is.

VTK pipeline sources and filters of the FatigueIK toolkit, for VTK's Python
(Debian: /usr/bin/python3 with python3-vtk9).

    import fatigueik
    src = fatigueik.vtkPostureSource()
    src.SetDofAngle("r_shoulder_flexion", 90)
    src.Update()

data_dir() is the folder of the shipped data (Models/, Strategies/, Scenarios/,
ParaView/); an installed package uses the data installed beside it
(PREFIX/share/fatigueik), wherever the prefix was moved.
"""
import os as _os

# The build tree's data folder (the source tree's Data/); empty in an install.
_BUILD_TREE_DATA = "@FATIGUEIK_PYTHON_BUILD_DATA@"
# PREFIX/lib/python3/dist-packages/fatigueik -> PREFIX/share/fatigueik
_INSTALLED_DATA = _os.path.normpath(
    _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "..", "..", "..", "..",
                  "share", "fatigueik"))


def _has_data(folder):
    return bool(folder) and _os.path.isfile(_os.path.join(folder, "Strategies", "direct.json"))


# The C++ filters look for the strategies in FATIGUEIK_DATA first: point it at the data
# installed beside this package unless the user chose a folder.
if not _os.environ.get("FATIGUEIK_DATA") and _has_data(_INSTALLED_DATA):
    _os.environ["FATIGUEIK_DATA"] = _INSTALLED_DATA


def data_dir():
    """The shipped data folder: $FATIGUEIK_DATA, else the install's, else the build tree's."""
    for folder in (_os.environ.get("FATIGUEIK_DATA"), _INSTALLED_DATA, _BUILD_TREE_DATA):
        if _has_data(folder):
            return folder
    raise RuntimeError("fatigueik: no data folder found (set FATIGUEIK_DATA)")


from .FatigueIKFilters import *  # noqa: E402,F401,F403

__version__ = "@PROJECT_VERSION@"
