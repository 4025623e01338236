global:
  scrape_interval: 15s
scrape_configs:
  - job_name: uavwpt-api
    static_configs:
      - targets: ["api:8000"]
  - job_name: uavwpt-workers  # every replica of the scaled `worker` service
    dns_sd_configs:
      - names: ["worker"]
        type: A
        port: 9100
