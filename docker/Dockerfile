# RAGMOP on Debian 12, in two stages (from the repository root):
#   podman build -f docker/Dockerfile -t ragmop:local .      (or docker build)
# or through docker/compose.yaml; docker/test-containers.sh builds and runs it.
#
# build:   the build group of docker/install-deps.sh (compilers, -dev packages, ccache)
#          and the three programs, compiled through ccache in a cache mount, so a rebuild
#          after a source change recompiles only what changed.
# runtime: debian:bookworm with the programs (/usr/local/bin: ragmop, ragmop-coordinator,
#          ragmop-worker), the shared libraries they load (copied from the build stage,
#          as ldd lists them), gnuplot (the runtime group: report.html's plots) and
#          configs/ (cases, studies, DDS configurations) in /src/configs. No compiler,
#          no Chromium, no build tree.
# The DDS configuration is not set here: docker/compose.yaml sets CYCLONEDDS_URI for
# every container it starts (README "With containers"); without it a program keeps to
# loopback, as everywhere.

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh build && rm -rf /var/lib/apt/lists/*
# Only what the build reads: an edit to the README, the tests or docker/ keeps the layers.
COPY CMakeLists.txt /src/CMakeLists.txt
COPY common /src/common
COPY idl /src/idl
COPY services /src/services
COPY configs /src/configs
WORKDIR /src
# One step builds the three programs in a scratch tree, puts them (without debug
# sections) and every shared library they load, by its soname in its real folder (/lib
# is a link to /usr/lib), in /out for the runtime stage to copy as one tree, and removes
# the scratch tree: the layer holds /out only (tens of MB), not the 4 GB build tree.
# The flags are the host build's RelWithDebInfo -O2 without -g (same code, same
# numbers as a host build, so host and container workers can share a pool).
RUN --mount=type=cache,id=ragmop-ccache,target=/ccache \
    export CCACHE_DIR=/ccache CCACHE_BASEDIR=/src CCACHE_MAXSIZE=2G \
 && rm -rf /tmp/build /out \
 && cmake -S . -B /tmp/build -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" \
      -DRAGMOP_BUILD_TESTS=OFF -DRAGMOP_BUILD_BENCH=OFF \
      -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
 && cmake --build /tmp/build -j"$(nproc)" --target ragmop ragmop-coordinator ragmop-worker \
 && { ccache --show-stats | grep -E 'Hits|Misses' || true; } \
 && mkdir -p /out/usr/local/bin \
 && for p in ragmop ragmop-coordinator ragmop-worker; do \
      objcopy --strip-debug /tmp/build/bin/$p /out/usr/local/bin/$p; done \
 && for lib in $(ldd /out/usr/local/bin/* | awk '/=> \// { print $3 }' | sort -u); do \
      dir=$(readlink -f "$(dirname "$lib")"); mkdir -p "/out$dir"; cp -L "$lib" "/out$dir/"; done \
 && mkdir -p /out/src && cp -r /src/configs /out/src/configs \
 && rm -rf /tmp/build

FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /out/ /
RUN ldconfig && ragmop --version && ragmop-coordinator --version && ragmop-worker --version
WORKDIR /src
CMD ["ragmop", "--help"]
