"""ParaView, the real client of a run's snapshots.xdmf (issue 15, item 8). See
validation/paraview/README.md.

Modules that need ParaView (run under pvpython, headless: `xvfb-run -a pvpython -m validation.paraview.render_sections`):
  xdmf_readers      open snapshots.xdmf with ParaView's XDMF readers (by absolute path), fetch
                    what a reader read at one time, its leaf datasets
  section_pipeline  the mid-plane section: a clip at the plane through the body axis, then the
                    soil, wall and body particles apart (Threshold on `kind`), sigma_zz in kPa
  section_view      the render view: camera on the section, colours, colour bar, the body
                    outline, time, PNG

Modules that do not (Debian's /usr/bin/python3 or pvpython):
  fields            the fields a section is coloured by (sigma_zz, plastic strain): array,
                    title, colour map, how its range is chosen
  colour_range      the colour range of a field from the values drawn
  snapshot_times    a run's snapshots by time (one entry per time, a decomposed run's pieces
                    together) and the names of the PNG files rendered from them
  launcher          find pvpython and an X server (xvfb-run) and run a pvpython script headless,
                    or say why it cannot be run
  body_outline      the outline of the body particles' silhouette (numpy; its contour: vtk)
  xdmf_check        what ParaView's readers should read (the HDF5 files, h5py), the comparison
                    with what read_xdmf.py reports, one pvpython per reader
  renders           render_sections.py from Debian's python3 (the report), its renders.json
"""
