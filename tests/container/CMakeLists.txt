# The container path of the README (docker/test-containers.sh): the image built from
# docker/Dockerfile and docker/compose.yaml run with podman and podman-compose, one
# coordinator and three workers, then six. It builds the image from the source tree,
# not from this build folder. Exit 77 = skipped (podman cannot run here). The first run
# on a machine fetches the build packages and compiles the programs in the image (about
# 48 minutes on the loaded 2-core VM); a rerun reuses the layers and the ccache mount
# (6 to 8 minutes in all; README "With containers"). It runs alone (RUN_SERIAL): its image
# build takes both cores, and the timed service tests beside it would be starved.
add_test(NAME container.compose COMMAND bash ${PROJECT_SOURCE_DIR}/docker/test-containers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(container.compose PROPERTIES TIMEOUT 3600 SKIP_RETURN_CODE 77 LABELS container
  RUN_SERIAL TRUE)
