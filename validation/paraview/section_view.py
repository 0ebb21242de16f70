"""The render view of a mid-plane section (section_pipeline.Section), pvpython only.

Looking along +y at the cut face (x to the right, z up), orthographic. Every particle is a
disc of diameter dp (Point Gaussian, "Plain circle", radius dp/2): the soil coloured by one
field (fields.Field, its range from colour_range), the walls light grey, the body particles
a darker grey, and the body outlined in black (body_outline: the silhouette of its particles
behind the plane, at the snapshot's time). A colour bar with the field's title at the right, a title and the time (with the
step and the snapshot's name) at the top, x and z axes in metres. One camera for every
snapshot of a run (frame() with the union of their bounds), so that the images compare.
"""

from paraview import simple

WHITE = [1.0, 1.0, 1.0]
BLACK = [0.0, 0.0, 0.0]
WALL_GREY = [0.80, 0.80, 0.80]
BODY_GREY = [0.55, 0.55, 0.55]
OUTLINE_WIDTH = 2.5     # pixels
# Where the particles go in the image (fractions of its width and height): the colour bar
# takes the right of the image, the title and time its top.
DATA_WIDTH, DATA_HEIGHT = 0.72, 0.70
DATA_CENTRE_X, DATA_CENTRE_Y = 0.44, 0.49
# vtkGridAxesActor3D flags (faces and axes alike): min x, y, z = 1, 2, 4; max x, y, z = 8, 16, 32
MAX_Y_FACE = 0x10
MIN_X_AND_Z_AXES = 0x01 | 0x04


def _discs(source, view, radius):
    display = simple.Show(source, view)
    display.SetRepresentationType("Point Gaussian")
    display.GaussianRadius = radius
    display.ShaderPreset = "Plain circle"
    return display


def _grey(display, colour):
    simple.ColorBy(display, None)
    display.AmbientColor = colour
    display.DiffuseColor = colour


def _text(view, location, size):
    source = simple.Text(Text="")
    display = simple.Show(source, view)
    display.Color = BLACK
    display.FontSize = size
    display.WindowLocation = location
    display.Justification = "Left"
    return source


class SectionView:
    def __init__(self, section, dp, size):
        self.section = section
        self.dp = dp
        self.size = [int(size[0]), int(size[1])]
        view = simple.CreateView("RenderView")
        view.ViewSize = self.size
        view.OrientationAxesVisibility = 0
        if hasattr(view, "UseColorPaletteForBackground"):
            view.UseColorPaletteForBackground = 0
        view.Background = WHITE
        view.CameraParallelProjection = 1
        self.view = view
        self.soil = _discs(section.soil, view, dp / 2)
        self.walls = _discs(section.walls, view, dp / 2)
        self.body = _discs(section.body, view, dp / 2)
        _grey(self.walls, WALL_GREY)
        _grey(self.body, BODY_GREY)
        self._outline_source = simple.TrivialProducer()
        self.set_outline(None)
        self.outline = simple.Show(self._outline_source, view)
        self.outline.SetRepresentationType("Wireframe")
        self.outline.ColorArrayName = ["POINTS", ""]   # no array: ColorBy(None) refuses it
        self.outline.AmbientColor = BLACK
        self.outline.DiffuseColor = BLACK
        self.outline.LineWidth = OUTLINE_WIDTH
        self.caption = _text(view, "Upper Left Corner", self._points(18))
        self._axes()
        self._bars = []

    def _points(self, size):
        """A font size given for a 1280 pixels wide image, scaled to this one's width (the
        caption's two lines and the colour bar fit narrower images too)."""
        return max(8, round(size * self.size[0] / 1280))

    def _axes(self):
        """x and z axes along the edges of the box face behind the particles (y max)."""
        grid = self.view.AxesGrid
        grid.Visibility = 1
        grid.FacesToRender = MAX_Y_FACE
        grid.AxesToLabel = MIN_X_AND_Z_AXES
        grid.XTitle, grid.YTitle, grid.ZTitle = "x (m)", "y (m)", "z (m)         "
        for axis in ("X", "Y", "Z"):
            setattr(grid, f"{axis}TitleColor", BLACK)
            setattr(grid, f"{axis}LabelColor", BLACK)
            setattr(grid, f"{axis}TitleFontSize", self._points(16))
            setattr(grid, f"{axis}LabelFontSize", self._points(14))
        grid.GridColor = [0.5, 0.5, 0.5]

    def frame(self, bounds):
        """Camera on bounds (xmin, xmax, ymin, ymax, zmin, zmax), looking along +y."""
        xmin, xmax, ymin, ymax, zmin, zmax = bounds
        aspect = self.size[0] / self.size[1]
        scale = max((xmax - xmin) / (2 * DATA_WIDTH * aspect), (zmax - zmin) / (2 * DATA_HEIGHT))
        cx = 0.5 * (xmin + xmax) + (0.5 - DATA_CENTRE_X) * 2 * scale * aspect
        cz = 0.5 * (zmin + zmax) + (0.5 - DATA_CENTRE_Y) * 2 * scale
        self.view.CameraFocalPoint = [cx, self.section.y_plane, cz]
        self.view.CameraPosition = [cx, ymin - 10 * (xmax - xmin + zmax - zmin), cz]
        self.view.CameraViewUp = [0.0, 0.0, 1.0]
        self.view.CameraParallelScale = scale
        # the axes' box around the discs (radius dp/2), not through the outer ones' centres
        self.view.AxesGrid.UseCustomBounds = 1
        self.view.AxesGrid.CustomBounds = [xmin - self.dp, xmax + self.dp, ymin, ymax,
                                           zmin - self.dp, zmax + self.dp]

    def colour(self, field, value_range):
        """The soil coloured by field over value_range = (low, high), with its colour bar."""
        for bar in self._bars:
            bar.Visibility = 0
        simple.ColorBy(self.soil, ("POINTS", field.array))
        lut = simple.GetColorTransferFunction(field.array)
        lut.ApplyPreset(field.preset, True)
        if field.invert:
            lut.InvertTransferFunction()
        lut.AutomaticRescaleRangeMode = "Never"
        lut.RescaleTransferFunction(float(value_range[0]), float(value_range[1]))
        bar = simple.GetScalarBar(lut, self.view)
        bar.Title = field.title
        bar.ComponentTitle = ""
        bar.TitleColor = BLACK
        bar.LabelColor = BLACK
        bar.TitleFontSize = self._points(18)
        bar.LabelFontSize = self._points(16)
        bar.WindowLocation = "Any Location"
        bar.Orientation = "Vertical"
        bar.Position = [0.86, 0.12]
        bar.ScalarBarLength = 0.7
        bar.AutomaticLabelFormat = 0
        bar.LabelFormat = "%-.3g"
        bar.RangeLabelFormat = "%-#.4g"
        bar.Visibility = 1
        self._bars.append(bar)
        self.field = field

    def annotate(self, title, clock):
        """Two lines at the top left: what is shown, and when."""
        self.caption.Text = f"{title}\n{clock}"

    def set_outline(self, polydata):
        """The body outline drawn from now on (a vtkPolyData of lines; None: none)."""
        if polydata is None:
            from vtkmodules.vtkCommonDataModel import vtkPolyData
            polydata = vtkPolyData()
        self._outline_source.GetClientSideObject().SetOutput(polydata)
        self._outline_source.MarkModified(self._outline_source)
        self._outline_source.UpdatePipeline()

    def save(self, path, time):
        """The view at time (a time value of the reader) as a PNG of the view's size."""
        self.view.ViewTime = time
        simple.SaveScreenshot(path, self.view, ImageResolution=self.size)

    def close(self):
        """Deletes the view: left to pvpython's exit, its X window's teardown fails
        (GLXBadContext) and pvpython exits with status 1 after writing every PNG."""
        simple.Delete(self.view)
