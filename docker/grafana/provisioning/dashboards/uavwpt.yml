apiVersion: 1
providers:
  - name: uavwpt
    folder: uavwpt
    type: file
    options:
      path: /var/lib/grafana/dashboards
