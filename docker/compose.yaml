# docker compose -f docker/compose.yaml up --build
# Scale workers: add worker-N services, or `docker compose up --scale worker-1=4`.
name: uavwpt

x-env: &env
  UAVWPT_REDIS_URL: redis://redis:6379/0
  UAVWPT_QUEUE_NAME: uavwpt
  UAVWPT_RESULT_TTL_S: "86400"
  UAVWPT_JOB_RETRIES: "1"
  UAVWPT_HEARTBEAT_TIMEOUT_S: "10"

services:
  redis:
    image: redis:7-alpine
    command: ["redis-server", "--save", "", "--appendonly", "no"]

  api:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: uavwpt:latest
    command: ["uavwpt", "serve", "--host", "0.0.0.0", "--port", "8000"]
    environment: *env
    ports: ["8000:8000"]
    depends_on: [redis]

  worker-1:
    image: uavwpt:latest
    command: ["uavwpt", "worker", "--name", "worker-1", "--metrics-port", "9100"]
    environment: *env
    depends_on: [redis, api]

  worker-2:
    image: uavwpt:latest
    command: ["uavwpt", "worker", "--name", "worker-2", "--metrics-port", "9100"]
    environment: *env
    depends_on: [redis, api]

  prometheus:
    image: prom/prometheus:v3.1.0
    command: ["--config.file=/etc/prometheus/prometheus.yml"]
    volumes: ["./prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["9090:9090"]
    depends_on: [api]

  grafana:
    image: grafana/grafana:11.4.0
    environment:
      GF_AUTH_ANONYMOUS_ENABLED: "true"
      GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    ports: ["3000:3000"]
    depends_on: [prometheus]
