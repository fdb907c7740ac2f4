"""Read the fluid written by fix lb/ibm ... vtk N prefix with VTK's own reader, as ParaView does."""
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPImageDataReader


def read_fluid(pvti):
    """(nodes per dimension, origin, spacing, velocity[z][y][x][3], density[z][y][x])"""
    reader = vtkXMLPImageDataReader()
    reader.SetFileName(pvti)
    reader.Update()
    image = reader.GetOutput()
    nodes = tuple(n - 1 for n in image.GetDimensions())    # a lattice node is a VTK cell
    data = image.GetCellData()
    if data.GetArray("velocity") is None:
        raise RuntimeError(f"{pvti}: no velocity cell data")
    shape = (nodes[2], nodes[1], nodes[0])
    velocity = vtk_to_numpy(data.GetArray("velocity")).reshape(shape + (3,)).copy()
    density = vtk_to_numpy(data.GetArray("density")).reshape(shape).copy()
    return nodes, image.GetOrigin(), image.GetSpacing(), velocity, density
