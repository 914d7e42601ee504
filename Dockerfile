# The geom HTTP service.
#
#   docker build -t geom .
#   docker run --rm -p 8000:8000 geom                  # http://localhost:8000/
#   docker run --rm -p 8000:8000 -e GEOM_TIMEOUT_SECONDS=5 geom --workers 2
#
# Arguments after the image name go to `geom serve`; limits and options are GEOM_*
# environment variables (docs/service.md). What the image installs is pinned: the base
# images to a minor version, the Rust crates by Cargo.lock, the Python packages by
# docker/service.lock (with their hashes; regenerate it with the command at its top).

# ---------------------------------------------------------------- builder
# The Rust kernel compiled by maturin into a wheel (abi3: any CPython >= 3.11).
FROM rust:1.95-slim-bookworm AS builder

RUN apt-get update \
    && apt-get install -y --no-install-recommends python3 python3-venv \
    && rm -rf /var/lib/apt/lists/*
RUN python3 -m venv /opt/maturin \
    && /opt/maturin/bin/pip install --no-cache-dir "maturin==1.16.0"

WORKDIR /src
# The crates are downloaded from the manifests alone, so that this layer is kept until
# a manifest or Cargo.lock changes: cargo reads every target a manifest declares, so
# empty ones stand in for the sources, which the next COPY puts in their place.
COPY Cargo.toml Cargo.lock ./
COPY crates/geom-kernel/Cargo.toml crates/geom-kernel/
COPY crates/geom-py/Cargo.toml crates/geom-py/
RUN mkdir -p crates/geom-kernel/src crates/geom-kernel/benches crates/geom-py/src \
    && touch crates/geom-kernel/src/lib.rs crates/geom-kernel/benches/families.rs \
        crates/geom-py/src/lib.rs \
    && cargo fetch --locked
COPY crates ./crates
COPY pyproject.toml README.md ./
COPY geom ./geom
COPY service ./service
# --strip: the kernel without its symbols and line tables (7.5 MB -> 1.1 MB)
RUN /opt/maturin/bin/maturin build --release --locked --strip --out /dist

# ---------------------------------------------------------------- runtime
FROM python:3.12-slim-bookworm AS runtime

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

# tini: signals to the server, and orphans reaped (the server forks kernel processes)
RUN apt-get update \
    && apt-get install -y --no-install-recommends tini \
    && rm -rf /var/lib/apt/lists/*

# the service extra's packages, exactly as locked (every file's hash checked), then the
# wheel alone
COPY docker/service.lock /tmp/service.lock
RUN pip install --require-hashes --no-deps -r /tmp/service.lock \
    && rm /tmp/service.lock
COPY --from=builder /dist/*.whl /tmp/wheels/
RUN pip install --no-deps /tmp/wheels/*.whl \
    && rm -rf /tmp/wheels \
    && pip check

COPY docker/healthcheck.py /usr/local/lib/geom-healthcheck.py

RUN useradd --system --uid 10001 --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin geom
USER geom
WORKDIR /tmp

ENV GEOM_HOST=0.0.0.0 \
    GEOM_PORT=8000
EXPOSE 8000

# /healthz on the port the server listens on: --port among its arguments, else GEOM_PORT
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "/usr/local/lib/geom-healthcheck.py"]

ENTRYPOINT ["tini", "--", "geom", "serve"]
