# One library per layer; each includes only the layers below it (calibration/README.md):
# util -> labdata -> design_io -> protocols -> library -> calibrate, scene.
add_subdirectory(util)
add_subdirectory(labdata)
add_subdirectory(design_io)
add_subdirectory(protocols)
add_subdirectory(library)
add_subdirectory(calibrate)
add_subdirectory(scene)
