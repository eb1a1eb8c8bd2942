# RAGMOP on Debian 12: the same dependency script as CI and the README, then a build.
#   docker build -f docker/Dockerfile -t ragmop .            (from the repository root)
# or through docker/compose.yaml. Programs end up on PATH: ragmop, ragmop-coordinator,
# ragmop-worker.
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN rm -rf build && cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAGMOP_BUILD_TESTS=OFF \
      -DRAGMOP_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)"
ENV PATH=/src/build/bin:$PATH
CMD ["ragmop", "--help"]
