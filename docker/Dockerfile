# syntax=docker/dockerfile:1
#
# Eyrie: build with the pinned Rust toolchain, run as a non-root user on distroless.
#   docker build -f docker/Dockerfile -t eyrie .
#   docker run --rm -p 8080:8080 eyrie
# tests/cli/container_cmd.rs reads this file's ENV, CMD, HEALTHCHECK and STOPSIGNAL and runs the
# binary exactly so; keep those instructions in exec (JSON) form on one line each.

# ---- builder: the toolchain the project is developed and tested with (rust-version 1.95) ----
FROM rust:1.95.0-slim-bookworm AS builder
WORKDIR /src

# Dependencies first, in their own layer: the manifests, with stub sources in place of ours,
# so this layer is rebuilt only when Cargo.toml or Cargo.lock change.
COPY Cargo.toml Cargo.lock ./
COPY benches ./benches
RUN mkdir -p src \
 && echo 'fn main() {}' > src/main.rs \
 && echo '//! stub' > src/lib.rs \
 && cargo build --release --locked --bin eyrie \
 && rm -rf src target/release/eyrie target/release/deps/eyrie-* target/release/deps/libeyrie-* \
           target/release/.fingerprint/eyrie-*

# Then the project itself (the scenario presets are compiled in).
COPY src ./src
COPY scenarios ./scenarios
RUN cargo build --release --locked --bin eyrie \
 && install -D -m 0755 target/release/eyrie /out/eyrie

# ---- runtime: glibc + libgcc only, no shell, no package manager; uid 65532 ----
FROM gcr.io/distroless/cc-debian12:nonroot
COPY --from=builder /out/eyrie /usr/local/bin/eyrie
USER nonroot:nonroot
ENV EYRIE_BIND=0.0.0.0:8080 EYRIE_LOG_FORMAT=json RUST_LOG=info
EXPOSE 8080
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 CMD ["eyrie", "healthcheck"]
ENTRYPOINT []
CMD ["eyrie", "serve"]
