# syntax=docker/dockerfile:1
# The geom HTTP service.
#
#   docker build -t geom .
#   docker run --rm -p 8000:8000 geom                  # http://localhost:8000/
#   docker run --rm -p 8000:8000 -e GEOM_TIMEOUT_SECONDS=5 geom --workers 2
#
# Arguments after the image name go to `geom serve`; limits and options are GEOM_*
# environment variables (docs/service.md).

# ---------------------------------------------------------------- builder
# The Rust kernel compiled by maturin into a wheel (abi3: any CPython >= 3.11).
FROM rust:1-slim-bookworm AS builder

RUN apt-get update \
    && apt-get install -y --no-install-recommends python3 python3-venv \
    && rm -rf /var/lib/apt/lists/*
RUN python3 -m venv /opt/maturin \
    && /opt/maturin/bin/pip install --no-cache-dir "maturin>=1.5,<2"

WORKDIR /src
# manifests first, so that the dependency download is cached across source changes
COPY Cargo.toml Cargo.lock ./
COPY crates ./crates
RUN cargo fetch --locked
COPY pyproject.toml README.md ./
COPY geom ./geom
COPY service ./service
RUN /opt/maturin/bin/maturin build --release --locked --out /dist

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

COPY --from=builder /dist/*.whl /tmp/wheels/
# the wheel's `service` extra: FastAPI, uvicorn, prometheus-client
RUN for wheel in /tmp/wheels/*.whl; do pip install "${wheel}[service]"; done \
    && rm -rf /tmp/wheels

RUN useradd --system --uid 10001 --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin geom
USER geom
WORKDIR /tmp

ENV GEOM_HOST=0.0.0.0 \
    GEOM_PORT=8000
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:%s/healthz' % os.environ.get('GEOM_PORT', '8000'), timeout=4)"]

ENTRYPOINT ["tini", "--", "geom", "serve"]
