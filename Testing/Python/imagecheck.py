"""Picture checks for the tests: a PNG's size and number of distinct colours (a blank or
single-colour picture has one or two), and whether two pictures differ."""
import os

import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def pixels(path):
    """(height, width, components) uint8 array of a PNG; raises if it is not one."""
    if not os.path.isfile(path):
        raise FileNotFoundError(path)
    reader = vtkPNGReader()
    if not reader.CanReadFile(path):
        raise ValueError(f"{path} is not a PNG")
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    return vtk_to_numpy(scalars).reshape(h, w, scalars.GetNumberOfComponents())


def distinct_colours(path):
    p = pixels(path)[:, :, :3]
    return len(numpy.unique(p.reshape(-1, 3), axis=0))


def size(path):
    p = pixels(path)
    return p.shape[1], p.shape[0]


def fraction_different(a, b):
    """Fraction of the pixels whose colour differs between two pictures of the same size."""
    pa, pb = pixels(a)[:, :, :3], pixels(b)[:, :, :3]
    if pa.shape != pb.shape:
        return 1.0
    return float(numpy.mean(numpy.any(pa != pb, axis=2)))
