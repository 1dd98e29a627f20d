# Behavior plugins shipped with usph: each folder builds one .so into the plugin directory.
add_subdirectory(gravity)
add_subdirectory(fluid)
add_subdirectory(heat)
add_subdirectory(elastic)
add_subdirectory(rigid)
add_subdirectory(sand)
add_subdirectory(cloth)
add_subdirectory(control)
