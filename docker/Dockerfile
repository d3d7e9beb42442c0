# cohelm's images, in two stages (tools/containers.sh builds them; README, section Containers).
#  build:   Debian 12 with the compilers and -dev packages (docker/build-packages.txt); compiles
#           the services (no tests) and lists the Debian packages that own the shared
#           libraries the binaries load.
#  runtime: Debian 12 with only those runtime packages, the binaries and deploy/ (configs,
#           Cyclone XMLs, scenarios), running as the unprivileged user cohelm (uid 10001).
# The base image is Debian's own (debootstrap'ed by tools/containers.sh when no registry is
# reachable, tagged docker.io/library/debian:12). Build with the host's network (apt):
#   podman build --network host -f docker/Dockerfile -t cohelm:VERSION .
FROM docker.io/library/debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/build-packages.txt /tmp/build-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(sed -e 's/#.*//' /tmp/build-packages.txt) \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
ARG JOBS=2
# ccache: tools/containers.sh mounts a persistent compiler cache at /ccache (podman build -v),
# so a rebuild after a change recompiles only what changed; the tree is /src/build with
# base_dir /src, and LANG is fixed (ccache hashes it). Without the mount it compiles from scratch.
ARG LANG=C.UTF-8
RUN export CCACHE_DIR=/ccache CCACHE_BASEDIR=/src \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
      -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null \
 && cmake --build build --parallel "$JOBS" \
      --target vehicle_io vision control haptic_console recorder trial cohelm-topic \
 && (ccache -s | sed -n '1,6p')
RUN mkdir -p /out/bin \
 && for b in vehicle_io vision control haptic_console recorder trial cohelm-topic; do \
      cp build/bin/$b /out/bin/ && strip /out/bin/$b; done \
 && sh docker/runtime-packages.sh /out/bin/* >/out/runtime-packages.txt \
 && cat /out/runtime-packages.txt

FROM docker.io/library/debian:12 AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(cat /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && useradd --system --uid 10001 --home-dir /opt/cohelm --shell /usr/sbin/nologin cohelm
COPY --from=build /out/bin/ /opt/cohelm/build/bin/
COPY deploy/ /opt/cohelm/deploy/
ENV COHELM_SOURCE_DIR=/opt/cohelm
WORKDIR /opt/cohelm
USER cohelm
ARG VERSION=unknown
LABEL org.opencontainers.image.title="cohelm" org.opencontainers.image.version="$VERSION"
