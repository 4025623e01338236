global:
  scrape_interval: 15s
scrape_configs:
  - job_name: uavwpt-api
    static_configs:
      - targets: ["api:8000"]
  - job_name: uavwpt-workers
    static_configs:
      - targets: ["worker-1:9100", "worker-2:9100"]
