# mrmp's image: mrmpd and the mrmp CLI on Debian 12 (docs/deploy.md).
#   podman build -f deploy/Dockerfile -t mrmp .     (or docker build)
# The build stage installs the build packages with deploy/install-deps.sh and
# builds Release; the runtime stage has only the runtime libraries, the two
# programs, the DDS profiles and the examples, and runs as the user mrmp.
ARG BASE=debian:bookworm-slim

FROM ${BASE} AS build
ARG JOBS=2
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN bash /src/deploy/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt README.md /src/
COPY idl /src/idl
COPY common /src/common
COPY client /src/client
COPY server /src/server
COPY deploy /src/deploy
COPY examples /src/examples
COPY docs /src/docs
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMRMP_BUILD_TESTS=OFF \
      -DMRMP_BUILD_BENCH=OFF -DCMAKE_INSTALL_PREFIX=/usr/local \
 && cmake --build /build -j"${JOBS}" --target mrmp mrmpd \
 && cmake --install /build --prefix /stage/usr/local \
 && rm -rf /stage/usr/local/include /stage/usr/local/lib/cmake /stage/usr/local/lib/*.a

FROM ${BASE}
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && groupadd --system mrmp && useradd --system --gid mrmp --home-dir /var/lib/mrmp mrmp \
 && mkdir -p /var/lib/mrmp /etc/mrmp && chown mrmp:mrmp /var/lib/mrmp
COPY --from=build /stage/usr/local /usr/local
# DDS from the environment: the LAN profile by default; compose files and
# `podman run -e` set the domain, interface and peers (deploy/cyclonedds-lan.xml),
# or CYCLONEDDS_URI to another profile (the loopback one with host networking
# on one machine; the secure one added after it for DDS Security).
ENV CYCLONEDDS_URI=file:///usr/local/share/mrmp/cyclonedds-lan.xml \
    MRMP_DDS_DOMAIN=0 \
    MRMP_SERVER_ID=mrmpd \
    STATE_DIRECTORY=/var/lib/mrmp
VOLUME /var/lib/mrmp
USER mrmp
WORKDIR /var/lib/mrmp
# Healthy while this daemon (by its server id, not any daemon on the domain)
# publishes a live mrmp/server_status.
HEALTHCHECK --interval=5s --timeout=8s --start-period=10s --retries=2 \
  CMD ["/bin/sh", "-c", "exec mrmp health --server-id \"$MRMP_SERVER_ID\" --timeout 5"]
ENTRYPOINT ["/bin/sh", "-c", "exec mrmpd --server-id \"$MRMP_SERVER_ID\" --state-dir /var/lib/mrmp \"$@\"", "mrmpd"]
