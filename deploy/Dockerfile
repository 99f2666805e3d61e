# Sylva's container image (Debian 12): lavapipe on any CPU, the NVIDIA driver's Vulkan ICD on
# GPU nodes. From the repository root:
#   docker build -f deploy/Dockerfile -t sylva .
#   docker run --rm -p 8080:8080 --read-only sylva                  # CPU (lavapipe)
#   docker run --rm -p 8080:8080 --read-only --gpus all sylva       # NVIDIA GPU
# The build stage runs the README's set-up and build commands; the runtime stage installs
# only deploy/packages-runtime.txt and holds the binary (shaders embedded) and the assets.

FROM debian:12 AS build
WORKDIR /src
COPY deploy/setup.sh deploy/packages-build.txt deploy/packages-runtime.txt deploy/
RUN bash deploy/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release && cmake --build --preset release --target sylva \
 && cmake --install build/release --prefix /opt/install/usr/local --strip

FROM debian:12-slim AS runtime
COPY deploy/setup.sh deploy/packages-runtime.txt /tmp/deploy/
RUN bash /tmp/deploy/setup.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/deploy
RUN useradd --system --uid 10001 --user-group --home-dir /nonexistent --no-create-home \
      --shell /usr/sbin/nologin sylva \
 && install -d -o 10001 -g 10001 -m 0750 /var/cache/sylva
COPY --from=build /opt/install/usr/local/ /usr/local/
COPY deploy/docker-entrypoint.sh /usr/local/bin/sylva-entrypoint
# The NVIDIA driver's Vulkan ICD: libGLX_nvidia.so.0 is mounted by the NVIDIA container
# toolkit when NVIDIA_DRIVER_CAPABILITIES has "graphics"; without a GPU the loader skips it
# and Sylva renders on lavapipe.
COPY deploy/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json
ENV SYLVA_HOST=0.0.0.0 \
    SYLVA_PORT=8080 \
    SYLVA_STATE_DIR=/var/cache/sylva \
    HOME=/nonexistent \
    NVIDIA_DRIVER_CAPABILITIES=graphics,compute,utility
# Tile and shader caches: a writable volume, so `--read-only` works.
VOLUME /var/cache/sylva
USER 10001:10001
EXPOSE 8080
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=15s --timeout=5s --start-period=120s --retries=3 CMD ["sylva", "health"]
ENTRYPOINT ["sylva-entrypoint"]
CMD ["serve", "--host", "0.0.0.0"]
