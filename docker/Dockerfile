# Test harness image: Debian 12 with sleigh's packages (the same list as docker/setup.sh).
#   docker build -f docker/Dockerfile -t sleigh-test .
#   docker run --rm sleigh-test            # builds and runs the whole suite on loopback
FROM debian:12
COPY docker/debian-packages.txt docker/setup.sh /opt/sleigh-setup/
RUN bash /opt/sleigh-setup/setup.sh && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . /src
RUN bash tests/web/setup.sh
CMD ["bash", "tests/run.sh"]
