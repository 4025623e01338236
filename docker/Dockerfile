# The uavwpt service image: API and workers (no torch: the service runs numpy, numba,
# onnxruntime). Build from the repository root: docker build -f docker/Dockerfile .
FROM python:3.11-slim AS build
WORKDIR /src
# the exact versions of docker/requirements.lock (`make lock`), every file's hash checked;
# then uavwpt itself without resolving anything again
COPY docker/requirements.lock ./
RUN pip install --no-cache-dir --prefix=/install --require-hashes -r requirements.lock
COPY pyproject.toml README.md ./
COPY uavwpt ./uavwpt
RUN pip install --no-cache-dir --prefix=/install --no-deps .

FROM python:3.11-slim
RUN useradd --create-home --uid 10001 uavwpt
COPY --from=build /install /usr/local
COPY models /app/models
# the kernels compiled once, here, for any x86-64 CPU (NUMBA_CPU_NAME=generic: the cache
# is keyed by the CPU, and a host's own name would miss on another host), into a cache the
# service user reads; a container then loads them in about a second instead of compiling
# them for minutes (docs/cold-start.md)
ENV UAVWPT_MODELS_DIR=/app/models \
    NUMBA_CACHE_DIR=/app/numba-cache \
    NUMBA_CPU_NAME=generic \
    PYTHONUNBUFFERED=1
WORKDIR /app
RUN mkdir -p /app/numba-cache && uavwpt warm-up && chown -R uavwpt /app/numba-cache
USER uavwpt
EXPOSE 8000
HEALTHCHECK --interval=10s --timeout=3s CMD python -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz')"
CMD ["uavwpt", "serve", "--host", "0.0.0.0", "--port", "8000"]
