# sleigh's images, from the repository root (docker/README.md has the whole story):
#   bash docker/base.sh                                   # the Debian 12 base, no registry needed
#   export DOCKER_BUILDKIT=1                              # Docker 20.10; later ones: buildx
#   docker build --network host -f docker/Dockerfile --target runtime -t sleigh .
#   docker build --network host -f docker/Dockerfile --target test -t sleigh/test .
#   docker run --rm --network none sleigh/test            # the whole suite; args go to ctest
#   docker run --rm --network host sleigh --domain 0      # a server (loopback DDS, default fleet)
# With a registry: --build-arg BASE=debian:12. --network host: apt reaches the archive the way
# the host does, and no bridge is needed (the engine may have none). BuildKit is needed for the
# compiler cache (RUN --mount=type=cache) and skips the stages a target does not use.
#
# Stages, in cache order: deps (the package lists only: kept while sources change), build
# (configure, build the four programs only, strip; ccache in a cache mount, so a one-line change
# recompiles one file), runtime (runtime libraries + the stripped programs), test (the rest of
# the build tree: tests and benchmarks; its entrypoint runs tests/run.sh). The programs are
# about half of the build's steps (75 of 154), and `--target runtime` compiles no test.
ARG BASE=sleigh/debian:12

FROM ${BASE} AS deps
COPY docker/setup.sh docker/debian-packages.txt docker/image-packages.txt /opt/sleigh-setup/
RUN bash /opt/sleigh-setup/setup.sh /opt/sleigh-setup/debian-packages.txt /opt/sleigh-setup/image-packages.txt \
    && rm -rf /var/lib/apt/lists/*

# The same configuration as tests/run.sh, so that the test image's run of it builds nothing.
# The programs only: the runtime image needs nothing else.
FROM deps AS build
ARG JOBS=2
ENV CCACHE_DIR=/var/cache/ccache CCACHE_BASEDIR=/src
WORKDIR /src
COPY . /src
RUN --mount=type=cache,target=/var/cache/ccache \
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLEIGH_WERROR=ON \
          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
    && cmake --build build -j "${JOBS}" --target sleighd sleighctl sleigh-speed-controller sleigh-analyze \
         sleigh-web sleigh-record sleigh-replay \
    && { ccache --show-stats || true; } \
    && mkdir -p /opt/sleigh/bin \
    && for p in sleighd sleighctl sleigh-speed-controller sleigh-analyze sleigh-web sleigh-record \
                sleigh-replay; do \
         strip --strip-unneeded -o "/opt/sleigh/bin/$p" "build/bin/$p"; \
       done

# Runtime libraries only, from docker/runtime-packages.txt; everything before the programs'
# COPY is kept across source changes.
FROM ${BASE} AS runtime
COPY docker/setup.sh docker/runtime-packages.txt /opt/sleigh-setup/
RUN bash /opt/sleigh-setup/setup.sh /opt/sleigh-setup/runtime-packages.txt \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --user-group --create-home --home-dir /home/sleigh sleigh
COPY server/config/cyclonedds-loopback.xml /etc/sleigh/cyclonedds-loopback.xml
ENV CYCLONEDDS_URI=file:///etc/sleigh/cyclonedds-loopback.xml
COPY --from=build /opt/sleigh/bin/ /usr/local/bin/
# A library missing from runtime-packages.txt fails the build here, not the first run.
RUN ! ldd /usr/local/bin/sleighd /usr/local/bin/sleighctl /usr/local/bin/sleigh-speed-controller \
        /usr/local/bin/sleigh-analyze /usr/local/bin/sleigh-web /usr/local/bin/sleigh-record \
        /usr/local/bin/sleigh-replay | grep -F 'not found' \
    && sleighd --help > /dev/null
USER sleigh
WORKDIR /home/sleigh
# sleighd waits for SIGINT/SIGTERM itself (blocked in every thread, taken by sigwait), so it
# stops cleanly as PID 1; so do sleighctl and sleigh-speed-controller (their own handlers).
ENTRYPOINT ["sleighd"]

# The suite in the build tree, built here (the same ccache): tests/run.sh then configures
# (unchanged), builds (nothing to do) and runs ctest with the arguments given. tini is PID 1 and
# passes SIGTERM to the whole group.
FROM build AS test
ARG JOBS=2
# The browser test's npm package (playwright-core, pinned by tests/web/package-lock.json). Here,
# not in deps, so that the runtime image never depends on reaching the npm registry: on a
# machine whose TLS goes through a private CA the host trusts, npm in the image fails
# ("self-signed certificate in certificate chain"; docker/README.md).
RUN bash tests/web/setup.sh && rm -rf /var/lib/apt/lists/*
RUN --mount=type=cache,target=/var/cache/ccache \
    cmake --build build -j "${JOBS}" && { ccache --show-stats || true; }
ENTRYPOINT ["tini", "-g", "--", "bash", "/src/tests/run.sh"]
CMD []
