"""The outline of the body particles of a section, seen along +y (numpy; contour() needs vtk).

What a section shows of a body is the silhouette of its particles behind the plane (those with
y >= y_plane), projected on the (x, z) plane: for a footpad cut through its axis, the whole
profile. The outline is drawn around that silhouette, about dp/2 outside the outermost particle
centres, where the body's surface is (the body particles sit on a lattice of spacing dp inside
it):

  1. occupancy: a raster of cell RASTER_CELL * dp over the particles' (x, z) box (with a margin),
     1 at every node within DISC_RADIUS * dp of a particle, else 0 (DISC_RADIUS = 0.55: the
     discs overlap between lattice neighbours, so a body without holes has none);
  2. blurred: a Gaussian of standard deviation BLUR_SIGMA * dp, which fills the small gaps the
     discs leave between diagonal neighbours and smooths the scallops between the outer ones;
  3. the contour of the blurred raster at 0.5 (marching squares, vtkContourFilter), as closed
     polylines: about dp/2 outside the outer centres of a straight edge (tested:
     validation/paraview/tests/test_units.py).

Any shape, any number of pads or bodies (each closed loop of the contour is one piece), and any
pose: only the particles' positions at the snapshot's time are used.
"""

import numpy as np

RASTER_CELL = 0.2     # in dp
DISC_RADIUS = 0.6     # in dp
BLUR_SIGMA = 0.4      # in dp
MARGIN = 2.0          # in dp, around the particles' box
LEVEL = 0.5


def _blur(grid, sigma_cells):
    """grid convolved with a normalised Gaussian of sigma_cells along both axes (zero outside)."""
    half = max(1, int(np.ceil(3.0 * sigma_cells)))
    x = np.arange(-half, half + 1, dtype=float)
    kernel = np.exp(-0.5 * (x / sigma_cells) ** 2)
    kernel /= kernel.sum()
    rows = np.apply_along_axis(np.convolve, 1, grid, kernel, mode="same")
    return np.apply_along_axis(np.convolve, 0, rows, kernel, mode="same")


def occupancy(xz, dp):
    """(origin (x, z), cell, field): the blurred occupancy raster of the points xz (M x 2, m) for
    particle spacing dp; field[k, i] is the value at origin + (i, k) * cell. None for no points."""
    xz = np.asarray(xz, dtype=float).reshape(-1, 2)
    if xz.shape[0] == 0:
        return None
    cell = RASTER_CELL * dp
    lo = xz.min(axis=0) - MARGIN * dp
    hi = xz.max(axis=0) + MARGIN * dp
    n = np.ceil((hi - lo) / cell).astype(int) + 1
    grid = np.zeros((n[1], n[0]))
    radius = DISC_RADIUS * dp
    reach = int(np.ceil(radius / cell))
    base = np.floor((xz - lo) / cell).astype(int)
    for di in range(-reach, reach + 2):
        for dk in range(-reach, reach + 2):
            i = base[:, 0] + di
            k = base[:, 1] + dk
            node_x = lo[0] + i * cell
            node_z = lo[1] + k * cell
            near = (node_x - xz[:, 0]) ** 2 + (node_z - xz[:, 1]) ** 2 <= radius * radius
            near &= (i >= 0) & (i < n[0]) & (k >= 0) & (k < n[1])
            grid[k[near], i[near]] = 1.0
    return (float(lo[0]), float(lo[1])), cell, _blur(grid, BLUR_SIGMA / RASTER_CELL)


def contour(xz, dp, y):
    """The outline of the points xz as a vtkPolyData of closed polylines in the plane y (the
    polylines' points are (x, y, z)); an empty vtkPolyData for no points."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkContourFilter, vtkStripper

    raster = occupancy(xz, dp)
    if raster is None:
        return vtkPolyData()
    (x0, z0), cell, field = raster
    image = vtkImageData()
    image.SetDimensions(field.shape[1], field.shape[0], 1)   # the raster's z is the image's y
    image.SetOrigin(x0, z0, 0.0)
    image.SetSpacing(cell, cell, 1.0)
    scalars = numpy_to_vtk(np.ascontiguousarray(field.ravel()), deep=True)
    scalars.SetName("occupancy")
    image.GetPointData().SetScalars(scalars)
    contours = vtkContourFilter()
    contours.SetInputData(image)
    contours.SetValue(0, LEVEL)
    stripper = vtkStripper()
    stripper.SetInputConnection(contours.GetOutputPort())
    stripper.JoinContiguousSegmentsOn()
    stripper.Update()
    out = vtkPolyData()
    out.DeepCopy(stripper.GetOutput())
    if out.GetNumberOfPoints():
        flat = vtk_to_numpy(out.GetPoints().GetData()).copy()
        placed = np.column_stack([flat[:, 0], np.full(len(flat), float(y)), flat[:, 1]])
        out.GetPoints().SetData(numpy_to_vtk(placed, deep=True))
    out.GetPointData().Initialize()
    return out
