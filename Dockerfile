# POMDP Coder: the server plus the Rust toolchain it compiles model programs with.
# Not built or run on the development machines (no Docker engine there); see README.
FROM rust:1.95-bookworm

WORKDIR /app
COPY . .

# The wasm target for guests, the release binary (the product only, not the benchmarks), then
# the guest SDK and the built-in domain libraries prebuilt into the image (offline, from
# Cargo.lock, so the container needs no network).
RUN rustup target add wasm32-unknown-unknown \
    && cargo build --release --locked -p pomdp-coder \
    && cp target/release/pomdp-coder /usr/local/bin/pomdp-coder \
    && POMDP_CODER_HOME=/app POMDP_CODER_GUEST_TARGET=/opt/guest-target \
       pomdp-coder prepare --data /tmp/prepare \
    && rm -rf target /tmp/prepare

# The service runs as an unprivileged user. It compiles model programs at run time with the
# toolchain and the vendored registry, so it owns the guest build and cargo's registry cache (for
# cargo's lock files) and its data folder, nothing else. (The image's curl, from its Debian base,
# is what docker-compose.yml's health checks call.)
RUN useradd --system --uid 10001 --user-group --home-dir /data --no-create-home pomdp \
    && mkdir -p /data \
    && chown -R pomdp:pomdp /data /opt/guest-target "$CARGO_HOME/registry"

ENV POMDP_CODER_HOME=/app \
    POMDP_CODER_GUEST_TARGET=/opt/guest-target \
    POMDP_CODER_DATA=/data \
    POMDP_CODER_ADDR=0.0.0.0:8080

USER pomdp
VOLUME /data
EXPOSE 8080
CMD ["pomdp-coder", "serve"]
