# The Andabata workspace as an image. It runs the same scripts/setup.sh as a developer
# machine and CI, so there is no second install path to drift:
#   docker build -f docker/Dockerfile -t andabata .                       # Debian 12
#   docker build -f docker/Dockerfile --build-arg DEBIAN=trixie -t andabata:trixie .
#   docker run --rm -v "$PWD/results:/ws/results" andabata                # make demo
ARG DEBIAN=bookworm
FROM debian:${DEBIAN}
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      make git ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /ws
COPY . /ws
ENV ROS_HOSTNAME=localhost
RUN make build
CMD ["make", "demo"]
