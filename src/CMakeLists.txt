# The application, in layers; each folder is one library and depends only on the
# layers below it (see the README's architecture map):
#   common <- scene <- model <- run <- io, studies <- diagnosis <- cli
add_subdirectory(common)
add_subdirectory(scene)
add_subdirectory(model)
add_subdirectory(run)
add_subdirectory(io)
add_subdirectory(studies)
add_subdirectory(diagnosis)
add_subdirectory(cli)
