# docker compose -f docker/compose.yaml --env-file docker/.env up --build
# (copy docker/env.example to docker/.env and set the secrets first)
# More workers: docker compose ... up --scale worker=4 (each names itself uniquely).
name: uavwpt

x-env: &env
  UAVWPT_REDIS_URL: "redis://:${REDIS_PASSWORD:?set REDIS_PASSWORD in docker/.env}@redis:6379/0"
  UAVWPT_QUEUE_NAME: uavwpt
  UAVWPT_RESULT_TTL_S: "86400"
  UAVWPT_JOB_RETRIES: "1"
  UAVWPT_HEARTBEAT_TIMEOUT_S: "10"
  UAVWPT_API_KEYS: "${UAVWPT_API_KEYS:-}"
  UAVWPT_RATE_LIMIT: "${UAVWPT_RATE_LIMIT:-600/minute}"

services:
  redis:
    image: redis:7-alpine
    # a password, and the append-only file so that queued jobs survive a restart
    command: ["redis-server", "--requirepass", "${REDIS_PASSWORD:?set REDIS_PASSWORD in docker/.env}",
              "--appendonly", "yes", "--appendfsync", "everysec", "--save", ""]
    volumes: ["redis-data:/data"]
    restart: unless-stopped
    mem_limit: 512m
    healthcheck:
      test: ["CMD-SHELL", "REDISCLI_AUTH=\"$$REDIS_PASSWORD\" redis-cli ping | grep -q PONG"]
      interval: 10s
    environment:
      REDIS_PASSWORD: "${REDIS_PASSWORD:?set REDIS_PASSWORD in docker/.env}"

  api:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: uavwpt:latest
    command: ["uavwpt", "serve", "--host", "0.0.0.0", "--port", "8000"]
    environment: *env
    # loopback by default: put a TLS proxy in front, or set UAVWPT_BIND=0.0.0.0
    ports: ["${UAVWPT_BIND:-127.0.0.1}:8000:8000"]
    restart: unless-stopped
    mem_limit: 2g
    depends_on:
      redis: {condition: service_healthy}

  worker:
    image: uavwpt:latest
    command: ["uavwpt", "worker", "--metrics-port", "9100"]
    environment: *env
    restart: unless-stopped
    mem_limit: 2g
    deploy: {replicas: 2}
    healthcheck:  # the worker's own metrics endpoint, not the API's port
      test: ["CMD", "python", "-c",
             "import urllib.request; urllib.request.urlopen('http://127.0.0.1:9100/metrics')"]
      interval: 15s
    depends_on:
      redis: {condition: service_healthy}

  prometheus:
    image: prom/prometheus:v3.1.0
    command: ["--config.file=/etc/prometheus/prometheus.yml"]
    volumes: ["./prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["127.0.0.1:9090:9090"]
    restart: unless-stopped
    mem_limit: 512m
    depends_on: [api]

  grafana:
    image: grafana/grafana:11.4.0
    environment:
      GF_SECURITY_ADMIN_PASSWORD: "${GRAFANA_ADMIN_PASSWORD:?set GRAFANA_ADMIN_PASSWORD in docker/.env}"
      GF_AUTH_ANONYMOUS_ENABLED: "false"
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    ports: ["127.0.0.1:3000:3000"]
    restart: unless-stopped
    mem_limit: 512m
    depends_on: [prometheus]

volumes:
  redis-data: {}
